// The `mloco` binary on bad input: a one-line error naming the file, the field and the reason, the
// exit code of that error class, and no output file left behind.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include "cli_run.hpp"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;

using mloco::testing::CliRun;
CliRun mloco(const std::string& args) {
  return mloco::testing::runMloco(args);
}

class CliBadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mloco_cli_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  fs::path dir_;
};

constexpr const char* kWorld = R"(name: test
branches:
  - name: bar1
    center: [0, 0, 2]
    length: 1.0
    radius: 0.02
start: {mode: hang, branch: bar1, hands: [right]}
)";

TEST_F(CliBadInput, MissingWorldFileExitsWithMissingFileAndNamesIt) {
  const CliRun r = mloco("sim --world /nonexistent/w.yaml --duration 0.1");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("/nonexistent/w.yaml"), std::string::npos) << r.output;
}

TEST_F(CliBadInput, NanInTheWorldIsRejectedWithFieldAndNoRecording) {
  std::string text = kWorld;
  text.replace(text.find("0.02"), 4, ".nan");
  const std::string world = write("w.yaml", text);
  const std::string record = (dir_ / "r.bin").string();
  const CliRun r = mloco("sim --world " + world + " --duration 0.1 --record " + record);
  EXPECT_EQ(r.code, 4) << r.output;
  EXPECT_NE(r.output.find("branches[0].radius"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(record));
}

TEST_F(CliBadInput, MisspeltKeyIsRejectedWithASuggestion) {
  std::string text = kWorld;
  text.replace(text.find("radius"), 6, "radus");
  const CliRun r = mloco("sim --world " + write("w.yaml", text) + " --duration 0.1");
  EXPECT_EQ(r.code, 4) << r.output;
  EXPECT_NE(r.output.find("radus"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("radius"), std::string::npos) << r.output;
}

TEST_F(CliBadInput, StartBranchThatDoesNotExist) {
  std::string text = kWorld;
  text.replace(text.find("branch: bar1"), 12, "branch: bar9");
  const CliRun r = mloco("sim --world " + write("w.yaml", text) + " --duration 0.1");
  EXPECT_EQ(r.code, 4) << r.output;
  EXPECT_NE(r.output.find("bar9"), std::string::npos) << r.output;
}

TEST_F(CliBadInput, RobotWithNanMassIsRejectedBeforeItReachesOde) {
  const std::string urdf = write("r.urdf", R"(<robot name="r">
  <link name="base"><inertial><mass value="nan"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>
  <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
</robot>)");
  const CliRun r = mloco("sim --robot " + urdf + " --start stand --duration 0.1");
  EXPECT_EQ(r.code, 4) << r.output;
  EXPECT_NE(r.output.find("r.urdf"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("base"), std::string::npos) << r.output;
  const CliRun info = mloco("info --robot " + urdf);
  EXPECT_EQ(info.code, 4) << info.output;
}

TEST_F(CliBadInput, MalformedUrdfIsAClearError) {
  const CliRun r = mloco("info --robot " + write("bad.urdf", "<robot name='x'><link name='a'>"));
  EXPECT_EQ(r.code, 4) << r.output;
  EXPECT_NE(r.output.find("bad.urdf"), std::string::npos) << r.output;
}

TEST_F(CliBadInput, UnknownOptionIsAUsageError) {
  const CliRun r = mloco("sim --no-such-option");
  EXPECT_EQ(r.code, 2) << r.output;
}

TEST_F(CliBadInput, BrachiateRefusesMalformedCoefficientsAndMethods) {
  for (const char* args :
       {"--coefficients 1,1,1", "--coefficients 1,1,1,1,1,9", "--coefficients 1,1,1,1,1,1 --r0 0.8",
        "--method cmaes", "--alpha 0", "--max-trials 0"}) {
    const CliRun r = mloco(std::string("brachiate --no-learn ") + args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.output;
    EXPECT_EQ(r.output.find("caught bar"), std::string::npos) << args;  // no trial ran
  }
}

TEST_F(CliBadInput, BrachiateRefusesABadParameterFileBeforeAnyTrial) {
  const std::string params = write("p.yaml", "swing: {period: -2}\n");
  const CliRun r = mloco("brachiate --no-learn --params " + params);
  EXPECT_EQ(r.code, 4) << r.output;
  EXPECT_NE(r.output.find("p.yaml: swing.period"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("caught bar"), std::string::npos);  // no trial ran
  EXPECT_EQ(mloco("brachiate --no-learn --params " + write("q.yaml", "swing: {period: 2}\nswng: {}\n")).code,
            4);
  EXPECT_EQ(mloco("brachiate --no-learn --params /nonexistent/p.yaml").code, 3);
}

TEST_F(CliBadInput, BrachiateWithARobotWithoutArmsIsAClearError) {
  // The acrobot has no semantics file: no hooks to hang from, no arm joints by role.
  const CliRun r =
      mloco(std::string("brachiate --no-learn --robot ") + MLOCO_SOURCE_DIR + "/robots/acrobot/acrobot.urdf");
  EXPECT_EQ(r.code, 4) << r.output;
  EXPECT_NE(r.output.find("hook"), std::string::npos) << r.output;
}

TEST(Cli, BrachiateParameterFileChangesTheLearnerDefaults) {
  const std::string path = (fs::temp_directory_path() / "mloco_params_test.yaml").string();
  std::ofstream(path) << "learning: {model: paper, broyden: false}\n";
  const CliRun r = mloco("brachiate --style sidehand --no-learn --json --params " + path);
  fs::remove(path);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("\"model\": \"paper\""), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"broyden\": false"), std::string::npos) << r.output;
  // A flag still wins over the file.
  std::ofstream(path) << "learning: {model: paper}\n";
  const CliRun f = mloco("brachiate --no-learn --json --model affine --params " + path);
  fs::remove(path);
  EXPECT_NE(f.output.find("\"model\": \"affine\""), std::string::npos) << f.output;
}

TEST(Cli, BrachiationWhereTheLightYawLinkDivergedNoLongerDiverges) {
  // Arm reaching and body lift at 2.4x drove the light shoulder-yaw link unstable in ODE before
  // the motors carried their rotors' reflected inertia (robots/gorilla2 semantics, `motors`).
  const CliRun r = mloco("brachiate --no-learn --json --coefficients 1,1,2.4,2.4,1,1");
  EXPECT_NE(r.code, 5) << r.output;
  EXPECT_EQ(r.output.find("diverged at step"), std::string::npos) << r.output;
}

TEST(Cli, SimHoldsTheDefaultHangAndReportsJson) {
  const CliRun r = mloco("sim --start hang --hands both --duration 1 --json");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("\"outcome\": \"still hanging\""), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"grippers_holding\": 2"), std::string::npos) << r.output;
}

TEST(Cli, ReleasedRobotFallsAndSaysSo) {
  const CliRun r = mloco("sim --start hang --hands both --duration 1.5 --release-at 0.5 --json");
  EXPECT_EQ(r.code, 0) << r.output;  // a requested release is not a failure
  EXPECT_NE(r.output.find("\"outcome\": \"fell from the branch\""), std::string::npos) << r.output;
}

}  // namespace
