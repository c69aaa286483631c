#pragma once
// Lower layer of the hierarchical behaviour controller (paper eq. 1-3): a behaviour controller owns
// one primitive trajectory per actuator it drives and outputs the desired trajectories, rescaled in
// amplitude by the activation coefficient r and shifted in time by the timing coefficients.
#include <string>
#include <vector>

#include "core/cubic_spline.hpp"

namespace mloco::core {

/// Timing coefficients of one behaviour: the window [t_st^m + start, t_st^{m+1} + end] [s].
struct TimingShift {
  double start = 0.0;  ///< t_k^m [s]
  double end = 0.0;    ///< t_k^{m+1} [s]

  /// Relative timing coefficient tau (1 = no shift): the whole window moves by
  /// (tau - 1) * duration, so learning can start from tau = 1 like every other coefficient.
  static TimingShift relative(double tau, double duration) {
    const double shift = (tau - 1.0) * duration;
    return {shift, shift};
  }
  static TimingShift absolute(double start_s, double end_s) { return {start_s, end_s}; }
};

/// Everything eq. (1)-(3) need besides the primitive, fixed when the coordinator starts.
struct Activation {
  double phase_start = 0.0;     ///< t_st^m [s]
  double phase_duration = 1.0;  ///< t_st^{m+1} - t_st^m [s], > 0
  double r = 1.0;               ///< effective activation coefficient (eq. 4 product)
  TimingShift shift;

  double windowStart() const { return phase_start + shift.start; }
  double windowEnd() const { return phase_start + phase_duration + shift.end; }
};

/// A desired actuator state: position [rad or m] and velocity [rad/s or m/s].
struct Setpoint {
  double position = 0.0;
  double velocity = 0.0;
};

/// Eq. (1)-(3) for one actuator at simulated time t [s]. `primitive` is in phase-local time
/// (0 at t_st^m, `phase_duration` at t_st^{m+1}). Before the window it holds the primitive's start
/// value, after it the end value (both with zero velocity). Throws InputError when the window
/// length is not positive or a coefficient is not finite.
Setpoint shapePrimitive(const CubicSpline& primitive, const Activation& activation, double t);

/// Throws InputError unless `activation` gives a finite r and a window of positive length.
void validateActivation(const Activation& activation, const std::string& behaviour);

/// Lifecycle state of a behaviour (BehaviorTree.CPP style).
enum class BehaviourStatus { Idle, Running, Finished, Halted };
const char* toString(BehaviourStatus status);

/// A behaviour with start/running/halted hooks. Owners call tick(); subclasses customise the hooks.
class Behaviour {
 public:
  explicit Behaviour(std::string name) : name_(std::move(name)) {}
  virtual ~Behaviour() = default;
  Behaviour(const Behaviour&) = delete;
  Behaviour& operator=(const Behaviour&) = delete;

  const std::string& name() const { return name_; }
  BehaviourStatus status() const { return status_; }

  /// Advances to simulated time t [s]: calls onStart on the first tick after reset(), onRunning
  /// while running; a finished or halted behaviour stays so until reset().
  virtual BehaviourStatus tick(double t) final;
  /// Stops a running behaviour (calls onHalted); otherwise does nothing.
  void halt(double t);
  /// Back to Idle so the next tick starts the behaviour again.
  void reset() { status_ = BehaviourStatus::Idle; }

 protected:
  /// First tick; returns Running or Finished.
  virtual BehaviourStatus onStart(double t) = 0;
  /// Later ticks; returns Running or Finished.
  virtual BehaviourStatus onRunning(double t) = 0;
  virtual void onHalted(double /*t*/) {}

 private:
  std::string name_;
  BehaviourStatus status_ = BehaviourStatus::Idle;
};

/// One primitive trajectory y_k^m for one actuator (index into the controller's actuator vector).
struct ActuatorPrimitive {
  int actuator = 0;
  CubicSpline primitive;
};

/// Behaviour controller k: outputs the desired trajectories of its actuators by eq. (1)-(3).
/// Finishes at the end of its (shifted) window. Subclasses may override the hooks to react to
/// sensors; they call the base hook to keep the setpoints current.
class BehaviourController : public Behaviour {
 public:
  explicit BehaviourController(std::string name) : Behaviour(std::move(name)) {}

  /// Adds the primitive of `actuator`, in phase-local time. One primitive per actuator.
  void addPrimitive(int actuator, CubicSpline primitive);
  const std::vector<ActuatorPrimitive>& primitives() const { return primitives_; }
  bool drives(int actuator) const;

  /// Sets the coefficients for the next run and resets to Idle (called when the coordinator
  /// starts).
  void activate(const Activation& activation);
  const Activation& activation() const { return activation_; }
  /// Setpoints of the last tick, in the order of primitives().
  const std::vector<Setpoint>& setpoints() const { return setpoints_; }

 protected:
  BehaviourStatus onStart(double t) override { return evaluate(t); }
  BehaviourStatus onRunning(double t) override { return evaluate(t); }
  /// Computes setpoints() at t; Finished once t reaches the window end.
  BehaviourStatus evaluate(double t);

 private:
  std::vector<ActuatorPrimitive> primitives_;
  std::vector<Setpoint> setpoints_;
  Activation activation_;
};

}  // namespace mloco::core
