// `mloco plan [--world FILE | --map FILE] (--from X,Y --to X,Y | --queries FILE | --scen FILE [--bucket B])
// [--time-budget S] [--max-cells N] [--seed N] [--modes FILE] [--resolution M] [--json] [--route OUT.json]
// [--picture OUT.png|.svg]`: routes with a locomotion mode per stretch (docs/planner.md). Exit codes:
// 0 found, 6 unreachable (proved), 1 no route within the time budget, 2-4 bad arguments or input files.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>

#include "apps/command.hpp"
#include "apps/plot.hpp"
#include "apps/route_picture.hpp"
#include "core/errors.hpp"
#include "core/process_clock.hpp"
#include "planner/route_planner.hpp"
#include "world/map_import.hpp"
#include "world/world_file.hpp"

namespace mloco::apps {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kMaxTimeBudget = 86400.0;  // [s]
constexpr double kDefaultResolution = 0.1;  // [m] for worlds

struct PlanOptions {
  std::string world;
  std::string map;
  std::string from;
  std::string to;
  std::string queries;
  std::string scen;
  int bucket = -1;
  double time_budget = 1.0;
  std::int64_t max_cells = world::limits::kDefaultMaxCells;
  std::uint32_t seed = 1;
  std::string modes;
  double resolution = kDefaultResolution;
  bool resolution_given = false;
  bool json = false;
  std::string route;
  std::string picture;
};

/// One problem: endpoints, and for a scenario its optimal length [m].
struct Query {
  Eigen::Vector2d from{0.0, 0.0};
  Eigen::Vector2d to{0.0, 0.0};
  std::optional<world::MovingAiScenario> scenario;
};

double seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

Eigen::Vector2d parsePoint(const std::string& text, const std::string& option) {
  std::istringstream ss(text);
  double x = 0.0, y = 0.0;
  char comma = 0;
  if (!(ss >> x >> comma >> y) || comma != ',' || !(ss >> std::ws).eof() || !std::isfinite(x) ||
      !std::isfinite(y))
    throw core::Error(core::ExitCode::Usage, option + ": expected X,Y in metres, found '" + text + "'");
  return {x, y};
}

// An output is checked before any work: its folder exists, it is no directory, device or FIFO, and
// it is none of the inputs.
void checkOutput(const std::string& path, const PlanOptions& o) {
  namespace fs = std::filesystem;
  if (path.empty()) return;
  const fs::path p(path);
  std::error_code ec;
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  if (!fs::is_directory(dir, ec))
    throw core::InputError(path, "", "cannot be written: its folder does not exist");
  if (fs::exists(p, ec) && !fs::is_regular_file(p, ec))
    throw core::InputError(
        path, "", "exists and is not a regular file (a directory, device or FIFO is never replaced)");
  for (const std::string& input : {o.world, o.map, o.modes, o.queries, o.scen})
    if (!input.empty() && fs::exists(p, ec) && fs::equivalent(p, input, ec))
      throw core::InputError(path, "", "is also an input (" + input + "): refusing to overwrite it");
}

void checkOptions(const PlanOptions& o) {
  auto usage = [](const std::string& m) { throw core::Error(core::ExitCode::Usage, m); };
  if (!(o.time_budget > 0.0 && o.time_budget <= kMaxTimeBudget))
    usage("--time-budget: must be > 0 and at most " + std::to_string(int(kMaxTimeBudget)) + " [s]");
  if (!(o.resolution >= world::limits::kMinResolution && o.resolution <= world::limits::kMaxResolution))
    usage("--resolution: must lie in [0.001, 1000] m");
  if (o.resolution_given && !o.map.empty() && std::filesystem::path(o.map).extension() != ".map")
    usage(
        "--resolution: a raster map's header fixes its resolution; --resolution applies to worlds and .map "
        "files");
  if (o.max_cells < 1 || o.max_cells > world::limits::kMaxCellsLimit)
    usage("--max-cells: must lie in [1, " + std::to_string(world::limits::kMaxCellsLimit) + "]");
  const int sources = int(!o.from.empty() || !o.to.empty()) + int(!o.queries.empty()) + int(!o.scen.empty());
  if (sources != 1) usage("give either --from and --to, or --queries FILE, or --scen FILE");
  if (!o.from.empty() != !o.to.empty()) usage("--from and --to go together");
  if (o.bucket >= 0 && o.scen.empty()) usage("--bucket: needs --scen");
  if (!o.scen.empty() && !o.world.empty()) usage("--scen: plans on a Moving AI map (--map), not a world");
  if ((!o.queries.empty() || !o.scen.empty()) && (!o.route.empty() || !o.picture.empty()))
    usage("--route and --picture draw one route: give --from and --to");
  if (!o.picture.empty()) imageFormatFor(o.picture);
  checkOutput(o.route, o);
  checkOutput(o.picture, o);
}

std::vector<Query> readQueries(const std::string& path) {
  core::requireReadableFile(path);
  std::ifstream in(path);
  std::vector<Query> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream ss(line);
    std::string a, b, rest;
    if (!(ss >> a)) continue;
    if (!(ss >> b) || (ss >> rest))
      throw core::InputError(path, "line " + std::to_string(n), "expected 'X,Y X,Y' (from, to in metres)");
    try {
      out.push_back({parsePoint(a, "from"), parsePoint(b, "to"), std::nullopt});
    } catch (const core::Error& e) {
      throw core::InputError(path, "line " + std::to_string(n), e.what());
    }
    if (out.size() > 1000000) throw core::InputError(path, "", "more than 1000000 queries");
  }
  if (out.empty()) throw core::InputError(path, "", "holds no query (one 'X,Y X,Y' per line)");
  return out;
}

