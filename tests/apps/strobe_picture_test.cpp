#include "apps/strobe_picture.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/errors.hpp"
#include "tests/apps/png_pixels.hpp"
#include "tests/browser/synthetic_recording.hpp"

namespace mloco::apps {
namespace {

namespace fs = std::filesystem;

std::string outPath(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "mloco_strobe_test";
  fs::create_directories(dir);
  return (dir / name).string();
}

class StrobePicture : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { recording_ = new world::Recording(mloco::testing::syntheticApe()); }
  static void TearDownTestSuite() { delete recording_; }
  static const world::Recording& recording() { return *recording_; }
  static world::Recording* recording_;
};
world::Recording* StrobePicture::recording_ = nullptr;

TEST_F(StrobePicture, PicksEvenlySpacedInstants) {
  const auto shown = strobeFrames(recording(), 9);
  ASSERT_EQ(shown.size(), 9u);
  EXPECT_EQ(shown.front(), 0u);
  EXPECT_EQ(shown.back(), recording().frames.size() - 1);
  for (std::size_t k = 0; k < shown.size(); ++k)
    EXPECT_NEAR(recording().frames[shown[k]].time, 0.5 * k, 0.01);
  EXPECT_EQ(strobeFrames(recording(), 1000).size(), recording().frames.size());
  EXPECT_THROW(strobeFrames(world::Recording{}, 3), core::InputError);
}

TEST_F(StrobePicture, SideViewDrawsTheRobotAtEveryInstantLaterDarker) {
  StrobeOptions o;
  o.instants = 5;
  const std::string path = outPath("side.png");
  writeStrobe(recording(), o, path);
  const testing::PngPixels png(path);
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png.width(), o.width);
  EXPECT_EQ(png.height(), o.height);
  const int trunk = recording().findBody("trunk");
  const auto shown = strobeFrames(recording(), o.instants);
  std::vector<int> darkness;
  for (std::size_t i : shown) {
    const Eigen::Vector2d px = strobePixel(recording(), o, recording().frames[i].bodies[trunk].position);
    ASSERT_GT(px.x(), 80);
    ASSERT_LT(px.x(), o.width - 30);
    EXPECT_GT(png.inkAround(int(px.x()), int(px.y()), 3), 40)
        << "no robot drawn at t = " << recording().frames[i].time;
    darkness.push_back(765 - png.at(int(px.x()), int(px.y())).sum());
  }
  // The robot at t = 0 (swung back) and at the end (on the ground) do not overlap: the later is darker.
  EXPECT_GT(darkness.back(), darkness.front() + 60);
  // Empty sky far above the branch stays white.
  const Eigen::Vector2d sky = strobePixel(recording(), o, {0.0, 0.0, 2.6});
  if (sky.y() > 60) {
    EXPECT_EQ(png.inkAround(int(sky.x()) + 200, int(sky.y()), 2), 0);
  }
}

TEST_F(StrobePicture, TimeBarShowsOneTickPerInstant) {
  for (int instants : {4, 7}) {
    StrobeOptions o;
    o.instants = instants;
    const std::string path = outPath("ticks.png");
    writeStrobe(recording(), o, path);
    const testing::PngPixels png(path);
    ASSERT_TRUE(png.ok());
    // The instants row of the time bar (see strobe_picture.cpp layout): count the dark ticks.
    const int y = o.height - 190 + 58 + 32;
    int runs = 0;
    bool inside = false;
    for (int x = 70; x < o.width - 20; ++x) {
      const bool ink = !png.at(x, y).nearWhite(40);
      if (ink && !inside) ++runs;
      inside = ink;
    }
    EXPECT_EQ(runs, instants);
  }
}

