#pragma once
// One episode of a robot in a world: the World, the OdeRobot placed at its start, the PD layer, the
// motion-capture markers, and a fixed-step loop that tracks desired joint trajectories by torque.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "robots/ode_robot.hpp"
#include "robots/pd_controller.hpp"
#include "robots/robot_model.hpp"
#include "world/motion_capture.hpp"
#include "world/world.hpp"

namespace mloco::robots {

struct SimulationOptions {
  std::uint32_t seed = 1;
  double mocap_rate = 60.0;    ///< [Hz], the paper's tracker
  double mocap_noise = 0.0;    ///< std deviation per axis [m]
  bool fixed_base = false;     ///< weld the root body to the world (test rigs)
  bool self_collision = true;  ///< links collide with each other (OdeRobot); off for test rigs only
};

/// Where and how the robot starts: root pose, joint positions, and which grippers hold at t = 0.
struct StartPose {
  Eigen::Isometry3d X_WRoot = Eigen::Isometry3d::Identity();
  Eigen::VectorXd q;
  std::vector<Side> holding;  ///< hooks closed at t = 0
};

/// The start a WorldSpec's StartSpec asks for: standing on the ground in the semantics' `stand`
/// posture (q = 0 without one), or hanging with the holding arm(s) in the `hang_left`/`hang_right`
/// posture and the grip point(s) on the branch axis, the body turned so that its COM hangs below
/// the grip. Throws InputError for a branch that does not exist, or a robot without hooks or those
/// postures.
StartPose resolveStart(const RobotModel& model, const world::WorldSpec& world, const world::StartSpec& start);

/// The markers of the simulated tracker (paper Fig. 13) as the model's semantics name them.
std::vector<world::Marker> defaultMarkers(const RobotModel& model, const OdeRobot& robot);

struct SimulationSnapshot {
  world::Snapshot world;
  RobotSnapshot robot;
};

class RobotSimulation {
 public:
  /// Builds the world and places the robot; grippers in `start.holding` must reach their branch
  /// (throws core::Error otherwise: no grasp is granted that the hand did not reach).
  RobotSimulation(const world::WorldSpec& world, const RobotModel& model, const StartPose& start,
                  const SimulationOptions& options = {});

  world::World& world() { return *world_; }
  const world::World& world() const { return *world_; }
  OdeRobot& robot() { return *robot_; }
  const OdeRobot& robot() const { return *robot_; }
  const RobotModel& model() const { return model_; }
  world::MotionCapture& mocap() { return *mocap_; }
  const world::MotionCapture& mocap() const { return *mocap_; }
  PdController& pd() { return pd_; }
  double time() const { return world_->time(); }
  double timestep() const { return world_->timestep(); }

  /// One step: PD torques towards (q_des, qd_des), clamped; world step; joint sensing; tracker.
  world::StepResult step(const Eigen::VectorXd& q_des, const Eigen::VectorXd& qd_des);
  /// Same, with motor torques given directly (still clamped at the effort limits).
  world::StepResult stepTorques(const Eigen::VectorXd& tau);

  const Eigen::VectorXd& lastTorques() const { return last_tau_; }
  /// Torques the PD layer asks for, before the motor clamp: gains scaled per joint by
  /// `gain_scale` (1 = as designed) plus the feed-forward torque `tau_ff` [N m].
  void pdTorques(const Eigen::VectorXd& q_des, const Eigen::VectorXd& qd_des,
                 const Eigen::VectorXd& gain_scale, const Eigen::VectorXd& tau_ff, Eigen::VectorXd& tau);

  /// Largest |tau| / effort over all joints and steps so far (<= 1 by the clamp).
  double maxEffortRatio() const { return max_effort_ratio_; }
  /// Name of the joint that reached maxEffortRatio.
  const std::string& maxEffortJoint() const { return max_effort_joint_; }

  /// Called after every step (recorders, probes).
  void setObserver(std::function<void(const RobotSimulation&)> observer) { observer_ = std::move(observer); }

  SimulationSnapshot snapshot() const { return {world_->snapshot(), robot_->snapshot()}; }
  void restore(const SimulationSnapshot& s);

 private:
  const RobotModel& model_;
  std::unique_ptr<world::World> world_;
  std::unique_ptr<OdeRobot> robot_;
  std::unique_ptr<world::MotionCapture> mocap_;
  PdController pd_;
  Eigen::VectorXd last_tau_;
  Eigen::VectorXd qd_;  ///< scratch for pdTorques
  double max_effort_ratio_ = 0.0;
  std::string max_effort_joint_;
  std::function<void(const RobotSimulation&)> observer_;
};

}  // namespace mloco::robots
