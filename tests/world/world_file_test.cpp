#include "world/world_file.hpp"

#include "core/errors.hpp"
#include "core/limits.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace mloco::world {
namespace {

using ::testing::HasSubstr;

constexpr const char* kFile = "test_world.yaml";

/// Parses `yaml`, expects an InputError and returns it.
core::InputError parseError(const std::string& yaml) {
  try {
    parseWorld(yaml, kFile);
  } catch (const core::InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for:\n" << yaml;
  return core::InputError("", "", "");
}

/// The message names the file, the field path and the reason, in the documented order.
void expectNames(const core::InputError& e, const std::string& field, const std::string& reason) {
  EXPECT_EQ(e.file(), kFile);
  EXPECT_EQ(e.field(), field);
  EXPECT_THAT(e.reason(), HasSubstr(reason));
  const std::string prefix = std::string(kFile) + ": " + (field.empty() ? "" : field + ": ");
  EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << e.what();
  EXPECT_EQ(e.code(), core::ExitCode::BadInput);
}

TEST(WorldFile, DefaultWorldHasDocumentedContent) {
  const WorldSpec world = defaultWorld();
  EXPECT_EQ(world.source, "<default>");
  EXPECT_EQ(world.bounds.min, Eigen::Vector2d(-8, -4));
  EXPECT_EQ(world.bounds.max, Eigen::Vector2d(8, 4));
  EXPECT_DOUBLE_EQ(world.timestep, 0.001);
  EXPECT_TRUE(world.ground.enabled);
  EXPECT_DOUBLE_EQ(world.ground.height, 0.0);

  ASSERT_EQ(world.branches.size(), 11u);
  for (int k = 0; k < 11; ++k) {
    const BranchSpec& b = world.branches[k];
    const bool bar = k < 5;
    EXPECT_EQ(b.name, (bar ? "bar" : "low") + std::to_string(bar ? k + 1 : k - 4));
    const Eigen::Vector3d c = bar ? Eigen::Vector3d(0.6 * k, 0, 2.0) : Eigen::Vector3d(-0.3 + 0.6 * (k - 5), 2.0, 1.40);
    EXPECT_NEAR((b.center - c).norm(), 0.0, 1e-12) << b.name;
    EXPECT_EQ(b.direction, Eigen::Vector3d(0, 1, 0));
    EXPECT_DOUBLE_EQ(b.length, 1.0);
    EXPECT_DOUBLE_EQ(b.radius, 0.02);
  }

  ASSERT_EQ(world.water.size(), 1u);
  EXPECT_EQ(world.water[0].kind, WaterSpec::Kind::Water);
  EXPECT_EQ(world.water[0].area.min, Eigen::Vector2d(0.3, -4));
  EXPECT_EQ(world.water[0].area.max, Eigen::Vector2d(2.1, 4));
  EXPECT_DOUBLE_EQ(world.water[0].depth, 1.0);

  ASSERT_EQ(world.walls.size(), 2u);
  for (const WallSpec& wall : world.walls) {
    EXPECT_DOUBLE_EQ(wall.from.x(), -5.0);
    EXPECT_DOUBLE_EQ(wall.to.x(), -3.0);
    EXPECT_DOUBLE_EQ(std::abs(wall.from.y()), 0.3);
    EXPECT_DOUBLE_EQ(wall.from.y(), wall.to.y());
    EXPECT_DOUBLE_EQ(wall.thickness, 0.1);
    EXPECT_DOUBLE_EQ(wall.height, 1.5);
  }
  EXPECT_DOUBLE_EQ(world.walls[0].from.y() + world.walls[1].from.y(), 0.0);

  ASSERT_EQ(world.rough.size(), 1u);
  EXPECT_EQ(world.rough[0].area.min, Eigen::Vector2d(3.5, -2));
  EXPECT_EQ(world.rough[0].area.max, Eigen::Vector2d(6.5, 2));
  EXPECT_DOUBLE_EQ(world.rough[0].amplitude, 0.06);
  EXPECT_DOUBLE_EQ(world.rough[0].cell, 0.1);
  EXPECT_EQ(world.rough[0].seed, 7u);

  ASSERT_TRUE(world.start.has_value());
  EXPECT_EQ(world.start->mode, StartSpec::Mode::Hang);
  EXPECT_EQ(world.start->branch, "bar1");
  EXPECT_EQ(world.start->hands, (std::vector<Hand>{Hand::Left, Hand::Right}));
  EXPECT_NE(defaultWorldText().find("ladders:"), std::string::npos);
}

TEST(WorldFile, DocumentedExampleParses) {
  std::ifstream in(std::string(MLOCO_SOURCE_DIR) + "/docs/world-format.md");
  ASSERT_TRUE(in) << "docs/world-format.md not found";
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto begin = doc.find("```yaml\n");
  ASSERT_NE(begin, std::string::npos);
  const auto end = doc.find("```", begin + 8);
  const WorldSpec world = parseWorld(doc.substr(begin + 8, end - begin - 8), "world-format.md");
  EXPECT_EQ(world.name, "river_crossing");
  EXPECT_EQ(world.branches.size(), 1u + 5u + 4u);
  EXPECT_EQ(world.water.size(), 2u);
  ASSERT_NE(world.findBranch("vine3"), nullptr);
  EXPECT_NEAR((world.findBranch("vine3")->center - Eigen::Vector3d(4.3, 0, 1.95)).norm(), 0, 1e-12);
}

TEST(WorldFile, EmptySectionsGiveDefaults) {
  const WorldSpec world = parseWorld("name: empty\n", kFile);
  EXPECT_EQ(world.name, "empty");
  EXPECT_EQ(world.source, kFile);
  EXPECT_DOUBLE_EQ(world.gravity, 9.81);
  EXPECT_TRUE(world.branches.empty());
  EXPECT_FALSE(world.start.has_value());
}

TEST(WorldFile, ReadsEverySection) {
  const WorldSpec world = parseWorld(R"(
name: all
bounds: {min: [-3, -3], max: [3, 3]}
gravity: 3.7
timestep: 0.002
ground: {enabled: false, height: 0.5, friction: 0.4}
patches: [{name: step, area: {min: [1, 1], max: [2, 2]}, top: 0.2}]
rough: [{area: {min: [-2, -2], max: [-1, -1]}, amplitude: 0.03, cell: 0.05, seed: 11}]
walls: [{from: [0, 0], to: [0, 1]}]
water: [{kind: gap, area: {min: [-1, 1], max: [0, 2]}, depth: 2}]
branches: [{name: b, center: [0, 0, 1], direction: [0, 0, 3], length: 0.5, radius: 0.03}]
start: {mode: stand, position: [1.5, -1], yaw: 0.5}
)",
                                     kFile);
  EXPECT_DOUBLE_EQ(world.gravity, 3.7);
  EXPECT_DOUBLE_EQ(world.timestep, 0.002);
  EXPECT_FALSE(world.ground.enabled);
  EXPECT_DOUBLE_EQ(world.ground.friction, 0.4);
  ASSERT_EQ(world.patches.size(), 1u);
  EXPECT_EQ(world.patches[0].name, "step");
  EXPECT_DOUBLE_EQ(world.patches[0].top, 0.2);
  ASSERT_EQ(world.rough.size(), 1u);
  EXPECT_EQ(world.rough[0].name, "rough1");
  EXPECT_EQ(world.rough[0].seed, 11u);
  ASSERT_EQ(world.walls.size(), 1u);
  EXPECT_EQ(world.walls[0].name, "wall1");
  EXPECT_DOUBLE_EQ(world.walls[0].thickness, 0.1);
  ASSERT_EQ(world.water.size(), 1u);
  EXPECT_EQ(world.water[0].kind, WaterSpec::Kind::Gap);
  EXPECT_EQ(world.water[0].name, "gap1");
  ASSERT_EQ(world.branches.size(), 1u);
  EXPECT_EQ(world.branches[0].direction, Eigen::Vector3d(0, 0, 1));  // normalised on read
  ASSERT_TRUE(world.start.has_value());
  EXPECT_EQ(world.start->mode, StartSpec::Mode::Stand);
  EXPECT_EQ(world.start->position, Eigen::Vector2d(1.5, -1));
  EXPECT_DOUBLE_EQ(world.start->yaw, 0.5);
}

TEST(WorldFile, EvenLadderExpands) {
  const WorldSpec world = parseWorld(R"(
ladders:
  - {name: rung, start: [-1, 0.5, 1.8], step: [0, 2, 0], count: 4, spacing: 0.5, rise: 0.1,
     direction: [1, 0, 0], length: 0.8, radius: 0.025}
)",
                                     kFile);
  ASSERT_EQ(world.branches.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    const BranchSpec& b = world.branches[k];
    EXPECT_EQ(b.name, "rung" + std::to_string(k + 1));
    EXPECT_NEAR((b.center - Eigen::Vector3d(-1, 0.5 + 0.5 * k, 1.8 + 0.1 * k)).norm(), 0, 1e-12);
    EXPECT_EQ(b.direction, Eigen::Vector3d(1, 0, 0));
    EXPECT_DOUBLE_EQ(b.length, 0.8);
    EXPECT_DOUBLE_EQ(b.radius, 0.025);
  }
}

