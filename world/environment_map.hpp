#pragma once
// The environment as a layered 2.5D grid (in the manner of ETH's grid_map) plus the branch network.
// Cell (ix, iy) covers [origin + (ix, iy) * resolution, origin + (ix + 1, iy + 1) * resolution) in the
// ground plane of W. Layers are named float grids; NaN means unknown, and unknown is never traversable.
// Standard layers: "elevation" [m], "roughness" [m], "slope" [rad] (of the surface, from the world),
// "terrain_class" (a TerrainClass code), "clearance" [m] (distance to the nearest obstacle, out-of-bounds or
// unknown cell). See docs/map-format.md.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "world/world_spec.hpp"

namespace mloco::world {

/// Polled during long loading and preparation work; returning true cancels it (a time budget ran out).
using StopFn = std::function<bool()>;

/// Thrown when a StopFn fires: no result within the time budget (exit code 1).
class Cancelled : public core::Error {
 public:
  Cancelled()
      : core::Error(core::ExitCode::Failure,
                    "no route within the time budget: map preparation did not finish") {}
};

/// Throws Cancelled if `stop` is set and fires.
inline void pollStop(const StopFn& stop) {
  if (stop && stop()) throw Cancelled();
}

/// What the ground of a cell is. The code is the value stored in the "terrain_class" layer.
enum class TerrainClass : std::uint8_t { Ground = 0, Rough = 1, Water = 2, Obstacle = 3, OutOfBounds = 4 };
constexpr int kTerrainClassCount = 5;

/// "ground", "rough", "water", "obstacle", "out_of_bounds".
const char* terrainClassName(TerrainClass c);
/// The class named `name`, or nullopt.
std::optional<TerrainClass> terrainClassFromName(const std::string& name);

namespace layers {
constexpr const char* kElevation = "elevation";
constexpr const char* kRoughness = "roughness";
constexpr const char* kSlope = "slope";
constexpr const char* kTerrainClass = "terrain_class";
constexpr const char* kClearance = "clearance";
}  // namespace layers

/// Limits every map is held to before anything is allocated (docs/map-format.md, "Limits").
namespace limits {
/// Default cell budget (`mloco plan --max-cells`): 2048 x 2048 cells, about 0.4 GB of planner memory.
constexpr std::int64_t kDefaultMaxCells = std::int64_t(1) << 22;
/// The largest budget that may be asked for: every cell and lattice node index stays an int.
constexpr std::int64_t kMaxCellsLimit = std::int64_t(1) << 28;
constexpr double kMinResolution = 1e-3;           ///< [m]
constexpr double kMaxResolution = 1e3;            ///< [m]
constexpr double kMaxCoordinate = 1e6;            ///< largest |coordinate| of a map corner [m]
constexpr std::int64_t kMaxGraspPoints = 200000;  ///< grasp points of one branch network
}  // namespace limits

/// Throws core::InputError(source, field, "... N x M cells ... budget ...") unless a map of
/// size_x x size_y cells (doubles, so that absurd sizes are named rather than overflowed) has at least
/// one cell each way and no more than `max_cells` cells.
void requireCellBudget(const std::string& source, const std::string& field, double size_x, double size_y,
                       std::int64_t max_cells);
/// Throws core::InputError(source, field, ...) unless `resolution` [m] is finite and within
/// [limits::kMinResolution, limits::kMaxResolution].
void requireResolution(const std::string& source, const std::string& field, double resolution);

class EnvironmentMap {
 public:
  /// An empty map of size_x * size_y cells of `resolution` [m], lower-left corner at `origin` [m].
  /// Throws core::InputError (naming `source`) for a resolution or corner outside the limits or more
  /// than limits::kMaxCellsLimit cells; callers check their own (smaller) budget first.
  EnvironmentMap(double resolution, const Eigen::Vector2d& origin, int size_x, int size_y,
                 const std::string& source = "");

  /// Rasterises a world: patches and ground set elevation, rough areas get class Rough and the
  /// heights, roughness and slope of their heightfield, water/gaps class Water, ramps (after water: a
  /// ramp over water is a bridge) the height and grade of their slab's top where it is the highest
  /// surface (class Ground), walls class Obstacle (every cell a wall overlaps) and are kept as
  /// geometry; branches are copied. The "slope" layer holds the surface's slope at each cell centre. Ends
  /// with updateClearance(). A resolution outside the limits, bounds of zero extent or a raster above
  /// `max_cells` cells are refused (core::InputError) before anything is allocated. `stop` is polled between
  /// features and during the clearance transform (Cancelled).
  static EnvironmentMap fromWorld(const WorldSpec& world, double resolution,
                                  std::int64_t max_cells = limits::kDefaultMaxCells, const StopFn& stop = {});

  double resolution() const { return resolution_; }
  const Eigen::Vector2d& origin() const { return origin_; }
  int sizeX() const { return size_x_; }
  int sizeY() const { return size_y_; }
  /// At most limits::kMaxCellsLimit, so an int.
  int cellCount() const { return int(std::int64_t(size_x_) * size_y_); }
  /// Extent of the map in W [m].
  Rect bounds() const;
  std::string source;  ///< file or world the map came from, for error messages

