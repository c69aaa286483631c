#pragma once
// Which states (x, y, heading, mode) a route may pass through, which motions between them are
// allowed, and what they cost in time. The single authority for validity: the lattice search, the
// path simplification and the tests all ask it. Rules (docs/planner.md):
//  ground mode: the cell under the centre is known and has speed > 0 for the mode, its slope is within
//    max_slope, the cell is at least half the footprint width from ground the mode cannot stand on
//    (water, unknown), and the mode's FCL footprint at the heading does not touch the obstacle geometry
//    (walls as boxes, obstacle and out-of-bounds cells as boxes, a frame around the map);
//  branch mode: within reach/2 (horizontally) of a branch, and the hanging footprint touches nothing.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "planner/mode_models.hpp"
#include "world/environment_map.hpp"

namespace mloco::planner {

/// A point of a route: position [m] in W, heading [rad] (yaw about +z), mode index into ModeSet.
struct PlanState {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
  int mode = 0;
  Eigen::Vector2d position() const { return {x, y}; }
};

/// Polled during map preparation; returning true cancels it (the time budget ran out).
using world::StopFn;
/// Thrown when preparation is cancelled by its StopFn: no route within the time budget (exit code 1).
using PreparationCancelled = world::Cancelled;
using world::pollStop;

/// The cells a footprint overlaps when placed at a fixed offset from a cell centre: the lattice's
/// poses repeat on every cell, so their cell tests reduce to a list of neighbour offsets.
struct CellStencil {
  int mode = 0;
  Eigen::Vector2d offset{0.0, 0.0};    ///< footprint centre relative to the cell centre [m]
  double yaw = 0.0;                    ///< [rad]
  std::vector<Eigen::Vector2i> cells;  ///< neighbour offsets whose square the footprint overlaps
};

/// A stretch of ground where a ground mode is slower than its model says (where a walk was blocked
/// or fell): every cell whose centre lies within `radius` of `center` costs `factor` times its time.
/// Penalised, not forbidden: a route still passes there when every other way costs more.
struct SpeedPenalty {
  std::string mode;                  ///< a ground mode's name; "" = every ground mode
  Eigen::Vector2d center{0.0, 0.0};  ///< [m] in W
  double radius = 0.5;               ///< [m], > 0
  double factor = 10.0;              ///< >= 1
};

class ValidityChecker {
 public:
  /// Prepares the per-mode layers and obstacle geometry; `stop` is polled per map row. InputError
  /// (field "penalties") for a penalty naming no ground mode, or with a radius or factor out of range.
  ValidityChecker(const world::EnvironmentMap& map, const ModeSet& modes, const StopFn& stop = {},
                  const std::vector<SpeedPenalty>& penalties = {});
  ~ValidityChecker();
  ValidityChecker(const ValidityChecker&) = delete;
  ValidityChecker& operator=(const ValidityChecker&) = delete;

  const world::EnvironmentMap& map() const { return map_; }
  const ModeSet& modes() const { return modes_; }
  /// Grasp network of branch mode `mode` (empty for ground modes).
  const world::BranchNetwork& network(int mode) const { return networks_[mode]; }

  bool isValid(const PlanState& s) const;
  /// Ground mode: every condition except the FCL footprint test, at cell (ix, iy)'s centre.
  bool cellPassable(int mode, int ix, int iy) const { return passable_[mode][map_.linear(ix, iy)] != 0; }
  /// Whether the footprint of `mode` (grown by the mode's margin) at (x, y, yaw) overlaps obstacle
  /// geometry: free at once where the clearance layer proves it; else exactly against the squares of
  /// the solid cells around it (and everything beyond the map edge); FCL only where a wall's raster
  /// cells are touched, against the walls' exact boxes.
  bool footprintCollides(int mode, double x, double y, double yaw) const;
  /// The stencil of `mode`'s footprint at `offset` [m] from a cell centre with heading `yaw`.
  CellStencil stencil(int mode, const Eigen::Vector2d& offset, double yaw) const;
  /// footprintCollides() at cell (ix, iy)'s centre + s.offset with heading s.yaw (same answer).
  bool stencilCollides(const CellStencil& s, int ix, int iy) const;
  /// Lower bound [m] of the distance from cell (ix, iy)'s centre to the obstacle geometry: a footprint
  /// whose circumscribed circle fits is free (footprintCollides skips everything there).
  float clearance(int ix, int iy) const;
  /// The same question asked of FCL alone over all the geometry (solid cells as boxes, walls, a frame),
  /// built on first use: the reference for tests and benchmarks.
  bool referenceCollides(int mode, double x, double y, double yaw) const;
  /// The footprint the checker uses for `mode`: the mode's own, grown by its margin.
  const Footprint& footprint(int mode) const { return shapes_[mode]; }
  /// FCL queries made (walls only).
  std::uint64_t fclChecks() const { return fcl_checks_; }

