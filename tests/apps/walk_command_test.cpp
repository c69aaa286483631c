// `mloco walk` as a user runs it: the JSON report's fields, the exit codes for a reached goal, a
// missed goal and bad usage, and the --out files.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_run.hpp"

namespace {

namespace fs = std::filesystem;
using mloco::testing::runMloco;

const std::string kFlat = std::string(MLOCO_SOURCE_DIR) + "/tests/data/flat_world.yaml";

nlohmann::json jsonOf(const std::string& output) {
  const auto begin = output.find('{');
  EXPECT_NE(begin, std::string::npos) << output;
  return nlohmann::json::parse(output.substr(begin, output.rfind('}') - begin + 1));
}

TEST(WalkCommand, ReachesAShortDistanceAndReportsEveryField) {
  const auto run =
      runMloco("walk --mode quadruped --world " + kFlat + " --distance 0.4 --duration 6 --json", false);
  ASSERT_EQ(run.code, 0) << run.output;
  const auto j = jsonOf(run.output);
  for (const char* key :
       {"mode", "reached", "fell", "distance", "duration", "mean_speed", "turn_rate", "cost_of_transport",
        "max_torque_ratio", "max_speed_ratio", "footsteps", "final_position", "final_heading", "wall_time"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["mode"], "quadruped");
  EXPECT_EQ(j["direction"], "forward");
  EXPECT_TRUE(j["reached"].get<bool>());
  EXPECT_FALSE(j["fell"].get<bool>());
  EXPECT_GT(j["final_position"][0].get<double>(), 0.35);
  EXPECT_LT(j["duration"].get<double>(), 6.0);
  EXPECT_LE(j["max_torque_ratio"].get<double>(), 1.0);
}

TEST(WalkCommand, AMissedGoalExitsOneWithTheReason) {
  const auto run = runMloco("walk --mode quadruped --world " + kFlat + " --distance 5 --duration 1");
  EXPECT_EQ(run.code, 1) << run.output;
  EXPECT_NE(run.output.find("did not reach the goal"), std::string::npos) << run.output;
}

TEST(WalkCommand, ANegativeDistanceWalksBackward) {
  const auto run =
      runMloco("walk --mode quadruped --world " + kFlat + " --distance -0.4 --duration 8 --json", false);
  ASSERT_EQ(run.code, 0) << run.output;
  const auto j = jsonOf(run.output);
  EXPECT_EQ(j["direction"], "backward");
  EXPECT_LT(j["final_position"][0].get<double>(), -0.3);
  EXPECT_LT(std::abs(j["final_heading"].get<double>()), 0.2);
  // Only the quadruped walks backward.
  EXPECT_EQ(runMloco("walk --mode biped --world " + kFlat + " --distance -1").code, 2);
}

TEST(WalkCommand, BadUsageExitsTwo) {
  EXPECT_EQ(runMloco("walk --mode quadruped --world " + kFlat).code, 2);  // no goal
  EXPECT_EQ(runMloco("walk --to 1,1 --distance 2").code, 2);
  EXPECT_EQ(runMloco("walk --mode hexapod --distance 1").code, 2);
  EXPECT_EQ(runMloco("walk --distance 1 --push 10,0,1").code, 2);
}

TEST(WalkCommand, OutWritesTheRecordingPicturesAndPlots) {
  const fs::path dir = fs::temp_directory_path() / ("mloco_walk_out_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const auto run = runMloco("walk --world " + kFlat + " --distance 0 --duration 1 --out " + dir.string());
  EXPECT_EQ(run.code, 1) << run.output;  // no end: the duration runs out, not reached
  for (const char* f : {"report.json", "walk.bin", "strobe.png", "replay.html", "com_cop.png", "torques.png"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  fs::remove_all(dir);
}

}  // namespace
