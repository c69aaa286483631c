#pragma once
// The locomotion supervisor: plans a route across the world's environment map (planner::RoutePlanner)
// and runs it in ONE continuous physics episode through the control loop. The route follower turns
// the route into legs (locomotion/supervisor/route_follower.hpp); each leg's controller comes from
// the mode registry and takes over at a tick boundary with the handover of the one before. Progress
// is watched against the plan; a fall is met by the get-up (when the registry has one) and a replan
// from where the robot lies; every recovery is an event in the recording and the report.
#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "locomotion/mode_registry.hpp"
#include "locomotion/supervisor/route_follower.hpp"
#include "locomotion/walking/walk_run.hpp"
#include "planner/mode_models.hpp"
#include "planner/route.hpp"
#include "robots/robot_model.hpp"
#include "robots/robot_simulation.hpp"
#include "world/recording.hpp"
#include "world/world_spec.hpp"

namespace mloco::locomotion::supervisor {

/// Where a change of mode (a transition leg: the way down off a branch, the get-up after a fall,
/// ...) starts in a traverse: what a replay of it alone needs (a simulation built as the
/// episode's, restored to the snapshot, the controller made from `goal` and handed `handover`).
/// A test hook (TraverseSetup::at_change).
struct ChangeStart {
  world::WorldSpec world;  ///< as simulated (the ground's friction varied)
  robots::SimulationSnapshot snapshot;
  robots::StartPose built_at;
  robots::SimulationOptions options;
  Handover handover;
  std::string controller;
  ModeGoal goal;  ///< its model and world pointers are the traverse's: set them again
};

struct TraverseSetup {
  world::WorldSpec world;
  /// The world the planner's map is made from, when it differs from the one simulated (a map that
  /// is out of date: a wall the map does not show). Empty: `world`.
  std::optional<world::WorldSpec> plan_world;
  BlockedStretch blocked;
  std::shared_ptr<const robots::RobotModel> model;
  Eigen::Vector2d from{0.0, 0.0};  ///< [m] in W
  Eigen::Vector2d to{0.0, 0.0};    ///< [m] in W
  planner::ModeSet modes = planner::ModeSet::defaults();
  std::uint32_t seed = 1;
  double time_limit = 600.0;    ///< [s] simulated, for the whole traverse
  double plan_budget = 2.0;     ///< [s] wall clock per plan
  double resolution = 0.1;      ///< [m] of the environment map
  double goal_tolerance = 0.3;  ///< [m] the COM this near the goal counts as reached
  int max_replans = 3;
  /// A branch leg whose free hand misses in the episode is rehearsed again from a snapshot of
  /// the hang the miss leaves and run again from the branch still held, at most this often.
  int max_grasp_retries = 2;
  /// Test hook (a forced missed grasp): called with the first branch leg's learned coefficients
  /// (one vector per gap) before the episode runs them; it may spoil them.
  std::function<void(std::vector<Eigen::VectorXd>&)> spoil_first_leg;
  /// Test hook: called as each transition leg starts (before its controller takes over); true
  /// stops the traverse there (not reached, "stopped by the test hook").
  std::function<bool(const ChangeStart&)> at_change;
  double friction_scale = 1.0;  ///< on the ground's friction
  double tracker_noise = 0.0;   ///< [m] per axis
  /// A disturbance to test recovery: a horizontal force on the trunk from `push->at` [s], in the
  /// direction `push_angle` [rad] from the robot's heading at that moment (pi/2 = to its left).
  std::optional<walking::Push> push;
  double push_angle = 1.5707963267948966;
  bool record = false;
  /// Called about every 0.2 s of simulated time: the leg's label, its mode, the distance to the goal.
  std::function<void(const std::string& leg, const std::string& mode, double to_go, double t)> progress;
  /// Makes the controllers (default: ModeRegistry::builtIn()).
  std::shared_ptr<const ModeRegistry> registry;
  /// The brachiation style of branch legs ("overhand" or "sidehand"): the one rehearsed first.
  std::string brachiation_style = "sidehand";
  /// A branch leg whose rehearsal in that style does not learn every gap is rehearsed in the other
  /// style from the same snapshot (its trials count too), and runs in the style that learned.
  bool other_style = true;
};

struct LegReport {
  std::string kind;        ///< "segment", "settle" (the stance held before a change) or "transition"
  std::string controller;  ///< the registry name that ran it
  std::string from, to;    ///< planner modes at its start and end
  std::string label;
  double planned_time = 0.0;   ///< [s]
  double executed_time = 0.0;  ///< [s]
  bool succeeded = false;
  std::string message;
  int plan = 0;  ///< which plan it came from (0 = the first, k = after the k-th replan)
  double max_speed_ratio = 0.0;  ///< the leg's largest measured joint rate against its limit
  std::string max_speed_joint;   ///< ... and its joint ("" when the leg ran no step)
};

struct TraverseEvent {
  double time = 0.0;  ///< [s]
  /// "fall", "blocked", "penalised", "get_up", "replan", "missed_grasp", "retry", "rehearse",
  /// "learned", "push", "note"
  std::string what;
  std::string text;
};

struct TraverseResult {
  bool reached = false;
  bool diverged = false;
  bool unreachable = false;    ///< the planner proved the goal unreachable from the start
  std::string message;         ///< why not reached ("" when reached)
  double planned_time = 0.0;   ///< [s] of the first plan, with a settle (kSettleTime) before each change from a ground mode
  double executed_time = 0.0;  ///< [s] simulated
  double wall_time = 0.0;      ///< [s]
  int replans = 0, falls = 0, missed_grasps = 0, blocked = 0;
  /// Brachiation trials rehearsed from snapshots of the episode to learn the branch legs' motions
  /// (locomotion/brachiation/brachiation_learning.hpp), every one counted.
  int learning_trials = 0;
  std::vector<LegReport> legs;
  std::vector<planner::Route> plans;  ///< the first plan and every replan
  std::vector<TraverseEvent> events;
  std::vector<Eigen::Vector2d> trace;  ///< the COM in the ground plane every 0.1 s [m]
  Eigen::Vector2d final_position{0.0, 0.0};
  double max_torque_ratio = 0.0;
  /// Over the episode's own steps (not the rehearsals'): the largest joint rate against its limit,
  /// that joint's name, and the share of steps with some joint beyond its limit.
  double max_speed_ratio = 0.0;
  std::string max_speed_joint;
  double over_speed_share = 0.0;
  std::shared_ptr<world::Recorder> recorder;  ///< when TraverseSetup::record
};

/// Plans and runs the traverse. InputError for a start or goal off the map; the planner's proof
/// of unreachability is a result (unreachable = true), not an exception.
TraverseResult traverse(const TraverseSetup& setup);

}  // namespace mloco::locomotion::supervisor