std::vector<Query> scenarioQueries(const PlanOptions& o, const world::EnvironmentMap& map) {
  std::vector<Query> out;
  for (const auto& s : world::loadMovingAiScenarios(o.scen)) {
    if (o.bucket >= 0 && s.bucket != o.bucket) continue;
    if (s.width != map.sizeX() || s.height != map.sizeY())
      throw core::InputError(o.scen, "map",
                             "scenario for a " + std::to_string(s.width) + "x" + std::to_string(s.height) +
                                 " map, the map is " + std::to_string(map.sizeX()) + "x" +
                                 std::to_string(map.sizeY()));
    out.push_back({world::movingAiCellCenter(map, s.start.x(), s.start.y()),
                   world::movingAiCellCenter(map, s.goal.x(), s.goal.y()), s});
  }
  if (out.empty())
    throw core::InputError(o.scen, "",
                           "holds no scenario" + std::string(o.bucket >= 0 ? " in that bucket" : ""));
  return out;
}

// The scenario file's map, relative to the scenario file, when --map is not given.
std::string scenarioMap(const PlanOptions& o) {
  if (!o.map.empty()) return o.map;
  const auto scenarios = world::loadMovingAiScenarios(o.scen);
  if (scenarios.empty()) throw core::InputError(o.scen, "", "holds no scenario");
  // The file names it as in the benchmark's tree (maps/random/x.map); else it lies next to the scenarios.
  const std::filesystem::path folder = std::filesystem::path(o.scen).parent_path();
  const std::filesystem::path named = folder / scenarios.front().map;
  if (std::filesystem::exists(named)) return named.string();
  return (folder / std::filesystem::path(scenarios.front().map).filename()).string();
}

world::EnvironmentMap loadMap(const PlanOptions& o, const world::StopFn& stop) {
  const std::string map = o.scen.empty() ? o.map : scenarioMap(o);
  if (!map.empty())
    return world::loadMapFile(map, o.max_cells, o.resolution_given ? o.resolution : 1.0, stop);
  const world::WorldSpec w = o.world.empty() ? world::defaultWorld() : world::loadWorldFile(o.world);
  return world::EnvironmentMap::fromWorld(w, o.resolution, o.max_cells, stop);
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
                fmt("(%.2f, %.2f)", a.x(), a.y()).c_str(), fmt("(%.2f, %.2f)", b.x(), b.y()).c_str(),
                s.length, s.time);
    if (i < route.transitions.size()) {
      const auto& t = route.transitions[i];
      std::printf("     %s -> %s at %s: %.2f s\n", t.from.c_str(), t.to.c_str(),
                  fmt("(%.2f, %.2f)", t.where.x(), t.where.y()).c_str(), t.time);
    }
  }
  std::printf("total: length %.2f m, travel %.2f s, transitions %.2f s (%zu), time %.2f s\n", route.length(),
              route.travelTime(), route.transitionTime(), route.transitions.size(), route.totalTime());
}

