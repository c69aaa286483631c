#pragma once
// Mode-aware route planning on an environment map: OMPL's planning problem over SE(2) x {modes},
// solved by the mode lattice (exact, proves unreachability), then shortened by cost-aware string
// pulling and OMPL's shortcutting within the time budget, every motion re-checked. Deterministic for a
// given seed (single thread; OMPL's simplifier gets the seed as its local seed).
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "planner/mode_models.hpp"
#include "planner/route.hpp"
#include "planner/validity_checker.hpp"

namespace mloco::planner {

struct PlanRequest {
  Eigen::Vector2d from{0.0, 0.0};  ///< [m] in W
  Eigen::Vector2d to{0.0, 0.0};    ///< [m] in W
  double time_budget = 1.0;        ///< wall-clock limit for search plus refinement [s]
  std::uint32_t seed = 1;
  bool refine = true;  ///< shorten the lattice route (string pulling, OMPL shortcutting)
  /// Anytime schedule of heuristic weights: each pass that finishes within the budget replaces the
  /// route if cheaper; a final weight of 1 makes the last pass optimal on the lattice.
  std::vector<double> weights{2.0, 1.0};
};

struct PlanResult {
  enum class Status { Found, Unreachable, Timeout };
  Status status = Status::Unreachable;
  Route route;                        ///< when Found
  std::vector<PlanState> states;      ///< the route as OMPL states (every motion valid), when Found
  double cost = 0.0;                  ///< objective value of `states` [s]
  double lattice_cost = 0.0;          ///< objective value of the unrefined lattice route [s]
  double lattice_weight = 0.0;        ///< heuristic weight of the pass that found it (1 = lattice optimum)
  double first_solution_time = 0.0;   ///< wall clock to the first lattice route [s]
  Eigen::Vector2d closest{0.0, 0.0};  ///< reached point nearest to the goal [m] (Unreachable)
  double closest_distance = 0.0;      ///< [m]
  double planning_time = 0.0;         ///< wall clock [s]
  std::size_t expansions = 0;
};

const char* statusName(PlanResult::Status s);

/// The cheap endpoint checks, for use before any preparation: throws core::InputError(map.source,
/// field, reason) for a point outside the map, on an unknown cell or in an obstacle cell.
void requireEndpointCell(const world::EnvironmentMap& map, const Eigen::Vector2d& p,
                         const std::string& field);

class RoutePlanner {
 public:
  /// Precomputes the per-mode layers, the obstacle geometry and the lattice for `map` (which must
  /// outlive the planner). `stop` is polled throughout; when it fires, PreparationCancelled is thrown.
  /// `penalties` slow ground modes where given (SpeedPenalty); InputError for a bad one.
  RoutePlanner(const world::EnvironmentMap& map, const ModeSet& modes, const StopFn& stop = {},
               const std::vector<SpeedPenalty>& penalties = {});
  ~RoutePlanner();

  /// Throws core::InputError (field "from"/"to") for a start or goal outside the map, in an obstacle,
  /// or where no ground mode can stand; otherwise returns Found, Unreachable (proved, with the closest
  /// reachable point) or Timeout (budget spent before a route or a proof).
  PlanResult plan(const PlanRequest& request);

  const ValidityChecker& checker() const { return *checker_; }
  /// Whether some ground mode may stand at `p` at one of the 8 lattice headings (what a route's start
  /// and goal need); false off the map.
  bool groundModeStandsAt(const Eigen::Vector2d& p) const;
  /// The nearest point to `p`, on rings `resolution` apart out to `radius` [m] (16 per ring), where
  /// groundModeStandsAt(); nothing when `p` lies on no ground or rough cell (e.g. in the water) or
  /// no such point is that near.
  std::optional<Eigen::Vector2d> nearestStandable(const Eigen::Vector2d& p, double radius) const;
  /// The motion-by-motion check the planner guarantees for returned routes.
  bool pathValid(const std::vector<PlanState>& states) const;
  double pathCost(const std::vector<PlanState>& states) const;
  /// Splits states into mode segments and transitions.
  Route toRoute(const std::vector<PlanState>& states) const;

 private:
  struct Impl;
  void checkEndpoint(const Eigen::Vector2d& p, const std::string& field) const;
  std::vector<PlanState> pullStrings(const std::vector<PlanState>& states) const;
  /// motionCost() of each motion of `states`, in order.
  std::vector<double> motionCosts(const std::vector<PlanState>& states) const;
  /// toRoute() with each motion's cost given.
  Route toRoute(const std::vector<PlanState>& states, const std::vector<double>& costs) const;

  std::unique_ptr<ValidityChecker> checker_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mloco::planner
