#pragma once
// The mode lattice's steps, tested once per map, and its A* heuristic: the exact cost-to-go [s] on a
// relaxation of the lattice, searched backwards from the goal cell for each query. The relaxation has
// one node per cell and one per grasp point: a step between neighbouring cells exists where some
// ground mode may take it in the lattice and costs what the cheapest such mode pays; changes between
// ground modes are free; getting on and off a branch and moving along the branch links exist where the
// lattice's edges do (tested once per map) and cost the cheapest of them. Every lattice edge has a
// counterpart that costs no more, so the heuristic is admissible and consistent, and it knows walls,
// footprints, rough ground, water and which branches cross it. See docs/planner.md.
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "planner/validity_checker.hpp"
#include "planner/zeroed_array.hpp"

namespace mloco::planner {

/// The lattice's step table, per ground mode slot (ground modes in increasing mode index) and cell,
/// index slot * cellCount() + cell: bit d (0..7, d x 45 degrees, counter-clockwise from +x) = the step
/// to neighbour d is allowed (both cells passable, no corner cutting, height step within max_step, FCL
/// footprint free at heading d at both cell centres and midway); bit 8 + h (h = 0..3) = the footprint is
/// free at the cell centre at heading h x 45 degrees, and so at h + 4 too (box and cylinder footprints
/// are symmetric under a half turn). Cells a mode cannot pass have no bits.
/// `stop` is polled per map row (PreparationCancelled when it fires).
std::vector<std::uint16_t> latticeSteps(const ValidityChecker& checker, const std::vector<int>& ground_modes,
                                        const StopFn& stop = {});

class LatticeHeuristic {
 public:
  /// `steps` from latticeSteps() for the same checker and `ground_modes`.
  /// `stop` is polled per map row (PreparationCancelled).
  LatticeHeuristic(const ValidityChecker& checker, const std::vector<int>& ground_modes,
                   const std::vector<std::uint16_t>& steps, const StopFn& stop = {});

  /// Searches backwards from `goal_cell` until `start_cell` is settled and the frontier lies a margin
  /// beyond it, or until the relaxation is exhausted (then at() is +inf wherever the goal cannot be
  /// reached). Returns false, leaving no usable result, if `stop` fired first (polled every 1024 nodes).
  bool compute(int goal_cell, int start_cell, const std::function<bool()>& stop);

  /// Lower bound [s] of the time from relaxation node `node` to the goal: settled nodes get their exact
  /// relaxed distance, the others the search frontier (every unsettled node lies at least that far).
  double at(int node) const {
    const float d = dist_[node];
    return d < frontier_ ? d : frontier_;
  }
  /// Relaxation node of grasp point `point` of the branch mode in slot `slot` (branch modes in
  /// increasing mode index); cells are nodes 0 .. cellCount() - 1.
  int graspNode(int slot, int point) const { return cells_ + grasp_base_[slot] + point; }
  /// Nodes processed by the last compute() (for benchmarks).
  std::size_t settled() const { return settled_; }

 private:
  int cells_ = 0;
  int size_x_ = 0;
  double bucket_ = 1.0;  ///< bucket width [s]: the cheapest step between cells
  double inv_bucket_ = 1.0;
  double step_unit_ = 1.0;  ///< [s] per unit of step_cost_
  MapTable<std::uint16_t>
      step_cost_;  ///< per cell x 8 neighbours: cheapest lattice step, rounded down; 0xffff: none
  std::vector<int> grasp_base_;  ///< first grasp index of each branch mode slot
  std::vector<int> grasp_cell_;  ///< per grasp: the cell the lattice can get on at it from, else -1
  std::vector<double> on_cost_;  ///< per grasp: cheapest lattice edge from that cell onto it [s] (inf: none)
  std::vector<double>
      off_cost_;  ///< per grasp: cheapest lattice edge off it to the cell below [s] (inf: none)
  std::vector<std::vector<std::pair<int, double>>>
      grasp_links_;                               ///< per grasp: (other grasp's node, time [s])
  std::vector<std::uint8_t> has_grasp_;           ///< per cell: some grasp can be left to it
  std::vector<std::pair<int, int>> cell_grasps_;  ///< (cell, grasp node) of those, sorted by cell

  // Per query.
  std::vector<float> dist_;                                  ///< [s], rounded down
  std::vector<std::vector<std::pair<float, int>>> buckets_;  ///< a ring of (distance, node) buckets
  float frontier_ = std::numeric_limits<float>::infinity();
  std::size_t settled_ = 0;
};

}  // namespace mloco::planner