TEST(WorldFile, UnevenLadderExpands) {
  const WorldSpec world = parseWorld(R"(
branches: [{name: first, center: [-2, 0, 2]}]
ladders:
  - name: u
    start: [0, 0, 2]
    spacings: [0.4, 0.7, 0.5]
    heights: [0, 0.1, -0.2, 0.05]
start: {mode: hang, branch: u1, hands: [right, left], second_branch: u2}
)",
                                     kFile);
  ASSERT_EQ(world.branches.size(), 5u);
  EXPECT_EQ(world.branches[0].name, "first");
  const double xs[] = {0.0, 0.4, 1.1, 1.6};
  const double zs[] = {2.0, 2.1, 1.8, 2.05};
  for (int k = 0; k < 4; ++k) {
    const BranchSpec& b = world.branches[k + 1];
    EXPECT_EQ(b.name, "u" + std::to_string(k + 1));
    EXPECT_NEAR((b.center - Eigen::Vector3d(xs[k], 0, zs[k])).norm(), 0, 1e-12) << b.name;
    EXPECT_EQ(b.direction, Eigen::Vector3d(0, 1, 0));  // BranchSpec defaults
    EXPECT_DOUBLE_EQ(b.radius, 0.02);
  }
  EXPECT_EQ(world.start->hands, (std::vector<Hand>{Hand::Right, Hand::Left}));
  EXPECT_EQ(world.start->second_branch, "u2");
  EXPECT_NE(world.findBranch("u4"), nullptr);
}

