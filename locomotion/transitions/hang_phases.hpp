#pragma once
// The motion layer the hang transitions share: a core::HierarchicalController whose coordinators
// are the transition's phases, started one after the other when the controller's events say so
// (a phase's end, a grasp, a touchdown). Each phase drives one behaviour per limb group (left arm,
// right arm, left leg, right leg, the grippers) with one clamped cubic primitive per joint, from
// the desired posture in force when the phase starts to the phase's target, with zero rate at both
// ends: desired trajectories never step, whatever the posture the phase is handed.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/hierarchical_controller.hpp"
#include "locomotion/mode_controller.hpp"
#include "robots/robot_model.hpp"

namespace mloco::locomotion::transitions {

/// A set of joints one behaviour drives (q indices).
struct LimbGroup {
  std::string name;
  std::vector<int> joints;
};

/// The limb groups of a robot from its semantics: left_arm, right_arm (without the grippers),
/// left_leg, right_leg, grippers; InputError naming the role when a joint is missing.
std::vector<LimbGroup> limbGroups(const robots::RobotModel& model, const std::string& who);

/// The standing robot's helpers shared by the hang transitions (all from the model).
class StandingBody {
 public:
  explicit StandingBody(const robots::RobotModel& model, double gravity);

  /// `q` with both ankles tilted so that the COM of posture `q` is over them again (arms held
  /// forward put it ahead of the ankles): the whole robot leans back about them.
  Eigen::VectorXd leanedBack(Eigen::VectorXd q) const;
  /// Feeds `share` of the weight's moment about each loaded sole's ankle forward to that ankle
  /// (half each), plus `damping` [N m s/rad] against the trunk's pitch rate: as the arms move
  /// the COM shifts, and the ankles' PD alone gives way and tilts (or rocks) the whole robot.
  void holdAnkles(const RobotState& s, double share, double damping, ControlOutput& out) const;
  /// Balance on the measured COM while standing (each loaded sole): the ankle strategy moves both
  /// ankles' desired pitch by `com_gain` [rad/m] times the COM's offset ahead of the soles'
  /// centre (plus `com_damping` [rad s/m] times its rate), so the shanks carry the body back over
  /// the feet; the hip strategy moves the hips' by `hip_com_gain` [rad/m] times that offset (flexing
  /// them when the COM is behind) and by `trunk_gain` [1] times the trunk's pitch (plus
  /// `trunk_damping` [s] times its rate), which keeps the trunk upright. All scaled by `share` in [0, 1]
  /// (ramped in, so the commands never step).
  struct Balance {
    double com_gain = 0.0, com_damping = 0.0, trunk_gain = 0.0, trunk_damping = 0.0;
    double hip_com_gain = 0.0;  ///< [rad/m] hip pitch per metre of COM offset (hip strategy)
  };
  /// The same in the frontal plane (across the trunk): the ankle strategy moves both ankles'
  /// desired roll by `com_gain` [rad/m] times the COM's offset to the trunk's left of the loaded
  /// soles' centre (plus `com_damping` [rad s/m] times its rate), tipping the shanks back over the
  /// feet; the hips' roll by `trunk_gain` [1] times the trunk's roll (plus `trunk_damping` [s] times
  /// its rate), which keeps the trunk upright over the legs. Scaled by `share` as balance().
  struct SideBalance {
    double com_gain = 0.0, com_damping = 0.0, trunk_gain = 0.0, trunk_damping = 0.0;
  };
  void balanceSideways(const RobotState& s, const SideBalance& b, double share, ControlOutput& out) const;
  void balance(const RobotState& s, const Balance& b, double share, ControlOutput& out) const;
  /// Near shoulder pitch -90 deg the shoulder yaw and roll axes line up on the light shoulder
  /// link and their stiff PD loops drive it into a chatter (each motor saturating against the
  /// other at the step rate); a sagittal arm swing needs next to no yaw or roll torque there:
  /// their gains are scaled by `gain` within `zone` [rad] of it.
  void easeShoulderGimbal(const RobotState& s, double zone, double gain, ControlOutput& out) const;

 private:
  const robots::RobotModel& model_;
  double weight_;                  ///< [N]
  Eigen::Vector3d sole_to_ankle_;  ///< the ankle pitch axis in the sole frame [m]
};

class PhaseSequence {
 public:
  /// Desired posture `q0` [rad] in force at the start; targets are clamped to `model`'s joint limits.
  PhaseSequence(const robots::RobotModel& model, std::vector<LimbGroup> groups, const Eigen::VectorXd& q0);

  /// Starts phase `name` at time `t` [s]: every group's joints move over `duration` [s] from the
  /// desired posture now in force to `target` (size dof; clamped to the joint limits). Returns
  /// the coordinator's name.
  std::string start(const std::string& name, double t, double duration, const Eigen::VectorXd& target);
  /// The current phase's name ("" before the first), when it started, and whether it has ended.
  const std::string& phase() const { return phase_; }
  double phaseStart() const { return phase_start_; }
  bool phaseFinished() const;
  double elapsed(double t) const { return t - phase_start_; }

  /// Evaluates at `t` [s] into `q_des`, `qd_des`.
  void update(double t, Eigen::VectorXd& q_des, Eigen::VectorXd& qd_des);
  const Eigen::VectorXd& desired() const { return controller_.desiredPositions(); }

 private:
  std::vector<LimbGroup> groups_;
  core::HierarchicalController controller_;
  std::string phase_, coordinator_;
  double phase_start_ = 0.0;
  int count_ = 0;
  Eigen::VectorXd lower_, upper_;
};

}  // namespace mloco::locomotion::transitions
