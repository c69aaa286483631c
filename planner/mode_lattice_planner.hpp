#pragma once
// An OMPL planner over a mode-layered lattice: one layer of the map's grid cells (8-connected, no
// corner cutting) per ground mode, one node per grasp point for each branch mode, and explicit edges
// for the mode changes the mode models allow where they allow them. A* with an admissible heuristic
// (LatticeHeuristic: the exact cost-to-go on a relaxation of this lattice, searched backwards from the
// goal) finds the fastest lattice route or proves that none exists. Every ground step is tested with
// the ValidityChecker once per map (latticeSteps), every other edge when the search meets it, and the
// extracted path is re-validated motion by motion (lattice nodes on a rejected motion are dropped and
// the search repeats). See docs/planner.md.
#include <ompl/base/Planner.h>

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include "planner/lattice_heuristic.hpp"
#include "planner/narrow_openings.hpp"
#include "planner/validity_checker.hpp"
#include "planner/zeroed_array.hpp"

namespace mloco::planner {

/// The lattice search itself, reusable across queries on one map (its step table is built once).
class ModeLattice {
 public:
  enum class Status { Found, Unreachable, Timeout };
  struct Result {
    Status status = Status::Unreachable;
    std::vector<PlanState> states;      ///< start .. goal, every motion valid, when Found
    double cost = 0.0;                  ///< [s]
    Eigen::Vector2d closest{0.0, 0.0};  ///< reached point nearest to the goal [m]
    double closest_distance = 0.0;      ///< [m]
    std::size_t expansions = 0;
  };

  /// Builds the step table and the heuristic's tables; `stop` is polled (PreparationCancelled).
  explicit ModeLattice(const ValidityChecker& checker, const StopFn& stop = {});
  /// Fastest route from `from` to `to` (any mode at either end); `stop` is polled during the search.
  /// `weight` > 1 inflates the heuristic (weighted A*): fewer expansions, a route at most `weight`
  /// times the lattice optimum. Unreachability is proved at any weight (the search is exhaustive).
  Result search(const Eigen::Vector2d& from, const Eigen::Vector2d& to, const std::function<bool()>& stop,
                double weight = 1.0);
  /// Whether the lattice is a plain grid (one ground mode, no branch mode) searched with the octile
  /// heuristic: then the exact pass is as cheap as a weighted one.
  bool plainGrid() const { return !heuristic_; }

 private:
  /// Whether the footprint of ground node `node` is free at heading `dir` x 45 degrees.
  bool headingFree(int node, int dir) const;
  /// Where the lattice node of `cell` lies: its centre, or its point on a narrow opening's middle line.
  Eigen::Vector2d cellPoint(int cell) const;
  Eigen::Vector2d nodePosition(int node) const;
  int nodeMode(int node) const;
  /// The heuristic's node for lattice node `node` (its cell, or its grasp point).
  int heuristicNode(int node) const {
    return node < ground_nodes_ ? node % cells_ : node - ground_nodes_ + cells_;
  }
  /// One query's constants: the goal node, the stamps of this generation, the goal cell and links.
  struct Query {
    int goal_node = 0;
    std::uint16_t reached = 0, closed = 0;
    double weight = 1.0;
    int goal_cell = -1;
    std::vector<double> goal_link;  ///< per ground mode: cost from the goal cell's centre to the goal
    double h_step = 0.0;            ///< octile heuristic per cell [s]
  };
  Result runOnce(const Eigen::Vector2d& from, const Eigen::Vector2d& to, const std::function<bool()>& stop,
                 double weight, std::vector<int>& nodes);
  /// runOnce() on a plain grid (one ground mode, no branch mode): the same search, same order and same
  /// result, in one tight loop over the cells with the octile heuristic.
  void searchPlainGrid(const Query& q, const Eigen::Vector2d& to, const std::function<bool()>& stop,
                       Result& result);
  void beginQuery(Query& q, double weight);
  /// Links the start to its cell and the goal cell to the goal; false when either is off the map.
  bool seedQuery(Query& q, const Eigen::Vector2d& from, const Eigen::Vector2d& to);
  /// Lowers node v's cost to `cost` through u (arriving at heading `dir`); h < 0: look it up.
  void relax(const Query& q, int v, double cost, int u, int dir, double h = -1.0);
  void expandGround(const Query& q, int u, const Eigen::Vector2d& pu);
  void expandBranch(const Query& q, int u, const Eigen::Vector2d& pu);
  std::vector<PlanState> statesOf(const std::vector<int>& nodes, const Eigen::Vector2d& from,
                                  const Eigen::Vector2d& to, std::vector<int>& state_node) const;

