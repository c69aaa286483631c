// `mloco walk --mode biped` as a user runs it (short walks): the JSON report of a reached goal, a
// push that topples the robot (exit 1, the fall and its cause), a speed the gait cannot make
// (exit 4), the --out files, and walks up and down a 5 degree ramp (tests/data/biped_slope.yaml).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_run.hpp"

namespace {

namespace fs = std::filesystem;
using mloco::testing::runMloco;

const std::string kData = std::string(MLOCO_SOURCE_DIR) + "/tests/data/";
const std::string kFlat = kData + "flat_world.yaml";

nlohmann::json jsonOf(const std::string& output) {
  const auto begin = output.find('{');
  EXPECT_NE(begin, std::string::npos) << output;
  if (begin == std::string::npos) return {};
  return nlohmann::json::parse(output.substr(begin, output.rfind('}') - begin + 1));
}

TEST(WalkBiped, WalksHalfAMetreAndStandsWithinTheMotorLimits) {
  const auto run =
      runMloco("walk --mode biped --world " + kFlat + " --distance 0.5 --duration 15 --json", false);
  ASSERT_EQ(run.code, 0) << run.output;
  const auto j = jsonOf(run.output);
  EXPECT_EQ(j["mode"], "biped");
  EXPECT_TRUE(j["reached"].get<bool>());
  EXPECT_FALSE(j["fell"].get<bool>());
  EXPECT_NEAR(j["final_position"][0].get<double>(), 0.5, 0.1);
  EXPECT_LT(std::abs(j["final_position"][1].get<double>()), 0.1);
  EXPECT_GE(j["footsteps"].get<int>(), 4);
  EXPECT_LE(j["max_torque_ratio"].get<double>(), 1.0);
  EXPECT_LT(j["max_speed_ratio"].get<double>(), 1.2);  // the motor line holds the rates
  EXPECT_LT(j["max_tilt"].get<double>(), 0.3);
}

TEST(WalkBiped, AHardPushIsAFallAndExitsOne) {
  // 60 N s sideways at 3 s, while walking on: far beyond what a step can catch.
  const auto run =
      runMloco("walk --mode biped --world " + kFlat + " --distance 0 --duration 8 --push 300,0.2,3 --json");
  EXPECT_EQ(run.code, 1) << run.output;
  const auto j = jsonOf(run.output);
  EXPECT_TRUE(j["fell"].get<bool>());
  EXPECT_GT(j["fall_time"].get<double>(), 3.0);
  EXPECT_FALSE(j["fall_cause"].get<std::string>().empty());
  EXPECT_NE(run.output.find("fell at"), std::string::npos) << run.output;
}

TEST(WalkBiped, ASpeedBeyondTheStepsIsABadValue) {
  const auto run = runMloco("walk --mode biped --world " + kFlat + " --distance 1 --speed 0.9");
  EXPECT_EQ(run.code, 4) << run.output;
  EXPECT_NE(run.output.find("speed: the biped walks at most"), std::string::npos) << run.output;
}

TEST(WalkBiped, OutWritesTheStrobeAndPlots) {
  const fs::path dir = fs::temp_directory_path() / ("mloco_walk_biped_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const auto run =
      runMloco("walk --mode biped --world " + kFlat + " --distance 0 --duration 2.5 --out " + dir.string());
  EXPECT_EQ(run.code, 1) << run.output;  // walking on: the duration ends it, not reached
  for (const char* f : {"report.json", "walk.bin", "strobe.png", "replay.html", "com_cop.png", "torques.png"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  fs::remove_all(dir);
}

/// Walks the 5 degree ramp world in the seeded variations 1-4 of docs/walking.md (mass, friction,
/// tracker noise) with `args`; counts the runs that stood at the goal without a fall and beyond `x`.
int rampRuns(const std::string& args, double x) {
  const double mass[4] = {0.9737, 1.0474, 0.9105, 0.9842}, friction[4] = {1.0105, 0.7895, 1.2, 0.9789};
  int made = 0;
  for (int s = 0; s < 4; ++s) {
    char more[160];
    std::snprintf(more, sizeof more,
                  " --duration 30 --seed %d --mass-scale %.4f --friction %.4f --tracker-noise 0.002 --json",
                  s + 1, mass[s], friction[s]);
    // At 0.32 m/s, where the ramp figures were measured (the default 0.25 is the passage speed).
    const auto run = runMloco(
        "walk --mode biped --speed 0.32 --world " + kData + "biped_slope.yaml " + args + more, false);
    const auto j = jsonOf(run.output);
    if (run.code == 0 && !j["fell"].get<bool>() && j["final_position"][0].get<double>() > x) ++made;
  }
  return made;
}

TEST(WalkBiped, WalksDownAFiveDegreeRampInTheVariations) {
  // From the 0.1 m landing (x 1.64-2.64) down the ramp (to x = 3.79) onto the ground beyond: the
  // soles sense the lower ground at each touch-down (5 of 5 variations in the figures).
  EXPECT_EQ(rampRuns("--start 2.2,0 --to 4.4,0", 4.0), 4);
}

TEST(WalkBiped, WalksUpAFiveDegreeRampInTheVariations) {
  // From the flat up the ramp (x 0.5-1.64) onto the landing: the loaded sole's sensed pitch tells
  // the grade (sole_grade), so the swing soles aim up it (5 of 5 variations in the figures).
  EXPECT_EQ(rampRuns("--to 2.1,0", 1.9), 4);
}

}  // namespace
