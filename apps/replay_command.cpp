// `mloco replay FILE`: turns a recording into a browser replay (--html), a stroboscopic picture
// (--strobe) and plots (--plot with --series); without outputs it prints a summary of the recording.
#include <cstdio>
#include <iostream>

#include "apps/command.hpp"
#include "apps/plot.hpp"
#include "apps/replay_html.hpp"
#include "apps/strobe_picture.hpp"
#include "core/errors.hpp"
#include "core/output_file.hpp"
#include "world/recording.hpp"

namespace mloco::apps {
namespace {

struct ReplayOptions {
  std::string input;
  std::string html;
  std::string strobe;
  std::string view = "side";
  int frames = 10;
  std::string plot;
  std::vector<std::string> series;
};

void printSummary(const world::Recording& r, const std::string& path) {
  std::printf("%s: %s in %s, %zu frames at %.0f Hz, %.2f-%.2f s, %zu bodies, %zu markers\n", path.c_str(),
              r.robot_name.c_str(), r.world_name.c_str(), r.frames.size(), r.frame_rate, r.startTime(),
              r.endTime(), r.bodies.size(), r.marker_names.size());
  for (const auto& m : r.modes) std::printf("  mode %8.3f s  %s\n", m.time, m.mode.c_str());
  for (const auto& e : r.events)
    std::printf("  event %7.3f s  %-11s %s\n", e.time, world::eventKindName(e.kind), e.text.c_str());
}

int runReplay(const ReplayOptions& o) {
  // Check every output name before any work, so a typo fails fast and writes nothing.
  if (!o.strobe.empty()) imageFormatFor(o.strobe);
  if (!o.plot.empty()) imageFormatFor(o.plot);
  if (!o.plot.empty() && o.series.empty())
    throw core::InputError("", "--series", "--plot needs at least one --series", core::ExitCode::Usage);
  if (o.plot.empty() && !o.series.empty())
    throw core::InputError("", "--plot", "--series needs --plot OUT.png|OUT.svg", core::ExitCode::Usage);
  const StrobeView view = parseStrobeView(o.view);
  // Devices, directories, /proc files, unwritable places and the input itself are refused here.
  if (!o.html.empty()) core::checkOutputFile(o.html, {o.input}, "--html");
  if (!o.strobe.empty()) core::checkOutputFile(o.strobe, {o.input}, "--strobe");
  if (!o.plot.empty()) core::checkOutputFile(o.plot, {o.input}, "--plot");

  const world::Recording r = world::readRecording(o.input);
  std::vector<std::string> written;
  try {
    if (!o.html.empty()) {
      writeReplayHtml(r, o.html);
      written.push_back(o.html);
    }
    if (!o.strobe.empty()) {
      StrobeOptions so;
      so.view = view;
      so.instants = o.frames;
      writeStrobe(r, so, o.strobe);
      written.push_back(o.strobe);
    }
    if (!o.plot.empty()) {
      writePlot(recordingPlot(r, o.series), o.plot);
      written.push_back(o.plot);
    }
  } catch (const core::InputError& e) {
    // Problems of the recording's content name the recording; failed writes name their output.
    if (!e.file().empty()) throw;
    throw core::InputError(o.input, e.field(), e.reason(), e.code());
  }
  if (written.empty()) printSummary(r, o.input);
  for (const auto& w : written) std::printf("wrote %s\n", w.c_str());
  return 0;
}

}  // namespace

void addReplayCommand(CLI::App& app, CommandList& commands) {
  auto options = std::make_shared<ReplayOptions>();
  CLI::App* sub =
      app.add_subcommand("replay", "Look at a recording: browser replay, stroboscopic picture, plots");
  sub->add_option("file", options->input, "recording written by --record (docs/recording-format.md)")
      ->required();
  sub->add_option("--html", options->html, "write a self-contained HTML replay (opens offline)");
  sub->add_option("--strobe", options->strobe, "write a stroboscopic picture (.png or .svg)");
  sub->add_option("--view", options->view, "strobe view: side (x-z) or front (y-z)")->capture_default_str();
  sub->add_option("--frames", options->frames, "number of instants in the strobe picture")
      ->capture_default_str()
      ->check(CLI::Range(1, 200));
  sub->add_option("--plot", options->plot, "write a plot (.png or .svg) of the --series");
  sub->add_option("--series", options->series,
                  "what to plot (repeatable): marker:NAME:yz (path in a plane xy/xz/yz), body:NAME:z "
                  "(coordinate over time), angle:BODY_A:BODY_B (angle between two bodies over time)");
  commands.push_back({sub, [options] { return runReplay(*options); }});
}

}  // namespace mloco::apps
