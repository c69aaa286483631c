#pragma once
// Brachiation by the hierarchical behaviour controller (paper Fig. 10): coordinator "preliminary
// swing" (leg swing, body rotation 1) pumps the pendulum until its amplitude suffices; coordinator
// "locomotion" (leg stretch, body rotation 2, body lift, arm reaching) carries the free hand to the
// next branch. The free gripper is armed so it closes when the hand reaches the branch; the
// trailing hand lets go only after the free arm's force sensor confirms the catch. With several
// gaps a "secondary swing" (the latter half of the preliminary swing) follows each catch.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "core/hierarchical_controller.hpp"
#include "locomotion/mode_controller.hpp"

namespace mloco::locomotion::brachiation {

enum class Style { Overhand, Sidehand };
const char* toString(Style style);

/// The six learned coefficients (r3, r4, r5, r6, t3, t4) of the locomotion coordinator.
constexpr int kCoefficientCount = 6;
/// Learner entry i -> behaviour and kind (activation r or relative timing tau).
std::vector<std::string> coefficientNames();

struct SwingParams {
  double period = 2.0;          ///< primitive period of one leg-swing cycle [s]
  double hip_amplitude = 1.2;   ///< hip pitch amplitude at the swing frequency [rad]
  double hip_phase = 0.0;       ///< its phase after the back extreme [rad]
  double hip_lift = 0.0;        ///< extra hip flexion at the bottoms (twice the frequency) [rad]
  double knee_amplitude = 0.0;  ///< knee flexion at the bottoms (twice the frequency) [rad]
  double required_amplitude = 0.7;   ///< back-extreme swing angle that starts locomotion [rad]
  double secondary_required = 0.7;  ///< the same for the secondary swing (one hand) [rad]
  int max_cycles = 14;          ///< swing cycles before giving up
  double arm_return_time = 0.8;  ///< arms back to the hanging posture after a catch [s]
};

struct LocomotionParams {
  double duration = 1.2;           ///< t_st^{m+1} - t_st^m of the locomotion coordinator [s]
  double sidehand_duration = 1.4;  ///< the same for side-hand (the paper's side-hand is slower) [s]
  double catch_force = 15.0;       ///< |grasp force| that confirms a catch [N]
  double confirm_time = 0.02;      ///< the force must last this long [s]
  double arm_clearance = 0.08;     ///< arm the free gripper once this far from the old branch [m]
  double give_up_after = 0.6;      ///< after the coordinator's window without a catch [s]
};

/// One gap: from the branch both (or the support) hand(s) hold to the next branch.
struct Gap {
  int from_branch = -1;
  int to_branch = -1;
  std::string support;  ///< side that stays ("l" or "r")
  std::string free;     ///< side that reaches
};

/// Events of one episode, in simulated time [s] (NaN when it did not happen).
struct BrachiationEvents {
  std::vector<double> release;       ///< free hand opened, per gap
  std::vector<double> catch_time;    ///< free hand closed on the target, per gap
  std::vector<double> confirmed;     ///< force sensor confirmed, trailing hand opened, per gap
  double locomotion_start = 0.0;     ///< first locomotion coordinator start
};

class BrachiationController : public ModeController {
 public:
  /// `gaps` in order; `coefficients[g]` are the six coefficients of gap g (all 1 = as designed).
  BrachiationController(Style style, std::vector<Gap> gaps,
                        std::vector<Eigen::VectorXd> coefficients, SwingParams swing = {},
                        LocomotionParams locomotion = {});

  std::string name() const override { return "brachiation"; }
  bool configure(const robots::RobotModel& model) override;
  bool canActivate(const robots::RobotSimulation& sim) const override;
  void activate(robots::RobotSimulation& sim) override;
  ControlOutput update(robots::RobotSimulation& sim, double t, double dt) override;
  void deactivate(robots::RobotSimulation& sim) override;

  /// The gap whose swing has just reached the required amplitude (its locomotion starts at the
  /// next update), -1 otherwise. A learning run snapshots the simulation at this point.
  int readyGap() const { return ready_gap_; }
  /// Skips the swing: locomotion of gap `gap` starts at time t from the desired joint positions
  /// `q_des` [rad] (used after restoring a snapshot taken when readyGap() == gap, with the
  /// readyDesired() of that run). Earlier gaps count as done.
  void startLocomotionAt(double t, const Eigen::VectorXd& q_des, int gap = 0);
  /// Desired joint positions [rad] when the last swing became ready.
  const Eigen::VectorXd& readyDesired() const { return ready_q_; }
  /// Replaces the coefficients of gap g (before its locomotion starts).
  void setCoefficients(int gap, const Eigen::VectorXd& r);

  int gapsDone() const { return gaps_done_; }
  const BrachiationEvents& events() const { return events_; }
  const std::vector<Gap>& gaps() const { return gaps_; }
  /// Back-extreme swing angles measured by the tracker during the swings [rad].
  const std::vector<double>& swingAmplitudes() const { return amplitudes_; }
  const core::HierarchicalController& behaviours() const { return *hc_; }

 private:
  enum class Phase { Swing, Locomotion, Caught, Done, Failed };
  void buildSwing(const std::string& name, int gap, bool secondary);
  void buildLocomotion(int gap);
  void buildArmReturn(int gap);
  void beginLocomotion(robots::RobotSimulation* sim, double t);
  bool swingExtreme(const robots::RobotSimulation& sim, double* amplitude);
  int q(const std::string& joint) const;
  double duration() const;  ///< of this style's locomotion coordinator [s]

  Style style_;
  std::vector<Gap> gaps_;
  std::vector<Eigen::VectorXd> coefficients_;
  SwingParams swing_;
  LocomotionParams loco_;
  const robots::RobotModel* model_ = nullptr;
  Eigen::VectorXd q0_;
  std::unique_ptr<core::HierarchicalController> hc_;

  Phase phase_ = Phase::Swing;
  int gap_ = 0;
  int gaps_done_ = 0;
  int ready_gap_ = -1;
  int pending_gap_ = 0;
  bool start_pending_ = false;
  double pending_start_ = 0.0;
  Eigen::VectorXd ready_q_;
  double loco_start_ = 0.0;
  double force_since_ = -1.0;
  double caught_at_ = -1.0;
  int cycles_ = 0;
  bool armed_ = false;
  std::size_t frames_seen_ = 0;
  double last_extreme_ = -1e9;
  std::vector<double> theta_;  ///< swing angle per tracker frame of the current swing [rad]
  std::vector<double> amplitudes_;
  BrachiationEvents events_;
};

}  // namespace mloco::locomotion::brachiation
