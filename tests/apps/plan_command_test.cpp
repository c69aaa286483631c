// `mloco plan` on bad and hostile input, data-driven: each case writes its files, runs the real binary
// and expects an exit code and a message fragment, within seconds (the sizes here would take minutes
// and gigabytes if they were allocated). Then the many-query modes and the timeout's JSON.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include "cli_run.hpp"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

using mloco::testing::CliRun;
CliRun mloco(const std::string& args, bool with_stderr = true) {
  return mloco::testing::runMloco(args, with_stderr);
}

struct File {
  std::string name;
  std::string text;  ///< "->TARGET" makes a symlink to TARGET
};

struct BadCase {
  std::string label;
  std::vector<File> files;  ///< written to the case's folder; "$D" in args names it
  std::string args;
  int code;
  std::string fragment;  ///< in the output
};

void PrintTo(const BadCase& c, std::ostream* os) {
  *os << c.label;
}

const std::string kTinyMap = "type octile\nheight 3\nwidth 4\nmap\n....\n.T..\n....\n";
const std::string kWorld = "name: w\nbounds: {min: [0, 0], max: [4, 3]}\n";

std::vector<BadCase> badCases() {
  return {
      {"map header 100000 x 100000",
       {{"big.map", "type octile\nheight 100000\nwidth 100000\nmap\n"}},
       "plan --map $D/big.map --from 0.5,0.5 --to 1.5,0.5",
       4,
       "100000 x 100000 cells"},
      {"map width 2e9",
       {{"wide.map", "type octile\nheight 1\nwidth 2000000000\nmap\n.\n"}},
       "plan --map $D/wide.map --from 0.5,0.5 --to 1.5,0.5",
       4,
       "budget"},
      {"map header garbage",
       {{"g.map", "type octile\nheight \x01\x02\xff\nwidth 3\nmap\n"}},
       "plan --map $D/g.map --from 0.5,0.5 --to 1.5,0.5",
       4,
       "\\x01\\x02\\xff"},
      {"pgm header 4294967297 x 1",
       {{"r.yaml", "resolution: 1\nlayers:\n  terrain_class: {image: c.pgm}\n"},
        {"c.pgm", "P5\n4294967297 1\n255\n\x00"}},
       "plan --map $D/r.yaml --from 0.5,0.5 --to 0.5,0.5",
       4,
       "4.29497e+09 x 1 cells"},
      {"pgm header 100000 x 100000",
       {{"r.yaml", "resolution: 1\nlayers:\n  terrain_class: {image: c.pgm}\n"},
        {"c.pgm", "P5\n100000 100000\n255\n"}},
       "plan --map $D/r.yaml --from 0.5,0.5 --to 0.5,0.5",
       4,
       "budget"},
      {"raster resolution 1e300",
       {{"r.yaml", "resolution: 1e300\nlayers:\n  terrain_class: {image: c.pgm}\n"},
        {"c.pgm", "P2\n2 1\n255\n0 0\n"}},
       "plan --map $D/r.yaml --from 0.5,0.5 --to 0.5,0.5",
       4,
       "resolution"},
      {"world cells overflow an int",
       {{"w.yaml", "name: w\nbounds: {min: [0, 0], max: [9000, 9001]}\n"}},
       "plan --world $D/w.yaml --resolution 0.001 --from 1,1 --to 2,2",
       4,
       "9e+06 x 9.001e+06 cells"},
      {"world bounds 1e6",
       {{"w.yaml", "name: w\nbounds: {min: [-1000000, -1000000], max: [1000000, 1000000]}\n"}},
       "plan --world $D/w.yaml --from 1,1 --to 2,2",
       4,
       "within +-10000 m"},
      {"world bounds 1e9",
       {{"w.yaml", "name: w\nbounds: {min: [-1e9, -1e9], max: [1e9, 1e9]}\n"}},
       "plan --world $D/w.yaml --from 1,1 --to 2,2",
       4,
       "bounds"},
      {"max-cells refuses a small map",
       {{"t.map", kTinyMap}},
       "plan --map $D/t.map --max-cells 5 --from 0.5,0.5 --to 3.5,0.5",
       4,
       "4 x 3 cells"},
      {"resolution 0", {}, "plan --resolution 0 --from 0,0 --to 1,0", 2, "--resolution"},
      {"resolution nan", {}, "plan --resolution nan --from 0,0 --to 1,0", 2, "--resolution"},
      {"resolution inf", {}, "plan --resolution inf --from 0,0 --to 1,0", 2, "--resolution"},
      {"resolution 1e-9", {}, "plan --resolution 1e-9 --from 0,0 --to 1,0", 2, "--resolution"},
      {"resolution with a raster map",
       {{"r.yaml", "resolution: 1\nlayers:\n  terrain_class: {image: c.pgm}\n"},
        {"c.pgm", "P2\n2 1\n255\n0 0\n"}},
       "plan --map $D/r.yaml --resolution 0.5 --from 0.5,0.5 --to 1.5,0.5",
       2,
       "raster"},
      {"time budget 1e10", {}, "plan --time-budget 1e10 --from 0,0 --to 1,0", 2, "--time-budget"},
      {"time budget inf", {}, "plan --time-budget inf --from 0,0 --to 1,0", 2, "--time-budget"},
      {"time budget 2^64",
       {},
       "plan --time-budget 18446744073709551616 --from 0,0 --to 1,0",
       2,
       "--time-budget"},
      {"start outside the map",
       {{"t.map", kTinyMap}},
       "plan --map $D/t.map --from 50,50 --to 0.5,0.5",
       4,
       "outside the map"},
      {"goal in an obstacle",
       {{"t.map", kTinyMap}},
       "plan --map $D/t.map --from 0.5,0.5 --to 1.5,1.5",
       4,
       "obstacle"},
      {"map is a device",
       {{"z.map", "->/dev/zero"}},
       "plan --map $D/z.map --from 0.5,0.5 --to 1.5,0.5",
       4,
       "not a regular file"},
      {"world of zero extent",
       {{"w.yaml", "name: w\nbounds: {min: [0, 0], max: [0, 3]}\n"}},
       "plan --world $D/w.yaml --from 0,1 --to 0,2",
       4,
       "bounds"},
      {"ground speed 1e-39",
       {{"m.yaml",
         "modes:\n  - {name: w, kind: ground, footprint: {shape: cylinder, radius: 0.1}, speed: {ground: "
         "1e-39}}\n"}},
       "plan --modes $D/m.yaml --from 0,0 --to 1,0",
       4,
       "speed.ground"},
      {"ground speed 1e300",
       {{"m.yaml",
         "modes:\n  - {name: w, kind: ground, footprint: {shape: cylinder, radius: 0.1}, speed: {ground: "
         "1e300}}\n"}},
       "plan --modes $D/m.yaml --from 0,0 --to 1,0",
       4,
       "speed.ground"},
      {"footprint 1e308",
       {{"m.yaml",
         "modes:\n  - {name: w, kind: ground, footprint: {shape: cylinder, radius: 1e308}, speed: {ground: "
         "1}}\n"}},
       "plan --modes $D/m.yaml --from 0,0 --to 1,0",
       4,
       "radius"},
      {"picture with an unknown extension, before planning",
       {},
       "plan --from 0,0 --to 1,0 --picture $D/x.bmp",
       2,
       ".png or .svg"},
      {"route into a missing folder",
       {},
       "plan --from -6,0 --to 6,0 --route $D/none/r.json",
       4,
       "folder does not exist"},
      {"picture onto a directory",
       {{"d.png/x", ""}},
       "plan --from -6,0 --to 6,0 --picture $D/d.png",
       4,
       "not a regular file"},
      {"route onto its own map",
       {{"t.map", kTinyMap}},
       "plan --map $D/t.map --from 0.5,0.5 --to 3.5,0.5 --route $D/t.map",
       4,
       "also an input"},
      {"queries file with a bad line", {{"q.txt", "0,0 1,0\n0,0\n"}}, "plan --queries $D/q.txt", 4, "line 2"},
  };
}

class PlanBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(PlanBadInput, RefusedWithCodeAndReason) {
  const BadCase& c = GetParam();
  const fs::path dir = fs::temp_directory_path() / ("mloco_plan_bad_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const File& f : c.files) {
    fs::create_directories((dir / f.name).parent_path());
    if (f.text.rfind("->", 0) == 0)
      fs::create_symlink(f.text.substr(2), dir / f.name);  // "->TARGET": a symlink
    else
      std::ofstream(dir / f.name, std::ios::binary) << f.text;
  }
  std::string args = c.args;
  for (std::size_t at; (at = args.find("$D")) != std::string::npos;) args.replace(at, 2, dir.string());
  const CliRun r = mloco(args);
  fs::remove_all(dir);
  EXPECT_EQ(r.code, c.code) << c.label << "\n" << r.output;
  EXPECT_NE(r.output.find(c.fragment), std::string::npos) << c.label << ": no '" << c.fragment << "' in\n"
                                                          << r.output;
}

INSTANTIATE_TEST_SUITE_P(Cases, PlanBadInput, ::testing::ValuesIn(badCases()),
                         [](const ::testing::TestParamInfo<BadCase>& info) {
                           return "case" + std::to_string(info.index);
                         });

class PlanCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mloco_plan_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  fs::path dir_;
};

