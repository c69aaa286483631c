#pragma once
// One episode of a mode transition: the robot started as the `from` side asks (standing in the
// semantics' `stand` posture, in the knuckle stance, lying on its back or front, or hanging from a
// branch with both hands), the transition's mode created by name through ModeRegistry::builtIn()
// (the pair -> name table below), run through the ControlLoop until it succeeds, fails, falls or
// the duration ends, measured on the way (torque and joint-rate ratios). Optionally the next mode
// then takes over in the same episode (the ControlLoop's handover) and runs for a while, to show
// that it can start from the transition's end posture.
#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "locomotion/mode_registry.hpp"
#include "robots/robot_model.hpp"
#include "world/recording.hpp"
#include "world/world_spec.hpp"

namespace mloco::locomotion::transitions {

/// The registry name of the transition from `from` to `to` (biped, quadruped, hang, lying), or ""
/// when the table has none.
std::string transitionModeName(const std::string& from, const std::string& to);

struct TransitionSetup {
  world::WorldSpec world;
  std::shared_ptr<const robots::RobotModel> model;
  std::string from = "biped";  ///< biped, quadruped, hang or lying
  std::string to = "quadruped";
  Eigen::Vector2d at{0.0, 0.0};                                    ///< ground starts: where [m]
  double yaw = 0.0;                                                ///< ground starts: heading [rad]
  world::StartSpec::Lying lying = world::StartSpec::Lying::Front;  ///< from lying: which side
  double lying_turn = 0.0;  ///< [rad] from lying: turned further towards the left side (StartSpec)
  std::string branch;       ///< from hang (or to hang): the branch ("" = the world's first)
  std::uint32_t seed = 1;
  double friction_scale = 1.0;  ///< on the ground's friction
  double tracker_noise = 0.0;   ///< [m]
  double duration = 20.0;       ///< [s] simulated, at most, for the transition
  bool record = false;
  /// After a success: this mode takes over ("" = none) with `then_goal` for `then_duration` [s].
  std::string then_mode;
  ModeGoal then_goal;
  double then_duration = 0.0;
};

struct TransitionResult {
  std::string from, to, mode;
  bool succeeded = false;
  bool fell = false;
  std::string fall_cause;
  bool diverged = false;
  std::string message;    ///< the mode's: why it succeeded or failed
  double duration = 0.0;  ///< [s] from the start to the transition's success (or its end)
  double max_torque_ratio = 0.0;
  std::string max_torque_joint;
  double max_speed_ratio = 0.0;
  std::string max_speed_joint;
  double over_speed_share = 0.0;        ///< share of the steps with a joint beyond its rate limit
  double max_desired_rate_ratio = 0.0;  ///< the desired trajectory's fastest change / rate limit
  Eigen::Vector3d final_com = Eigen::Vector3d::Zero();
  /// The next mode, when one ran: whether it ran its time (or reached its goal) without failing.
  bool then_ok = false;
  std::string then_message;
  double then_distance = 0.0;  ///< [m] COM moved in the ground plane while it ran
  double episode_time = 0.0;   ///< [s] simulated in all
  double wall_time = 0.0;      ///< [s]
  std::shared_ptr<world::Recorder> recorder;
};

/// A seeded variation of the robot and the start (issue 12's robustness set): mass x0.9-1.1,
/// ground friction x0.6-1.2, start offset +-5 cm per axis, heading +-10 deg; the same seed gives
/// the same variation.
struct Variation {
  double mass_scale = 1.0;
  double friction_scale = 1.0;
  Eigen::Vector2d offset{0.0, 0.0};  ///< [m]
  double yaw = 0.0;                  ///< [rad]
};
Variation seededVariation(std::uint32_t seed);

/// Runs one episode; core::Error (Usage) for a pair with no transition ("not available yet"),
/// InputError for a bad start (branch).
TransitionResult runTransition(const TransitionSetup& setup,
                               const std::function<void(double)>& progress = {});

}  // namespace mloco::locomotion::transitions
