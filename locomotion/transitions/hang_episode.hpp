#pragma once
// One episode of the hang transitions: the robot standing (at a position and yaw, in a posture)
// or hanging (StartSpec hang), a chain of modes made by ModeRegistry::builtIn() run through the
// ControlLoop one after the other (each must succeed before the next takes over with the handover),
// then optionally a follow-up mode for a while (the hold on the branch, a short walk) to show the
// handover. Measured on the way: durations, falls, torque and joint-rate ratios, self-contact.
// Also the seeded variations of the tests and the docs' 20-seed figures.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "locomotion/mode_registry.hpp"
#include "robots/robot_model.hpp"
#include "world/recording.hpp"
#include "world/world_spec.hpp"

namespace mloco::locomotion::transitions {

struct HangEpisodeSetup {
  world::WorldSpec world;
  std::shared_ptr<const robots::RobotModel> model;
  world::StartSpec start;          ///< stand (position, yaw, posture) or hang
  std::vector<std::string> modes;  ///< registry names, run in this order
  ModeGoal goal;                   ///< for every mode (model and world filled in)
  std::vector<ModeGoal> goals;     ///< or one per mode, in the order of `modes` (overrides `goal`)
  std::string follow;              ///< a mode to run after the last one succeeded ("" = none)
  ModeGoal follow_goal;            ///< its goal
  /// Or makes the follow-up from the desired posture in force at the switch (e.g. a hold of it).
  std::function<std::unique_ptr<ModeController>(const Eigen::VectorXd& q_des)> follow_factory;
  double follow_time = 0.0;  ///< [s] how long the follow-up runs
  double limit = 20.0;       ///< [s] simulated, at most
  std::uint32_t seed = 1;
  double friction_scale = 1.0;  ///< on the ground's friction
  double tracker_noise = 0.0;   ///< [m] per axis
  bool record = false;          ///< keep a recording (HangEpisodeResult::recorder)
  /// Called after every step with the state and the active mode (probes, dev traces).
  std::function<void(const RobotState&, const ModeController&)> observe;
};

struct HangEpisodeResult {
  bool succeeded = false;  ///< every mode succeeded (and the follow-up did not fail or fall)
  bool fell = false;
  bool diverged = false;
  std::string message;            ///< why not ("" when it succeeded)
  std::vector<double> durations;  ///< [s] per mode that ended, from its start to its success
  bool follow_ok = false;         ///< the follow-up ran its time without failing or falling
  bool hooks_holding_at_end = false;
  int soles_on_ground_at_end = 0;
  double max_torque_ratio = 0.0;
  std::string max_torque_joint;
  double max_torque_time = 0.0;  ///< [s] when it was first reached
  double max_speed_ratio = 0.0;  ///< largest |qd| / velocity limit over joints and steps
  std::string max_speed_joint;
  double max_self_penetration = 0.0;  ///< [m]
  std::string max_self_penetration_pair;
  std::vector<Eigen::Vector3d> grasps_in_grip;  ///< per grasp formed: the branch axis in the grip frame [m]
  double duration = 0.0;                        ///< [s] simulated in all
  std::shared_ptr<world::Recorder> recorder;
};

HangEpisodeResult runHangEpisode(const HangEpisodeSetup& setup);

/// A seeded variation of the tests: mass x[0.9, 1.1], ground friction x[0.6, 1.2], start offset
/// within +-5 cm on each axis, heading within +-10 deg (the same for a given seed).
struct HangVariation {
  double mass_scale = 1.0;
  double friction_scale = 1.0;
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();  ///< [m]
  double yaw = 0.0;                                  ///< [rad]
  static HangVariation ofSeed(std::uint32_t seed);
};

}  // namespace mloco::locomotion::transitions
