#pragma once
// Which controller runs which mode: a registry of factories by mode name. Route modes are the
// planner's (planner::ModeSet) and must each have a controller before a route is run; checkPlannerModes
// reports those that do not. Modes that are no planner mode (e.g. "hold") are registered as such.
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "locomotion/mode_controller.hpp"
#include "planner/mode_models.hpp"

namespace mloco::locomotion {

/// ModeGoal::posture for "hold": keep the posture measured when it takes over.
inline constexpr const char* kMeasuredPosture = "measured";

/// What a route segment asks of a mode: the robot, the world, and the segment's goal.
struct ModeGoal {
  const robots::RobotModel* model = nullptr;
  const world::WorldSpec* world = nullptr;
  std::vector<int> branches;  ///< branch modes: world branch indices to visit, the held one first
  robots::Side first_free = robots::Side::Left;  ///< branch modes: the hand that reaches first
  /// hold: the named posture of the robot's semantics, or kMeasuredPosture (the posture measured
  /// when it takes over)
  std::string posture = "stand";
  bool open_hooks = false;  ///< hold: both hooks open (and disarmed) at the first tick
  std::string style;  ///< a mode's variant ("overhand", "sidehand"); "" = its default

  // Ground modes (biped, quadruped): where to walk, in the world frame.
  bool has_target = false;           ///< walk to `target`; false = walk along `heading`
  Eigen::Vector2d target{0.0, 0.0};  ///< [m] a point on the ground
  /// [m] points to pass on the way to `target`, in order, without stopping: each counts as passed
  /// once the COM comes within `via_radius` of it (a route's corners).
  std::vector<Eigen::Vector2d> via;
  double via_radius = 0.3;              ///< [m]
  double heading = 0.0;                 ///< [rad] direction of travel when there is no target
  /// [m] how far along `heading` (no target); 0 = no end. Negative: backward, facing `heading`
  /// and travelling the other way (the quadruped only; `mloco walk` refuses it for the biped).
  double distance = 0.0;
  double final_heading = std::nan("");  ///< [rad] heading to turn to at the goal; NaN = any
  double speed = 0.0;                   ///< [m/s] desired speed; 0 = the mode's default
};

class ModeRegistry {
 public:
  /// Makes an unconfigured controller for a goal; InputError when the goal does not suit the mode.
  using Factory = std::function<std::unique_ptr<ModeController>(const ModeGoal&)>;

  /// Registers `factory` for `name`; `route_mode` says whether the planner's routes use it.
  /// Registering a name twice is a programmer error.
  void add(const std::string& name, bool route_mode, Factory factory);
  /// A registered mode's factory swapped for `factory` (e.g. a test's variant of a built-in mode);
  /// replacing a name never registered is a programmer error.
  void replace(const std::string& name, Factory factory);
  bool has(const std::string& name) const;
  /// A new, unconfigured controller for `name`; InputError("mode", ...) naming the known modes
  /// when there is none.
  std::unique_ptr<ModeController> create(const std::string& name, const ModeGoal& goal) const;
  std::vector<std::string> names() const;

  /// The planner's modes that have no controller here, and the registered route modes the planner
  /// does not know, as one message each ("" when both agree).
  std::vector<std::string> checkPlannerModes(const planner::ModeSet& modes) const;

  /// The modes mloco ships: "hold" (keep a posture), "brachiation" and "quadruped".
  static ModeRegistry builtIn();

 private:
  struct Entry {
    std::string name;
    bool route_mode = false;
    Factory factory;
  };
  std::vector<Entry> entries_;
};

}  // namespace mloco::locomotion
