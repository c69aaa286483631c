#pragma once
// The browser replay: ONE self-contained HTML page (the three.js viewer bundled from viewer/ at build
// time, and the recording as inline JSON with a base64 float32 frame block) that opens from disk with
// no network. Data layout: docs/recording-format.md, section "HTML replay".
#include <nlohmann/json.hpp>
#include <string>

#include "world/recording.hpp"

namespace mloco::apps {

/// The document the viewer reads: names, scene, bodies and shapes, marker names, frame times, events,
/// modes, and "frames": base64 of float32 little-endian values, per frame and body px py pz qx qy qz qw,
/// then per marker x y z.
nlohmann::json replayData(const world::Recording& recording);

/// The whole page.
std::string replayHtml(const world::Recording& recording);

/// Writes the page atomically to `path`.
void writeReplayHtml(const world::Recording& recording, const std::string& path);

/// Standard base64 (RFC 4648, with padding).
std::string base64Encode(const std::string& bytes);

}  // namespace mloco::apps
