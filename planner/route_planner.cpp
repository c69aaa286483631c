#include "planner/route_planner.hpp"

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/util/Console.h>

#include <chrono>
#include <cmath>
#include <sstream>

#include "core/errors.hpp"
#include "planner/mode_lattice_planner.hpp"
#include "planner/ompl_space.hpp"

namespace mloco::planner {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

// OMPL's simplifier with its random stream seeded per query, so that a seed fixes the result.
class SeededSimplifier : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, const ob::OptimizationObjectivePtr& obj,
                   std::uint32_t seed)
      : og::PathSimplifier(si, ob::GoalPtr(), obj) {
    rng_.setLocalSeed(seed);
  }
};

std::string point(const Eigen::Vector2d& p) {
  std::ostringstream ss;
  ss << "(" << p.x() << ", " << p.y() << ")";
  return ss.str();
}

// Whether every terrain class the ground mode may stand on has the same speed.
bool uniformSpeed(const ModeModel& m) {
  double v = 0.0;
  for (double s : m.speed) {
    if (s <= 0.0) continue;
    if (v > 0.0 && s != v) return false;
    v = s;
  }
  return true;
}

bool samePosition(const PlanState& a, const PlanState& b) {
  return (a.position() - b.position()).norm() < 1e-12;
}

}  // namespace

const char* statusName(PlanResult::Status s) {
  switch (s) {
    case PlanResult::Status::Found:
      return "found";
    case PlanResult::Status::Unreachable:
      return "unreachable";
    case PlanResult::Status::Timeout:
      return "timeout";
  }
  return "?";
}

struct RoutePlanner::Impl {
  ob::SpaceInformationPtr si;
  ob::OptimizationObjectivePtr objective;
  std::unique_ptr<ModeLattice> lattice;
};

RoutePlanner::RoutePlanner(const world::EnvironmentMap& map, const ModeSet& modes, const StopFn& stop,
                           const std::vector<SpeedPenalty>& penalties)
    : checker_(std::make_unique<ValidityChecker>(map, modes, stop, penalties)), impl_(std::make_unique<Impl>()) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  impl_->si = makeSpaceInformation(*checker_);
  impl_->objective = std::make_shared<TravelTimeObjective>(impl_->si, *checker_);
  impl_->lattice = std::make_unique<ModeLattice>(*checker_, stop);
}

RoutePlanner::~RoutePlanner() = default;

void requireEndpointCell(const world::EnvironmentMap& map, const Eigen::Vector2d& p,
                         const std::string& field) {
  const auto cell = map.cellAt(p);
  if (!cell) {
    const world::Rect b = map.bounds();
    throw core::InputError(map.source, field,
                           "point " + point(p) + " is outside the map [" + std::to_string(b.min.x()) + ", " +
                               std::to_string(b.max.x()) + "] x [" + std::to_string(b.min.y()) + ", " +
                               std::to_string(b.max.y()) + "]");
  }
  bool known = true;
  const world::TerrainClass c = map.terrainClass(cell->x(), cell->y(), &known);
  if (!known) throw core::InputError(map.source, field, "point " + point(p) + " lies on an unknown cell");
  if (c == world::TerrainClass::Obstacle || c == world::TerrainClass::OutOfBounds)
    throw core::InputError(
        map.source, field,
        "point " + point(p) + " lies in an obstacle (" + world::terrainClassName(c) + " cell)");
}

bool RoutePlanner::groundModeStandsAt(const Eigen::Vector2d& p) const {
  if (!checker_->map().cellAt(p)) return false;
  for (int m = 0; m < int(checker_->modes().modes.size()); ++m) {
    if (checker_->modes().modes[m].kind != ModeModel::Kind::Ground) continue;
    for (int d = 0; d < 8; ++d)
      if (checker_->isValid({p.x(), p.y(), d * M_PI / 4, m})) return true;
  }
  return false;
}

