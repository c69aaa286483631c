#include "apps/replay_html.hpp"

#include <cstring>

#include "core/errors.hpp"
#include "core/output_file.hpp"
#include "embedded_replay_viewer_js.hpp"

namespace mloco::apps {
namespace {

using nlohmann::json;

json vec(const Eigen::Vector3d& v) {
  return json::array({v.x(), v.y(), v.z()});
}
json vec(const Eigen::Vector2d& v) {
  return json::array({v.x(), v.y()});
}

const char* shapeKind(world::RecordedShape::Kind k) {
  switch (k) {
    case world::RecordedShape::Kind::Box:
      return "box";
    case world::RecordedShape::Kind::Cylinder:
      return "cylinder";
    case world::RecordedShape::Kind::Sphere:
      return "sphere";
  }
  return "box";
}

const char* boxKind(world::RecordedBox::Kind k) {
  switch (k) {
    case world::RecordedBox::Kind::Patch:
      return "patch";
    case world::RecordedBox::Kind::Wall:
      return "wall";
    case world::RecordedBox::Kind::Land:
      return "land";
    case world::RecordedBox::Kind::Ramp:
      return "ramp";
  }
  return "patch";
}

void appendFloat(std::string& out, double v) {
  const float f = static_cast<float>(v);
  std::uint32_t bits;
  std::memcpy(&bits, &f, 4);
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((bits >> (8 * i)) & 0xFFu));
}

// Inside <script>, the text must not close the element early.
std::string scriptSafe(std::string text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '<' && i + 1 < text.size() && (text[i + 1] == '/' || text[i + 1] == '!')) {
      out += "\\u003c";
      continue;
    }
    out.push_back(text[i]);
  }
  return out;
}

std::string htmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else
      out.push_back(c);
  }
  return out;
}

}  // namespace

std::string base64Encode(const std::string& bytes) {
  static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const std::uint32_t n = (std::uint32_t(static_cast<unsigned char>(bytes[i])) << 16) |
                            (std::uint32_t(static_cast<unsigned char>(bytes[i + 1])) << 8) |
                            std::uint32_t(static_cast<unsigned char>(bytes[i + 2]));
    out += alphabet[(n >> 18) & 63], out += alphabet[(n >> 12) & 63], out += alphabet[(n >> 6) & 63],
        out += alphabet[n & 63];
  }
  if (i < bytes.size()) {
    std::uint32_t n = std::uint32_t(static_cast<unsigned char>(bytes[i])) << 16;
    if (i + 1 < bytes.size()) n |= std::uint32_t(static_cast<unsigned char>(bytes[i + 1])) << 8;
    out += alphabet[(n >> 18) & 63], out += alphabet[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? alphabet[(n >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

json replayData(const world::Recording& r) {
  json scene;
  scene["ground"] = {{"enabled", r.scene.ground_enabled}, {"height", r.scene.ground_height}};
  scene["boxes"] = json::array();
  for (const auto& b : r.scene.boxes)
    scene["boxes"].push_back({{"name", b.name},
                              {"kind", boxKind(b.kind)},
                              {"center", vec(b.center)},
                              {"size", vec(b.size)},
                              {"yaw", b.yaw},
                              {"pitch", b.pitch}});
  scene["water"] = json::array();
  for (const auto& w : r.scene.water)
    scene["water"].push_back({{"name", w.name},
                              {"kind", w.kind == world::WaterSpec::Kind::Water ? "water" : "gap"},
                              {"min", vec(w.area.min)},
                              {"max", vec(w.area.max)},
                              {"depth", w.depth}});
  scene["heightfields"] = json::array();
  for (const auto& h : r.scene.heightfields)
    scene["heightfields"].push_back({{"name", h.name},
                                     {"nx", h.nx},
                                     {"ny", h.ny},
                                     {"cell", h.cell},
                                     {"origin", vec(h.origin)},
                                     {"heights", h.heights}});
  scene["branches"] = json::array();
  for (const auto& b : r.scene.branches)
    scene["branches"].push_back({{"name", b.name},
                                 {"center", vec(b.center)},
                                 {"direction", vec(b.direction)},
                                 {"length", b.length},
                                 {"radius", b.radius}});
  json bodies = json::array();
  for (const auto& b : r.bodies) {
    json shapes = json::array();
    for (const auto& s : b.shapes) {
      const auto& q = s.X_BS.orientation;
      shapes.push_back({{"kind", shapeKind(s.kind)},
                        {"size", vec(s.size)},
                        {"position", vec(s.X_BS.position)},
                        {"quaternion", json::array({q.x(), q.y(), q.z(), q.w()})},
                        {"colour", json::array({s.colour.r, s.colour.g, s.colour.b})}});
    }
    bodies.push_back({{"name", b.name}, {"shapes", shapes}});
  }
  json times = json::array();
  std::string values;
  values.reserve(r.frames.size() * (r.bodies.size() * 28 + r.marker_names.size() * 12));
  for (const auto& f : r.frames) {
    times.push_back(f.time);
    for (const auto& p : f.bodies) {
      for (int k = 0; k < 3; ++k) appendFloat(values, p.position[k]);
      const auto& q = p.orientation;
      appendFloat(values, q.x()), appendFloat(values, q.y()), appendFloat(values, q.z()),
          appendFloat(values, q.w());
    }
    for (const auto& m : f.markers)
      for (int k = 0; k < 3; ++k) appendFloat(values, m[k]);
  }
  json events = json::array();
  for (const auto& e : r.events)
    events.push_back({{"time", e.time}, {"kind", world::eventKindName(e.kind)}, {"text", e.text}});
  json modes = json::array();
  for (const auto& m : r.modes) modes.push_back({{"time", m.time}, {"mode", m.mode}});
  return {{"format", "mloco-replay"},
          {"version", 1},
          {"robot", r.robot_name},
          {"world", r.world_name},
          {"frameRate", r.frame_rate},
          {"scene", scene},
          {"bodies", bodies},
          {"markers", r.marker_names},
          {"times", times},
          {"frames", base64Encode(values)},
          {"events", events},
          {"modes", modes}};
}

std::string replayHtml(const world::Recording& r) {
  if (r.frames.empty()) throw core::InputError("", "frames", "the recording has no frames to replay");
  const std::string viewer(embedded::replay_viewer_js, embedded::replay_viewer_js_size);
  if (viewer.find("</script") != std::string::npos)
    throw core::Error(core::ExitCode::Internal, "the embedded viewer script contains \"</script\"");
  const std::string data = replayData(r).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string html;
  html.reserve(viewer.size() + data.size() + 1024);
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  html +=
      "<title>mloco replay: " + htmlEscape(r.robot_name) + " in " + htmlEscape(r.world_name) + "</title>\n";
  html += "</head>\n<body>\n<script type=\"application/json\" id=\"mloco-data\">";
  html += scriptSafe(data);
  html += "</script>\n<script>\n";
  html += viewer;
  html += "\n</script>\n</body>\n</html>\n";
  return html;
}

void writeReplayHtml(const world::Recording& r, const std::string& path) {
  core::writeOutputFile(path, replayHtml(r));
}

}  // namespace mloco::apps