  const ValidityChecker& checker_;
  const world::EnvironmentMap& map_;
  std::vector<int> ground_modes_;  ///< mode index of each ground slot
  std::vector<int> branch_modes_;
  std::vector<int> branch_base_;  ///< first node of each branch mode
  int cells_ = 0;
  int ground_nodes_ = 0;  ///< ground modes x cells; the grasp points follow
  int node_count_ = 0;
  std::vector<std::uint16_t> steps_;               ///< per ground node: latticeSteps(), moved nodes retested
  std::vector<MovedNode> moved_;                   ///< nodes on narrow openings' middle lines, by cell
  ZeroedArray<std::uint8_t> forbidden_;            ///< per node (+ the goal node)
  std::vector<std::array<int, 3>> grasp_by_cell_;  ///< (cell, branch mode slot, point), sorted by cell
  MapTable<float> inv_speed_;                      ///< per ground node, 1/speed [s/m]
  /// Plain grid: 1/speed [s/m] shared by every cell the mode may stand on, else 0.
  float uniform_inv_speed_ = 0.0f;
  bool any_forbidden_ = false;      ///< some node of forbidden_ is set
  std::vector<std::int8_t> class_;  ///< terrain class code per cell, -1 unknown
  /// The tight heuristic, for maps with mode changes; null where a single ground mode and no branch
  /// mode make the lattice a plain 8-connected grid, whose octile distance / top speed is tight enough
  /// and needs no per-query search.
  std::unique_ptr<LatticeHeuristic> heuristic_;
  double inv_top_speed_ = 0.0;  ///< [s/m] of the fastest ground mode
  int goal_x_ = 0;              ///< goal cell of the current query (octile heuristic)
  int goal_y_ = 0;
  double heuristicAt(int node) const;
  int heuristic_goal_ = -1;  ///< cells the heuristic was last computed for
  int heuristic_start_ = -1;
  // Search state, kept between queries; a node's entries are current only where stamp_ says so
  // (2 x generation: reached, + 1: closed), so a query needs no clearing pass.
  // One record per node (the search reads and writes these together: one cache line, not three).
  // One record per node (the search reads and writes these together: one cache line, not four).
  struct Node {
    double g = kNoCost;
    int parent = -1;
    std::uint16_t stamp = 0;
    std::uint16_t steps = 0;  ///< the first ground layer's steps_ (the plain grid's search reads these)
  };
  static constexpr double kNoCost = std::numeric_limits<double>::infinity();
  ZeroedArray<Node> node_;  ///< all-zero bytes = never reached (stamp 0)
  std::uint32_t generation_ = 0;
  ZeroedArray<std::uint8_t> in_dir_;
  struct OpenSlot {
    double f;
    std::uint64_t key;
  };
  std::vector<OpenSlot> open_;  ///< the open list's heap, reused across queries
  /// The open list's binary heap (top = lowest f, then lowest key); entries are never equal, so the
  /// order of pops is fixed by the entries alone.
  /// Whether a comes after b (bitwise, so that the compiler need not branch).
  static bool later(const OpenSlot& a, const OpenSlot& b) {
    return (a.f > b.f) | ((a.f == b.f) & (a.key > b.key));
  }
  static void heapPush(std::vector<OpenSlot>& heap, double f, std::uint64_t key);
  static std::uint64_t heapPop(std::vector<OpenSlot>& heap);
  void pushOpen(double f, std::uint64_t key) { heapPush(open_, f, key); }
  std::uint64_t popOpen() { return heapPop(open_); }
  /// Heap order (top = lowest f, then lowest key), as a function object so that the heap inlines it.
  struct OpenLater {
    bool operator()(const OpenSlot& a, const OpenSlot& b) const {
      return a.f != b.f ? a.f > b.f : a.key > b.key;
    }
  };
};

/// OMPL face of ModeLattice: reads start and goal from the problem definition, adds an exact solution
/// path, or reports ABORT (proved unreachable: lastResult().status) or TIMEOUT.
class ModeLatticePlanner : public ompl::base::Planner {
 public:
  ModeLatticePlanner(const ompl::base::SpaceInformationPtr& si, ModeLattice& lattice);
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  /// Heuristic weight of the next solve() (1 = optimal on the lattice).
  void setWeight(double weight) { weight_ = weight; }
  const ModeLattice::Result& lastResult() const { return last_; }

 private:
  ModeLattice& lattice_;
  ModeLattice::Result last_;
  double weight_ = 1.0;
};

}  // namespace mloco::planner