std::optional<Eigen::Vector2d> RoutePlanner::nearestStandable(const Eigen::Vector2d& p, double radius) const {
  const auto& map = checker_->map();
  const auto cell = map.cellAt(p);
  if (!cell || !p.allFinite()) return std::nullopt;
  bool known = true;
  const world::TerrainClass c = map.terrainClass(cell->x(), cell->y(), &known);
  if (!known || (c != world::TerrainClass::Ground && c != world::TerrainClass::Rough)) return std::nullopt;
  if (groundModeStandsAt(p)) return p;
  const double step = map.resolution();
  for (int ring = 1; ring * step <= radius + 1e-9; ++ring)
    for (int k = 0; k < 16; ++k) {
      const double a = 2.0 * M_PI * k / 16.0;
      const Eigen::Vector2d q = p + ring * step * Eigen::Vector2d(std::cos(a), std::sin(a));
      if (groundModeStandsAt(q)) return q;
    }
  return std::nullopt;
}

void RoutePlanner::checkEndpoint(const Eigen::Vector2d& p, const std::string& field) const {
  const auto& map = checker_->map();
  requireEndpointCell(map, p, field);
  const world::TerrainClass c = map.terrainClass(map.cellAt(p)->x(), map.cellAt(p)->y());
  if (groundModeStandsAt(p)) return;
  throw core::InputError(map.source, field,
                         "no ground mode can stand at " + point(p) +
                             " (terrain: " + world::terrainClassName(c) +
                             "; too close to an obstacle, too steep, or a class every mode avoids)");
}

bool RoutePlanner::pathValid(const std::vector<PlanState>& states) const {
  if (states.empty()) return false;
  for (const auto& s : states)
    if (!checker_->isValid(s)) return false;
  for (std::size_t i = 0; i + 1 < states.size(); ++i)
    if (!checker_->motionValid(states[i], states[i + 1])) return false;
  return true;
}

double RoutePlanner::pathCost(const std::vector<PlanState>& states) const {
  double c = 0.0;
  for (std::size_t i = 0; i + 1 < states.size(); ++i) c += checker_->motionCost(states[i], states[i + 1]);
  return c;
}

std::vector<PlanState> RoutePlanner::pullStrings(const std::vector<PlanState>& states) const {
  // Per run of one ground mode: from each anchor, jump to the farthest later waypoint reachable in a
  // straight valid line that costs no more than the path it replaces (probed by doubling, then bisection).
  std::vector<PlanState> out;
  std::size_t a = 0;
  while (a < states.size()) {
    std::size_t b = a;
    while (b + 1 < states.size() && states[b + 1].mode == states[a].mode) ++b;
    const int mode = states[a].mode;
    if (checker_->modes().modes[mode].kind == ModeModel::Kind::Branch) {
      // Brachiation waypoints are the grasps themselves: keep them.
      out.insert(out.end(), states.begin() + a, states.begin() + b + 1);
      a = b + 1;
      continue;
    }
    // Where the mode has one speed on every terrain it may cross, a valid straight line never costs
    // more than the path it replaces: only its validity needs asking (and no prefix costs).
    const bool one_speed = uniformSpeed(checker_->modes().modes[mode]) && !checker_->penalised(mode);
    std::vector<Eigen::Vector2d> pts;
    std::vector<double> prefix;  // cost of the original run up to each point
    double acc = 0.0;
    for (std::size_t i = a; i <= b; ++i) {
      if (i > a && !one_speed) acc += checker_->motionCost(states[i - 1], states[i]);
      if (pts.empty() || (pts.back() - states[i].position()).norm() > 1e-12) {
        pts.push_back(states[i].position());
        prefix.push_back(acc);
      }
    }
    PlanState first = states[a];
    // A transition happens in place and keeps the heading it arrives with.
    if (!out.empty() && samePosition(out.back(), first)) first.yaw = out.back().yaw;
    std::vector<PlanState> run{first};
    double yaw = first.yaw;
    auto ok = [&](std::size_t i, std::size_t j) {
      const Eigen::Vector2d d = pts[j] - pts[i];
      const double h = std::atan2(d.y(), d.x());
      const PlanState p0{pts[i].x(), pts[i].y(), yaw, mode};
      const PlanState p1{pts[i].x(), pts[i].y(), h, mode};
      const PlanState p2{pts[j].x(), pts[j].y(), h, mode};
      return (one_speed || checker_->motionCost(p1, p2) <= prefix[j] - prefix[i] + 1e-9) &&
             checker_->motionValid(p0, p1) && !checker_->lineHitsSolid(p1, p2) &&
             checker_->motionValid(p1, p2);
    };
    std::size_t i = 0;
    bool failed = false;
    while (i + 1 < pts.size()) {
      std::size_t lo = i + 1;
      if (!ok(i, lo)) {
        failed = true;
        break;
      }
      std::size_t k = 2;
      std::size_t hi = pts.size();
      while (i + k < pts.size()) {
        if (!ok(i, i + k)) {
          hi = i + k;
          break;
        }
        lo = i + k;
        k *= 2;
      }
      while (hi - lo > 1) {
        const std::size_t mid = (lo + hi) / 2;
        if (ok(i, mid))
          lo = mid;
        else
          hi = mid;
      }
      const Eigen::Vector2d d = pts[lo] - pts[i];
      const double h = std::atan2(d.y(), d.x());
      if (std::abs(std::remainder(h - yaw, 2.0 * M_PI)) > 1e-9)
        run.push_back({pts[i].x(), pts[i].y(), h, mode});
      run.push_back({pts[lo].x(), pts[lo].y(), h, mode});
      yaw = h;
      i = lo;
    }
    if (failed) run.assign(states.begin() + a, states.begin() + b + 1);
    out.insert(out.end(), run.begin(), run.end());
    a = b + 1;
  }
  return out;
}

