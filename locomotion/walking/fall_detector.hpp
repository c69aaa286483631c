#pragma once
// When a walking robot has fallen, from what it senses: its trunk tilted beyond a threshold (the
// root link's z axis from vertical, from RobotState), or the ground pressing on a link that is no
// end effector's contact link (a knee, the trunk, the head: the world's contact points, as skin
// sensors would report them). Shared by the ground modes (biped, quadruped); thresholds are data
// (the embedded locomotion/walking/walking_params.yaml).
#include <optional>
#include <string>
#include <vector>

#include "locomotion/common/robot_state.hpp"
#include "robots/robot_model.hpp"
#include "world/world.hpp"

namespace mloco::core {
class YamlNode;
}

namespace mloco::locomotion::walking {

struct FallLimits {
  double max_tilt = 1.1;           ///< [rad]
  double min_contact_force = 5.0;  ///< [N]

  /// The embedded walking_params.yaml (`walking.fall`).
  static FallLimits defaults();
  /// `base` with the keys of `node` (the `fall:` map); unknown keys refused.
  static FallLimits read(const core::YamlNode& node, FallLimits base);
};

/// A detected fall: when and why.
struct Fall {
  double time = 0.0;  ///< [s]
  std::string cause;  ///< "trunk tilted 1.3 rad" or "l_knee... on the ground"
};

class FallDetector {
 public:
  explicit FallDetector(const robots::RobotModel& model, FallLimits limits = FallLimits::defaults());

  /// The trunk's tilt from vertical [rad].
  static double tilt(const RobotState& state);
  /// A fall by the trunk's tilt alone (what a mode can see), or nothing.
  std::optional<Fall> checkTilt(const RobotState& state) const;
  /// A fall by the tilt or by a ground contact on a link that is no end effector's contact link.
  std::optional<Fall> check(const RobotState& state, const std::vector<world::ContactPoint>& contacts) const;
  const FallLimits& limits() const { return limits_; }

 private:
  const robots::RobotModel& model_;
  FallLimits limits_;
  std::vector<bool> allowed_;  ///< per link: an end effector's contact link
};

}  // namespace mloco::locomotion::walking