TEST_F(StrobePicture, FrontViewAndSvg) {
  StrobeOptions o;
  o.view = StrobeView::Front;
  o.instants = 3;
  const std::string png_path = outPath("front.png");
  writeStrobe(recording(), o, png_path);
  const testing::PngPixels png(png_path);
  ASSERT_TRUE(png.ok());
  const int head = recording().findBody("head");
  const Eigen::Vector2d px = strobePixel(recording(), o, recording().frames[0].bodies[head].position);
  EXPECT_GT(png.inkAround(int(px.x()), int(px.y()), 3), 40);
  // Front view puts y to the right: the left hand (larger y) lies right of the right hand.
  const Eigen::Vector2d l =
      strobePixel(recording(), o, recording().frames[0].bodies[recording().findBody("left_hand")].position);
  const Eigen::Vector2d r =
      strobePixel(recording(), o, recording().frames[0].bodies[recording().findBody("right_hand")].position);
  EXPECT_GT(l.x(), r.x());

  const std::string svg = renderStrobe(recording(), o, ImageFormat::Svg);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_GT(svg.size(), 5000u);
}

// The synthetic ape stays within about 1 m of x = 0. A wall and a branch placed at `x` beside it
// (y = -0.25, where the robot never reaches), drawn in the front view or not.
std::pair<testing::Pixel, testing::Pixel> frontViewAt(double x) {
  world::Recording r = mloco::testing::syntheticApe();
  r.scene.boxes.push_back({"wall", world::RecordedBox::Kind::Wall, {x, -0.25, 0.5}, {2.0, 0.1, 1.0}, 0.0});
  r.scene.branches.push_back({"far", {x, -0.25, 1.6}, Eigen::Vector3d::UnitX(), 1.0, 0.05});
  StrobeOptions o;
  o.view = StrobeView::Front;
  o.instants = 4;
  const std::string path = outPath("front_crop.png");
  writeStrobe(r, o, path);
  const testing::PngPixels png(path);
  EXPECT_TRUE(png.ok());
  const Eigen::Vector2d wall = strobePixel(r, o, {x, -0.25, 0.8});
  const Eigen::Vector2d branch = strobePixel(r, o, {x, -0.25, 1.6});
  return {png.at(int(wall.x()), int(wall.y())), png.at(int(branch.x()), int(branch.y()))};
}

TEST_F(StrobePicture, FrontViewCropsWhatLiesFarAlongTheViewingDirection) {
  // Within kStrobeFrontBand of the robot along x: drawn (grey wall, brown branch).
  const auto [near_wall, near_branch] = frontViewAt(0.6);
  EXPECT_FALSE(near_wall.nearWhite(40));
  EXPECT_NEAR(near_wall.r, near_wall.b, 20);  // grey, not the robot's or the branch's colours
  EXPECT_GT(near_branch.r, near_branch.b + 40);
  // 6 m in front of it: left out, the sky shows.
  const auto [far_wall, far_branch] = frontViewAt(6.0);
  EXPECT_TRUE(far_wall.nearWhite(12));
  EXPECT_TRUE(far_branch.nearWhite(12));
  // In an SVG render the near wall is one more path; the far one is not in the file at all.
  world::Recording r = mloco::testing::syntheticApe();
  r.scene.boxes.push_back({"wall", world::RecordedBox::Kind::Wall, {9.0, -0.25, 0.5}, {0.3, 0.1, 1.0}, 0.0});
  StrobeOptions front;
  front.view = StrobeView::Front;
  const std::string svg_far = renderStrobe(r, front, ImageFormat::Svg);
  r.scene.boxes.back().center.x() = 1.2;
  const std::string svg_near = renderStrobe(r, front, ImageFormat::Svg);
  EXPECT_GT(svg_near.size(), svg_far.size());
}

TEST_F(StrobePicture, BadOutputNameAndViewAreUsageErrors) {
  EXPECT_THROW(writeStrobe(recording(), {}, outPath("x.jpg")), core::InputError);
  EXPECT_FALSE(fs::exists(outPath("x.jpg")));
  EXPECT_THROW(parseStrobeView("top"), core::InputError);
  EXPECT_EQ(parseStrobeView("front"), StrobeView::Front);
}

}  // namespace
}  // namespace mloco::apps