std::vector<double> RoutePlanner::motionCosts(const std::vector<PlanState>& states) const {
  std::vector<double> costs;
  for (std::size_t i = 0; i + 1 < states.size(); ++i)
    costs.push_back(checker_->motionCost(states[i], states[i + 1]));
  return costs;
}

Route RoutePlanner::toRoute(const std::vector<PlanState>& states) const {
  return toRoute(states, motionCosts(states));
}

Route RoutePlanner::toRoute(const std::vector<PlanState>& states, const std::vector<double>& costs) const {
  Route route;
  const auto& modes = checker_->modes().modes;
  for (std::size_t i = 0; i < states.size(); ++i) {
    const PlanState& s = states[i];
    if (i == 0 || s.mode != states[i - 1].mode) {
      if (i > 0)
        route.transitions.push_back(
            {s.position(), modes[states[i - 1].mode].name, modes[s.mode].name, costs[i - 1]});
      route.segments.push_back({modes[s.mode].name, {}, 0.0, 0.0});
    } else {
      route.segments.back().time += costs[i - 1];
      route.segments.back().length += (s.position() - states[i - 1].position()).norm();
    }
    auto& w = route.segments.back().waypoints;
    if (!w.empty() && (w.back().head<2>() - s.position()).norm() < 1e-12)
      w.back().z() = s.yaw;
    else
      w.emplace_back(s.x, s.y, s.yaw);
  }
  return route;
}

