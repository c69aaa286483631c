// The route picture: PNG and SVG, markers for start, goal and the closest reached point, and no file
// left behind for a bad name.
#include "apps/route_picture.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/errors.hpp"
#include "png_pixels.hpp"

namespace mloco::apps {
namespace {

world::EnvironmentMap flatMap() {
  world::EnvironmentMap map(0.1, Eigen::Vector2d::Zero(), 100, 50, "<flat>");
  map.addLayer(world::layers::kElevation, 0.0f);
  map.addLayer(world::layers::kTerrainClass, float(world::TerrainClass::Ground));
  map.updateClearance();
  return map;
}

// The pixel at W point p of a flatMap() picture (1400 px / 100 cells = 14 px per cell).
testing::Pixel at(const testing::PngPixels& png, const Eigen::Vector2d& p) {
  return png.at(int(p.x() / 0.1 * 14.0), int(50 * 14.0 - p.y() / 0.1 * 14.0));
}

TEST(RoutePicture, UnreachableGoalHasStartGoalAndClosestMarkers) {
  const std::string path = ::testing::TempDir() + "/mloco_route_markers.png";
  const RouteMarkers markers{{2.0, 2.5}, {8.0, 2.5}, Eigen::Vector2d(5.0, 4.0), {}, {}};
  writeRoutePicture(flatMap(), nullptr, {"biped"}, markers, path);
  const testing::PngPixels png(path);
  ASSERT_TRUE(png.ok());
  const testing::Pixel start = at(png, markers.start);
  const testing::Pixel goal = at(png, markers.goal);
  EXPECT_GT(start.g, 150);
  EXPECT_LT(start.r, 60);
  EXPECT_GT(goal.r, 180);
  EXPECT_LT(goal.g, 60);
  // The closest point is a ring: its edge is orange, its centre terrain.
  const testing::Pixel ring = png.at(int(5.0 / 0.1 * 14.0), int(50 * 14.0 - 4.0 / 0.1 * 14.0 - 2.8 * 6.0));
  EXPECT_GT(ring.r, 200);
  EXPECT_GT(ring.g, 100);
  EXPECT_LT(ring.b, 80);
}

TEST(RoutePicture, SvgAndBadNames) {
  const std::string dir = ::testing::TempDir();
  const RouteMarkers markers{{2.0, 2.5}, {8.0, 2.5}, std::nullopt, {}, {}};
  writeRoutePicture(flatMap(), nullptr, {"biped"}, markers, dir + "/mloco_route.svg");
  EXPECT_GT(std::filesystem::file_size(dir + "/mloco_route.svg"), 1000u);
  EXPECT_THROW(writeRoutePicture(flatMap(), nullptr, {"biped"}, markers, dir + "/x.bmp"), core::InputError);
  EXPECT_FALSE(std::filesystem::exists(dir + "/x.bmp"));
}

}  // namespace
}  // namespace mloco::apps
