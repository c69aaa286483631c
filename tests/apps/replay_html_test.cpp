#include "apps/replay_html.hpp"

#include <gtest/gtest.h>

#include "core/errors.hpp"
#include "tests/browser/synthetic_recording.hpp"

namespace mloco::apps {
namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

std::string embeddedJson(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"mloco-data\">";
  const std::size_t a = html.find(open);
  const std::size_t b = html.find("</script>", a);
  EXPECT_NE(a, std::string::npos);
  return html.substr(a + open.size(), b - a - open.size());
}

TEST(ReplayHtml, Base64MatchesTheStandardVectors) {
  EXPECT_EQ(base64Encode(""), "");
  EXPECT_EQ(base64Encode("f"), "Zg==");
  EXPECT_EQ(base64Encode("fo"), "Zm8=");
  EXPECT_EQ(base64Encode("foo"), "Zm9v");
  EXPECT_EQ(base64Encode("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64Encode(std::string("\xff\x00\x10", 3)), "/wAQ");
}

TEST(ReplayHtml, OnePageWithViewerAndDataAndNothingFetched) {
  const world::Recording r = mloco::testing::syntheticApe();
  const std::string html = replayHtml(r);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_EQ(count(html, "<script"), 2u);
  EXPECT_EQ(count(html, "</script>"), 2u);
  EXPECT_EQ(count(html, "<script src"), 0u);
  EXPECT_EQ(count(html, "<link"), 0u);
  EXPECT_NE(html.find("mlocoReplay"), std::string::npos);  // the bundled viewer is inline
  EXPECT_GT(html.size(), 200000u);                         // three.js is in it

  const auto data = nlohmann::json::parse(embeddedJson(html));
  EXPECT_EQ(data["format"], "mloco-replay");
  EXPECT_EQ(data["times"].size(), r.frames.size());
  EXPECT_EQ(data["bodies"].size(), r.bodies.size());
  EXPECT_EQ(data["bodies"][1]["shapes"][0]["kind"], "cylinder");
  const std::size_t values = r.frames.size() * (r.bodies.size() * 7 + r.marker_names.size() * 3);
  EXPECT_EQ(data["frames"].get<std::string>().size(), (values * 4 + 2) / 3 * 4);
  ASSERT_EQ(data["events"].size(), r.events.size());
  EXPECT_EQ(data["events"][1]["kind"], "release");
  EXPECT_EQ(data["events"][1]["text"], "right_hand releases b1");
  EXPECT_EQ(data["modes"][1]["mode"], "falling");
  EXPECT_EQ(data["scene"]["branches"][0]["name"], "b1");
  EXPECT_EQ(data["scene"]["heightfields"][0]["heights"].size(), 30u);
}

TEST(ReplayHtml, NamesCannotBreakOutOfTheScript) {
  world::Recording r = mloco::testing::syntheticApe();
  r.robot_name = "</script><script>alert(1)</script>";
  r.events[0].text = "<!-- sneaky";
  const std::string html = replayHtml(r);
  EXPECT_EQ(count(html, "</script>"), 2u);
  EXPECT_EQ(count(html, "<!--"), 0u);
  const auto data = nlohmann::json::parse(embeddedJson(html));
  EXPECT_EQ(data["robot"], r.robot_name);
  EXPECT_EQ(data["events"][0]["text"], "<!-- sneaky");
}

TEST(ReplayHtml, RecordingWithoutFramesIsAnError) {
  EXPECT_THROW(replayHtml(world::Recording{}), core::InputError);
}

}  // namespace
}  // namespace mloco::apps
