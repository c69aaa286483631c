#include "core/hierarchical_controller.hpp"

#include "core/check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "core/errors.hpp"

namespace mloco::core {

HierarchicalController::HierarchicalController(Eigen::VectorXd initial)
    : desired_position_(std::move(initial)),
      desired_velocity_(Eigen::VectorXd::Zero(desired_position_.size())),
      last_time_(-std::numeric_limits<double>::infinity()) {
  if (!desired_position_.allFinite()) throw internalError("initial desired positions", "not finite");
}

BehaviourCoordinator& HierarchicalController::addCoordinator(const std::string& name, double duration) {
  for (const auto& p : phases_)
    if (p.coordinator->name() == name) throw internalError("coordinator " + name, "added twice");
  Phase p;
  p.coordinator = std::make_unique<BehaviourCoordinator>(name, duration, actuatorCount());
  phases_.push_back(std::move(p));
  return *phases_.back().coordinator;
}

HierarchicalController::Phase& HierarchicalController::phase(const std::string& name) {
  for (auto& p : phases_)
    if (p.coordinator->name() == name) return p;
  throw internalError("coordinator " + name, "no such coordinator");
}

const HierarchicalController::Phase& HierarchicalController::phase(const std::string& name) const {
  return const_cast<HierarchicalController*>(this)->phase(name);
}

BehaviourCoordinator& HierarchicalController::coordinator(const std::string& name) {
  return *phase(name).coordinator;
}

const BehaviourCoordinator& HierarchicalController::coordinator(const std::string& name) const {
  return *phase(name).coordinator;
}

BehaviourController& HierarchicalController::behaviour(const std::string& name) const {
  for (const auto& p : phases_)
    if (auto* b = p.coordinator->find(name)) return *b;
  throw internalError("behaviour " + name, "no coordinator drives it");
}

void HierarchicalController::checkNames() const {
  std::set<std::string> driven;
  for (const auto& p : phases_)
    for (const auto* b : p.coordinator->behaviours())
      if (!driven.insert(b->name()).second)
        throw internalError("behaviour " + b->name(), "driven by two coordinators");
  for (const auto& p : phases_)
    for (const auto& m : p.coordinator->modulated())
      if (!driven.count(m))
        throw internalError("coordinator " + p.coordinator->name(),
                            "modulates '" + m + "', which no coordinator drives");
}

void HierarchicalController::startCoordinator(const std::string& name, double t_start) {
  if (!std::isfinite(t_start)) throw internalError("coordinator " + name, "start time is not finite");
  checkNames();
  Phase& p = phase(name);
  p.pending = true;
  p.start_time = t_start;
}

void HierarchicalController::stopCoordinator(const std::string& name, double t) {
  Phase& p = phase(name);
  p.pending = false;
  for (auto* b : p.coordinator->behaviours()) b->halt(t);
}

bool HierarchicalController::coordinatorStarted(const std::string& name) const {
  return phase(name).started;
}

double HierarchicalController::coordinatorStartTime(const std::string& name) const {
  const Phase& p = phase(name);
  return p.started || p.pending ? p.start_time : std::numeric_limits<double>::quiet_NaN();
}

bool HierarchicalController::coordinatorFinished(const std::string& name) const {
  const Phase& p = phase(name);
  if (!p.started || p.pending) return false;
  for (const auto* b : p.coordinator->behaviours())
    if (b->status() != BehaviourStatus::Finished) return false;
  return true;
}

double HierarchicalController::effectiveActivation(const std::string& behaviour) const {
  double r = 1.0;
  for (const auto& p : phases_)
    if (p.coordinator->addresses(behaviour)) r *= p.coordinator->activation(behaviour);
  return r;
}

void HierarchicalController::activate(Phase& p, double t) {
  for (auto* b : p.coordinator->behaviours()) b->halt(t);  // a restart ends the previous run
  for (auto& other : phases_) {
    if (&other == &p || !other.started) continue;
    for (auto* ob : other.coordinator->behaviours()) {
      if (ob->status() != BehaviourStatus::Running) continue;
      bool shared = false;
      for (const auto& prim : ob->primitives())
        for (const auto* b : p.coordinator->behaviours()) shared = shared || b->drives(prim.actuator);
      if (shared) ob->halt(t);
    }
  }
  for (auto* b : p.coordinator->behaviours()) {
    Activation a;
    a.phase_start = p.start_time;
    a.phase_duration = p.coordinator->duration();
    a.r = effectiveActivation(b->name());
    a.shift = p.coordinator->timing(b->name());
    b->activate(a);
  }
  p.pending = false;
  p.started = true;
  p.order = next_order_++;
}

void HierarchicalController::update(double t) {
  if (!std::isfinite(t) || t < last_time_)
    throw Error(ExitCode::Internal, "HierarchicalController::update: time " + std::to_string(t) +
                                        " is not finite or went backwards");
  last_time_ = t;
  // Pending starts take effect in the order of their start times (ties: insertion order).
  std::vector<Phase*> due;
  for (auto& p : phases_)
    if (p.pending && p.start_time <= t) due.push_back(&p);
  std::stable_sort(due.begin(), due.end(),
                   [](const Phase* a, const Phase* b) { return a->start_time < b->start_time; });
  for (auto* p : due) activate(*p, t);

  std::vector<Phase*> running;
  for (auto& p : phases_)
    if (p.started) running.push_back(&p);
  std::sort(running.begin(), running.end(),
            [](const Phase* a, const Phase* b) { return a->order < b->order; });
  desired_velocity_.setZero();  // held actuators rest
  for (auto* p : running) {
    for (auto* b : p->coordinator->behaviours()) {
      const auto s = b->status();
      if (s != BehaviourStatus::Idle && s != BehaviourStatus::Running) continue;
      b->tick(t);
      const auto& prims = b->primitives();
      for (std::size_t i = 0; i < prims.size(); ++i) {
        desired_position_[prims[i].actuator] = b->setpoints()[i].position;
        desired_velocity_[prims[i].actuator] = b->setpoints()[i].velocity;
      }
    }
  }
}

std::vector<std::string> HierarchicalController::activeBehaviours() const {
  std::vector<std::string> out;
  for (const auto& p : phases_)
    for (const auto* b : p.coordinator->behaviours())
      if (b->status() == BehaviourStatus::Running) out.push_back(b->name());
  return out;
}

bool HierarchicalController::isActive(const std::string& name) const {
  return behaviour(name).status() == BehaviourStatus::Running;
}

}  // namespace mloco::core
