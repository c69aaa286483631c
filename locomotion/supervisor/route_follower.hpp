#pragma once
// Turns a planned route into legs, each one mode controller's job: a ground segment becomes one leg
// (walk to its end, passing its corners as via points), a branch segment one leg along the branches its grasp
// points lie on, and a change of mode one leg of the transition controller for that pair. The legs name their
// controllers as the mode registry knows them (ModeRegistry::builtIn()).
#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "locomotion/mode_registry.hpp"
#include "planner/route.hpp"

namespace mloco::locomotion::supervisor {

struct Leg {
  enum class Kind { Segment, Transition };
  Kind kind = Kind::Segment;
  int index = 0;              ///< the route's segment or transition
  std::string controller;     ///< registry name
  std::string from_mode;      ///< the mode the robot is in when the leg starts (the planner's name)
  std::string to_mode;        ///< and when it ends
  ModeGoal goal;              ///< model and world are filled in by the supervisor
  double planned_time = 0.0;  ///< [s] the planner's estimate for this leg
  /// > 0: the leg holds (`controller` "hold", `goal.posture`) for this long [s] and then ends.
  double hold_for = 0.0;
  std::string label;  ///< for the terminal and the recording, e.g. "quadruped to (2.40, 0.00)"
};

/// The registry name of the transition controller for a change of planner mode `from` -> `to`
/// ("biped_to_quadruped", "ground_to_hang", ...), "" when that change has none.
std::string transitionController(const std::string& from, const std::string& to);

/// How long a ground mode's stance is held before a change of mode [s]: a walk ends with the
/// robot slowing to a stop in its gait's last posture, a transition starts from the stance at rest.
constexpr double kSettleTime = 1.0;
/// [s] the robot lies still (holding the posture it fell into) before it gets up after a fall.
constexpr double kLieStillTime = 1.5;

/// A leg that holds the stance of ground mode `mode` for kSettleTime ("hold" with that posture).
Leg settleLeg(const std::string& mode, int index);
/// The change from planner mode `from` to `to` (its controller from the transitions' table; throws
/// core::Error(Unreachable) when there is none), started from `from`'s posture.
Leg transitionLeg(const std::string& from, const std::string& to, int index);


/// The stance posture a ground mode starts and ends in (a named posture of the semantics).
std::string stancePosture(const std::string& mode);

/// The world branch nearest to `p` in the ground plane (by distance to its axis), -1 when the
/// world has none within `tolerance` [m].
int nearestBranch(const world::WorldSpec& world, const Eigen::Vector2d& p, double tolerance = 0.3);

/// When a ground leg counts as blocked, and how a replan then avoids where it was.
struct BlockedStretch {
  /// [s] a ground leg with neither `progress` [m] less to go along it nor a turn of `turn` [rad]
  /// for this long is blocked (it ends, and the supervisor replans).
  double stall_time = 15.0;
  double progress = 0.1;  ///< [m]
  double turn = 0.3;      ///< [rad]
  /// A replan after a blocked leg or a fall in a ground mode slows that mode `factor` times in the
  /// cells within `radius` + the mode's half width of where it happened (planner::SpeedPenalty).
  double radius = 0.5;    ///< [m]
  double factor = 10.0;
};

/// [m] left along the polyline `line` from the point on it nearest to `p` (the distance to its
/// only point when it has one).
double lengthToGo(const std::vector<Eigen::Vector2d>& line, const Eigen::Vector2d& p);

/// Watches a ground leg for progress along its line (the COM at its start, its via points, its
/// target): blocked once neither the length to go has dropped by `progress` nor the heading turned
/// by `turn` for `stall_time` (BlockedStretch).
class StallWatch {
 public:
  StallWatch(const BlockedStretch& limits, std::vector<Eigen::Vector2d> line)
      : limits_(limits), line_(std::move(line)) {}
  /// Fed every tick: time [s], the COM [m], the heading [rad]; true once the leg is blocked.
  bool blocked(double t, const Eigen::Vector2d& com, double yaw);

 private:
  BlockedStretch limits_;
  std::vector<Eigen::Vector2d> line_;
  double t0_ = -1.0, best_ = 0.0, yaw0_ = 0.0;
};

/// The legs of `route`; Error(Unreachable) naming the segment when a branch segment's grasp
/// points lie on no branch or a change of mode has no controller.
std::vector<Leg> legsOf(const planner::Route& route, const world::WorldSpec& world);

}  // namespace mloco::locomotion::supervisor