  bool inside(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < size_x_ && iy < size_y_; }
  /// The cell containing `p`, or nullopt outside the map.
  std::optional<Eigen::Vector2i> cellAt(const Eigen::Vector2d& p) const {
    const double fx = std::floor((p.x() - origin_.x()) / resolution_);
    const double fy = std::floor((p.y() - origin_.y()) / resolution_);
    // Compared as doubles: a far point never overflows an int.
    if (!(fx >= 0.0 && fy >= 0.0 && fx < size_x_ && fy < size_y_)) return std::nullopt;
    return Eigen::Vector2i(int(fx), int(fy));
  }
  Eigen::Vector2d cellCenter(int ix, int iy) const {
    return origin_ + Eigen::Vector2d(ix + 0.5, iy + 0.5) * resolution_;
  }
  int linear(int ix, int iy) const { return iy * size_x_ + ix; }

  /// Adds (or resets) a layer filled with `fill`.
  /// `stop` is polled every 64 rows of the fill (Cancelled): a large map's first touch of its pages is slow.
  std::vector<float>& addLayer(const std::string& name, float fill, const StopFn& stop = {});
  bool hasLayer(const std::string& name) const { return layers_.count(name) > 0; }
  /// Throws core::InputError(source, name, "no such layer") if missing.
  const std::vector<float>& layer(const std::string& name) const;
  std::vector<float>& layer(const std::string& name);
  std::vector<std::string> layerNames() const;
  float at(const std::string& name, int ix, int iy) const { return layer(name)[linear(ix, iy)]; }

  /// Class of a cell; NaN in terrain_class or elevation, or a point outside, reads OutOfBounds/unknown.
  /// `known` (optional) receives false for unknown cells.
  TerrainClass terrainClass(int ix, int iy, bool* known = nullptr) const;
  /// terrainClass() of every cell in one pass: the class code, or -1 for an unknown cell.
  std::vector<std::int8_t> classCodes() const;

  /// Recomputes the "clearance" layer: Euclidean distance [m] from each cell centre to the nearest
  /// blocked cell (obstacle, out of bounds, unknown), minus half a cell diagonal, so that it is a lower
  /// bound of the distance to any point of a blocked cell. Cells beyond the map edge count as blocked.
  void updateClearance(const StopFn& stop = {});

  /// Throws core::InputError if a layer holds no known value, or terrain_class holds a value that is no
  /// class code, or a required layer (elevation, terrain_class) is missing.
  void validate() const;

  const std::vector<WallSpec>& walls() const { return walls_; }
  std::vector<WallSpec>& walls() { return walls_; }
  const std::vector<BranchSpec>& branches() const { return branches_; }
  std::vector<BranchSpec>& branches() { return branches_; }

 private:
  double resolution_;
  Eigen::Vector2d origin_;
  int size_x_;
  int size_y_;
  std::map<std::string, std::vector<float>> layers_;
  std::vector<WallSpec> walls_;
  std::vector<BranchSpec> branches_;
};

/// Exact Euclidean distance transform (Felzenszwalb-Huttenlocher): for each cell of a size_x * size_y
/// grid, the distance in cells from its centre to the nearest centre of a cell with `blocked` true.
/// Cells beyond the grid edge count as blocked when `edge_blocked`. Grids without blocked cells get +inf.
std::vector<float> distanceTransform(const std::vector<bool>& blocked, int size_x, int size_y,
                                     bool edge_blocked, const StopFn& stop = {});

/// Where the branches can be held, and which holds reach which. Built for one brachiation reach.
struct BranchNetwork {
  struct GraspPoint {
    int branch = 0;                    ///< index into EnvironmentMap::branches()
    Eigen::Vector3d position;          ///< on the branch axis [m] in W
    double height_above_ground = 0.0;  ///< [m]; NaN over unknown ground
    bool from_ground = false;          ///< grasp height within range: can be grasped standing below it
  };
  struct Link {
    int from = 0;
    int to = 0;
    double distance = 0.0;  ///< [m], 3D
  };
  std::vector<GraspPoint> points;
  std::vector<Link> links;                   ///< both directions listed
  std::vector<std::vector<int>> links_from;  ///< indices into links, per point

  /// Grasp points every `spacing` [m] along each branch (at least its centre); links between points no
  /// farther apart than `reach` [m] (on the same branch: neighbours only); `from_ground` where the branch
  /// is between grasp_min and grasp_max [m] above the map's elevation. More than
  /// limits::kMaxGraspPoints points are refused (core::InputError) before they are made. Branches
  /// thicker than `max_radius` [m] (the hook's largest graspable radius) get no grasp points.
  static BranchNetwork build(const EnvironmentMap& map, double reach, double grasp_min, double grasp_max,
                             double spacing, double max_radius = std::numeric_limits<double>::infinity());
};

/// Horizontal distance [m] from `p` to the axis segment of `branch`.
double horizontalDistanceToBranch(const BranchSpec& branch, const Eigen::Vector2d& p);

}  // namespace mloco::world
