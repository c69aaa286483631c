#include "apps/plot.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/errors.hpp"
#include "tests/apps/png_pixels.hpp"
#include "tests/browser/synthetic_recording.hpp"

namespace mloco::apps {
namespace {

namespace fs = std::filesystem;

std::string outPath(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "mloco_plot_test";
  fs::create_directories(dir);
  return (dir / name).string();
}

TEST(Plot, NiceTicksAreRoundNumbers) {
  const auto t = niceTicks(0.0, 1.0, 5);
  ASSERT_EQ(t.size(), 6u);
  EXPECT_NEAR(t[1], 0.2, 1e-12);
  const auto u = niceTicks(-3.7, 12.1, 6);
  // 15.8 / 6 = 2.6 per tick rounds up to 5.
  EXPECT_NEAR(u.front(), 0.0, 1e-12);
  EXPECT_NEAR(u[1] - u[0], 5.0, 1e-12);
  EXPECT_EQ(u.size(), 3u);
  EXPECT_TRUE(niceTicks(1.0, 1.0).empty());
}

TEST(Plot, ImageFormatFollowsTheExtension) {
  EXPECT_EQ(imageFormatFor("a/b.PNG"), ImageFormat::Png);
  EXPECT_EQ(imageFormatFor("b.svg"), ImageFormat::Svg);
  EXPECT_THROW(imageFormatFor("b.pdf"), core::InputError);
}

TEST(Plot, DrawsTheSeriesWhereItsDataAre) {
  PlotSpec spec;
  spec.title = "test";
  spec.x_label = "time [s]";
  spec.y_label = "height [m]";
  spec.x_range = Range{0, 1};
  spec.y_range = Range{0, 1};
  Series line;
  line.label = "half";
  line.colour = Rgb{1.0, 0.0, 0.0};
  line.line_width = 3;
  line.points = {{0.0, 0.5}, {1.0, 0.5}};
  spec.series.push_back(line);
  const std::string path = outPath("line.png");
  writePlot(spec, path);
  const testing::PngPixels png(path);
  ASSERT_TRUE(png.ok());
  ASSERT_EQ(png.width(), 900);
  // Axes box: left 80, top 44, width 796, height 494 (plot.cpp layout); y = 0.5 is its middle row.
  const int y = 44 + 247;
  int red = 0, red_elsewhere = 0;
  for (int x = 100; x < 600; ++x) {
    const auto p = png.at(x, y);
    if (p.r > 200 && p.g < 60 && p.b < 60) ++red;
    const auto q = png.at(x, y + 100);
    if (q.r > 200 && q.g < 60 && q.b < 60) ++red_elsewhere;
  }
  EXPECT_GT(red, 490);
  EXPECT_EQ(red_elsewhere, 0);
  // The legend swatch (top right of the box) is red too.
  int legend_red = 0;
  for (int yy = 50; yy < 90; ++yy)
    for (int x = 600; x < 870; ++x) {
      const auto p = png.at(x, yy);
      if (p.r > 200 && p.g < 60 && p.b < 60) ++legend_red;
    }
  EXPECT_GT(legend_red, 30);
  EXPECT_NE(renderPlot(spec, ImageFormat::Svg).find("<svg"), std::string::npos);
}

TEST(Plot, EmptyPlotIsAnErrorNamingTheOutput) {
  PlotSpec spec;
  try {
    writePlot(spec, outPath("empty.png"));
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.file(), outPath("empty.png"));
  }
  EXPECT_FALSE(fs::exists(outPath("empty.png")));
}

TEST(Plot, RecordingPathsAndTimeSeries) {
  const world::Recording r = mloco::testing::syntheticApe();
  const PlotSpec path = recordingPlot(r, {"marker:com:yz", "body:trunk:yz"});
  ASSERT_EQ(path.series.size(), 2u);
  EXPECT_EQ(path.series[0].points.size(), r.frames.size());
  EXPECT_EQ(path.x_label, "y [m]");
  EXPECT_EQ(path.y_label, "z [m]");
  EXPECT_TRUE(path.equal_aspect);
  EXPECT_NEAR(path.series[0].points[0].y(), r.frames[0].markers[1].z(), 1e-12);

  const PlotSpec series = recordingPlot(r, {"body:trunk:z", "marker:grip:x"});
  EXPECT_EQ(series.x_label, "time [s]");
  EXPECT_EQ(series.y_label, "position [m]");
  EXPECT_NEAR(series.series[1].points.back().x(), r.endTime(), 1e-12);
  ASSERT_EQ(series.x_marks.size(), 3u);  // grasp, release, fall
  EXPECT_EQ(series.x_marks[1].label, "right_hand releases b1");

  // The synthetic robot is rigid: the "joint angle" between two of its bodies stays zero.
  const PlotSpec angle = recordingPlot(r, {"angle:trunk:head"});
  EXPECT_EQ(angle.y_label, "angle [rad]");
  for (const auto& p : angle.series[0].points) EXPECT_NEAR(p.y(), 0.0, 1e-6);
}

TEST(Plot, BadRecordingSeriesAreNamed) {
  const world::Recording r = mloco::testing::syntheticApe();
  const auto message = [&](const std::vector<std::string>& s) -> std::string {
    try {
      recordingPlot(r, s);
    } catch (const core::InputError& e) {
      EXPECT_EQ(e.field(), "--series");
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message({"marker:nose:yz"}).find("no marker named nose"), std::string::npos);
  EXPECT_NE(message({"marker:com"}).find("three parts"), std::string::npos);
  EXPECT_NE(message({"marker:com:yz", "body:trunk:z"}).find("cannot share a plot"), std::string::npos);
  EXPECT_NE(message({"body:trunk:w"}).find("last part"), std::string::npos);
  EXPECT_NE(message({}).find("at least one"), std::string::npos);
}

}  // namespace
}  // namespace mloco::apps