TEST(WorldFile, LadderRejectsMixedOrMismatchedSpacing) {
  expectNames(parseError("ladders: [{name: l, start: [0, 0, 2], count: 3, spacing: 0.5, "
                         "spacings: [0.5, 0.5]}]\n"),
              "ladders[0]", "not both");
  expectNames(parseError("ladders: [{name: l, start: [0, 0, 2], count: 3, spacing: 0.5, "
                         "heights: [0, 1]}]\n"),
              "ladders[0].heights", "has 2 entries but the ladder has 3 branches");
  expectNames(parseError("ladders: [{name: l, start: [0, 0, 2], spacings: [0.5, 0]}]\n"),
              "ladders[0].spacings[1]", "must be > 0");
}

TEST(WorldFile, MalformedYaml) {
  const auto e = parseError("name: w\nbranches: [{name: a, center: [0, 0, 1]\n");
  EXPECT_EQ(e.file(), kFile);
  EXPECT_THAT(e.reason(), HasSubstr("YAML syntax error at line"));
  EXPECT_EQ(e.code(), core::ExitCode::BadInput);
}

TEST(WorldFile, MissingFile) {
  try {
    loadWorldFile("/nonexistent/dir/world.yaml");
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/dir/world.yaml");
    EXPECT_EQ(e.code(), core::ExitCode::MissingFile);
    EXPECT_THAT(e.reason(), HasSubstr("does not exist"));
  }
}

