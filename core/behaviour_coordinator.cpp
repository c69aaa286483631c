#include "core/behaviour_coordinator.hpp"

#include "core/check.hpp"

#include <cmath>

#include "core/errors.hpp"

namespace mloco::core {

BehaviourCoordinator::BehaviourCoordinator(std::string name, double duration, int actuator_count)
    : name_(std::move(name)), duration_(duration), actuator_count_(actuator_count) {
  if (!(duration_ > 0.0) || !std::isfinite(duration_))
    throw internalError("coordinator " + name_, "duration must be positive and finite");
}

BehaviourController& BehaviourCoordinator::drive(std::unique_ptr<BehaviourController> behaviour) {
  const std::string field = "coordinator " + name_;
  if (!behaviour) throw internalError(field, "null behaviour");
  if (addresses(behaviour->name()))
    throw internalError(field, "behaviour '" + behaviour->name() + "' added twice");
  for (const auto& p : behaviour->primitives()) {
    if (p.actuator >= actuator_count_)
      throw internalError(field, "behaviour '" + behaviour->name() + "' drives actuator " +
                                     std::to_string(p.actuator) + " of only " +
                                     std::to_string(actuator_count_));
    for (const auto& other : links_)
      if (other.behaviour && other.behaviour->drives(p.actuator))
        throw internalError(field, "behaviours '" + other.name + "' and '" + behaviour->name() +
                                       "' both drive actuator " + std::to_string(p.actuator));
  }
  Link l;
  l.name = behaviour->name();
  l.behaviour = std::move(behaviour);
  links_.push_back(std::move(l));
  return *links_.back().behaviour;
}

void BehaviourCoordinator::modulate(const std::string& behaviour, double r) {
  if (addresses(behaviour))
    throw internalError("coordinator " + name_, "behaviour '" + behaviour + "' added twice");
  Link l;
  l.name = behaviour;
  links_.push_back(std::move(l));
  setActivation(behaviour, r);
}

BehaviourCoordinator::Link& BehaviourCoordinator::link(const std::string& behaviour) {
  for (auto& l : links_)
    if (l.name == behaviour) return l;
  throw internalError("coordinator " + name_, "no behaviour '" + behaviour + "'");
}

const BehaviourCoordinator::Link& BehaviourCoordinator::link(const std::string& behaviour) const {
  return const_cast<BehaviourCoordinator*>(this)->link(behaviour);
}

void BehaviourCoordinator::setActivation(const std::string& behaviour, double r) {
  if (!std::isfinite(r))
    throw internalError("coordinator " + name_ + ": " + behaviour, "activation coefficient is not finite");
  link(behaviour).r = r;
}

double BehaviourCoordinator::activation(const std::string& behaviour) const {
  return link(behaviour).r;
}

void BehaviourCoordinator::setTiming(const std::string& behaviour, const TimingShift& shift) {
  Link& l = link(behaviour);
  if (!l.behaviour)
    throw internalError("coordinator " + name_ + ": " + behaviour,
                        "timing applies only to behaviours this coordinator drives");
  Activation probe;
  probe.phase_duration = duration_;
  probe.shift = shift;
  validateActivation(probe, behaviour);
  l.shift = shift;
}

void BehaviourCoordinator::setRelativeTiming(const std::string& behaviour, double tau) {
  setTiming(behaviour, TimingShift::relative(tau, duration_));
}

TimingShift BehaviourCoordinator::timing(const std::string& behaviour) const {
  return link(behaviour).shift;
}

std::vector<BehaviourController*> BehaviourCoordinator::behaviours() const {
  std::vector<BehaviourController*> out;
  for (const auto& l : links_)
    if (l.behaviour) out.push_back(l.behaviour.get());
  return out;
}

bool BehaviourCoordinator::addresses(const std::string& behaviour) const {
  for (const auto& l : links_)
    if (l.name == behaviour) return true;
  return false;
}

std::vector<std::string> BehaviourCoordinator::modulated() const {
  std::vector<std::string> out;
  for (const auto& l : links_)
    if (!l.behaviour) out.push_back(l.name);
  return out;
}

BehaviourController* BehaviourCoordinator::find(const std::string& behaviour) const {
  for (const auto& l : links_)
    if (l.name == behaviour) return l.behaviour.get();
  return nullptr;
}

void applyCoefficients(BehaviourCoordinator& coordinator, const std::vector<CoefficientRef>& refs,
                       const Eigen::VectorXd& values) {
  if (static_cast<std::size_t>(values.size()) != refs.size())
    throw internalError(
        "coordinator " + coordinator.name(),
        std::to_string(values.size()) + " coefficients for " + std::to_string(refs.size()) + " entries");
  for (std::size_t i = 0; i < refs.size(); ++i) {
    if (refs[i].kind == CoefficientRef::Kind::Activation)
      coordinator.setActivation(refs[i].behaviour, values[i]);
    else
      coordinator.setRelativeTiming(refs[i].behaviour, values[i]);
  }
}

}  // namespace mloco::core