PlanResult RoutePlanner::plan(const PlanRequest& request) {
  const auto t0 = std::chrono::steady_clock::now();
  checkEndpoint(request.from, "from");
  checkEndpoint(request.to, "to");
  PlanResult result;
  const auto& modes = checker_->modes().modes;
  auto endpointState = [&](const Eigen::Vector2d& p) {
    for (int m = 0; m < int(modes.size()); ++m)
      for (int d = 0; d < 8; ++d)
        if (modes[m].kind == ModeModel::Kind::Ground && checker_->isValid({p.x(), p.y(), d * M_PI / 4, m}))
          return PlanState{p.x(), p.y(), d * M_PI / 4, m};
    return PlanState{p.x(), p.y(), 0.0, 0};
  };
  auto pdef = std::make_shared<ob::ProblemDefinition>(impl_->si);
  ob::ScopedState<> start(impl_->si), goal(impl_->si);
  toOmpl(endpointState(request.from), start.get());
  toOmpl(endpointState(request.to), goal.get());
  pdef->setStartAndGoalStates(start, goal);
  pdef->setOptimizationObjective(impl_->objective);
  auto planner = std::make_shared<ModeLatticePlanner>(impl_->si, *impl_->lattice);
  planner->setProblemDefinition(pdef);
  planner->setup();
  const ob::PlannerTerminationCondition ptc = ob::timedPlannerTerminationCondition(request.time_budget);
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  ModeLattice::Result best;
  bool found = false;
  bool unreachable = false;
  // On a plain grid the octile heuristic makes the exact pass as cheap as a weighted one: skip those.
  const bool exact_only = request.weights.empty() || impl_->lattice->plainGrid();
  for (double weight : exact_only ? std::vector<double>{1.0} : request.weights) {
    if (found && ptc()) break;
    planner->setWeight(std::max(1.0, weight));
    const ob::PlannerStatus status = planner->solve(ptc);
    const ModeLattice::Result& lr = planner->lastResult();
    result.expansions += lr.expansions;
    // Only an exact solution is a route; OMPL's APPROXIMATE_SOLUTION would also convert to true.
    if (status == ob::PlannerStatus::EXACT_SOLUTION && !pdef->hasApproximateSolution()) {
      if (!found || lr.cost < best.cost) {
        best = lr;
        result.lattice_weight = std::max(1.0, weight);
      }
      if (!found) result.first_solution_time = elapsed();
      found = true;
    } else if (lr.status == ModeLattice::Status::Unreachable) {
      unreachable = true;
      result.closest = lr.closest;
      result.closest_distance = lr.closest_distance;
      break;
    } else {
      break;  // budget spent
    }
  }
  if (!found) {
    result.status = unreachable ? PlanResult::Status::Unreachable : PlanResult::Status::Timeout;
    result.planning_time = elapsed();
    return result;
  }
  const ModeLattice::Result& lr = best;
  std::vector<PlanState> states = lr.states;
  result.lattice_cost = lr.cost;  // summed motion by motion over these states by the lattice
  double cost = result.lattice_cost;
  std::vector<double> costs;  // motionCost of each motion of `states`, where known
  // A plain grid's route is string pulled only: the any-angle lines it leaves are within a few per
  // cent of the optimum (docs/planner.md), and OMPL's random shortcuts cost more than the search.
  const bool plain = impl_->lattice->plainGrid();
  if (request.refine && !ptc()) {
    // String pulling runs once if budget remains (bounded work); OMPL's shortcutting only within it.
    std::vector<PlanState> pulled = pullStrings(states);
    std::vector<double> pulled_costs = motionCosts(pulled);
    double c = 0.0;
    for (double m : pulled_costs) c += m;  // pathCost(pulled), in its order
    // On a plain grid the path is one run of one ground mode, every motion of which string pulling
    // has just validated; with mode changes the whole path is checked again.
    if (c <= cost && (plain || pathValid(pulled))) {
      states = std::move(pulled);
      costs = std::move(pulled_costs);
      cost = c;
    }
    // OMPL shortcutting per run of one ground mode (endpoints and mode changes stay where they are).
    SeededSimplifier simplifier(impl_->si, impl_->objective, request.seed);
    std::vector<PlanState> refined;
    bool shortened = false;
    std::size_t a = 0;
    while (a < states.size()) {
      std::size_t b = a;
      while (b + 1 < states.size() && states[b + 1].mode == states[a].mode) ++b;
      std::vector<PlanState> run(states.begin() + a, states.begin() + b + 1);
      if (!plain && run.size() > 2 && !ptc() && modes[run.front().mode].kind == ModeModel::Kind::Ground) {
        og::PathGeometric path = toOmplPath(impl_->si, run);
        simplifier.shortcutPath(path);
        std::vector<PlanState> shorter = fromOmplPath(path);
        if (pathCost(shorter) < pathCost(run) - 1e-9 && pathValid(shorter)) {
          run = std::move(shorter);
          shortened = true;
        }
      }
      refined.insert(refined.end(), run.begin(), run.end());
      a = b + 1;
    }
    // Unchanged runs need no second check; a changed one is re-checked with its neighbours.
    const double c2 = shortened ? pathCost(refined) : cost;
    if (shortened && c2 <= cost && pathValid(refined)) {
      states = std::move(refined);
      costs.clear();
      cost = c2;
    }
  }
  result.status = PlanResult::Status::Found;
  result.states = states;
  result.cost = cost;
  result.route = costs.empty() ? toRoute(states) : toRoute(states, costs);
  result.planning_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace mloco::planner
