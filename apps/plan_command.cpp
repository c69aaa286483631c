// `mloco plan [--world FILE | --map FILE] --from X,Y --to X,Y [--time-budget S] [--seed N]
// [--modes FILE] [--resolution M] [--json] [--route OUT.json] [--picture OUT.png|.svg]`: a route with
// a locomotion mode per stretch (docs/planner.md). Exit codes: 0 found, 6 unreachable (proved),
// 1 no route within the time budget, 2-4 bad arguments or input files.
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "apps/command.hpp"
#include "core/errors.hpp"
#include "planner/route_picture.hpp"
#include "planner/route_planner.hpp"
#include "world/map_import.hpp"
#include "world/world_file.hpp"

namespace mloco::apps {
namespace {

struct PlanOptions {
  std::string world;
  std::string map;
  std::string from;
  std::string to;
  double time_budget = 1.0;
  std::uint32_t seed = 1;
  std::string modes;
  double resolution = 0.1;
  bool json = false;
  std::string route;
  std::string picture;
};

Eigen::Vector2d parsePoint(const std::string& text, const std::string& option) {
  std::istringstream ss(text);
  double x = 0.0, y = 0.0;
  char comma = 0;
  if (!(ss >> x >> comma >> y) || comma != ',' || !(ss >> std::ws).eof() || !std::isfinite(x) || !std::isfinite(y))
    throw core::Error(core::ExitCode::Usage, option + ": expected X,Y in metres, found '" + text + "'");
  return {x, y};
}

std::string fmt(const char* f, double a, double b) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, f, a, b);
  return buffer;
}

void printTable(const planner::PlanResult& r) {
  const planner::Route& route = r.route;
  std::printf("route found in %.3f s (%zu lattice expansions)\n", r.planning_time, r.expansions);
  std::printf("  #  %-12s %-18s %-18s %10s %9s\n", "mode", "from [m]", "to [m]", "length [m]", "time [s]");
  for (std::size_t i = 0; i < route.segments.size(); ++i) {
    const auto& s = route.segments[i];
    const auto& a = s.waypoints.front();
    const auto& b = s.waypoints.back();
    std::printf("%3zu  %-12s %-18s %-18s %10.2f %9.2f\n", i + 1, s.mode.c_str(),
                fmt("(%.2f, %.2f)", a.x(), a.y()).c_str(), fmt("(%.2f, %.2f)", b.x(), b.y()).c_str(), s.length,
                s.time);
    if (i < route.transitions.size()) {
      const auto& t = route.transitions[i];
      std::printf("     %s -> %s at %s: %.2f s\n", t.from.c_str(), t.to.c_str(),
                  fmt("(%.2f, %.2f)", t.where.x(), t.where.y()).c_str(), t.time);
    }
  }
  std::printf("total: length %.2f m, travel %.2f s, transitions %.2f s (%zu), time %.2f s\n", route.length(),
              route.travelTime(), route.transitionTime(), route.transitions.size(), route.totalTime());
}

int runPlan(const PlanOptions& o) {
  const Eigen::Vector2d from = parsePoint(o.from, "--from");
  const Eigen::Vector2d to = parsePoint(o.to, "--to");
  if (!(o.time_budget > 0.0)) throw core::Error(core::ExitCode::Usage, "--time-budget: must be > 0 [s]");
  world::EnvironmentMap map = !o.map.empty()
                                  ? world::loadMapFile(o.map)
                                  : world::EnvironmentMap::fromWorld(
                                        o.world.empty() ? world::defaultWorld() : world::loadWorldFile(o.world),
                                        o.resolution);
  const planner::ModeSet modes = o.modes.empty() ? planner::ModeSet::defaults() : planner::ModeSet::loadFile(o.modes);
  planner::RoutePlanner planner(map, modes);
  planner::PlanRequest req;
  req.from = from;
  req.to = to;
  req.time_budget = o.time_budget;
  req.seed = o.seed;
  const planner::PlanResult r = planner.plan(req);
  std::vector<std::string> names;
  for (const auto& m : modes.modes) names.push_back(m.name);
  const bool found = r.status == planner::PlanResult::Status::Found;
  if (found && !o.route.empty()) planner::writeRouteJson(r.route, o.route);
  if (!o.picture.empty()) planner::writeRoutePicture(map, found ? &r.route : nullptr, names, o.picture);
  if (o.json) {
    nlohmann::json j = {{"status", planner::statusName(r.status)},
                        {"planning_time", r.planning_time},
                        {"first_solution_time", r.first_solution_time},
                        {"lattice_weight", r.lattice_weight},
                        {"expansions", r.expansions}};
    if (found) j["route"] = planner::routeToJson(r.route);
    else j["closest"] = {{"point", {r.closest.x(), r.closest.y()}}, {"distance_to_goal", r.closest_distance}};
    std::cout << j.dump(2) << "\n";
  } else if (found) {
    printTable(r);
  } else if (r.status == planner::PlanResult::Status::Unreachable) {
    std::printf("unreachable: no route from (%.2f, %.2f) to (%.2f, %.2f) for these modes (proved in %.3f s)\n",
                from.x(), from.y(), to.x(), to.y(), r.planning_time);
    std::printf("closest reachable point: (%.2f, %.2f), %.2f m from the goal\n", r.closest.x(), r.closest.y(),
                r.closest_distance);
  } else {
    std::printf("no route found within the time budget of %.3f s\n", o.time_budget);
  }
  if (found) return int(core::ExitCode::Ok);
  return int(r.status == planner::PlanResult::Status::Unreachable ? core::ExitCode::Unreachable
                                                                  : core::ExitCode::Failure);
}

}  // namespace

void addPlanCommand(CLI::App& app, CommandList& commands) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* sub = app.add_subcommand("plan", "Plan a route with a locomotion mode per stretch");
  auto* world = sub->add_option("--world", o->world, "World file (default: the embedded default world)");
  auto* map = sub->add_option("--map", o->map, "Map file: Moving AI .map or raster .yaml (docs/map-format.md)");
  world->excludes(map);
  sub->add_option("--from", o->from, "Start X,Y [m]")->required();
  sub->add_option("--to", o->to, "Goal X,Y [m]")->required();
  sub->add_option("--time-budget", o->time_budget, "Planning time limit [s] (default 1)");
  sub->add_option("--seed", o->seed, "Seed of the randomised refinement (default 1)");
  sub->add_option("--modes", o->modes, "Mode models YAML (default: planner/default_modes.yaml)");
  sub->add_option("--resolution", o->resolution, "Cell size when rasterising a world [m] (default 0.1)");
  sub->add_flag("--json", o->json, "Print JSON instead of a table");
  sub->add_option("--route", o->route, "Write the route as JSON to this file");
  sub->add_option("--picture", o->picture, "Draw map and route to this .png or .svg file");
  commands.push_back({sub, [o]() { return runPlan(*o); }});
}

}  // namespace mloco::apps
