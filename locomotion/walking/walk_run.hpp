#pragma once
// One walking episode of a ground mode (biped, quadruped): the robot standing at the start (the
// world's stand start, or the setup's position and yaw) in the start posture, the mode created by
// name through ModeRegistry::builtIn() from a ModeGoal, run through the ControlLoop until the mode
// reaches its goal, fails, falls or the duration ends; measured on the way. Nothing here knows the
// mode: the posture to start in is the setup's.
#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "locomotion/mode_registry.hpp"
#include "locomotion/walking/fall_detector.hpp"
#include "robots/robot_model.hpp"
#include "world/recording.hpp"
#include "world/world_spec.hpp"

namespace mloco::robots {
class RobotSimulation;
}

namespace mloco::locomotion::walking {

/// An external disturbance for a robustness test: a horizontal force on the trunk, lateral to the
/// robot's heading at its start (positive = to its left).
struct Push {
  double force = 0.0;     ///< [N]
  double duration = 0.0;  ///< [s]
  double at = 0.0;        ///< start time [s]
  double impulse() const { return force * duration; }
  bool activeAt(double t) const { return t >= at && t < at + duration; }
};

/// Adds `force` [N, in W] to the robot's root link (the trunk) for the coming step.
void pushTrunk(robots::RobotSimulation& sim, const Eigen::Vector3d& force);

struct WalkSetup {
  world::WorldSpec world;
  std::shared_ptr<const robots::RobotModel> model;
  std::string mode = "quadruped";
  std::string posture;  ///< the semantics' posture to start in ("" = stand)
  Eigen::Vector2d start{0.0, 0.0};
  double start_yaw = 0.0;
  /// The goal (ground fields of ModeGoal; the model and world are filled in by the run).
  ModeGoal goal;
  double duration = 60.0;  ///< [s] simulated, at most
  std::uint32_t seed = 1;
  double friction_scale = 1.0;  ///< on the ground's friction (and so every terrain's)
  double tracker_noise = 0.0;   ///< [m] per axis
  std::optional<Push> push;
  FallLimits fall = FallLimits::defaults();
  bool record = false;  ///< keep a recording (WalkResult::recorder)
  /// Makes the mode instead of ModeRegistry::builtIn() (e.g. with learned coefficients); unset =
  /// the registry's mode `mode`.
  std::function<std::unique_ptr<ModeController>(const ModeGoal&)> factory;
};

struct WalkResult {
  std::string mode;
  bool reached = false;  ///< the mode reached its goal
  bool fell = false;
  double fall_time = std::nan("");
  std::string fall_cause;
  bool diverged = false;
  std::string message;             ///< why it did not reach its goal ("" when it did)
  double distance = 0.0;           ///< [m] start to end of the COM in the ground plane
  double path_length = 0.0;        ///< [m] along the COM's ground track
  double duration = 0.0;           ///< [s] simulated
  double mean_speed = 0.0;         ///< distance / duration [m/s]
  double turn_rate = 0.0;          ///< |heading change| / duration [rad/s]
  double heading_change = 0.0;     ///< [rad] unwrapped, end minus start
  double cost_of_transport = 0.0;  ///< sum |tau qd| dt / (m g distance)
  double max_torque_ratio = 0.0;
  std::string max_torque_joint;
  double max_speed_ratio = 0.0;  ///< largest |qd| / velocity limit
  std::string max_speed_joint;
  double over_speed_share = 0.0;              ///< share of the steps with some joint beyond its rate limit
  int footsteps = 0;                          ///< touch-downs of the soles and knuckles
  Eigen::Vector2d final_position{0.0, 0.0};   ///< COM [m]
  double final_heading = 0.0;                 ///< [rad]
  double goal_error = std::nan("");           ///< [m] to a target point, when there is one
  double max_tilt = 0.0;                      ///< [rad] trunk from vertical, largest
  double wall_time = 0.0;                     ///< [s] of the episode
  std::shared_ptr<world::Recorder> recorder;  ///< when WalkSetup::record
};

/// One sample per 10 ms for plots: COM, the support's centre of pressure and the joint torques.
struct WalkSample {
  double t = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Vector3d cop = Eigen::Vector3d::Zero();  ///< over every end effector in contact
  Eigen::VectorXd tau;
};

/// Runs one episode; InputError for a bad goal, mode or start. `samples` (optional) collects
/// WalkSamples; `progress` (optional) is called every 0.1 s of simulated time with the time.
WalkResult runWalk(const WalkSetup& setup, std::vector<WalkSample>* samples = nullptr,
                   const std::function<void(double)>& progress = {});

}  // namespace mloco::locomotion::walking