int exitCodeOf(planner::PlanResult::Status s) {
  switch (s) {
    case planner::PlanResult::Status::Found:
      return int(core::ExitCode::Ok);
    case planner::PlanResult::Status::Unreachable:
      return int(core::ExitCode::Unreachable);
    case planner::PlanResult::Status::Timeout:
      break;
  }
  return int(core::ExitCode::Failure);
}

nlohmann::json resultJson(const planner::PlanResult& r, double preparation_time) {
  nlohmann::json j = {
      {"status", planner::statusName(r.status)}, {"preparation_time", preparation_time},
      {"planning_time", r.planning_time},        {"first_solution_time", r.first_solution_time},
      {"lattice_weight", r.lattice_weight},      {"expansions", r.expansions}};
  if (r.status == planner::PlanResult::Status::Found) j["route"] = planner::routeToJson(r.route);
  // Only a proof of unreachability has a closest point; a timeout knows none.
  if (r.status == planner::PlanResult::Status::Unreachable)
    j["closest"] = {{"point", {r.closest.x(), r.closest.y()}}, {"distance_to_goal", r.closest_distance}};
  return j;
}

int reportOne(const PlanOptions& o, const world::EnvironmentMap& map, const planner::ModeSet& modes,
              const Query& q, const planner::PlanResult& r, double preparation_time) {
  std::vector<std::string> names;
  for (const auto& m : modes.modes) names.push_back(m.name);
  const bool found = r.status == planner::PlanResult::Status::Found;
  if (found && !o.route.empty()) planner::writeRouteJson(r.route, o.route);
  if (!o.picture.empty()) {
    RouteMarkers markers{q.from, q.to, std::nullopt, {}, {}};
    if (r.status == planner::PlanResult::Status::Unreachable) markers.closest = r.closest;
    writeRoutePicture(map, found ? &r.route : nullptr, names, markers, o.picture);
  }
  if (o.json) {
    std::cout << resultJson(r, preparation_time).dump(2) << "\n";
  } else if (found) {
    printTable(r);
  } else if (r.status == planner::PlanResult::Status::Unreachable) {
    std::printf(
        "unreachable: no route from (%.2f, %.2f) to (%.2f, %.2f) for these modes (proved in %.3f s)\n",
        q.from.x(), q.from.y(), q.to.x(), q.to.y(), r.planning_time);
    std::printf("closest reachable point: (%.2f, %.2f), %.2f m from the goal\n", r.closest.x(), r.closest.y(),
                r.closest_distance);
  } else {
    std::printf("no route found within the time budget of %.3f s\n", o.time_budget);
  }
  return exitCodeOf(r.status);
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, std::size_t(std::ceil(p * double(v.size())) - 1.0));
  return v[i];
}

