#pragma once
// Upper layer of the hierarchical behaviour controller: a behaviour coordinator is one phase of the
// motion (t_st^m to t_st^{m+1}) and sends activation coefficients r_k^m and timing t_k^m to its
// behaviour controllers.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "core/behaviour.hpp"

namespace mloco::core {

class BehaviourCoordinator {
 public:
  /// `duration` = t_st^{m+1} - t_st^m [s], the span of the primitives; `actuator_count` bounds
  /// the actuator indices of the driven behaviours.
  BehaviourCoordinator(std::string name, double duration, int actuator_count);

  const std::string& name() const { return name_; }
  double duration() const { return duration_; }

  /// Adds behaviour k whose primitives span this phase (r = 1, no shift). Two behaviours of one
  /// coordinator may not drive the same actuator.
  BehaviourController& drive(std::unique_ptr<BehaviourController> behaviour);
  /// Sends an extra coefficient to a behaviour another coordinator drives (eq. 4 multiplies them).
  void modulate(const std::string& behaviour, double r);

  /// r_k^m for a driven or modulated behaviour.
  void setActivation(const std::string& behaviour, double r);
  double activation(const std::string& behaviour) const;
  /// Absolute timing coefficients [s] of a driven behaviour.
  void setTiming(const std::string& behaviour, const TimingShift& shift);
  /// Relative timing tau (1 = no shift): shifts the window by (tau - 1) * duration().
  void setRelativeTiming(const std::string& behaviour, double tau);
  TimingShift timing(const std::string& behaviour) const;

  /// The driven behaviours, in the order they were added.
  std::vector<BehaviourController*> behaviours() const;
  /// Whether this coordinator sends a coefficient (driven or modulated) to `behaviour`.
  bool addresses(const std::string& behaviour) const;
  /// The names it only modulates.
  std::vector<std::string> modulated() const;
  BehaviourController* find(const std::string& behaviour) const;

 private:
  struct Link {
    std::string name;
    std::unique_ptr<BehaviourController> behaviour;  ///< null for a modulation
    double r = 1.0;
    TimingShift shift;
  };
  Link& link(const std::string& behaviour);
  const Link& link(const std::string& behaviour) const;

  std::string name_;
  double duration_;
  int actuator_count_;
  std::vector<Link> links_;
};

/// One learnable coefficient of a coordinator: a behaviour's r_k^m or its relative timing tau.
struct CoefficientRef {
  enum class Kind { Activation, RelativeTiming };
  std::string behaviour;
  Kind kind = Kind::Activation;
};

/// Writes the learner's coefficient vector into the coordinator, entry i to refs[i]
/// (e.g. (r3, r4, r5, r6, t3, t4) of the locomotion coordinator). Throws InputError on a size
/// mismatch or an unknown behaviour.
void applyCoefficients(BehaviourCoordinator& coordinator, const std::vector<CoefficientRef>& refs,
                       const Eigen::VectorXd& values);

}  // namespace mloco::core