TEST(WorldFile, LoadsFileAndNamesItInErrors) {
  const auto path = std::filesystem::temp_directory_path() / "mloco_world_file_test.yaml";
  {
    std::ofstream out(path);
    out << "branches: [{name: a, center: [0, 0, 1]}]\n";
  }
  EXPECT_EQ(loadWorldFile(path.string()).source, path.string());
  {
    std::ofstream out(path);
    out << "branches: [{name: a, center: [0, 0, 1], radius: 0}]\n";
  }
  try {
    loadWorldFile(path.string());
    ADD_FAILURE() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.file(), path.string());
    EXPECT_EQ(e.field(), "branches[0].radius");
  }
  std::filesystem::remove(path);
}

TEST(WorldFile, NanValue) {
  expectNames(parseError("branches: [{name: a, center: [0, .nan, 1]}]\n"), "branches[0].center[1]",
              "expected a finite number, got '.nan'");
}

TEST(WorldFile, MisspeltKey) {
  expectNames(parseError("branches:\n  - name: a\n    center: [0, 0, 1]\n    radus: 0.02\n"),
              "branches[0].radus", "unknown field 'radus' (did you mean 'radius'?)");
  expectNames(parseError("timestpe: 0.001\n"), "timestpe",
              "unknown field 'timestpe' (did you mean 'timestep'?)");
}

TEST(WorldFile, ZeroBranchRadius) {
  expectNames(parseError("branches: [{name: a, center: [0, 0, 1], radius: 0}]\n"), "branches[0].radius",
              "must be > 0");
}

TEST(WorldFile, NegativeSizes) {
  expectNames(parseError("branches: [{name: a, center: [0, 0, 1], length: -1}]\n"), "branches[0].length",
              "must be > 0");
  expectNames(parseError("walls: [{from: [0, 0], to: [1, 0], thickness: -0.1}]\n"), "walls[0].thickness",
              "must be > 0");
  expectNames(parseError("rough: [{area: {min: [0, 0], max: [1, 1]}, cell: -0.1}]\n"), "rough[0].cell",
              "must be > 0");
  expectNames(parseError("rough: [{area: {min: [0, 0], max: [1, 1]}, amplitude: -0.01}]\n"),
              "rough[0].amplitude", "must be >= 0");
  expectNames(parseError("rough: [{area: {min: [0, 0], max: [1, 0.15]}}]\n"), "rough[0]",
              "cell 0.1 is too coarse");
  expectNames(parseError("water: [{area: {min: [0, 0], max: [1, 1]}, depth: 0}]\n"), "water[0].depth",
              "must be > 0");
}

TEST(WorldFile, ZeroDirection) {
  expectNames(parseError("branches: [{name: a, center: [0, 0, 1], direction: [0, 0, 0]}]\n"),
              "branches[0].direction", "direction must not be the zero vector");
}

TEST(WorldFile, InvertedRect) {
  expectNames(parseError("patches: [{area: {min: [1, 0], max: [0, 1]}, top: 0.1}]\n"), "patches[0].area",
              "must be below max");
  expectNames(parseError("bounds: {min: [0, 0], max: [1, 0]}\n"), "bounds", "must be below max");
}

TEST(WorldFile, DuplicateBranchName) {
  expectNames(parseError("branches:\n  - {name: a, center: [0, 0, 1]}\n  - {name: a, center: [1, 0, "
                         "1]}\n"),
              "branches[1].name", "duplicate name 'a' (already used by branches[0].name)");
  expectNames(parseError("branches: [{name: l2, center: [0, 0, 1]}]\n"
                         "ladders: [{name: l, start: [0, 0, 2], count: 3, spacing: 0.5}]\n"),
              "ladders[0]", "duplicate name 'l2'");
}