  /// a -> b: same mode: every state along the straight interpolation valid (steps <= resolution/4,
  /// heading steps <= 0.1 rad) and no step between cells above max_step; different modes: same
  /// position, a transition listed for the pair, allowed on the terrain there (and below a grasp
  /// point reachable from the ground for a branch mode), both states valid.
  bool motionValid(const PlanState& a, const PlanState& b) const;
  /// A quick proof that motionValid(a, b) is false for two states of ground mode `a.mode` at one
  /// heading: the straight line from a to b touches a solid cell (or leaves the map) and the footprint
  /// is wide enough that the motion's nearest sample (at most resolution/8 away) overlaps that cell.
  /// False means nothing (ask motionValid); cheaper than it where the line runs into a wall.
  bool lineHitsSolid(const PlanState& a, const PlanState& b) const;
  /// Time [s] of a -> b: travel at the terrain speed (integrated along the segment) or the transition
  /// time. Turning on the spot costs nothing.
  double motionCost(const PlanState& a, const PlanState& b) const;
  /// Whether `from` -> `to` may happen at p (ignores the validity of the two states).
  bool transitionAllowedAt(int from, int to, const Eigen::Vector2d& p) const;

  /// [m/s] of `mode` at cell (ix, iy): its model's speed on the cell's class, over any penalty there.
  double speedAt(int mode, int ix, int iy) const;
  /// Whether some penalty slows `mode` anywhere.
  bool penalised(int mode) const { return !slow_.empty() && !slow_[mode].empty(); }
  /// Slope [rad] of the elevation at a cell (NaN when unknown).
  float slope(int ix, int iy) const { return slope_[map_.linear(ix, iy)]; }

 private:
  struct Geometry;
  bool groundValid(int mode, const PlanState& s) const;
  void markWallCells(const world::WallSpec& wall);
  double footprintZ(int mode, double x, double y) const;
  bool cellsCollide(int mode, double x, double y, double yaw, bool* near_wall) const;
  /// footprintCollides() for a point known to lie in cell (ix, iy).
  bool footprintCollidesIn(int mode, double x, double y, double yaw, int ix, int iy) const;
  /// motionValid() for two states of ground mode `mode`: each sample's cell found once.
  bool groundMotionValid(const PlanState& a, const PlanState& b, int n, double dyaw) const;
  bool wallsCollide(int mode, double x, double y, double yaw) const;
  void buildReference() const;
  void applyPenalties(const std::vector<SpeedPenalty>& penalties);
  /// The time factor of `mode` at linear cell `c` (1 without a penalty).
  float slowAt(int mode, int c) const { return penalised(mode) ? slow_[mode][c] : 1.0f; }
  bool branchValid(const ModeModel& m, int mode, const PlanState& s) const;

  const world::EnvironmentMap& map_;
  ModeSet modes_;
  std::vector<std::vector<std::uint8_t>> passable_;  ///< per mode, per cell
  std::vector<float> slope_;
  std::vector<std::int8_t> class_;  ///< terrain class code per cell, -1 unknown
  /// Per ground mode, per cell: the class that sets its speed there, the slowest passable one under
  /// its footprint (empty: class_ everywhere).
  std::vector<std::vector<std::int8_t>> under_;
  int classFor(int mode, int cell) const { return under_[mode].empty() ? class_[cell] : under_[mode][cell]; }
  /// Fills under_[mode] when slower ground lies within reach_[mode] of faster ground.
  void buildTerrainUnder(int mode, const StopFn& stop);
  /// Per mode, per cell: the penalties' time factor (empty: the mode has none; all empty: no penalty).
  std::vector<std::vector<float>> slow_;
  std::vector<world::BranchNetwork> networks_;
  std::vector<Footprint> shapes_;                  ///< per mode, grown by its margin
  std::vector<double> reach_;                      ///< per mode, shapes_[mode].circumRadius()
  const std::vector<float>* elevation_ = nullptr;  ///< the map's elevation layer
  /// Per mode: no two cells the mode may stand on differ in elevation by more than its max_step, so
  /// a motion's step test can never fail.
  std::vector<std::uint8_t> no_steps_;
  std::unique_ptr<Geometry> geometry_;
  mutable std::uint64_t fcl_checks_ = 0;
};

}  // namespace mloco::planner
