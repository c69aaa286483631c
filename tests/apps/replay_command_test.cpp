#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "apps/command.hpp"
#include "core/errors.hpp"
#include "tests/apps/png_pixels.hpp"
#include "tests/browser/synthetic_recording.hpp"

namespace mloco::apps {
namespace {

namespace fs = std::filesystem;

fs::path dir() {
  const fs::path d = fs::temp_directory_path() / "mloco_replay_command_test";
  fs::create_directories(d);
  return d;
}

// Parses `args` (after "mloco") and runs the replay command.
int runReplay(std::vector<std::string> args) {
  CLI::App app;
  CommandList commands;
  addReplayCommand(app, commands);
  args.insert(args.begin(), "replay");
  std::reverse(args.begin(), args.end());  // CLI11 parses a reversed vector
  app.parse(args);
  return commands.at(0).run();
}

TEST(ReplayCommand, WritesHtmlStrobeAndPlot) {
  const std::string in = (dir() / "ape.bin").string();
  world::writeRecording(mloco::testing::syntheticApe(), in);
  const std::string html = (dir() / "ape.html").string(), strobe = (dir() / "ape.png").string(),
                    plot = (dir() / "ape_yz.svg").string();
  for (const auto& p : {html, strobe, plot}) fs::remove(p);
  EXPECT_EQ(runReplay({in, "--html", html, "--strobe", strobe, "--frames", "6", "--plot", plot, "--series",
                       "marker:com:yz", "--series", "marker:left_foot:yz"}),
            0);
  EXPECT_GT(fs::file_size(html), 200000u);
  const testing::PngPixels png(strobe);
  ASSERT_TRUE(png.ok());
  EXPECT_GT(png.width(), 0);
  std::ifstream svg(plot);
  const std::string text((std::istreambuf_iterator<char>(svg)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("<svg"), std::string::npos);
}

TEST(ReplayCommand, CorruptRecordingNamesTheFileAndWritesNothing) {
  const std::string good = (dir() / "good.bin").string();
  world::writeRecording(mloco::testing::syntheticApe(), good);
  std::ifstream in(good, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string bad = (dir() / "truncated.bin").string();
  std::ofstream(bad, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  const std::string html = (dir() / "never.html").string();
  fs::remove(html);
  try {
    runReplay({bad, "--html", html});
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.file(), bad);
    EXPECT_EQ(e.code(), core::ExitCode::BadInput);
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(html));
  EXPECT_FALSE(fs::exists(html + ".tmp"));
}

TEST(ReplayCommand, UsageErrorsComeBeforeReading) {
  const std::string missing = (dir() / "missing.bin").string();
  EXPECT_THROW(runReplay({missing, "--strobe", "out.gif"}), core::InputError);
  EXPECT_THROW(runReplay({missing, "--plot", (dir() / "p.png").string()}), core::InputError);
  EXPECT_THROW(runReplay({missing, "--view", "top", "--strobe", "x.png"}), core::InputError);
  try {
    runReplay({missing});
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.code(), core::ExitCode::MissingFile);
  }
}

TEST(ReplayCommand, ContentProblemsNameTheRecording) {
  const std::string in = (dir() / "plotme.bin").string();
  world::writeRecording(mloco::testing::syntheticApe(), in);
  try {
    runReplay({in, "--plot", (dir() / "p.png").string(), "--series", "marker:nose:yz"});
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.file(), in);
    EXPECT_EQ(e.field(), "--series");
  }
}

}  // namespace
}  // namespace mloco::apps