TEST_F(PlanCommand, QueriesShareOnePreparation) {
  const std::string q = write("q.txt", "# from to\n-6,0 6,0\n-6,1 -5,1\n\n");
  const CliRun r =
      mloco("plan --queries " + q + " --modes " MLOCO_SOURCE_DIR "/tests/data/planner_test_modes.yaml --json",
            false);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  ASSERT_EQ(j["queries"].size(), 2u);
  EXPECT_EQ(j["summary"]["found"], 2);
  EXPECT_EQ(j["queries"][0]["status"], "found");
  EXPECT_GT(j["queries"][0]["length"].get<double>(), 11.9);
}

TEST_F(PlanCommand, ScenarioFileGivesRatiosToTheOptimum) {
  const std::string map = write("t.map", "type octile\nheight 3\nwidth 4\nmap\n....\n.T..\n....\n");
  write("t.map.scen",
        "version 1\n0\tt.map\t4\t3\t0\t0\t3\t2\t4.41421356\n1\tt.map\t4\t3\t0\t1\t3\t1\t4.41421356\n");
  const std::string modes = write("m.yaml",
                                  "modes:\n  - {name: w, kind: ground, footprint: {shape: cylinder, "
                                  "radius: 0.1}, speed: {ground: 1}, max_step: 0.5}\n");
  const CliRun r = mloco(
      "plan --scen " + (dir_ / "t.map.scen").string() + " --bucket 1 --modes " + modes + " --json", false);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  ASSERT_EQ(j["queries"].size(), 1u);  // bucket 1 only
  const double ratio = j["queries"][0]["ratio"].get<double>();
  EXPECT_LE(ratio, 1.0 + 1e-9);
  EXPECT_GT(ratio, 0.8);
  EXPECT_EQ(j["summary"]["found"], 1);
  const CliRun table =
      mloco("plan --map " + map + " --scen " + (dir_ / "t.map.scen").string() + " --modes " + modes);
  EXPECT_EQ(table.code, 0) << table.output;
  EXPECT_NE(table.output.find("length / optimal"), std::string::npos) << table.output;
}

TEST_F(PlanCommand, AScenarioStartingOnTreesIsReportedInvalidAndTheOthersRun) {
  // Moving AI files hold a few scenarios that start on trees or water (bloodvenomfalls): that one is
  // reported with its reason, the rest are planned, and the exit code says the input was bad.
  write("t.map", "type octile\nheight 3\nwidth 4\nmap\n....\n.T..\n....\n");
  write("t.map.scen",
        "version 1\n0\tt.map\t4\t3\t1\t1\t3\t2\t2.41421356\n0\tt.map\t4\t3\t0\t1\t3\t1\t4.41421356\n");
  const std::string modes = write("m.yaml",
                                  "modes:\n  - {name: w, kind: ground, footprint: {shape: cylinder, "
                                  "radius: 0.1}, speed: {ground: 1}, max_step: 0.5}\n");
  const CliRun r =
      mloco("plan --scen " + (dir_ / "t.map.scen").string() + " --modes " + modes + " --json", false);
  ASSERT_EQ(r.code, 4) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  ASSERT_EQ(j["queries"].size(), 2u);
  EXPECT_EQ(j["queries"][0]["status"], "invalid");
  EXPECT_NE(j["queries"][0]["reason"].get<std::string>().find("from: point (1.5, 1.5) lies in an obstacle"),
            std::string::npos)
      << j["queries"][0]["reason"];
  EXPECT_EQ(j["queries"][1]["status"], "found");
  EXPECT_EQ(j["summary"]["invalid"], 1);
  EXPECT_EQ(j["summary"]["found"], 1);
}

TEST_F(PlanCommand, TimeoutJsonHasNoClosestPoint) {
  // A budget far below the preparation of a big world: a timeout, no made-up closest point.
  const std::string w = write("w.yaml", "name: w\nbounds: {min: [0, 0], max: [150, 150]}\n");
  const CliRun r = mloco("plan --world " + w + " --from 1,1 --to 140,140 --time-budget 0.001 --json", false);
  ASSERT_EQ(r.code, 1) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["status"], "timeout");
  EXPECT_FALSE(j.contains("closest"));
}

TEST_F(PlanCommand, MapResolutionIsApplied) {
  const std::string map = write("t.map", "type octile\nheight 3\nwidth 4\nmap\n....\n.T..\n....\n");
  const std::string modes = write("m.yaml",
                                  "modes:\n  - {name: w, kind: ground, footprint: {shape: cylinder, "
                                  "radius: 0.05}, speed: {ground: 1}, max_step: 0.5}\n");
  const CliRun r = mloco(
      "plan --map " + map + " --resolution 0.5 --modes " + modes + " --from 0.25,0.25 --to 1.75,0.25 --json",
      false);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_NEAR(j["route"]["length"].get<double>(), 1.5, 1e-6);
}

}  // namespace
