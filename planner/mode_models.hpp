#pragma once
// Locomotion modes as data: what the planner knows of a mode is its footprint, its speed on each
// terrain class, its limits (passage width from the footprint, step, slope), its reach on branches,
// and per pair of modes the time a change takes and where it may happen. Defaults in
// planner/default_modes.yaml; the format is described in docs/planner.md.
#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "world/environment_map.hpp"

namespace mloco::core {
class YamlNode;
}

namespace mloco::planner {

/// The shape a mode occupies in the ground plane (as an FCL box or cylinder standing on the ground).
struct Footprint {
  enum class Shape { Box, Cylinder };
  Shape shape = Shape::Cylinder;
  double length = 0.0;  ///< box: along the heading [m]
  double width = 0.0;   ///< box: across the heading [m]
  double radius = 0.0;  ///< cylinder [m]
  double height = 1.0;  ///< [m]
  /// Half the narrowest passage the footprint fits through [m].
  double halfWidth() const { return shape == Shape::Box ? 0.5 * width : radius; }
  /// Radius of the smallest circle about the centre that contains the footprint [m].
  double circumRadius() const;
  /// This footprint grown by `margin` [m] on every side (a box: length and width + 2 margin).
  Footprint inflated(double margin) const;
};

struct ModeModel {
  enum class Kind { Ground, Branch };
  std::string name;
  Kind kind = Kind::Ground;
  Footprint footprint;
  /// Speed [m/s] on each world::TerrainClass (index = class code); 0 = cannot go there.
  std::array<double, world::kTerrainClassCount> speed{};
  double max_slope = 0.5;  ///< [rad]
  double max_step = 0.1;   ///< largest height change between neighbouring cells [m]
  /// Clearance a route keeps from obstacles and walls [m]: the footprint is grown by it when checked.
  double margin = 0.05;
  // Branch modes:
  double branch_speed = 0.0;    ///< along the branch network [m/s]
  double reach = 0.0;           ///< largest distance between consecutive grasps [m]
  double grasp_min = 0.0;       ///< lowest branch height above ground graspable from the ground [m]
  double grasp_max = 0.0;       ///< highest [m]
  double grasp_spacing = 0.25;  ///< grasp points along a branch [m]
  /// Thickest branch the hook holds [m] (`mloco info`: the graspable radius); thicker ones are not
  /// used. Infinite when the mode model does not say.
  double max_branch_radius = std::numeric_limits<double>::infinity();

  double speedOn(world::TerrainClass c) const { return speed[static_cast<int>(c)]; }
  /// Fastest speed of this mode anywhere [m/s].
  double topSpeed() const;
};

/// A permitted change of mode.
struct TransitionModel {
  int from = 0;  ///< index into ModeSet::modes
  int to = 0;
  double time = 0.0;  ///< [s]
  /// Terrain classes under the robot where the change may happen.
  std::array<bool, world::kTerrainClassCount> on{};
};

struct ModeSet {
  std::vector<ModeModel> modes;
  std::vector<TransitionModel> transitions;

  /// Index of the mode named `name`, or -1.
  int index(const std::string& name) const;
  /// The transition from -> to, or nullptr if that change is not allowed.
  const TransitionModel* transition(int from, int to) const;
  /// Fastest speed of any mode [m/s] (for admissible heuristics).
  double topSpeed() const;

  /// The modes in planner/default_modes.yaml (embedded in the binary).
  static ModeSet defaults();
  /// Reads and strictly validates a modes file; errors are core::InputError(file, field, reason).
  static ModeSet loadFile(const std::string& path);
  static ModeSet parse(const std::string& yaml_text, const std::string& source);
  static ModeSet fromYaml(const core::YamlNode& root);
  /// Only the named modes (and the transitions among them); throws InputError naming `names` otherwise.
  ModeSet subset(const std::vector<std::string>& names) const;
};

/// The text of planner/default_modes.yaml.
std::string defaultModesText();

}  // namespace mloco::planner
