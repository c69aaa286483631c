// The planner's mode models are measured (locomotion/calibration): the embedded modes file says it
// was produced by `mloco calibrate`, a fresh short calibration agrees with it, and what the writer
// writes the planner reads back with the same figures.
#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.hpp"
#include "locomotion/calibration/mode_calibration.hpp"
#include "planner/mode_models.hpp"

namespace mloco::locomotion::calibration {
namespace {

using planner::ModeSet;
using world::TerrainClass;

TEST(ModeCalibration, TheEmbeddedModesSayTheyWereMeasured) {
  const std::string text = planner::defaultModesText();
  EXPECT_NE(text.find("Measured by `mloco calibrate"), std::string::npos);
}

TEST(ModeCalibration, AFreshShortCalibrationAgreesWithTheEmbeddedModes) {
  CalibrationOptions o;
  o.runs = 1;
  o.quick = true;  // flat and rough speeds on short patches
  o.brachiation = false;
  o.transitions = false;
  const Calibration c = calibrate(o);
  const ModeSet embedded = ModeSet::defaults();
  ASSERT_EQ(c.ground.size(), 2u);
  for (const GroundCalibration& g : c.ground) {
    const planner::ModeModel& m = embedded.modes[embedded.index(g.mode)];
    SCOPED_TRACE(g.mode);
    EXPECT_EQ(g.flat_speed.runs, 1);
    // A short patch and one run against the full calibration: within 25 %.
    EXPECT_NEAR(g.flat_speed.value, m.speedOn(TerrainClass::Ground), 0.25 * m.speedOn(TerrainClass::Ground));
    const double rough = m.speedOn(TerrainClass::Rough);
    if (rough == 0.0)
      EXPECT_EQ(g.rough_speed.succeeded, 0) << "the modes file says it cannot cross rough ground";
    else
      EXPECT_NEAR(g.rough_speed.value, rough, 0.25 * rough);
  }
}

Calibration synthetic() {
  Calibration c;
  GroundCalibration g;
  g.mode = "quadruped";
  g.flat_speed = {0.21, 5, 5, "flat"};
  g.rough_speed = {0.0, 5, 1, "rough"};
  g.max_slope = {0.1745, 10, 9, "5 deg 5/5, 10 deg 4/5"};
  g.max_step = {0.06, 20, 16, "steps"};
  c.ground.push_back(g);
  BranchCalibration b;
  b.style = "sidehand";
  b.reach = {0.7, 9, 6, "gaps"};
  b.speed = {0.04, 9, 6, "speed"};
  b.max_branch_radius = 0.02;
  c.branch.push_back(b);
  c.episodes = 40;
  return c;
}

TEST(ModeCalibration, WhatItWritesThePlannerReadsWithTheMeasuredFigures) {
  const Calibration c = synthetic();
  const ModeSet base = ModeSet::defaults();
  const ModeSet read = ModeSet::parse(toModesYaml(c, base, "test"), "<test>");
  const planner::ModeModel& q = read.modes[read.index("quadruped")];
  EXPECT_NEAR(q.speedOn(TerrainClass::Ground), 0.21, 1e-9);
  EXPECT_EQ(q.speedOn(TerrainClass::Rough), 0.0);  // failed most runs: cannot go there
  EXPECT_NEAR(q.max_slope, 0.1745, 1e-9);
  EXPECT_NEAR(q.max_step, 0.06, 1e-9);
  const planner::ModeModel& b = read.modes[read.index("brachiation")];
  EXPECT_NEAR(b.reach, 0.7, 1e-9);
  EXPECT_NEAR(b.branch_speed, 0.04, 1e-9);
  EXPECT_NEAR(b.max_branch_radius, 0.02, 1e-9);
  // Not measured: kept as in the base.
  const planner::ModeModel& biped = read.modes[read.index("biped")];
  const planner::ModeModel& biped0 = base.modes[base.index("biped")];
  EXPECT_EQ(biped.speedOn(TerrainClass::Ground), biped0.speedOn(TerrainClass::Ground));
  EXPECT_EQ(read.transitions.size(), base.transitions.size());
}

TEST(ModeCalibration, AWiderPassageWidensTheFootprintANarrowerOneDoesNotNarrowIt) {
  // The passage search also goes below the designed width (docs/calibration.md); the footprint
  // takes a wider measured passage, less the margins, and keeps its width for a narrower one.
  const ModeSet base = ModeSet::defaults();
  const planner::ModeModel& q0 = base.modes[base.index("quadruped")];
  for (double passage : {0.64, 0.80}) {
    Calibration c = synthetic();
    c.ground.front().passage = {passage, 15, 14, "narrowest passage walked through: ..."};
    const ModeSet read = ModeSet::parse(toModesYaml(c, base, "test"), "<test>");
    const planner::ModeModel& q = read.modes[read.index("quadruped")];
    ASSERT_EQ(q.footprint.shape, planner::Footprint::Shape::Box);
    EXPECT_NEAR(q.footprint.width, std::max(q0.footprint.width, passage - 2.0 * q.margin), 1e-9) << passage;
  }
}

TEST(ModeCalibration, RefusesNoRunsAndModesThatAreNotGroundModes) {
  CalibrationOptions o;
  o.runs = 0;
  EXPECT_THROW(calibrate(o), core::InputError);
  o.runs = 1;
  o.modes = {"brachiation"};
  EXPECT_THROW(calibrate(o), core::InputError);
}

}  // namespace
}  // namespace mloco::locomotion::calibration
