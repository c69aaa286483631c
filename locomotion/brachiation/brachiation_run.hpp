#pragma once
// One brachiation learning setup: the world, the robot hanging from the first branch, the
// preliminary swing run once, and trials of the locomotion phase restored from the snapshot taken
// when the swing was ready (bit-exact, so every trial starts from the same state).
#include <Eigen/Core>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "locomotion/brachiation/brachiation_controller.hpp"
#include "locomotion/brachiation/performance.hpp"
#include "locomotion/control_loop.hpp"
#include "robots/robot_simulation.hpp"
#include "world/world_spec.hpp"

namespace mloco::locomotion::brachiation {

/// The gaps along the branches that follow the start branch in the world, `branches` branches in
/// all (hands alternate). Throws core::Error(Unreachable) when a branch is beyond the arm span
/// (twice the model's shoulder-to-grip length) or more than 0.3 m above or below the previous one,
/// core::Error(BadInput) when the world has too few branches or no hanging start.
std::vector<Gap> planGaps(const world::WorldSpec& world, const robots::RobotModel& model, int branches);

/// A run that starts from a state an episode reached (the supervisor's, when a brachiation leg
/// begins) instead of hanging still from the world's start branch.
struct ResumeState {
  robots::SimulationSnapshot snapshot;  ///< of a simulation of the same world and model
  Eigen::VectorXd q_des;                ///< the desired positions in force then [rad] (the handover)
  std::vector<Gap> gaps;                ///< the gaps to cross from there
  /// How the episode's simulation was built: its constructor's start pose and options. ODE keeps
  /// each joint's anchors and axes in its bodies' frames as computed at construction, so a
  /// simulation built in another pose and restored differs from the episode in the last bits, and
  /// over a few gaps of swinging the run from the snapshot parts from the episode's own. Unset:
  /// built hanging from the first branch (default options with RunSetup's seed).
  std::optional<robots::StartPose> built_at;
  robots::SimulationOptions options;  ///< with built_at
};

struct RunSetup {
  std::optional<ResumeState> resume;  ///< set: start from there (branches and the world's start unused)
  world::WorldSpec world;
  std::shared_ptr<const robots::RobotModel> model;
  Style style = Style::Overhand;
  int branches = 2;
  std::uint32_t seed = 1;
  BrachiationParams params = BrachiationParams::defaults();
};

struct TrialResult {
  Performance performance;   ///< of the first gap (what the learner sees)
  bool caught = false;       ///< every gap caught and confirmed
  bool held_at_end = false;  ///< the last caught branch still held at the end of the trial
  int gaps_done = 0;
  double locomotion_time = 0.0;          ///< release to catch of the first gap [s] (NaN: no catch)
  std::vector<double> locomotion_times;  ///< per gap [s]
  /// Per gap, from the previous gap's catch to this one's [s] (the first gap: release to catch;
  /// NaN: not caught). Includes the secondary swing before a later gap's locomotion.
  std::vector<double> catch_to_catch;
  double max_effort_ratio = 0.0;
  double max_speed_ratio = 0.0;  ///< largest |qd| / velocity limit over joints and steps
  std::string max_speed_joint;   ///< where it happened
  /// Per grasp formed in the trial: where the branch axis sat in the hook's grip frame [m].
  std::vector<Eigen::Vector3d> grasps_in_grip;
  /// Fastest change of a desired joint position between ticks, against the joint's velocity limit
  /// (a step in a desired trajectory shows here), and that joint.
  double max_desired_rate_ratio = 0.0;
  std::string max_desired_rate_joint;
  double max_self_penetration = 0.0;      ///< [m] deepest contact between two of the robot's links
  std::string max_self_penetration_pair;  ///< "link_a/link_b" of it
  bool diverged = false;                  ///< the episode ended because the simulation diverged (see message)
  /// The trial ended before the tracker saw a frame (e.g. the mode failed at once): no indices.
  bool unusable = false;
  /// First gap, before its catch: the target branch's axis in the free hook's grip frame G at the
  /// step its axis came closest to the grip point [m] (the hook's enclosure in G: HookGeometry),
  /// and |cos| of the angle between the branch and G's y axis then (the grasp needs >= cos 30 deg).
  Eigen::Vector3d closest_in_grip = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  double closest_axis_cos = std::numeric_limits<double>::quiet_NaN();
  std::string message;
};

/// Per tracker frame of a trial: time and the free hand of gap 0 [m] in W.
struct HandSample {
  double time = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

class BrachiationRun {
 public:
  /// Builds the world and hangs the robot from the first branch with both hands.
  explicit BrachiationRun(RunSetup setup);

  const RunSetup& setup() const { return setup_; }
  const std::vector<Gap>& gaps() const { return gaps_; }
  robots::RobotSimulation& simulation() { return *sim_; }

  /// Runs the preliminary swing until its amplitude suffices and keeps the snapshot of gap 0.
  /// `attach` is called on the episode's control loop first (to record it).
  /// Throws core::Error(Failure) when the swing does not build up.
  void prepare(const std::function<void(ControlLoop&)>& attach = {});
  /// Keeps the snapshot at the start of gap `gap`'s locomotion (after its secondary swing),
  /// reached from gap 0's snapshot with `earlier[k]` as the coefficients of gap k < gap.
  /// Throws core::Error(Failure) when an earlier gap or the secondary swing fails.
  void prepareGap(int gap, const std::vector<Eigen::VectorXd>& earlier);
  bool prepared(int gap) const;
  double readyTime(int gap = 0) const { return starts_.at(gap).time; }
  const std::vector<double>& swingAmplitudes() const { return amplitudes_; }

  /// One trial of gaps first_gap .. first_gap + gaps - 1 from the snapshot of `first_gap`
  /// (coefficients per gap from first_gap on, missing ones = the last given). Performance,
  /// hand samples and `locomotion_time` are of first_gap. `attach` is called on the trial's
  /// control loop right after the restore (to attach a recorder).
  TrialResult trial(const std::vector<Eigen::VectorXd>& coefficients, int gaps,
                    const std::function<void(ControlLoop&)>& attach = {},
                    std::vector<HandSample>* hand = nullptr, int first_gap = 0);

  PerformanceGeometry geometry(int gap) const;

 private:
  /// A configured controller for gaps 0 .. end - 1 with coefficients `r`.
  std::unique_ptr<BrachiationController> controller(int end, const std::vector<Eigen::VectorXd>& r) const;
  /// [s] of swing time allowed on top for the approach from a resumed posture.
  double approachBudget() const;
  /// Episode time limit for `gaps` gaps from time `start` [s].
  double limit(double start, int gaps) const;

  RunSetup setup_;
  std::vector<Gap> gaps_;
  robots::StartPose start_;
  std::unique_ptr<robots::RobotSimulation> sim_;
  /// Where a gap's locomotion starts: the simulation, what the controller had in force (desired
  /// positions, knee floors), the time [s].
  struct GapStart {
    robots::SimulationSnapshot snapshot;
    BrachiationController::ReadyPoint ready;
    double time = -1.0;
  };
  std::vector<GapStart> starts_;  ///< per gap; time < 0: not prepared
  std::vector<double> amplitudes_;
};

}  // namespace mloco::locomotion::brachiation
