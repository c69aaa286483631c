#include "planner/mode_models.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/errors.hpp"

namespace mloco::planner {
namespace {

TEST(ModeModels, DefaultsDescribeThreeModes) {
  const ModeSet set = ModeSet::defaults();
  ASSERT_EQ(set.modes.size(), 3u);
  const ModeModel& biped = set.modes[set.index("biped")];
  const ModeModel& quad = set.modes[set.index("quadruped")];
  const ModeModel& brach = set.modes[set.index("brachiation")];
  // The passage tests rely on this ordering of widths and speeds (the measured modes keep it).
  EXPECT_LT(biped.footprint.halfWidth(), quad.footprint.halfWidth());
  EXPECT_GT(quad.speedOn(world::TerrainClass::Rough), biped.speedOn(world::TerrainClass::Rough));
  EXPECT_EQ(biped.speedOn(world::TerrainClass::Water), 0.0);
  EXPECT_EQ(brach.kind, ModeModel::Kind::Branch);
  EXPECT_GT(brach.reach, 0.6);
  ASSERT_NE(set.transition(set.index("biped"), set.index("brachiation")), nullptr);
  EXPECT_TRUE(set.transition(set.index("biped"), set.index("quadruped"))->on[0]);
  EXPECT_FALSE(set.transition(set.index("biped"), set.index("quadruped"))->on[1]);
  EXPECT_DOUBLE_EQ(set.topSpeed(), std::max({quad.topSpeed(), biped.topSpeed(), brach.branch_speed}));
}

void expectBad(const std::string& yaml, const std::string& field, const std::string& words) {
  try {
    ModeSet::parse(yaml, "modes.yaml");
    ADD_FAILURE() << "accepted:\n" << yaml;
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.file(), "modes.yaml");
    EXPECT_NE(e.field().find(field), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(ModeModels, StrictValidation) {
  const std::string walker =
      "modes:\n  - {name: w, kind: ground, footprint: {shape: box, length: 0.5, width: 0.3}, speed: {ground: "
      "1}}\n";
  EXPECT_NO_THROW(ModeSet::parse(walker, "modes.yaml"));
  expectBad(
      "modes:\n  - {name: w, kind: ground, footprint: {shape: box, length: 0.5, width: 0.3}, speed: {ground: "
      "1}, "
      "speeed: 2}\n",
      "modes[0]", "speeed");
  expectBad(
      "modes:\n  - {name: w, kind: ground, footprint: {shape: box, length: 0.5, width: 0.3}, speed: {ground: "
      "0}}\n",
      "speed", "speed > 0");
  expectBad("modes:\n  - {name: w, kind: ground, footprint: {shape: blob}, speed: {ground: 1}}\n", "shape",
            "box");
  expectBad(
      "modes:\n  - {name: w, kind: ground, footprint: {shape: cylinder, radius: -1}, speed: {ground: 1}}\n",
      "radius", "");
  expectBad(walker + "transitions:\n  - {from: w, to: v, time: 1, on: [ground]}\n", "to",
            "no mode named 'v'");
  expectBad(walker +
                "  - {name: v, kind: ground, footprint: {shape: cylinder, radius: 0.1}, speed: {rough: 1}}\n"
                "transitions:\n  - {from: w, to: v, time: 1, on: [obstacle]}\n",
            "on[0]", "terrain class");
  expectBad(
      "modes:\n  - {name: b, kind: branch, footprint: {shape: cylinder, radius: 0.1}, branch_speed: 1, "
      "reach: 1, "
      "grasp_height: [1, 2]}\n",
      "modes", "ground mode");
}

TEST(ModeModels, SubsetKeepsTransitionsAmongChosenModes) {
  const ModeSet set = ModeSet::loadFile(MLOCO_SOURCE_DIR "/tests/data/planner_test_modes.yaml")
                          .subset({"quadruped", "brachiation"});
  ASSERT_EQ(set.modes.size(), 2u);
  EXPECT_EQ(set.modes[0].name, "quadruped");
  EXPECT_NE(set.transition(0, 1), nullptr);
  EXPECT_EQ(set.transitions.size(), 2u);
  EXPECT_THROW(ModeSet::defaults().subset({"swimmer"}), core::InputError);
}

}  // namespace
}  // namespace mloco::planner