int reportMany(const PlanOptions& o, const std::vector<Query>& queries,
               const std::vector<planner::PlanResult>& results, const std::vector<std::string>& invalid,
               double resolution, double preparation_time) {
  nlohmann::json list = nlohmann::json::array();
  std::vector<double> times, ratios;
  int found = 0, unreachable = 0, timeout = 0, bad = 0;
  if (!o.json)
    std::printf("%5s %-24s %-24s %-11s %10s %10s %7s %9s\n", "#", "from [m]", "to [m]", "status",
                "length [m]", "optimal", "ratio", "time [ms]");
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const Query& q = queries[i];
    const planner::PlanResult& r = results[i];
    const bool valid = invalid[i].empty();
    const bool ok = valid && r.status == planner::PlanResult::Status::Found;
    const char* status = valid ? planner::statusName(r.status) : "invalid";
    found += ok;
    unreachable += valid && r.status == planner::PlanResult::Status::Unreachable;
    timeout += valid && r.status == planner::PlanResult::Status::Timeout;
    bad += !valid;
    if (valid) times.push_back(r.planning_time);
    nlohmann::json j = {{"from", {q.from.x(), q.from.y()}},
                        {"to", {q.to.x(), q.to.y()}},
                        {"status", status},
                        {"planning_time", valid ? r.planning_time : 0.0}};
    if (!valid) j["reason"] = invalid[i];
    double optimal = std::nan(""), ratio = std::nan("");
    if (q.scenario) {
      optimal = q.scenario->optimal_length * resolution;
      j["bucket"] = q.scenario->bucket;
      j["optimal_length"] = optimal;
    }
    if (ok) {
      j["length"] = r.route.length();
      j["time"] = r.route.totalTime();
      if (optimal > 0.0) {
        ratio = r.route.length() / optimal;
        ratios.push_back(ratio);
        j["ratio"] = ratio;
      }
    }
    if (valid && r.status == planner::PlanResult::Status::Unreachable)
      j["closest"] = {{"point", {r.closest.x(), r.closest.y()}}, {"distance_to_goal", r.closest_distance}};
    list.push_back(j);
    if (!o.json)
      std::printf("%5zu %-24s %-24s %-11s %10.2f %10.2f %7.4f %9.2f\n", i + 1,
                  fmt("(%.2f, %.2f)", q.from.x(), q.from.y()).c_str(),
                  fmt("(%.2f, %.2f)", q.to.x(), q.to.y()).c_str(), status,
                  ok ? r.route.length() : std::nan(""), optimal, ratio, valid ? 1e3 * r.planning_time : 0.0);
  }
  for (std::size_t i = 0; i < queries.size() && !o.json; ++i)
    if (!invalid[i].empty()) std::fprintf(stderr, "query %zu: %s\n", i + 1, invalid[i].c_str());
  const nlohmann::json summary = {
      {"queries", queries.size()},
      {"found", found},
      {"unreachable", unreachable},
      {"timeout", timeout},
      {"invalid", bad},
      {"preparation_time", preparation_time},
      {"planning_time_median", percentile(times, 0.5)},
      {"planning_time_p95", percentile(times, 0.95)},
      {"ratio_median", ratios.empty() ? nlohmann::json() : nlohmann::json(percentile(ratios, 0.5))},
      {"ratio_max", ratios.empty() ? nlohmann::json() : nlohmann::json(percentile(ratios, 1.0))}};
  if (o.json) {
    std::cout << nlohmann::json{{"summary", summary}, {"queries", list}}.dump(2) << "\n";
  } else {
    std::printf(
        "summary: %zu queries, %d found, %d unreachable, %d timeout, %d invalid; preparation %.1f ms; "
        "planning median %.2f ms, p95 %.2f ms",
        queries.size(), found, unreachable, timeout, bad, 1e3 * preparation_time,
        1e3 * percentile(times, 0.5), 1e3 * percentile(times, 0.95));
    if (!ratios.empty())
      std::printf("; length / optimal median %.4f, max %.4f", percentile(ratios, 0.5),
                  percentile(ratios, 1.0));
    std::printf("\n");
  }
  if (timeout > 0) return int(core::ExitCode::Failure);
  if (bad > 0) return int(core::ExitCode::BadInput);
  return unreachable > 0 ? int(core::ExitCode::Unreachable) : int(core::ExitCode::Ok);
}

planner::PlanResult timedOut(double elapsed) {
  planner::PlanResult r;
  r.status = planner::PlanResult::Status::Timeout;
  r.planning_time = elapsed;
  return r;
}

/// One query of a run: skipped when `invalid` names why its endpoints are unusable; an endpoint
/// where no ground mode can stand (found by the planner) is the input's error for a single query
/// and recorded in `invalid` for one of many.
planner::PlanResult planOrInvalid(planner::RoutePlanner& planner, const planner::PlanRequest& req,
                                  std::string& invalid, bool one, Clock::time_point t0) {
  if (!invalid.empty()) return planner::PlanResult{};
  if (req.time_budget <= 0.0) return timedOut(seconds(t0));
  try {
    return planner.plan(req);
  } catch (const core::InputError& e) {
    if (one) throw;
    invalid = e.what();
    return planner::PlanResult{};
  }
}

