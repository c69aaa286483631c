#include "planner/route_planner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/errors.hpp"
#include "test_course.hpp"
#include "world/world_file.hpp"

namespace mloco::planner {
namespace {

using world::EnvironmentMap;
using world::TerrainClass;

struct Course {
  EnvironmentMap map = EnvironmentMap::fromWorld(testing::testCourse(), 0.1);
  ModeSet modes = ModeSet::loadFile(MLOCO_SOURCE_DIR "/tests/data/planner_test_modes.yaml");
  RoutePlanner planner{map, modes};
};

Course& course() {
  static Course c;
  return c;
}

TerrainClass classAt(const EnvironmentMap& map, const Eigen::Vector2d& p) {
  const auto cell = map.cellAt(p);
  return map.terrainClass(cell->x(), cell->y());
}

// States sampled densely along the route (motions are straight lines).
template <class F>
void forEachSample(const std::vector<PlanState>& states, F&& f) {
  for (std::size_t i = 0; i + 1 < states.size(); ++i) {
    const Eigen::Vector2d a = states[i].position();
    const Eigen::Vector2d b = states[i + 1].position();
    const int n = std::max(1, int(std::ceil((b - a).norm() / 0.02)));
    for (int k = 0; k < n; ++k) f(a + (b - a) * (double(k) / n), states[i].mode, states[i + 1].mode);
  }
}

TEST(RoutePlanner, CourseUsesEachModeWhereItFits) {
  Course& c = course();
  PlanRequest req;
  req.from = {1.0, 0.0};
  req.to = {19.0, 0.0};
  req.time_budget = 10.0;
  const PlanResult r = c.planner.plan(req);
  ASSERT_EQ(r.status, PlanResult::Status::Found);
  EXPECT_TRUE(c.planner.pathValid(r.states));
  const int biped = c.modes.index("biped");
  const int quad = c.modes.index("quadruped");
  const int brach = c.modes.index("brachiation");
  double rough_quad = 0.0, rough_total = 0.0;
  int passage_samples = 0;
  forEachSample(r.states, [&](const Eigen::Vector2d& p, int ma, int mb) {
    if (ma != mb) return;  // an in-place transition
    if (p.x() > 5.0 && p.x() < 7.0) {
      ++passage_samples;
      EXPECT_EQ(ma, biped) << "in the passage at x=" << p.x();
      EXPECT_LT(std::abs(p.y()), 0.33);
    }
    const TerrainClass cls = classAt(c.map, p);
    if (cls == TerrainClass::Rough) {
      rough_total += 1.0;
      if (ma == quad) rough_quad += 1.0;
    }
    if (cls == TerrainClass::Water) {
      EXPECT_EQ(ma, brach) << "over water at x=" << p.x();
    }
  });
  EXPECT_GT(passage_samples, 50);
  ASSERT_GT(rough_total, 0.0);
  EXPECT_GT(rough_quad / rough_total, 0.95);
  EXPECT_GT(r.route.lengthIn("brachiation"), 1.8);
  // Every mode change where the models allow it.
  ASSERT_EQ(r.route.transitions.size() + 1, r.route.segments.size());
  ASSERT_GE(r.route.transitions.size(), 3u);
  for (const auto& t : r.route.transitions)
    EXPECT_TRUE(c.planner.checker().transitionAllowedAt(c.modes.index(t.from), c.modes.index(t.to), t.where))
        << t.from << " -> " << t.to << " at " << t.where.transpose();
  // The objective is travel time plus transition time, and refinement never makes it worse.
  EXPECT_NEAR(r.route.totalTime(), r.cost, 1e-6);
  EXPECT_LE(r.cost, r.lattice_cost + 1e-9);
}

TEST(RoutePlanner, SameSeedSameRoute) {
  Course& c = course();
  PlanRequest req;
  req.from = {1.0, -2.0};
  req.to = {13.0, 2.0};
  req.seed = 7;
  const PlanResult a = c.planner.plan(req);
  const PlanResult b = c.planner.plan(req);
  ASSERT_EQ(a.status, PlanResult::Status::Found);
  ASSERT_EQ(a.states.size(), b.states.size());
  for (std::size_t i = 0; i < a.states.size(); ++i) {
    EXPECT_EQ(a.states[i].x, b.states[i].x);
    EXPECT_EQ(a.states[i].y, b.states[i].y);
    EXPECT_EQ(a.states[i].mode, b.states[i].mode);
  }
}

TEST(RoutePlanner, GoalBehindAWallIsUnreachable) {
  world::WorldSpec w = testing::testCourse();
  w.walls.push_back({"dam", {8.0, -3.5}, {8.0, 3.5}, 0.2, 2.0});
  const EnvironmentMap map = EnvironmentMap::fromWorld(w, 0.1);
  RoutePlanner planner(map, ModeSet::loadFile(MLOCO_SOURCE_DIR "/tests/data/planner_test_modes.yaml"));
  PlanRequest req;
  req.from = {1.0, 0.0};
  req.to = {12.0, 0.0};
  req.time_budget = 10.0;
  const PlanResult r = planner.plan(req);
  EXPECT_EQ(r.status, PlanResult::Status::Unreachable);
  EXPECT_TRUE(r.states.empty());
  EXPECT_LT(r.closest.x(), 8.0);
  EXPECT_GT(r.closest.x(), 7.0);  // the passage leads right up to the dam
  EXPECT_NEAR(r.closest_distance, (r.closest - req.to).norm(), 1e-9);
}

TEST(RoutePlanner, WaterWithoutBranchesIsUnreachable) {
  world::WorldSpec w = testing::testCourse();
  w.branches.clear();
  const EnvironmentMap map = EnvironmentMap::fromWorld(w, 0.1);
  RoutePlanner planner(map, ModeSet::loadFile(MLOCO_SOURCE_DIR "/tests/data/planner_test_modes.yaml"));
  PlanRequest req;
  req.from = {14.0, 0.0};
  req.to = {19.0, 0.0};
  const PlanResult r = planner.plan(req);
  EXPECT_EQ(r.status, PlanResult::Status::Unreachable);
  EXPECT_LT(r.closest.x(), 15.3);
}

TEST(RoutePlanner, BadEndpointsAreInputErrors) {
  Course& c = course();
  auto expectError = [&](Eigen::Vector2d from, Eigen::Vector2d to, const std::string& field,
                         const std::string& words) {
    PlanRequest req;
    req.from = from;
    req.to = to;
    try {
      c.planner.plan(req);
      ADD_FAILURE() << "no error for " << field;
    } catch (const core::InputError& e) {
      EXPECT_EQ(e.field(), field);
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  expectError({-1.0, 0.0}, {19.0, 0.0}, "from", "outside the map");
  expectError({1.0, 0.0}, {19.0, 30.0}, "to", "outside the map");
  expectError({1.0, 0.0}, {5.0, 1.0}, "to", "obstacle");
  expectError({16.0, 0.0}, {19.0, 0.0}, "from", "no ground mode can stand");
}

TEST(RoutePlanner, OnlyExactSolutionsAreRoutes) {
  Course& c = course();
  PlanRequest req;
  req.from = {1.0, 0.0};
  req.to = {19.0, 0.0};
  req.time_budget = 0.0;  // the search stops at its first poll
  const PlanResult r = c.planner.plan(req);
  EXPECT_NE(r.status, PlanResult::Status::Found);
  EXPECT_TRUE(r.states.empty());
  EXPECT_TRUE(r.route.segments.empty());
}

// A penalty (SpeedPenalty) slows the ground modes in a disc: the route goes round it where that is
// cheaper, and goes through it where there is no other way.
TEST(RoutePlanner, APenaltyTurnsTheRouteAsideButForbidsNothing) {
  const world::WorldSpec open = world::parseWorld(
      "name: open\nbounds: {min: [-1, -3], max: [7, 3]}\nground: {enabled: true}\n"
      "walls:\n  - {name: w, from: [3, -3], to: [3, -0.9], thickness: 0.1, height: 1}\n", "<test>");
  const EnvironmentMap map = EnvironmentMap::fromWorld(open, 0.1);
  const ModeSet modes = ModeSet::defaults();
  PlanRequest req;
  req.from = {0.0, 0.0};
  req.to = {6.0, 0.0};
  auto nearest = [](const PlanResult& r, const Eigen::Vector2d& c) {
    double d = 1e9;
    forEachSample(r.states, [&](const Eigen::Vector2d& p, int, int) { d = std::min(d, (p - c).norm()); });
    return d;
  };
  const PlanResult plain = RoutePlanner(map, modes).plan(req);
  ASSERT_EQ(plain.status, PlanResult::Status::Found);
  EXPECT_LT(nearest(plain, {3.0, 0.0}), 0.1) << "straight through without a penalty";
  const PlanResult aside = RoutePlanner(map, modes, {}, {{"", {3.0, 0.0}, 0.7, 10.0}}).plan(req);
  ASSERT_EQ(aside.status, PlanResult::Status::Found);
  EXPECT_GT(nearest(aside, {3.0, 0.0}), 0.7 - 0.1) << "round the disc (cell centres within the radius)";
  EXPECT_GT(aside.cost, plain.cost);
  // A disc that covers the only way past the wall still lets the route through, at its cost.
  const PlanResult through = RoutePlanner(map, modes, {}, {{"", {3.0, 1.0}, 3.0, 10.0}}).plan(req);
  ASSERT_EQ(through.status, PlanResult::Status::Found);
  EXPECT_GT(through.cost, 5.0 * plain.cost);
  // One mode only: the other one takes the stretch.
  const PlanResult other = RoutePlanner(map, modes, {}, {{"quadruped", {3.0, 1.0}, 3.0, 10.0}}).plan(req);
  ASSERT_EQ(other.status, PlanResult::Status::Found);
  EXPECT_LT(other.cost, through.cost);
}

// The ground under the footprint sets a mode's speed: beside rocks, within the footprint's reach,
// a mode is as slow as on them; a route along the rocks' edge is charged so and keeps off them.
TEST(RoutePlanner, TheGroundUnderTheFootprintSetsTheSpeed) {
  const EnvironmentMap map = EnvironmentMap::fromWorld(
      world::parseWorld("name: edge\nbounds: {min: [-1, -3], max: [7, 3]}\nground: {enabled: true}\n"
                        "rough:\n  - {name: rocks, area: {min: [1, -3], max: [5, 0]}, amplitude: 0.02}\n",
                        "<test>"),
      0.1);
  const ModeSet modes = ModeSet::defaults();
  RoutePlanner planner(map, modes);
  const ValidityChecker& ck = planner.checker();
  int slowed = 0;
  for (const ModeModel& m : modes.modes) {
    if (m.kind != ModeModel::Kind::Ground) continue;
    const int mode = modes.index(m.name);
    const double reach = m.footprint.inflated(m.margin).circumRadius();
    const double rough = m.speedOn(world::TerrainClass::Rough), flat = m.speedOn(world::TerrainClass::Ground);
    if (!(rough > 0.0)) continue;  // it cannot stand near the rocks at all (the biped)
    ++slowed;
    ASSERT_LT(rough, flat) << m.name;
    auto speed = [&](double y) {
      const auto c = map.cellAt({3.0, y});
      return ck.speedAt(mode, c->x(), c->y());
    };
    EXPECT_EQ(speed(-1.0), rough) << m.name << ": on the rocks";
    EXPECT_EQ(speed(0.05), rough) << m.name << ": its centre off the rocks, its feet on them";
    EXPECT_EQ(speed(reach - 0.1), rough) << m.name;
    EXPECT_EQ(speed(reach + 0.15), flat) << m.name << ": beyond its reach";
  }
  EXPECT_GE(slowed, 1) << "the default modes have one that walks on rocks";
  PlanRequest req;
  req.from = {0.0, 0.2};
  req.to = {6.0, 0.2};
  const PlanResult r = planner.plan(req);
  ASSERT_EQ(r.status, PlanResult::Status::Found);
  double closest = 1e9;
  forEachSample(r.states, [&](const Eigen::Vector2d& p, int, int) {
    if (p.x() > 1.5 && p.x() < 4.5) closest = std::min(closest, p.y());
  });
  EXPECT_GT(closest, 0.45) << "the route keeps its feet off the rocks";
}

// Where no ground mode may stand (beside a wall, after a fall), the nearest point where one may.
TEST(RoutePlanner, FindsTheNearestPointAGroundModeStandsOn) {
  const EnvironmentMap map = EnvironmentMap::fromWorld(
      world::parseWorld("name: wall\nbounds: {min: [-1, -3], max: [7, 3]}\nground: {enabled: true}\n"
                        "walls:\n  - {name: w, from: [3, -3], to: [3, 3], thickness: 0.1, height: 1}\n"
                        "water:\n  - {name: pond, area: {min: [5, -1], max: [6, 1]}}\n",
                        "<test>"),
      0.1);
  const RoutePlanner planner(map, ModeSet::defaults());
  const Eigen::Vector2d beside(2.85, 0.0);  // 0.1 m from the wall's face
  EXPECT_FALSE(planner.groundModeStandsAt(beside));
  const auto q = planner.nearestStandable(beside, 0.6);
  ASSERT_TRUE(q.has_value());
  EXPECT_TRUE(planner.groundModeStandsAt(*q));
  EXPECT_LT(q->x(), 2.85) << "away from the wall";
  EXPECT_LE((*q - beside).norm(), 0.6 + 1e-9);
  EXPECT_EQ(*planner.nearestStandable({1.0, 0.0}, 0.6), Eigen::Vector2d(1.0, 0.0)) << "already standable";
  EXPECT_FALSE(planner.nearestStandable({5.5, 0.0}, 0.6).has_value()) << "in the water";
  EXPECT_FALSE(planner.nearestStandable(beside, 0.1).has_value()) << "too far for the radius";
}

TEST(RoutePlanner, BadPenaltiesAreInputErrors) {
  const EnvironmentMap map = EnvironmentMap::fromWorld(
      world::parseWorld("name: open\nbounds: {min: [-1, -3], max: [7, 3]}\nground: {enabled: true}\n", "<test>"),
      0.1);
  for (const SpeedPenalty& p : {SpeedPenalty{"swimming", {1.0, 0.0}, 0.5, 10.0},
                                SpeedPenalty{"brachiation", {1.0, 0.0}, 0.5, 10.0},
                                SpeedPenalty{"", {1.0, 0.0}, 0.0, 10.0}, SpeedPenalty{"", {1.0, 0.0}, 0.5, 0.5},
                                SpeedPenalty{"", {std::nan(""), 0.0}, 0.5, 10.0}}) {
    try {
      RoutePlanner(map, ModeSet::defaults(), {}, {p});
      ADD_FAILURE() << "no error for a penalty of '" << p.mode << "'";
    } catch (const core::InputError& e) {
      EXPECT_EQ(e.field(), "penalties");
    }
  }
}

TEST(Route, Json) {
  Course& c = course();
  PlanRequest req;
  req.from = {1.0, 0.0};
  req.to = {19.0, 0.0};
  const PlanResult r = c.planner.plan(req);
  ASSERT_EQ(r.status, PlanResult::Status::Found);
  const nlohmann::json j = routeToJson(r.route);
  EXPECT_NEAR(j["total_time"].get<double>(), r.route.totalTime(), 1e-9);
  ASSERT_EQ(j["segments"].size(), r.route.segments.size());
  EXPECT_EQ(j["segments"][0]["mode"], r.route.segments[0].mode);
  EXPECT_EQ(j["transitions"].size(), r.route.transitions.size());
  EXPECT_EQ(j["segments"][0]["waypoints"][0].size(), 3u);
}

}  // namespace
}  // namespace mloco::planner
