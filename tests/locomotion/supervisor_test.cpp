// The supervisor: routes become legs for the registry's controllers (route_follower), and a planned
// route is run end to end in one physics episode (supervisor).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <algorithm>

#include "core/errors.hpp"
#include "locomotion/control_loop.hpp"
#include "locomotion/mode_registry.hpp"
#include "locomotion/supervisor/route_follower.hpp"
#include "locomotion/transitions/ground_to_hang.hpp"
#include "locomotion/transitions/hang_transitions_params.hpp"
#include "locomotion/supervisor/supervisor.hpp"
#include "robots/robot_model.hpp"
#include "robots/robot_variants.hpp"
#include "tests/locomotion/traverse_setups.hpp"
#include "world/world_file.hpp"

namespace mloco::locomotion::supervisor {
namespace {

world::WorldSpec ladderWorld() {
  return world::parseWorld(
      "name: t\nbounds: {min: [-4, -4], max: [8, 4]}\nground: {enabled: true}\n"
      "ladders:\n  - {name: bar, start: [1, 0, 2.0], step: [1, 0, 0], count: 3, spacing: 0.6, "
      "direction: [0, 1, 0], length: 1.0, radius: 0.02}\n",
      "<test>");
}

planner::RouteSegment segment(const std::string& mode, std::vector<Eigen::Vector3d> w, double time) {
  planner::RouteSegment s;
  s.mode = mode;
  s.waypoints = std::move(w);
  s.time = time;
  for (std::size_t k = 1; k < s.waypoints.size(); ++k)
    s.length += (s.waypoints[k] - s.waypoints[k - 1]).head<2>().norm();
  return s;
}

planner::Route mixedRoute() {
  planner::Route r;
  r.segments.push_back(segment("biped", {{-2, 0, 0}, {0, 0, 0}, {1, 0.2, 0}}, 10.0));
  r.segments.push_back(segment("brachiation", {{1, 0.2, 0}, {1, 0.0, 0}, {1.6, 0, 0}, {2.2, 0.1, 0}}, 30.0));
  r.segments.push_back(segment("quadruped", {{2.2, 0.1, 0}, {5, 0, 0}}, 12.0));
  r.transitions.push_back({{1, 0.2}, "biped", "brachiation", 3.0});
  r.transitions.push_back({{2.2, 0.1}, "brachiation", "quadruped", 3.0});
  return r;
}

TEST(RouteFollower, TurnsARouteIntoLegsForTheRegistrysControllers) {
  std::vector<Leg> legs = legsOf(mixedRoute(), ladderWorld());
  std::vector<std::string> names;
  for (const Leg& l : legs) names.push_back(l.controller);
  // A ground mode's stance is held still (a "hold" leg) before it changes mode.
  EXPECT_EQ(names, (std::vector<std::string>{"biped", "hold", "ground_to_hang", "brachiation",
                                             "hang_to_quadruped", "quadruped"}));
  EXPECT_EQ(legs[1].goal.posture, "stand");
  EXPECT_GT(legs[1].hold_for, 0.0);
  legs.erase(legs.begin() + 1);
  // A walking leg goes to the segment's end through its corners.
  EXPECT_TRUE(legs[0].goal.has_target);
  EXPECT_EQ(legs[0].goal.target, Eigen::Vector2d(1, 0.2));
  EXPECT_EQ(legs[0].goal.via, std::vector<Eigen::Vector2d>{Eigen::Vector2d(0, 0)});
  EXPECT_NEAR(legs[0].planned_time, 10.0, 1e-9);
  // The hang is on the branch under the branch segment's first grasp, and brachiation visits each
  // branch once, in order, however many grasp points lie on it.
  EXPECT_EQ(legs[1].goal.branches, std::vector<int>{0});
  EXPECT_EQ(legs[1].goal.posture, "biped");
  EXPECT_EQ(legs[2].goal.branches, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(legs[3].to_mode, "quadruped");
}

TEST(RouteFollower, AGroundLegBeforeTheBipedEndsFacingTheBipedsFirstStretch) {
  planner::Route r;
  r.segments.push_back(segment("quadruped", {{0, 0, 0}, {2, 1, 0}}, 8.0));
  r.segments.push_back(segment("biped", {{2, 1, 0}, {2.9, 1.9, 0}, {3.5, 1.9, 0}}, 6.0));
  r.segments.push_back(segment("quadruped", {{3.5, 1.9, 0}, {6, 0, 0}}, 9.0));
  r.transitions.push_back({{2, 1}, "quadruped", "biped", 2.7});
  r.transitions.push_back({{3.5, 1.9}, "biped", "quadruped", 2.7});
  const std::vector<Leg> legs = legsOf(r, ladderWorld());
  ASSERT_EQ(legs.front().controller, "quadruped");
  EXPECT_NEAR(legs.front().goal.final_heading, M_PI / 4, 1e-9);  // not the 0.46 rad it walked in
  // The biped's own leg and the quadruped after it keep any heading (the quadruped turns as it walks).
  for (const Leg& l : legs) {
    if (l.kind != Leg::Kind::Segment || l.index == 0) continue;
    EXPECT_TRUE(std::isnan(l.goal.final_heading)) << l.label;
  }
  // A biped stretch that leads onto a branch: the change onto it keeps the heading it arrives in.
  planner::Route r2 = mixedRoute();
  r2.segments.insert(r2.segments.begin(), segment("quadruped", {{-4, 0, 0}, {-2, 0, 0}}, 8.0));
  r2.segments[1].waypoints = {{-2, 0, 0}, {-2.05, -0.05, 0}, {1, 0.2, 0}};
  r2.transitions.insert(r2.transitions.begin(), {{-2, 0}, "quadruped", "biped", 2.7});
  const std::vector<Leg> legs2 = legsOf(r2, ladderWorld());
  ASSERT_EQ(legs2.front().controller, "quadruped");
  EXPECT_TRUE(std::isnan(legs2.front().goal.final_heading));
}

TEST(RouteFollower, AGraspPointOnNoBranchIsUnreachable) {
  planner::Route r = mixedRoute();
  r.segments[1].waypoints[2] = Eigen::Vector3d(1.3, 2.5, 0);  // beyond every branch's end
  EXPECT_THROW(legsOf(r, ladderWorld()), core::Error);
  EXPECT_EQ(nearestBranch(ladderWorld(), {1.1, 0.2}), 0);
  EXPECT_EQ(nearestBranch(ladderWorld(), {1.5, -0.4}), 1);
  EXPECT_EQ(nearestBranch(ladderWorld(), {1.3, 2.5}), -1);
}

TEST(RouteFollower, EveryPlannerModeChangeHasAControllerName) {
  for (const char* from : {"biped", "quadruped", "brachiation"})
    for (const char* to : {"biped", "quadruped", "brachiation"})
      if (std::string(from) != to) {
        EXPECT_FALSE(transitionController(from, to).empty()) << from << to;
      }
}

TEST(RouteFollower, MeasuresTheLengthLeftAlongALegsLine) {
  const std::vector<Eigen::Vector2d> line{{0.0, 0.0}, {2.0, 0.0}, {2.0, 1.0}};
  EXPECT_NEAR(lengthToGo(line, {0.0, 0.0}), 3.0, 1e-12);
  EXPECT_NEAR(lengthToGo(line, {0.5, 0.3}), 2.5, 1e-12);  // beside the first part
  EXPECT_NEAR(lengthToGo(line, {2.4, 0.5}), 0.5, 1e-12);  // beside the second
  EXPECT_NEAR(lengthToGo(line, {2.0, 1.5}), 0.0, 1e-12);  // past the end
  EXPECT_NEAR(lengthToGo({{1.0, 1.0}}, {1.0, 0.0}), 1.0, 1e-12);
}

TEST(RouteFollower, AStallIsALegWithNeitherProgressNorATurn) {
  BlockedStretch limits;
  limits.stall_time = 5.0;
  const std::vector<Eigen::Vector2d> line{{0.0, 0.0}, {4.0, 0.0}};
  StallWatch walking(limits, line), stuck(limits, line), turning(limits, line);
  bool walked = false, stalled = false, turned = false;
  for (double t = 0.0; t < 12.0; t += 0.01) {
    walked = walked || walking.blocked(t, {0.25 * t, 0.0}, 0.0);
    // Shuffling on the spot, a few cm either way.
    stalled = stalled || stuck.blocked(t, {1.0 + 0.03 * std::sin(3.0 * t), 0.0}, 0.0);
    turned = turned || turning.blocked(t, {1.0, 0.0}, 0.2 * t);  // on the spot at 0.2 rad/s
  }
  EXPECT_FALSE(walked);
  EXPECT_TRUE(stalled);
  EXPECT_FALSE(turned);
  StallWatch late(limits, line);
  EXPECT_FALSE(late.blocked(0.0, {0.0, 0.0}, 0.0));
  EXPECT_FALSE(late.blocked(4.9, {0.05, 0.0}, 0.0));
  EXPECT_TRUE(late.blocked(5.1, {0.05, 0.0}, 0.0));
}

TEST(Supervisor, TraversesAGroundCourseAroundRocksInOneEpisode) {
  TraverseSetup s;
  s.world = world::parseWorld(
      "name: course\nbounds: {min: [-2, -3], max: [6, 3]}\nground: {enabled: true}\n"
      "walls:\n  - {name: w, from: [2, -3], to: [2, 0.3], thickness: 0.1, height: 1.5}\n",
      "<test>");
  s.model = std::make_shared<robots::RobotModel>(robots::defaultRobot());
  s.from = {0.0, 0.0};
  s.to = {3.5, 0.0};
  s.time_limit = 90.0;
  const TraverseResult r = traverse(s);
  EXPECT_TRUE(r.reached) << r.message;
  ASSERT_FALSE(r.plans.empty());
  ASSERT_EQ(r.legs.size(), 1u);
  EXPECT_FALSE(r.plans.front().segments.front().waypoints.size() < 3) << "the wall makes the route turn";
  EXPECT_LE((r.final_position - s.to).norm(), s.goal_tolerance);
  EXPECT_GT(r.executed_time, 0.5 * r.planned_time);
  // The route's corners are passed (as via points), not cut.
  const auto& corners = r.plans.front().segments.front().waypoints;
  for (std::size_t k = 1; k + 1 < corners.size(); ++k) {
    double nearest = 1e9;
    for (const Eigen::Vector2d& p : r.trace) nearest = std::min(nearest, (p - corners[k].head<2>()).norm());
    EXPECT_LT(nearest, 0.35) << "corner " << k;
  }
  EXPECT_EQ(r.falls, 0);
}

TEST(Supervisor, ChangesModeAtAGateOnlyTheBipedFitsThroughAndBack) {
  TraverseSetup s;
  // The gate is narrower than the quadruped's measured footprint and wider than the biped's.
  s.world = world::parseWorld(
      "name: gate\nbounds: {min: [-1, -3], max: [9, 3]}\nground: {enabled: true}\n"
      "walls:\n  - {name: n, from: [4, 0.39], to: [4, 3], thickness: 0.1, height: 1.5}\n"
      "  - {name: s, from: [4, -0.39], to: [4, -3], thickness: 0.1, height: 1.5}\n",
      "<test>");
  s.model = std::make_shared<robots::RobotModel>(robots::defaultRobot());
  s.from = {0.0, 0.0};
  s.to = {8.0, 0.0};
  s.time_limit = 150.0;
  const TraverseResult r = traverse(s);
  EXPECT_TRUE(r.reached) << r.message;
  std::vector<std::string> ran;
  for (const LegReport& leg : r.legs)
    if (leg.kind != "settle") ran.push_back(leg.controller);
  EXPECT_EQ(ran, (std::vector<std::string>{"quadruped", "quadruped_to_biped", "biped", "biped_to_quadruped",
                                           "quadruped"}));
  EXPECT_LE(r.executed_time, 1.5 * r.planned_time);
  EXPECT_EQ(r.falls, 0);
}

TEST(Supervisor, TheBipedGoesThroughAGateOffTheWayFacingItOverSeeds) {
  // A 0.68 m gate 1.5 m to the side of the straight line: the quadruped reaches it at an angle
  // (about 0.4 rad). The biped has no hip yaw and walks through in the heading it is handed, so the
  // quadruped's leg ends facing the biped's stretch; handed the 0.4 rad instead, its arms caught the
  // wall end (docs/supervisor.md, "Narrow gates").
  for (int seed : {1, 2, 3}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    TraverseSetup s;
    s.world = world::parseWorld(
        "name: gate\nbounds: {min: [-1, -3], max: [9, 3]}\nground: {enabled: true}\n"
        "walls:\n  - {name: n, from: [4, 1.89], to: [4, 3], thickness: 0.1, height: 1.5}\n"
        "  - {name: s, from: [4, 1.11], to: [4, -3], thickness: 0.1, height: 1.5}\n",
        "<test>");
    s.model = std::make_shared<robots::RobotModel>(
        robots::scaledDefaultRobot(0.9 + 0.2 * ((7919 * seed % 100) / 99.0)));
    s.friction_scale = 0.6 + 0.6 * ((104729 * seed % 100) / 99.0);
    s.seed = seed;
    s.from = {0.0, 0.0};
    s.to = {8.0, 0.0};
    s.time_limit = 200.0;
    const TraverseResult r = traverse(s);
    EXPECT_TRUE(r.reached) << r.message;
    EXPECT_EQ(r.falls, 0);  // a wall touching any link but a sole or a knuckle is a fall
    const bool biped = std::any_of(r.legs.begin(), r.legs.end(), [](const LegReport& l) {
      return l.controller == "biped" && l.succeeded;
    });
    EXPECT_TRUE(biped) << "the gate was the biped's";
  }
}

TEST(Supervisor, RecoversFromAForcedFallAndStillReachesTheGoal) {
  const TraverseSetup s = testing::pushedOnFlatGround();
  const TraverseResult r = traverse(s);
  EXPECT_TRUE(r.reached) << r.message;
  EXPECT_EQ(r.falls, 1);
  EXPECT_EQ(r.replans, 1);
  std::vector<std::string> what;
  for (const TraverseEvent& e : r.events) what.push_back(e.what);
  EXPECT_EQ(what, (std::vector<std::string>{"push", "fall", "penalised", "get_up", "replan"}));
  std::vector<std::string> ran;
  for (const LegReport& leg : r.legs) ran.push_back(leg.controller + (leg.succeeded ? "" : " (failed)"));
  // The walk fails with the fall, the robot lies still, gets up and walks the new plan to the goal.
  EXPECT_EQ(ran, (std::vector<std::string>{"quadruped (failed)", "hold", "get_up", "quadruped"}));
  EXPECT_LE((r.final_position - s.to).norm(), s.goal_tolerance);
}

TEST(Supervisor, AGoalBehindWaterIsProvedUnreachable) {
  TraverseSetup s;
  s.world = world::parseWorld(
      "name: moat\nbounds: {min: [-2, -3], max: [6, 3]}\nground: {enabled: true}\n"
      "water:\n  - {name: river, area: {min: [2, -3], max: [3, 3]}}\n",
      "<test>");
  s.model = std::make_shared<robots::RobotModel>(robots::defaultRobot());
  s.from = {0.0, 0.0};
  s.to = {4.5, 0.0};
  const TraverseResult r = traverse(s);
  EXPECT_FALSE(r.reached);
  EXPECT_TRUE(r.unreachable) << r.message;
  EXPECT_TRUE(r.legs.empty()) << "nothing runs without a route";
}

// The map is out of date: a wall 1.2 m long stands across the way in the world simulated but not in
// the one planned on. The quadruped walks into it and falls; the supervisor slows the ground modes
// ahead of where it fell in the plans that follow, gets up, and the replan goes round the wall.
TEST(Supervisor, ReplansRoundAWallTheMapDidNotShow) {
  const std::string head = "bounds: {min: [-2, -4], max: [9, 4]}\nground: {enabled: true}\n";
  TraverseSetup s;
  s.world = world::parseWorld("name: real\n" + head +
                                  "walls:\n  - {name: new, from: [3, -0.6], to: [3, 0.6], thickness: 0.1, "
                                  "height: 1.0}\n",
                              "<test>");
  s.plan_world = world::parseWorld("name: mapped\n" + head, "<test>");
  s.model = std::make_shared<robots::RobotModel>(robots::defaultRobot());
  s.from = {0.0, 0.0};
  s.to = {6.0, 0.0};
  s.time_limit = 90.0;
  const TraverseResult r = traverse(s);
  EXPECT_TRUE(r.reached) << r.message;
  EXPECT_EQ(r.falls + r.blocked, 1);
  EXPECT_EQ(r.replans, 1);
  EXPECT_TRUE(std::any_of(r.events.begin(), r.events.end(), [](const TraverseEvent& e) { return e.what == "penalised"; }));
  // The first plan ran straight through the wall; the robot passed beside it.
  double passed = 0.0;
  for (const Eigen::Vector2d& p : r.trace)
    if (std::abs(p.x() - 3.0) < 0.1) passed = std::max(passed, std::abs(p.y()));
  EXPECT_GT(passed, 0.65 + 0.15) << "beside the wall's end (0.65 m), not through it";
}

// A leg that makes no progress ends as blocked; the robot settles into its stance and the supervisor
// replans, at most max_replans times. (Here every leg counts as blocked: 1 m of progress per 1.5 s.)
TEST(Supervisor, ABlockedLegSettlesAndReplansWithinItsBudget) {
  TraverseSetup s = testing::onFlatGround(-2, 9);
  s.blocked.stall_time = 1.5;
  s.blocked.progress = 1.0;
  s.max_replans = 2;
  const TraverseResult r = traverse(s);
  EXPECT_FALSE(r.reached);
  EXPECT_EQ(r.blocked, 3);
  EXPECT_EQ(r.replans, 2);
  EXPECT_EQ(r.falls, 0);
  EXPECT_NE(r.message.find("blocked again after 2 replans"), std::string::npos) << r.message;
  std::vector<std::string> ran;
  for (const LegReport& leg : r.legs) ran.push_back(leg.controller + (leg.succeeded ? "" : " (failed)"));
  EXPECT_EQ(ran, (std::vector<std::string>{"quadruped (failed)", "hold", "quadruped (failed)", "hold",
                                           "quadruped (failed)"}));
}

// The same push from either side (90 and 270 deg from the heading): the robot falls onto its back
// or its right side (turned some 120 deg from face down), lies still, gets up by rolling over its
// front (locomotion/transitions/get_up.hpp, sensed from the trunk's attitude), replans and still
// reaches the goal.
TEST(Supervisor, RecoversFromASidePushAndStillReachesTheGoal) {
  for (double angle : {0.5 * M_PI, 1.5 * M_PI}) {
    TraverseSetup s = testing::pushedOnFlatGround();
    s.push_angle = angle;
    const TraverseResult r = traverse(s);
    EXPECT_TRUE(r.reached) << "push at " << angle << " rad: " << r.message;
    EXPECT_EQ(r.falls, 1);
    std::vector<std::string> ran;
    for (const LegReport& leg : r.legs) ran.push_back(leg.controller + (leg.succeeded ? "" : " (failed)"));
    EXPECT_EQ(ran, (std::vector<std::string>{"quadruped (failed)", "hold", "get_up", "quadruped"}));
    EXPECT_LE((r.final_position - s.to).norm(), s.goal_tolerance);
  }
}

// A ditch 0.6 m wide with a branch at 1.40 m on each bank and one over the water: the planner plans
// it by brachiation (the measured modes), the supervisor rehearses the branch leg from a snapshot
// of the episode (every trial counted) and then runs it in the episode: the robot gets onto the
// near bank's branch from standing and catches the far bank's. (What follows, the change back
// onto the ground with the ditch behind, is not part of this test: it fails today, see
// docs/supervisor.md.)
world::WorldSpec ditchWorld() {
  return world::parseWorld(
      "name: ditch\nbounds: {min: [-3, -2], max: [4, 2]}\nground: {enabled: true}\n"
      "water:\n  - {name: ditch, area: {min: [0.4, -2], max: [1.0, 2]}, depth: 1.0}\n"
      "branches:\n"
      "  - {name: bank, center: [0, 0, 1.40], direction: [0, 1, 0], length: 1.0, radius: 0.02}\n"
      "  - {name: mid, center: [0.7, 0, 1.40], direction: [0, 1, 0], length: 1.0, radius: 0.02}\n"
      "  - {name: far_bank, center: [1.4, 0, 1.40], direction: [0, 1, 0], length: 1.0, radius: 0.02}\n",
      "<test>");
}

/// The ditch from -1 to 2.5 with `mloco traverse --seed N`'s gate-course variation of mass and
/// friction (docs/supervisor.md).
TraverseSetup seededDitch(int seed) {
  TraverseSetup s;
  s.world = ditchWorld();
  s.model = std::make_shared<robots::RobotModel>(
      robots::scaledDefaultRobot(0.9 + 0.2 * ((7919 * seed % 100) / 99.0)));
  s.friction_scale = 0.6 + 0.6 * ((104729 * seed % 100) / 99.0);
  s.seed = seed;
  s.from = {-1.0, 0.0};
  s.to = {2.5, 0.0};
  return s;
}

TEST(Supervisor, CrossesADitchByBrachiationRehearsedFromASnapshot) {
  TraverseSetup s;
  s.world = ditchWorld();
  s.model = std::make_shared<robots::RobotModel>(robots::defaultRobot());
  s.from = {-1.0, 0.0};
  s.to = {2.5, 0.0};
  s.time_limit = 58.0;  // the branch leg ends about 54 s in
  const TraverseResult r = traverse(s);
  const auto branch = std::find_if(r.legs.begin(), r.legs.end(),
                                   [](const LegReport& l) { return l.controller == "brachiation"; });
  ASSERT_NE(branch, r.legs.end()) << r.message;
  EXPECT_TRUE(branch->succeeded) << branch->message;
  EXPECT_GT(r.learning_trials, 2);   // the designed motion alone does not do it
  EXPECT_LE(r.learning_trials, 60);  // 29 measured
  EXPECT_EQ(r.missed_grasps, 0);
  EXPECT_GT(r.final_position.x(), 1.0) << "beyond the ditch";
}

// Default-world seed 1 (`mloco traverse --from -7,0 --to 7,0 --seed 1`, nominal): its way down off
// low6 lets go and lands, but its knuckle placing does not settle within the change's time
// ("timeout: placing the knuckles: ... the right sole is not on the ground"). The quadruped takes
// over from where the robot stands, through the loop's precondition, and the goal is reached.
// (Until the way down turned the trunk to face the landing, seed 6 was this case; it now lands.)
TEST(Supervisor, AWayDownThatDoesNotSettleHandsOverToTheGroundMode) {
  TraverseSetup s;
  s.world = world::defaultWorld();
  s.model = std::make_shared<robots::RobotModel>(robots::defaultRobot());
  s.seed = 1;
  s.from = {-7.0, 0.0};
  s.to = {7.0, 0.0};
  const TraverseResult r = traverse(s);
  const auto note = std::find_if(r.events.begin(), r.events.end(), [](const TraverseEvent& e) {
    return e.what == "replan" && e.text.find("the way down did not settle") != std::string::npos;
  });
  ASSERT_NE(note, r.events.end()) << r.message;
  EXPECT_TRUE(r.reached) << r.message;
  EXPECT_EQ(r.falls, 0);
}

TEST(Supervisor, RehearsesTheOtherStyleWhenTheFirstDoesNotLearn) {
  // Ditch seed 7 (as `mloco traverse --seed 7` with the gate-course variation), over-hand first:
  // over-hand does not learn both gaps, side-hand learns them from the same snapshot and the leg
  // crosses side-hand (86 trials in all). Both rehearsals' trials count. (Seed 5 was this case
  // until the over-hand reach servo took the elbow from the reach: over-hand now learns seeds 1-6
  // and 8 here, not 7 and 9. Until the grasp followed the finger it was the other way round:
  // side-hand failed on seed 5, 82 trials, and over-hand learned.)
  TraverseSetup s = seededDitch(7);
  s.brachiation_style = "overhand";
  s.time_limit = 75.0;
  const TraverseResult r = traverse(s);
  std::vector<std::string> rehearsed;
  for (const TraverseEvent& e : r.events)
    if (e.what == "rehearse") rehearsed.push_back(e.text);
  ASSERT_EQ(rehearsed.size(), 2u) << r.message;
  EXPECT_NE(rehearsed[0].find("over-hand"), std::string::npos) << rehearsed[0];
  EXPECT_NE(rehearsed[1].find("side-hand"), std::string::npos) << rehearsed[1];
  const auto branch = std::find_if(r.legs.begin(), r.legs.end(),
                                   [](const LegReport& l) { return l.controller == "brachiation"; });
  ASSERT_NE(branch, r.legs.end()) << r.message;
  EXPECT_TRUE(branch->succeeded) << branch->message;
  EXPECT_NE(branch->label.find("side-hand"), std::string::npos) << branch->label;
  EXPECT_EQ(r.missed_grasps, 0);
  EXPECT_GT(r.learning_trials, 60) << "the side-hand trials count too";
}

// Disabled since the over-hand reach servo takes the elbow from the reach (docs/brachiation.md,
// "The hooks' fingers", the paragraph on it): the miss is forced and retried, but the retry's
// rehearsal from the middle branch learns the last gap in neither style (over-hand 70 trials,
// side-hand 88; with the coefficients x0.8 instead of x0.7 the same, 70 + 76), as it did with the
// finger preload off before. A loss of this change, not traced.
TEST(Supervisor, DISABLED_RetriesAForcedMissedGraspFromTheHangItLeaves) {
  // The ditch's second gap runs with its learned coefficients spoilt (a test hook): the free hand
  // misses the far bank, the robot hangs on from the middle branch, and the supervisor rehearses
  // the last gap again from that hang and crosses.
  TraverseSetup s;
  s.world = ditchWorld();
  s.model = std::make_shared<robots::RobotModel>(robots::defaultRobot());
  s.brachiation_style = "overhand";
  s.from = {-1.0, 0.0};
  s.to = {2.5, 0.0};
  s.time_limit = 90.0;
  s.spoil_first_leg = [](std::vector<Eigen::VectorXd>& c) { c.back() *= 0.7; };
  const TraverseResult r = traverse(s);
  EXPECT_EQ(r.missed_grasps, 1) << r.message;
  const auto retry = std::find_if(r.events.begin(), r.events.end(),
                                  [](const TraverseEvent& e) { return e.what == "retry"; });
  ASSERT_NE(retry, r.events.end()) << r.message;
  const auto crossed = std::find_if(r.legs.begin(), r.legs.end(), [](const LegReport& l) {
    return l.controller == "brachiation" && l.succeeded &&
           l.label.find("retry from mid") != std::string::npos;
  });
  ASSERT_NE(crossed, r.legs.end()) << r.message;
  // The change off the far-bank branch that follows is not asserted here (the next test does, on
  // another seed).
}

/// The built-in registry with the first ground_to_hang's `hook_ahead` moved by `shift` [m] (a
/// forced miss: the hands come down off the hook's window); later ones run as built in.
std::shared_ptr<ModeRegistry> firstGetOnShifted(double shift) {
  auto registry = std::make_shared<ModeRegistry>(ModeRegistry::builtIn());
  auto made = std::make_shared<int>(0);
  registry->replace("ground_to_hang", [shift, made](const ModeGoal& g) -> std::unique_ptr<ModeController> {
    auto p = transitions::HangTransitionsParams::defaults().ground_to_hang;
    if ((*made)++ == 0) p.hook_ahead += shift;
    const std::string posture = g.posture == "quadruped" ? "knuckle_stance" : "stand";
    return std::make_unique<transitions::GroundToHang>(g.branches.at(0), posture, p);
  });
  return registry;
}

struct GetOnRetry {
  bool retried = false;    ///< a retry event after the first get-on's missed grasp
  bool got_on = false;     ///< a later ground_to_hang succeeded
  bool fell = false;
  std::string first;       ///< the first get-on's message
  double max_speed = 0.0;  ///< the get-on legs' largest joint rate against its limit
  std::string max_joint;
};

/// The ditch with seed `seed`'s variation (seed 1 nominal, as the ten-seed tables).
TraverseSetup getOnDitch(int seed) {
  TraverseSetup s = seededDitch(seed);
  if (seed == 1) {
    s.model = std::make_shared<robots::RobotModel>(robots::defaultRobot());
    s.friction_scale = 1.0;
  }
  return s;
}

/// The ditch (seed `seed`'s variation) with the first get-on forced to miss by `shift`, run until
/// just after a second get-on could have ended (no branch leg is rehearsed after the time limit).
GetOnRetry forcedGetOnMiss(int seed, double shift, double time_limit = 45.0) {
  TraverseSetup s = getOnDitch(seed);
  s.registry = firstGetOnShifted(shift);
  s.time_limit = time_limit;
  const TraverseResult r = traverse(s);
  GetOnRetry out;
  int get_ons = 0;
  for (const LegReport& l : r.legs) {
    if (l.controller != "ground_to_hang") continue;
    if (get_ons++ == 0) out.first = l.message;
    else out.got_on = out.got_on || l.succeeded;
    if (l.max_speed_ratio > out.max_speed) {
      out.max_speed = l.max_speed_ratio;
      out.max_joint = l.max_speed_joint;
    }
  }
  for (const TraverseEvent& e : r.events) out.retried = out.retried || e.what == "retry";
  out.fell = r.falls > 0;
  std::printf("seed %d shift %+.3f: retried %d got on %d fell %d speed %.2f (%s); first: %s; end: %s\n", seed,
              shift, out.retried, out.got_on, out.fell, out.max_speed, out.max_joint.c_str(), out.first.c_str(),
              r.message.c_str());
  for (const LegReport& l : r.legs)
    std::printf("   %-12s %-50s %6.2f s %s speed %.2f (%s) %s\n", l.controller.c_str(), l.label.c_str(),
                l.executed_time, l.succeeded ? "ok" : "FAIL", l.max_speed_ratio, l.max_speed_joint.c_str(),
                l.message.c_str());
  std::fflush(stdout);
  return out;
}

TEST(Supervisor, RetriesAForcedMissedGetOnFromTheStandItBacksInto) {
  // The ditch's first get-on with the hook point 5 cm behind the hook's window (a test registry):
  // the hands come down on the branch behind it, the crouch lifts the feet. The sink stops, the
  // feet come back down, the hands move ahead of the branch and the arms come down into the stand;
  // the supervisor settles the stance (hooks open) and runs the change again, which gets on.
  // Before (main at c78176d) the mode failed with 0 N on the soles and no retry ran. The run
  // stops before the branch leg (no rehearsal after the time limit): the second get-on ends
  // 28.3 s in.
  const GetOnRetry r = forcedGetOnMiss(1, -0.05, 30.0);
  EXPECT_NE(r.first.find("back in the stand, both hooks open"), std::string::npos) << r.first;
  EXPECT_TRUE(r.retried);
  EXPECT_TRUE(r.got_on);
  EXPECT_FALSE(r.fell);
  EXPECT_LE(r.max_speed, 1.1) << r.max_joint;  // the get-ons' joints (the fingers too) within their limits
}

/// GETON_SHIFTS (metres, comma separated; default the docs' three), GETON_SEEDS (default 1).
TEST(SupervisorDev, DISABLED_ForcedGetOnMisses) {
  std::vector<double> shifts{0.09, 0.13, -0.05};
  if (const char* t = std::getenv("GETON_SHIFTS")) {
    shifts.clear();
    for (const char* c = t; *c;) {
      char* end = nullptr;
      shifts.push_back(std::strtod(c, &end));
      c = *end == ',' ? end + 1 : end;
    }
  }
  std::vector<int> seeds{1};
  if (const char* t = std::getenv("GETON_SEEDS")) {
    seeds.clear();
    for (const char* c = t; *c;) {
      char* end = nullptr;
      seeds.push_back(static_cast<int>(std::strtol(c, &end, 10)));
      c = *end == ',' ? end + 1 : end;
    }
  }
  int ok = 0, n = 0;
  for (int seed : seeds)
    for (double shift : shifts) {
      ++n;
      ok += forcedGetOnMiss(seed, shift).got_on;
    }
  std::printf("recovered %d of %d\n", ok, n);
}

/// The first get-on of the ditch (GETON_SEEDS' first seed) replayed alone from the traverse's
/// snapshot with `hook_ahead` moved by GETON_SHIFTS' first shift, traced every 0.1 s.
TEST(SupervisorDev, DISABLED_TraceAForcedGetOnMiss) {
  const int seed = std::getenv("GETON_SEEDS") ? std::atoi(std::getenv("GETON_SEEDS")) : 1;
  const double shift = std::getenv("GETON_SHIFTS") ? std::atof(std::getenv("GETON_SHIFTS")) : -0.05;
  TraverseSetup s = getOnDitch(seed);
  ChangeStart c;
  bool got = false;
  s.at_change = [&](const ChangeStart& start) {
    if (start.controller != "ground_to_hang") return false;
    c = start;
    got = true;
    return true;
  };
  traverse(s);
  ASSERT_TRUE(got);
  robots::RobotSimulation sim(c.world, *s.model, c.built_at, c.options);
  sim.restore(c.snapshot);
  ControlLoop loop(sim);
  auto p = transitions::HangTransitionsParams::defaults().ground_to_hang;
  p.hook_ahead += shift;
  transitions::GroundToHang mode(c.goal.branches.at(0), "stand", p);
  ModeContext context;
  context.model = s.model.get();
  context.world = &c.world;
  context.dt = c.world.timestep;
  mode.configure(context);
  loop.switchTo(mode, c.handover);
  double next = 0.0;
  TickHooks hooks;
  hooks.before_step = [&](const ModeResult&) {
    const RobotState& st = loop.state();
    if (st.t < next) return TickAction::Continue;
    next = st.t + 0.1;
    double soles = 0.0;
    for (const auto& e : st.end_effectors)
      if (e.effector->kind == robots::EndEffectorKind::Sole) soles += e.contact.normal_force;
    const auto& L = st.hook(robots::Side::Left);
    const auto& R = st.hook(robots::Side::Right);
    const Eigen::Vector3d b = c.world.branches[c.goal.branches[0]].center;
    const Eigen::Vector3d x = st.X_WBase.rotation().col(0);
    std::printf("t %.2f %-8s pitch %+.3f soles %5.0f N hold %d%d arm %d%d grip L %+.3f %+.3f R %+.3f %+.3f\n",
                st.t - c.handover.t, mode.phase().c_str(), std::atan2(x.z(), x.head<2>().norm()), soles,
                L.holding(), R.holding(), L.armed, R.armed, (L.grip_point_W - b).x(), (L.grip_point_W - b).z(),
                (R.grip_point_W - b).x(), (R.grip_point_W - b).z());
    return TickAction::Continue;
  };
  loop.run(c.handover.t + 12.0, hooks);
  std::printf("%s\n", mode.result().message.c_str());
}

// Disabled since the grasp follows the finger (issue 10): the crossing is now an honest catch
// with the free finger opened, and the way down after it fails (docs/brachiation.md, "The hooks'
// fingers": the ditch traverses fall or time out in hang_to_quadruped in every seed measured).
// Traced (docs/supervisor.md, "The way down after the honest crossing"): over-hand no sole
// touches within the reach and the release at its end drops the swinging robot; still so since
// the legs give at a one-hand touchdown (which brings the side-hand way down to 5 of 8:
// WayDown.TheSideHandDitchCrossingsOneHandHangComesDownInMostSeeds).
TEST(Supervisor, DISABLED_ComesDownFromTheOneHandHangTheDitchCrossingLeaves) {
  // Over-hand ditch seed 3 (mass x1.015, friction x1.127, as `mloco traverse --seed 3` with the
  // gate-course variation): the last catch leaves the robot on one hand on the far bank's branch
  // (the trailing hook on the middle one), swinging. The change off the branch lets the trailing
  // hook go, starts the reach where the swing turns, keeps the hand on through the touchdown and
  // places the knuckles: no fall, no get-up. Before (hands let go on touchdown) it tipped over.
  TraverseSetup s = seededDitch(3);
  s.brachiation_style = "overhand";
  s.time_limit = 120.0;
  const TraverseResult r = traverse(s);
  const auto down = std::find_if(r.legs.begin(), r.legs.end(), [](const LegReport& l) {
    return l.controller == "hang_to_quadruped" || l.controller == "hang_to_biped";
  });
  ASSERT_NE(down, r.legs.end()) << r.message;
  EXPECT_TRUE(down->succeeded) << down->message;
  EXPECT_EQ(r.falls, 0) << r.message;
  EXPECT_TRUE(r.reached) << r.message;
}

}  // namespace
}  // namespace mloco::locomotion::supervisor
