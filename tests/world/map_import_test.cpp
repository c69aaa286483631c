#include "world/map_import.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/errors.hpp"

namespace mloco::world {
namespace {

const std::string kGood =
    "type octile\nheight 3\nwidth 5\nmap\n"
    ".GSW@\n"
    "T...O\n"
    ".....\n";

TEST(MovingAiMap, SymbolsBecomeTerrainClasses) {
  const EnvironmentMap map = parseMovingAiMap(kGood, "g.map", 0.5, {1.0, 2.0});
  EXPECT_EQ(map.sizeX(), 5);
  EXPECT_EQ(map.sizeY(), 3);
  auto cls = [&](int x, int row) {
    const auto c = map.cellAt(movingAiCellCenter(map, x, row));
    return map.terrainClass(c->x(), c->y());
  };
  EXPECT_EQ(cls(0, 0), TerrainClass::Ground);
  EXPECT_EQ(cls(1, 0), TerrainClass::Ground);
  EXPECT_EQ(cls(2, 0), TerrainClass::Rough);
  EXPECT_EQ(cls(3, 0), TerrainClass::Water);
  EXPECT_EQ(cls(4, 0), TerrainClass::OutOfBounds);
  EXPECT_EQ(cls(0, 1), TerrainClass::Obstacle);
  EXPECT_EQ(cls(4, 1), TerrainClass::OutOfBounds);
  // File row 0 is the top: the largest y.
  EXPECT_NEAR(movingAiCellCenter(map, 0, 0).y(), 2.0 + 2.5 * 0.5, 1e-12);
  EXPECT_NEAR(movingAiCellCenter(map, 0, 2).y(), 2.0 + 0.5 * 0.5, 1e-12);
  EXPECT_TRUE(map.hasLayer(layers::kClearance));
}

TEST(MovingAiMap, CrlfLineEndingsAreAccepted) {
  std::string crlf;
  for (char c : kGood) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  EXPECT_NO_THROW(parseMovingAiMap(crlf, "crlf.map"));
}

void expectBad(const std::string& text, const std::string& field, const std::string& words) {
  try {
    parseMovingAiMap(text, "bad.map");
    ADD_FAILURE() << "accepted:\n" << text;
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.file(), "bad.map");
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(MovingAiMap, BadFilesGetClearErrors) {
  expectBad("type octile\nheigth 3\nwidth 5\nmap\n", "header", "height");
  expectBad("octile\nheight 3\nwidth 5\nmap\n", "header", "type octile");
  expectBad("type octile\nheight 3\nwidth 5\nmap\n.....\n....\n.....\n", "row 2", "ragged");
  expectBad("type octile\nheight 3\nwidth 5\nmap\n.....\n.....\n", "row 3", "missing");
  expectBad("type octile\nheight 2\nwidth 2\nmap\n..\n.x\n", "row 2 column 2", "unknown symbol 'x'");
  expectBad("type octile\nheight 1\nwidth 2\nmap\n..\n..\n", "row 2", "extra row");
}

TEST(MovingAiMap, ReadsTheSharedBenchmarkWhenPresent) {
  const std::string dir = std::string(MLOCO_SHARED_DIR) + "/benchmarks/movingai";
  if (!std::filesystem::exists(dir + "/arena.map")) GTEST_SKIP() << "no " << dir;
  const EnvironmentMap map = loadMovingAiMap(dir + "/arena.map");
  EXPECT_EQ(map.sizeX(), 49);
  const auto scen = loadMovingAiScenarios(dir + "/arena.map.scen");
  ASSERT_EQ(scen.size(), 160u);
  EXPECT_NEAR(scen[2].optimal_length, 3.41421, 1e-9);
  EXPECT_EQ(scen[2].start, Eigen::Vector2i(1, 13));
  const auto boston = loadMovingAiMap(dir + "/Boston_0_256.map");  // CRLF
  EXPECT_EQ(boston.sizeY(), 256);
}

class RasterMap : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(::testing::TempDir()) / "mloco_raster";
    std::filesystem::create_directories(dir_);
  }
  std::string write(const std::string& name, const std::string& text) {
    const std::string p = (dir_ / name).string();
    std::ofstream(p) << text;
    return p;
  }
  void image(const std::string& name, int w, int h, const std::vector<int>& px, int max = 255) {
    writePgm((dir_ / name).string(), PgmImage{w, h, max, px});
  }
  std::filesystem::path dir_;
};

TEST_F(RasterMap, LayersFromPgmImages) {
  // 3 x 2 pixels, top row first: classes, elevation 0..2 m with 255 = unknown.
  image("cls.pgm", 3, 2, {0, 1, 2, 3, 0, 0});
  image("elev.pgm", 3, 2, {0, 100, 255, 200, 50, 0}, 255);
  const std::string yaml = write("map.yaml",
                                 "resolution: 0.5\norigin: [1.0, -1.0, 0.0]\nlayers:\n"
                                 "  terrain_class: {image: cls.pgm}\n"
                                 "  elevation: {image: elev.pgm, min: 0.0, max: 2.0, unknown: 255}\n");
  const EnvironmentMap map = loadRasterMap(yaml);
  EXPECT_EQ(map.sizeX(), 3);
  EXPECT_EQ(map.sizeY(), 2);
  EXPECT_DOUBLE_EQ(map.origin().x(), 1.0);
  // Image row 0 is the top row (iy = 1).
  EXPECT_EQ(map.terrainClass(1, 1), TerrainClass::Rough);
  EXPECT_EQ(map.terrainClass(0, 0), TerrainClass::Obstacle);
  EXPECT_NEAR(map.at(layers::kElevation, 1, 1), 2.0 * 100 / 255, 1e-6);
  bool known = true;
  map.terrainClass(2, 1, &known);
  EXPECT_FALSE(known);  // elevation unknown there
}

TEST_F(RasterMap, OccupancyLikeMapServer) {
  image("occ.pgm", 3, 1, {254, 0, 205});  // free, occupied, unknown (ROS defaults)
  const EnvironmentMap map = loadRasterMap(
      write("occ.yaml", "resolution: 1.0\norigin: [0, 0]\nlayers:\n  occupancy: {image: occ.pgm}\n"));
  EXPECT_EQ(map.terrainClass(0, 0), TerrainClass::Ground);
  EXPECT_EQ(map.terrainClass(1, 0), TerrainClass::Obstacle);
  bool known = true;
  map.terrainClass(2, 0, &known);
  EXPECT_FALSE(known);
}

TEST_F(RasterMap, BadRastersGetClearErrors) {
  image("cls.pgm", 2, 2, {0, 0, 0, 0});
  image("small.pgm", 1, 2, {0, 0});
  image("nan.pgm", 2, 2, {9, 9, 9, 9});
  auto expectBad = [&](const std::string& yaml, const std::string& field, const std::string& words) {
    const std::string p = write("bad.yaml", yaml);
    try {
      loadRasterMap(p);
      ADD_FAILURE() << "accepted:\n" << yaml;
    } catch (const core::InputError& e) {
      EXPECT_NE(e.field().find(field), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  expectBad(
      "resolution: 1\nlayers:\n  elevation: {image: nan.pgm, unknown: 9}\n  terrain_class: {image: "
      "cls.pgm}\n",
      "layers.elevation", "every cell is unknown");
  expectBad("resolution: 1\nlayers:\n  terrain_class: {image: cls.pgm}\n  elevation: {image: small.pgm}\n",
            "elevation.image", "1x2 pixels");
  expectBad("resolution: 1\nlayers:\n  elevation: {image: cls.pgm}\n", "layers", "terrain_class");
  expectBad("resolution: 1\nlayers:\n  terrain_class: {image: missing.pgm}\n", "", "does not exist");
  expectBad("resolution: 1\nlayers:\n  colour: {image: cls.pgm}\n", "layers", "colour");
  write("text.pgm", "P7\n2 2\n255\n");
  expectBad("resolution: 1\nlayers:\n  terrain_class: {image: text.pgm}\n", "header", "P2 or P5");
}

TEST_F(RasterMap, OversizePgmHeadersAreRefusedBeforeAllocation) {
  // 4294967297 would wrap to 1 in 32 bits; the header is refused naming its real size.
  write("wrap.pgm", std::string("P5\n4294967297 1\n255\n") + '\0');
  try {
    loadPgm((dir_ / "wrap.pgm").string());
    ADD_FAILURE() << "a 4294967297 x 1 header was accepted";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("4.29497e+09 x 1 cells"), std::string::npos) << e.what();
  }
  write("big.pgm", "P5\n100000 100000\n255\n");
  EXPECT_THROW(loadPgm((dir_ / "big.pgm").string()), core::InputError);
  image("ok.pgm", 3, 2, {0, 0, 0, 0, 0, 0});
  EXPECT_THROW(loadPgm((dir_ / "ok.pgm").string(), 5), core::InputError);  // 6 pixels, budget 5
  EXPECT_EQ(loadPgm((dir_ / "ok.pgm").string(), 6).width, 3);
}

TEST(MovingAiMap, HeaderSizesAreCheckedAgainstTheCellBudget) {
  auto refused = [](const std::string& text, std::int64_t budget, const std::string& words) {
    try {
      parseMovingAiMap(text, "<t>", 1.0, Eigen::Vector2d::Zero(), budget);
      ADD_FAILURE() << "accepted:\n" << text;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  refused("type octile\nheight 100000\nwidth 100000\nmap\n", limits::kDefaultMaxCells,
          "100000 x 100000 cells");
  refused("type octile\nheight 1\nwidth 2000000000\nmap\n", limits::kDefaultMaxCells, "budget");
  refused("type octile\nheight 1\nwidth 99999999999999999999\nmap\n", limits::kDefaultMaxCells, "whole N");
  refused("type octile\nheight 2\nwidth 2\nmap\n..\n..\n", 3, "2 x 2 cells");
  refused("type octile\nheight \x01\xff\nwidth 2\nmap\n", 3, "\\x01\\xff");
  EXPECT_EQ(parseMovingAiMap("type octile\nheight 2\nwidth 2\nmap\n..\n..\n", "<t>", 1.0,
                             Eigen::Vector2d::Zero(), 4)
                .cellCount(),
            4);
}

TEST_F(RasterMap, OnlyRegularFilesAreRead) {
  std::filesystem::remove(dir_ / "zero.map");
  std::filesystem::create_symlink("/dev/zero", dir_ / "zero.map");
  try {
    loadMapFile((dir_ / "zero.map").string());
    ADD_FAILURE() << "a device was read as a map";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mloco::world