TEST(WorldFile, StartBranchDoesNotExist) {
  expectNames(parseError("branches: [{name: a, center: [0, 0, 1]}]\n"
                         "start: {mode: hang, branch: b}\n"),
              "start.branch", "no branch named 'b' (branches: a)");
}

TEST(WorldFile, OtherStartErrors) {
  expectNames(parseError("start: {mode: hang}\n"), "start.branch", "missing required field");
  expectNames(parseError("branches: [{name: a, center: [0, 0, 1]}]\n"
                         "start: {mode: hang, branch: a, hands: [left, left]}\n"),
              "start.hands", "twice");
  expectNames(parseError("start: {mode: stand, branch: a}\n"), "start.branch", "applies to mode hang only");
  expectNames(parseError("start: {mode: fly}\n"), "start.mode", "must be 'hang' or 'stand'");
  expectNames(parseError("water: [{name: r, area: {min: [0, 0], max: [1, 1]}}]\n"
                         "start: {mode: stand, position: [0.5, 0.5]}\n"),
              "start.position", "is in water 'r'");
}

TEST(WorldFile, TimestepRange) {
  expectNames(parseError("timestep: 0\n"), "timestep", "must be in [1e-05, 0.01] s, got 0");
  expectNames(parseError("timestep: 0.02\n"), "timestep", "must be in [1e-05, 0.01] s, got 0.02");
  expectNames(parseError("timestep: 1e-9\n"), "timestep", "must be in [1e-05, 0.01] s, got 1e-09");
  expectNames(parseError("timestep: 5e-324\n"), "timestep", "must be in [1e-05, 0.01] s");
  EXPECT_DOUBLE_EQ(parseWorld("timestep: 0.01\n", kFile).timestep, 0.01);
  EXPECT_DOUBLE_EQ(parseWorld("timestep: 1e-5\n", kFile).timestep, 1e-5);
}

TEST(WorldFile, ThingsOutsideBounds) {
  expectNames(parseError("bounds: {min: [-1, -1], max: [1, 1]}\n"
                         "branches: [{name: a, center: [0.8, 0, 1], direction: [1, 0, 0]}]\n"),
              "branches[0]", "branch 'a' end [1.3, 0] is outside the world bounds");
  expectNames(parseError("bounds: {min: [-1, -1], max: [1, 1]}\n"
                         "water: [{area: {min: [0, 0], max: [2, 1]}}]\n"),
              "water[0].area", "outside the world bounds");
  expectNames(parseError("bounds: {min: [-1, -1], max: [1, 1]}\n"
                         "walls: [{from: [0, 0], to: [0, 3]}]\n"),
              "walls[0].to", "outside the world bounds");
}

TEST(WorldFile, RootMustBeMap) {
  expectNames(parseError(""), "", "must be a map");
  expectNames(parseError("- a\n- b\n"), "", "must be a map");
}

