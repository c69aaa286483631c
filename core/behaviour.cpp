#include "core/behaviour.hpp"

#include "core/check.hpp"

#include <cmath>

#include "core/errors.hpp"

namespace mloco::core {

void validateActivation(const Activation& a, const std::string& behaviour) {
  const std::string field = "behaviour " + behaviour;
  if (!std::isfinite(a.r)) throw internalError(field, "activation coefficient is not finite");
  if (!std::isfinite(a.phase_start) || !std::isfinite(a.shift.start) || !std::isfinite(a.shift.end))
    throw internalError(field, "start time or timing coefficient is not finite");
  if (!(a.phase_duration > 0.0)) throw internalError(field, "phase duration must be positive");
  if (!(a.windowEnd() > a.windowStart()))
    throw internalError(field, "timing coefficients collapse the window (start shift " +
                                   std::to_string(a.shift.start) + " s, end shift " +
                                   std::to_string(a.shift.end) + " s, duration " +
                                   std::to_string(a.phase_duration) + " s)");
}

Setpoint shapePrimitive(const CubicSpline& primitive, const Activation& a, double t) {
  const double d = a.phase_duration;
  const double y0 = primitive.value(0.0), y1 = primitive.value(d);
  const double ws = a.windowStart(), we = a.windowEnd();
  if (t < ws) return {y0, 0.0};
  if (t >= we) return {y1, 0.0};
  const double w = we - ws;
  const double warp = d / w;  // eq. (2): primitive time per window time
  const double s = (t - ws) * warp;
  const double y = primitive.value(s), y_dot = primitive.derivative(s) * warp;
  const double b = y0 + (y1 - y0) * (t - ws) / w;  // eq. (3)
  const double b_dot = (y1 - y0) / w;
  return {b + a.r * (y - b), b_dot + a.r * (y_dot - b_dot)};  // eq. (1) about the base line
}

const char* toString(BehaviourStatus status) {
  switch (status) {
    case BehaviourStatus::Idle:
      return "idle";
    case BehaviourStatus::Running:
      return "running";
    case BehaviourStatus::Finished:
      return "finished";
    case BehaviourStatus::Halted:
      return "halted";
  }
  return "unknown";
}

BehaviourStatus Behaviour::tick(double t) {
  if (status_ == BehaviourStatus::Idle)
    status_ = onStart(t);
  else if (status_ == BehaviourStatus::Running)
    status_ = onRunning(t);
  return status_;
}

void Behaviour::halt(double t) {
  if (status_ != BehaviourStatus::Running) return;
  onHalted(t);
  status_ = BehaviourStatus::Halted;
}

void BehaviourController::addPrimitive(int actuator, CubicSpline primitive) {
  if (actuator < 0)
    throw internalError("behaviour " + name(), "negative actuator index " + std::to_string(actuator));
  if (drives(actuator))
    throw internalError("behaviour " + name(),
                        "actuator " + std::to_string(actuator) + " has two primitives");
  primitives_.push_back({actuator, std::move(primitive)});
  setpoints_.emplace_back();
}

bool BehaviourController::drives(int actuator) const {
  for (const auto& p : primitives_)
    if (p.actuator == actuator) return true;
  return false;
}

void BehaviourController::activate(const Activation& activation) {
  validateActivation(activation, name());
  activation_ = activation;
  reset();
}

BehaviourStatus BehaviourController::evaluate(double t) {
  for (std::size_t i = 0; i < primitives_.size(); ++i)
    setpoints_[i] = shapePrimitive(primitives_[i].primitive, activation_, t);
  return t >= activation_.windowEnd() ? BehaviourStatus::Finished : BehaviourStatus::Running;
}

}  // namespace mloco::core
