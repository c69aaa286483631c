#pragma once
// The common machinery of the ground transitions (biped_to_quadruped, quadruped_to_biped, get_up):
// a transition is a sequence of phases, each one behaviour coordinator of core's hierarchical
// behaviour controller with one behaviour per limb (left arm, right arm, left leg, right leg; the
// limbs of quadruped/knuckle_stance.hpp). A behaviour moves its limb's joints from the phase's
// start posture to its end posture along a clamped cubic-spline primitive (zero rate at both
// ends) inside its own timing window, so limbs can lead or lag within a phase. A subclass plans
// the postures (keyframes) from the model and the handed-over posture when it is activated;
// every phase is stretched so that no joint's planned rate exceeds the rate budget. Phases may
// wait for an event (the knuckles on the ground) before they start. After the last phase the
// transition succeeds once its end posture is statically stable for the settle time, measured
// from the RobotState (the required contacts made, the COM over their hull, the COM and joints
// at rest); it fails with Fell on the subclass's fall test and with Timeout when it does not settle.
#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/hierarchical_controller.hpp"
#include "locomotion/mode_controller.hpp"
#include "locomotion/quadruped/knuckle_stance.hpp"
#include "locomotion/transitions/transitions_params.hpp"

namespace mloco::locomotion::transitions {

constexpr int kLimbs = quadruped::kLimbs;

/// One phase: where every joint is at its end, how long it takes, each limb's window.
struct Keyframe {
  std::string name;
  double duration = 1.0;  ///< [s] at least (stretched to the rate budget)
  Eigen::VectorXd q;      ///< the posture at the end [rad]
  /// Per limb (quadruped::Limb order): its window as shares of the phase, start and end in [0, 1].
  std::array<std::array<double, 2>, kLimbs> window{{{0.0, 1.0}, {0.0, 1.0}, {0.0, 1.0}, {0.0, 1.0}}};
  /// The phase starts only once this holds (checked every tick after the previous phase ended).
  std::function<bool(const RobotState&)> start_when;
  double gain_scale = 1.0;        ///< on every joint's PD gains during the phase (and the settling)
  double ankle_gain_scale = 1.0;  ///< and again on the ankles' (soft ankles let the soles settle flat)
};

/// What the end posture must show to count as statically stable.
struct EndCondition {
  std::vector<robots::EndEffectorKind> contacts;  ///< each of both sides in contact
  std::vector<robots::EndEffectorKind> free;      ///< each of both sides out of contact
};

/// Statically stable by the RobotState, or why not.
struct Stability {
  bool ok = false;
  std::string why;
};
Stability checkStability(const RobotState& state, const EndCondition& end, const SettleParams& p);

/// Contact points of the four limbs (knuckle pads, soles) [m] in a level frame: x forward along
/// the heading, z up, origin at the nominal root position.
using Contacts = std::array<Eigen::Vector3d, kLimbs>;

/// The posture that puts every limb's contact at `contacts` with the trunk pitched forward by
/// `pitch` [rad] and the root at `base` [m] (the same frame); joints of no limb keep `q`.
Eigen::VectorXd solvePosture(const quadruped::QuadrupedKinematics& kin, Eigen::VectorXd q, double pitch,
                             const Eigen::Vector3d& base, const Contacts& contacts);
/// The contact points of posture q with the root at the origin pitched by `pitch`.
Contacts contactsOf(const quadruped::QuadrupedKinematics& kin, const Eigen::VectorXd& q, double pitch);
/// The whole robot's COM [m] for the root at `base` pitched by `pitch`, in the same frame.
Eigen::Vector3d comOf(const robots::RobotModel& model, const Eigen::VectorXd& q, double pitch,
                      const Eigen::Vector3d& base);

/// Keyframes that step each sole of `order` in turn from `contacts` to its place in `to` (up by
/// `height` [m] on the way, then down), half `time` [s] each, the trunk at `pitch` and `base`;
/// `q` is the posture they start from, `contacts` is updated to where they end.
std::vector<Keyframe> footSteps(const quadruped::QuadrupedKinematics& kin, const Eigen::VectorXd& q,
                                double pitch, const Eigen::Vector3d& base, Contacts& contacts,
                                const Contacts& to, const std::vector<int>& order, double time,
                                double height);
/// Whether both knuckles are on the ground.
bool knucklesDown(const RobotState& state);

/// The distance [m] of point p outside the convex hull of `points` in the plane (0 inside; for
/// one or two points the distance to the point or segment).
double distanceOutsideHull(std::vector<Eigen::Vector2d> points, const Eigen::Vector2d& p);

class TransitionController : public ModeController {
 public:
  TransitionController(std::string name, TransitionsParams params);

  /// The phases planned at activation (after activate()).
  const std::vector<Keyframe>& phases() const { return frames_; }
  /// The name of the running phase ("" before the first and "settle" after the last).
  std::string phaseName() const;

 protected:
  void onConfigure(const ModeContext& context) override;
  void onActivate(const RobotState& state, const Handover& handover) override;
  ModeResult onUpdate(const ControlInput& input, ControlOutput& out) override;

  /// The phases from the handed-over posture `q0` and the state at the handover.
  virtual std::vector<Keyframe> plan(const RobotState& state, const Eigen::VectorXd& q0) = 0;
  virtual EndCondition endCondition() const = 0;
  /// A fall, by what the robot senses, or nothing.
  virtual std::optional<std::string> fallen(const RobotState& state) const = 0;
  /// Feedback on the planned commands (every tick, after the primitives); none by default.
  virtual void balance(const RobotState& /*state*/, ControlOutput& /*out*/) {}
  /// How many attempts the transition makes (1 by default). After a failed one (a phase waited
  /// past the settle timeout for its start condition, or the end posture did not settle) the next
  /// is planned afresh: plan() from the state then and the commands in force (at rest: every
  /// phase had ended), so the desired trajectory goes on without a step.
  virtual int attempts() const { return 1; }

  const quadruped::QuadrupedKinematics& kinematics() const { return *kin_; }
  const robots::RobotModel& model() const { return *model_; }
  const TransitionsParams& params() const { return params_; }
  /// The knuckle stance of the quadruped mode's default params.
  const quadruped::Stance& stance() const { return stance_; }

 private:
  void build(const Eigen::VectorXd& q0, double t0);
  /// Starts the next phase when it is due (its event holds); true once all have started.
  void schedule(const RobotState& state);
  double stretched(const Keyframe& k, const Eigen::VectorXd& from) const;
  /// Plans and builds the phases from `state` and the posture `q0` at its time.
  void begin(const RobotState& state, const Eigen::VectorXd& q0);
  /// A failed attempt (`why`): the next one begins when attempts() allows, else Timeout.
  ModeResult attemptFailed(const RobotState& state, const std::string& why);

  TransitionsParams params_;
  const robots::RobotModel* model_ = nullptr;
  std::unique_ptr<quadruped::QuadrupedKinematics> kin_;
  quadruped::Stance stance_;
  std::unique_ptr<core::HierarchicalController> hc_;
  std::vector<Keyframe> frames_;
  std::vector<double> durations_;
  int next_ = 0;              ///< the phase to start next
  double phase_end_ = 0.0;    ///< [s] when the running phase ends
  double sequence_end_ = -1;  ///< [s] when the last phase ended (< 0 before)
  double stable_since_ = -1;  ///< [s] since when the end posture is stable (< 0: not)
  double gain_ = 1.0, ankle_gain_ = 1.0;
  std::string last_why_;
  int attempt_ = 1;  ///< the running attempt (1 = the first)
};

}  // namespace mloco::locomotion::transitions