int runPlan(const PlanOptions& o) {
  const Clock::time_point started = core::processStart();  // before anything may block
  const Clock::time_point t0 = Clock::now();
  checkOptions(o);
  std::vector<Query> queries;
  if (!o.from.empty())
    queries.push_back({parsePoint(o.from, "--from"), parsePoint(o.to, "--to"), std::nullopt});
  if (!o.queries.empty()) queries = readQueries(o.queries);
  const planner::ModeSet modes =
      o.modes.empty() ? planner::ModeSet::defaults() : planner::ModeSet::loadFile(o.modes);
  // One query: the budget covers the whole process, from its start (the loader's binding of the
  // libraries' symbols included) to the answer; many: reading and preparation get one budget counted
  // the same way, each query its own.
  const Clock::time_point deadline =
      started + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.time_budget));
  const world::StopFn stop = [deadline] { return Clock::now() >= deadline; };
  auto timeout = [&] {  // the budget ran out while reading the map
    if (queries.size() != 1) throw world::Cancelled();
    if (o.json)
      std::cout << resultJson(timedOut(seconds(t0)), 0.0).dump(2) << "\n";
    else
      std::printf("no route found within the time budget of %.3f s\n", o.time_budget);
    return int(core::ExitCode::Failure);
  };
  std::optional<world::EnvironmentMap> loaded;
  try {
    loaded.emplace(loadMap(o, stop));
  } catch (const world::Cancelled&) {
    return timeout();
  }
  const world::EnvironmentMap& map = *loaded;
  if (!o.scen.empty()) queries = scenarioQueries(o, map);
  // Cheap endpoint checks before the heavy preparation. One query: a bad endpoint is the input's
  // error. Many (a benchmark file may hold a few scenarios that start on water or trees): that query
  // is reported invalid with the reason, and the others run.
  const bool one = queries.size() == 1 && o.queries.empty() && o.scen.empty();
  std::vector<std::string> invalid(queries.size());
  for (std::size_t i = 0; i < queries.size(); ++i) {
    try {
      planner::requireEndpointCell(map, queries[i].from, "from");
      planner::requireEndpointCell(map, queries[i].to, "to");
    } catch (const core::InputError& e) {
      if (one) throw;
      invalid[i] = e.what();
    }
  }
  std::unique_ptr<planner::RoutePlanner> planner;
  const Clock::time_point prep0 = Clock::now();
  try {
    planner = std::make_unique<planner::RoutePlanner>(map, modes, stop);
  } catch (const world::Cancelled&) {
    if (queries.size() == 1)
      return reportOne(o, map, modes, queries.front(), timedOut(seconds(t0)), seconds(prep0));
    throw;
  }
  const double preparation_time = seconds(prep0);
  std::vector<planner::PlanResult> results;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    planner::PlanRequest req;
    req.from = queries[i].from;
    req.to = queries[i].to;
    req.seed = o.seed;
    req.time_budget =
        queries.size() == 1 ? std::chrono::duration<double>(deadline - Clock::now()).count() : o.time_budget;
    results.push_back(planOrInvalid(*planner, req, invalid[i], one, t0));
  }
  if (one) return reportOne(o, map, modes, queries.front(), results.front(), preparation_time);
  return reportMany(o, queries, results, invalid, map.resolution(), preparation_time);
}

}  // namespace

void addPlanCommand(CLI::App& app, CommandList& commands) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* sub = app.add_subcommand("plan", "Plan a route with a locomotion mode per stretch");
  auto* world = sub->add_option("--world", o->world, "World file (default: the embedded default world)");
  auto* map =
      sub->add_option("--map", o->map, "Map file: Moving AI .map or raster .yaml (docs/map-format.md)");
  world->excludes(map);
  sub->add_option("--from", o->from, "Start X,Y [m]");
  sub->add_option("--to", o->to, "Goal X,Y [m]");
  sub->add_option("--queries", o->queries, "File of queries, one 'X,Y X,Y' (from, to [m]) per line");
  sub->add_option("--scen", o->scen, "Moving AI scenario file (.scen); its map unless --map is given");
  sub->add_option("--bucket", o->bucket, "Only this bucket of the scenario file");
  sub->add_option("--time-budget", o->time_budget,
                  "Time limit [s] (default 1): the whole process for one query, counted from its start; with "
                  "--queries or --scen, the start and preparation, then each query");
  sub->add_option("--max-cells", o->max_cells,
                  "Largest map accepted [cells] (default 4194304 = 2048 x 2048)");
  sub->add_option("--seed", o->seed, "Seed of the randomised refinement (default 1)");
  sub->add_option("--modes", o->modes, "Mode models YAML (default: planner/default_modes.yaml)");
  auto* resolution =
      sub->add_option("--resolution", o->resolution,
                      "Cell size [m] of a rasterised world (default 0.1) or a .map (default 1)");
  sub->add_flag("--json", o->json, "Print JSON instead of a table");
  sub->add_option("--route", o->route, "Write the route as JSON to this file");
  sub->add_option("--picture", o->picture, "Draw map and route to this .png or .svg file");
  commands.push_back({sub, [o, resolution]() {
                        o->resolution_given = resolution->count() > 0;
                        return runPlan(*o);
                      }});
}

}  // namespace mloco::apps