TEST(WorldFile, MagnitudesBeyondThePhysicalRangesAreRefused) {
  expectNames(parseError("gravity: 1e308\n"), "gravity", "must be in [0, 1000] m/s^2");
  expectNames(parseError("ground: {height: 1e300}\n"), "ground.height", "must be in [-10000, 10000] m");
  expectNames(parseError("ground: {friction: 1e300}\n"), "ground.friction", "must be in [0, 100]");
  expectNames(parseError("walls: [{from: [0, 0], to: [1, 0], height: 1e308}]\n"), "walls[0].height",
              "must be in [0, 1000] m");
  expectNames(parseError("branches: [{name: a, center: [0, 0, 2], direction: [0, 1e308, 0]}]\n"),
              "branches[0].direction", "direction length must be in [1e-06, 1e+06]");
  expectNames(parseError("branches: [{name: a, center: [0, 0, 2], direction: [1e155, 1e155, 0]}]\n"),
              "branches[0].direction", "direction length must be in");
  expectNames(parseError("branches: [{name: a, center: [0, 0, 2], radius: 1e308}]\n"), "branches[0].radius",
              "must be in [0.0001, 10] m");
  expectNames(parseError("branches: [{name: a, center: [0, 0, 1e300]}]\n"), "branches[0].center",
              "coordinates must be within +-10000 m");
  expectNames(parseError("bounds: {min: [-1e308, -1], max: [1e308, 1]}\n"), "bounds.min",
              "coordinates must be within +-10000 m");
  expectNames(parseError("bounds: {min: [0, 0], max: [65536, 65537]}\n"), "bounds.max", "within +-10000 m");
  expectNames(parseError("ladders: [{name: l, start: [0, 0, 2], count: 3, spacing: 0.5, rise: 1e300}]\n"),
              "ladders[0].rise", "must be in [-1000, 1000] m");
  expectNames(parseError("rough: [{area: {min: [-4, -4], max: [4, 4]}, cell: 0.001}]\n"), "rough[0].cell",
              "heightfield samples");
  // A direction given with a large but sane length is normalised exactly.
  const WorldSpec w = parseWorld("branches: [{name: a, center: [0, 0, 2], direction: [0, 0, 5e5]}]\n", kFile);
  EXPECT_DOUBLE_EQ(w.branches[0].direction.z(), 1.0);
}

TEST(WorldFile, BranchBudgetIsCheckedBeforeTheBranchesAreBuilt) {
  std::string many = "bounds: {min: [-100, -100], max: [100, 100]}\nbranches:\n";
  for (int i = 0; i < 10000; ++i) many += "  - {name: b" + std::to_string(i) + ", center: [0, 0, 2]}\n";
  const auto start = std::chrono::steady_clock::now();
  expectNames(parseError(many), "branches", "10000 branches exceed the budget of 500 branches");
  // About 0.5 s in a release build (the YAML parse), a few seconds under the sanitizers; building the
  // branches used to take minutes.
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 10.0);
  expectNames(parseError("bounds: {min: [-100, -100], max: [7000, 100]}\n"
                         "ladders: [{name: l, start: [0, 0, 2], count: 10000, spacing: 0.6}]\n"),
              "branches", "10000 branches exceed the budget");
  expectNames(parseError("ladders: [{name: l, start: [0, 0, 2], count: 300, spacing: 0.01},\n"
                         "          {name: m, start: [0, 0, 3], count: 300, spacing: 0.01}]\n"),
              "branches", "600 branches exceed the budget of 500");
  auto& limits = core::limits();
  const auto saved = limits.branches;
  limits.branches = 600;
  EXPECT_EQ(parseWorld("ladders: [{name: l, start: [0, 0, 2], count: 300, spacing: 0.01},\n"
                       "          {name: m, start: [0, 0, 3], count: 300, spacing: 0.01}]\n",
                       kFile)
                .branches.size(),
            600u);
  limits.branches = saved;
}

TEST(WorldFile, InputsThatAreNotRegularFilesAreRefusedWithoutBlocking) {
  const auto start = std::chrono::steady_clock::now();
  for (const char* path : {"/dev/zero", "/dev/null", "/tmp"}) {
    try {
      loadWorldFile(path);
      ADD_FAILURE() << path;
    } catch (const core::InputError& e) {
      EXPECT_EQ(e.code(), core::ExitCode::MissingFile) << e.what();
      EXPECT_THAT(e.what(), HasSubstr("not a regular file"));
    }
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
}

TEST(WorldFile, NamesMustBeUtf8) {
  expectNames(parseError("name: \"caf\xe9\"\n"), "name", "not valid UTF-8");
  expectNames(parseError("branches: [{name: \"b\xff\", center: [0, 0, 2]}]\n"), "branches[0].name",
              "not valid UTF-8");
  EXPECT_EQ(parseWorld("name: \"caf\xc3\xa9\"\n", kFile).name, "caf\xc3\xa9");
}

}  // namespace
}  // namespace mloco::world
