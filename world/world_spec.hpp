#pragma once
// The world as a plain value: what a world file (docs/world-format.md) describes, with helpers such as
// ladders already expanded. Read by world_file.hpp, built into ODE by world.hpp, turned into an
// environment map by the planner. All lengths [m], angles [rad], frame W is REP-103 (x fwd, y left, z up).
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace mloco::world {

/// Axis-aligned rectangle in the ground plane [m].
struct Rect {
  Eigen::Vector2d min{0.0, 0.0};
  Eigen::Vector2d max{0.0, 0.0};
  bool contains(const Eigen::Vector2d& p) const {
    return p.x() >= min.x() && p.x() <= max.x() && p.y() >= min.y() && p.y() <= max.y();
  }
};

/// The infinite ground at height `height`, minus any water/gap regions.
struct GroundSpec {
  bool enabled = true;
  double height = 0.0;    ///< [m]
  double friction = 1.0;  ///< Coulomb coefficient [-]
};

/// A raised flat box: its top face at `top` [m] over `area`.
struct PatchSpec {
  std::string name;
  Rect area;
  double top = 0.0;
};

/// Rough ground: an ODE heightfield over `area`, heights from seeded value noise (rough_terrain.hpp).
struct RoughSpec {
  std::string name;
  Rect area;
  double amplitude = 0.05;  ///< peak height above the ground [m]
  double cell = 0.1;        ///< grid spacing of the heightfield [m]
  std::uint32_t seed = 1;
};

/// A vertical wall from `from` to `to` (centre line), making e.g. a narrow passage. Its solid is a box
/// with square caps: it runs half its thickness beyond each end of the centre line (boxLength()); the
/// physics, the map's raster, the planner's checker and the recording all build that box.
struct WallSpec {
  std::string name;
  Eigen::Vector2d from{0.0, 0.0};
  Eigen::Vector2d to{0.0, 0.0};
  double thickness = 0.1;  ///< [m]
  double height = 1.5;     ///< [m] above the ground
  /// Length of the wall's box along its centre line [m]: the centre line's length plus the two caps.
  double boxLength() const { return (to - from).norm() + thickness; }
};

/// A region without ground support: water (a river) or a gap. Ground modes cannot cross it.
struct WaterSpec {
  enum class Kind { Water, Gap };
  std::string name;
  Kind kind = Kind::Water;
  Rect area;
  double depth = 1.0;  ///< [m] below the ground to the bed
};

/// A ramp: a flat incline of `width` [m] whose top face runs straight from `from` to `to` (points in W,
/// [m]; the centre line of the top face). Its grade is atan(|to.z - from.z| / horizontal run). Built as a
/// solid slab (world/ramp_geometry.hpp) with the ground's contact parameters.
struct RampSpec {
  std::string name;
  Eigen::Vector3d from{0.0, 0.0, 0.0};
  Eigen::Vector3d to{1.0, 0.0, 0.0};
  double width = 1.0;  ///< [m], across the run
};

/// A branch: a solid cylinder the grippers can hook onto.
struct BranchSpec {
  std::string name;
  Eigen::Vector3d center{0.0, 0.0, 0.0};     ///< [m] in W
  Eigen::Vector3d direction{0.0, 1.0, 0.0};  ///< unit axis in W
  double length = 1.0;                       ///< [m]
  double radius = 0.02;                      ///< [m]
};

/// Which hand(s) hold the start branch.
enum class Hand { Left, Right };

/// Where the robot starts an episode.
struct StartSpec {
  enum class Mode { Hang, Stand };
  Mode mode = Mode::Stand;
  // Hang: hands on branches. `branch` holds `hands[0]`; with two hands, the second holds
  // `second_branch` if given, else the same branch.
  std::string branch;
  std::string second_branch;
  std::vector<Hand> hands{Hand::Right};
  // Stand: base position in the ground plane [m] and yaw [rad].
  Eigen::Vector2d position{0.0, 0.0};
  double yaw = 0.0;
  // Stand: a named posture of the robot's semantics to start in ("" = `stand`). The root is
  // pitched so that its knuckle pads and soles (those on the ground in that posture) are level.
  std::string posture;
  /// Stand: lying on the ground instead, on its back (face up), front (face down) or its left or
  /// right side (that side down), the head towards `yaw`, in the posture above; the root rotated
  /// so the body rests on the ground.
  enum class Lying { No, Back, Front, Left, Right };
  Lying lying = Lying::No;
  /// Lying: the body turned further about its long axis [rad], towards lying on its left side
  /// (negative: towards its right), e.g. `front` turned 0.9 lies half-way onto its left side.
  double lying_turn = 0.0;

  static StartSpec hang(const std::string& branch_name, std::vector<Hand> holding_hands) {
    StartSpec s;
    s.mode = Mode::Hang;
    s.branch = branch_name;
    s.hands = std::move(holding_hands);
    return s;
  }
  static StartSpec stand(const Eigen::Vector2d& where, double yaw_angle = 0.0) {
    StartSpec s;
    s.mode = Mode::Stand;
    s.position = where;
    s.yaw = yaw_angle;
    return s;
  }
};

struct WorldSpec {
  std::string name = "world";
  std::string source;                     ///< file it was read from, or "<default>" for the embedded world
  Rect bounds{{-5.0, -5.0}, {5.0, 5.0}};  ///< extent of the world in the ground plane [m]
  double gravity = 9.81;                  ///< magnitude, pointing to -z [m/s^2]
  double timestep = 0.001;                ///< simulation step [s]
  /// ODE's solver: Direct (dWorldStep, exact LCP: accurate for the robot's long chains) or Quick
  /// (dWorldQuickStep, iterative: faster with many contacts, softer joints).
  enum class Solver { Direct, Quick };
  Solver solver = Solver::Direct;
  int quick_iterations = 50;  ///< iterations of the Quick solver
  GroundSpec ground;
  std::vector<PatchSpec> patches;
  std::vector<RoughSpec> rough;
  std::vector<WallSpec> walls;
  std::vector<WaterSpec> water;
  std::vector<RampSpec> ramps;
  std::vector<BranchSpec> branches;
  std::optional<StartSpec> start;

  /// The branch with this name, or nullptr.
  const BranchSpec* findBranch(const std::string& branch_name) const {
    for (const auto& b : branches)
      if (b.name == branch_name) return &b;
    return nullptr;
  }
};

}  // namespace mloco::world
