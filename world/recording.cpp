#include "world/recording.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "core/errors.hpp"
#include "core/input_file.hpp"
#include "core/limits.hpp"
#include "core/output_file.hpp"
#include "core/utf8.hpp"
#include "world/ramp_geometry.hpp"

namespace mloco::world {
namespace {

using core::InputError;

constexpr char kMagic[8] = {'M', 'L', 'O', 'C', 'O', 'R', 'E', 'C'};
constexpr std::uint32_t kVersion = 2;  // written; version 1 (boxes without pitch) is still read
constexpr std::uint32_t kOldestVersion = 1;
constexpr std::size_t kMaxString = 65535;
constexpr double kMaxMagnitude = 1e6;  // [m], [s], [rad]: bound of every stored coordinate, size, time

std::string number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", v);
  return buffer;
}

// Sections in file order: tag and the name used in error messages.
struct SectionName {
  char tag[5];
  const char* name;
};
constexpr std::array<SectionName, 7> kSections{{{"HEAD", "header"},
                                                {"SCEN", "scene"},
                                                {"BODY", "bodies"},
                                                {"MARK", "markers"},
                                                {"FRAM", "frames"},
                                                {"EVNT", "events"},
                                                {"MODE", "modes"}}};
enum Section { Head, Scene, Bodies, Markers, Frames, Events, Modes };

// Bytes of one frame in the FRAM section: time, 7 float32 per body, 3 float32 per marker.
std::size_t frameBytes(std::size_t bodies, std::size_t markers) {
  return 8 + 28 * bodies + 12 * markers;
}

std::uint32_t crc32(const std::string& data) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t crc = 0xFFFFFFFFu;
  for (unsigned char byte : data) crc = table[(crc ^ byte) & 0xFFu] ^ (crc >> 8);
  return crc ^ 0xFFFFFFFFu;
}

std::string hex(std::uint32_t v) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "0x%08x", v);
  return buffer;
}

// ---- little-endian writer ------------------------------------------------------------------------
class Writer {
 public:
  void u8(std::uint8_t v) { out_.push_back(static_cast<char>(v)); }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out_.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
  }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) out_.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
  }
  void f32(double v) {
    const float f = static_cast<float>(v);
    std::uint32_t bits;
    std::memcpy(&bits, &f, 4);
    u32(bits);
  }
  void f64(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, 8);
    u64(bits);
  }
  void vec3(const Eigen::Vector3d& v) { f64(v.x()), f64(v.y()), f64(v.z()); }
  void str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    out_ += s;
  }
  void count(std::size_t n) { u32(static_cast<std::uint32_t>(n)); }
  void raw(const std::string& s) { out_ += s; }
  const std::string& bytes() const { return out_; }

 private:
  std::string out_;
};

// ---- bounds-checked little-endian reader ---------------------------------------------------------
class Reader {
 public:
  Reader(const std::string& data, std::string source, std::string field)
      : data_(data), source_(std::move(source)), field_(std::move(field)) {}

  [[noreturn]] void fail(const std::string& reason) const { throw InputError(source_, field_, reason); }
  std::size_t remaining() const { return data_.size() - pos_; }
  std::size_t position() const { return pos_; }
  void need(std::size_t n, const std::string& what) const {
    if (remaining() < n)
      fail("truncated: " + what + " needs " + std::to_string(n) + " bytes at offset " + std::to_string(pos_) +
           ", only " + std::to_string(remaining()) + " left");
  }
  std::uint8_t u8(const std::string& what) {
    need(1, what);
    return static_cast<unsigned char>(data_[pos_++]);
  }
  std::uint32_t u32(const std::string& what) {
    need(4, what);
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= std::uint32_t(static_cast<unsigned char>(data_[pos_ + i])) << (8 * i);
    pos_ += 4;
    return v;
  }
  std::uint64_t u64(const std::string& what) {
    need(8, what);
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= std::uint64_t(static_cast<unsigned char>(data_[pos_ + i])) << (8 * i);
    pos_ += 8;
    return v;
  }
  float f32(const std::string& what) {
    const std::uint32_t bits = u32(what);
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
  }
  double f64(const std::string& what) {
    const std::uint64_t bits = u64(what);
    double d;
    std::memcpy(&d, &bits, 8);
    return d;
  }
  Eigen::Vector3d vec3(const std::string& what) {
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = f64(what);
    return v;
  }
  std::string str(const std::string& what) {
    const std::uint32_t n = u32(what + " length");
    if (n > kMaxString)
      fail(what + ": string length " + std::to_string(n) + " exceeds " + std::to_string(kMaxString));
    need(n, what);
    std::string s = data_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  /// A count of elements each taking at least `min_bytes`: rejects counts the data cannot hold
  /// before anything is allocated.
  std::size_t count(const std::string& what, std::size_t min_bytes) {
    const std::uint32_t n = u32(what + " count");
    if (min_bytes > 0 && n > remaining() / min_bytes)
      fail("truncated or corrupt: " + what + " count " + std::to_string(n) + " needs at least " +
           std::to_string(std::uint64_t(n) * min_bytes) + " bytes, only " + std::to_string(remaining()) +
           " left");
    return n;
  }
  void expectEnd() const {
    if (remaining() != 0) fail(std::to_string(remaining()) + " unexpected bytes at the end of the section");
  }

 private:
  const std::string& data_;
  std::string source_;
  std::string field_;
  std::size_t pos_ = 0;
};

std::string indexed(const std::string& name, std::size_t i) {
  return name + "[" + std::to_string(i) + "]";
}

template <typename E>
E enumValue(std::uint8_t v, std::uint8_t max, Reader& reader, const std::string& what) {
  if (v > max) reader.fail(what + ": unknown value " + std::to_string(v));
  return static_cast<E>(v);
}

// ---- validation ----------------------------------------------------------------------------------
class Checker {
 public:
  explicit Checker(const std::string& source) : source_(source) {}
  [[noreturn]] void fail(const std::string& field, const std::string& reason) const {
    throw InputError(source_, field, reason);
  }
  // Coordinates [m], sizes [m], times [s] and angles [rad] must be finite and at most kMaxMagnitude
  // in absolute value (docs/recording-format.md), so that pictures and the viewer get sane numbers.
  void finite(double v, const std::string& field) const {
    if (!std::isfinite(v)) fail(field, "not a finite number");
    if (std::abs(v) > kMaxMagnitude)
      fail(field, "magnitude " + number(v) + " exceeds " + number(kMaxMagnitude));
  }
  void finite(const Eigen::Vector3d& v, const std::string& field) const {
    if (!v.allFinite()) fail(field, "not a finite vector");
    if (v.cwiseAbs().maxCoeff() > kMaxMagnitude)
      fail(field, "a component's magnitude exceeds " + number(kMaxMagnitude));
  }
  void positive(double v, const std::string& field) const {
    if (!std::isfinite(v) || v <= 0.0) fail(field, "must be a positive number, is " + number(v));
    if (v > kMaxMagnitude) fail(field, "magnitude " + number(v) + " exceeds " + number(kMaxMagnitude));
  }
  void name(const std::string& s, const std::string& field) const {
    if (s.size() > kMaxString) fail(field, "longer than " + std::to_string(kMaxString) + " bytes");
    const std::size_t bad = core::invalidUtf8Offset(s);
    if (bad != std::string::npos)
      fail(field, "is not valid UTF-8 text (bad byte at offset " + std::to_string(bad) + ")");
  }
  void unit(const Eigen::Quaterniond& q, const std::string& field) const {
    if (!q.coeffs().allFinite()) fail(field, "not a finite quaternion");
    if (std::abs(q.norm() - 1.0) > 1e-3)
      fail(field, "not a unit quaternion (norm " + std::to_string(q.norm()) + ")");
  }

 private:
  const std::string& source_;
};

void checkScene(const RecordedScene& scene, const Checker& c) {
  c.finite(scene.ground_height, "scene.ground_height");
  for (std::size_t i = 0; i < scene.boxes.size(); ++i) {
    const auto& b = scene.boxes[i];
    const std::string f = indexed("scene.boxes", i);
    c.name(b.name, f + ".name");
    c.finite(b.center, f + ".center");
    for (int k = 0; k < 3; ++k) c.positive(b.size[k], f + ".size");
    c.finite(b.yaw, f + ".yaw");
    c.finite(b.pitch, f + ".pitch");
  }
  for (std::size_t i = 0; i < scene.water.size(); ++i) {
    const auto& w = scene.water[i];
    const std::string f = indexed("scene.water", i);
    c.name(w.name, f + ".name");
    if (!w.area.min.allFinite() || !w.area.max.allFinite() || w.area.max.x() < w.area.min.x() ||
        w.area.max.y() < w.area.min.y() || w.area.min.cwiseAbs().maxCoeff() > kMaxMagnitude ||
        w.area.max.cwiseAbs().maxCoeff() > kMaxMagnitude)
      c.fail(f + ".area", "not a finite rectangle with min <= max");
    c.finite(w.depth, f + ".depth");
  }
  for (std::size_t i = 0; i < scene.heightfields.size(); ++i) {
    const auto& h = scene.heightfields[i];
    const std::string f = indexed("scene.heightfields", i);
    c.name(h.name, f + ".name");
    if (h.nx < 2 || h.ny < 2)
      c.fail(f, "needs at least 2 x 2 samples, has " + std::to_string(h.nx) + " x " + std::to_string(h.ny));
    if (h.heights.size() != std::size_t(h.nx) * std::size_t(h.ny))
      c.fail(f + ".heights", "has " + std::to_string(h.heights.size()) + " values, expected nx * ny = " +
                                 std::to_string(std::size_t(h.nx) * std::size_t(h.ny)));
    c.positive(h.cell, f + ".cell");
    if (!h.origin.allFinite() || h.origin.cwiseAbs().maxCoeff() > kMaxMagnitude)
      c.fail(f + ".origin", "not finite or beyond " + number(kMaxMagnitude));
    for (float v : h.heights)
      if (!std::isfinite(v) || std::abs(v) > kMaxMagnitude)
        c.fail(f + ".heights", "holds a non-finite or absurd height");
  }
  for (std::size_t i = 0; i < scene.branches.size(); ++i) {
    const auto& b = scene.branches[i];
    const std::string f = indexed("scene.branches", i);
    c.name(b.name, f + ".name");
    c.finite(b.center, f + ".center");
    c.finite(b.direction, f + ".direction");
    if (std::abs(b.direction.norm() - 1.0) > 1e-3) c.fail(f + ".direction", "not a unit vector");
    c.positive(b.length, f + ".length");
    c.positive(b.radius, f + ".radius");
  }
}

void checkBodies(const std::vector<RecordedBody>& bodies, const Checker& c) {
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const std::string f = indexed("bodies", i);
    c.name(bodies[i].name, f + ".name");
    for (std::size_t k = 0; k < bodies[i].shapes.size(); ++k) {
      const auto& s = bodies[i].shapes[k];
      const std::string g = f + "." + indexed("shapes", k);
      const int used = s.kind == RecordedShape::Kind::Box        ? 3
                       : s.kind == RecordedShape::Kind::Cylinder ? 2
                                                                 : 1;
      for (int d = 0; d < used; ++d) c.positive(s.size[d], g + ".size");
      c.finite(s.size, g + ".size");
      c.finite(s.X_BS.position, g + ".X_BS.position");
      c.unit(s.X_BS.orientation, g + ".X_BS.orientation");
      for (float v : {s.colour.r, s.colour.g, s.colour.b})
        if (!(v >= 0.0f && v <= 1.0f)) c.fail(g + ".colour", "components must lie in [0, 1]");
    }
  }
}

void checkFrames(const Recording& r, const Checker& c) {
  for (std::size_t i = 0; i < r.frames.size(); ++i) {
    const auto& fr = r.frames[i];
    const std::string f = indexed("frames", i);
    c.finite(fr.time, f + ".time");
    if (i > 0 && !(fr.time > r.frames[i - 1].time))
      c.fail(f + ".time", "times must increase strictly (" + std::to_string(fr.time) + " after " +
                              std::to_string(r.frames[i - 1].time) + ")");
    if (fr.bodies.size() != r.bodies.size())
      c.fail(f + ".bodies", "has " + std::to_string(fr.bodies.size()) + " poses for " +
                                std::to_string(r.bodies.size()) + " bodies");
    if (fr.markers.size() != r.marker_names.size())
      c.fail(f + ".markers", "has " + std::to_string(fr.markers.size()) + " positions for " +
                                 std::to_string(r.marker_names.size()) + " markers");
    for (std::size_t b = 0; b < fr.bodies.size(); ++b) {
      c.finite(fr.bodies[b].position, f + "." + indexed("bodies", b) + ".position");
      c.unit(fr.bodies[b].orientation, f + "." + indexed("bodies", b) + ".orientation");
    }
    for (std::size_t m = 0; m < fr.markers.size(); ++m)
      c.finite(fr.markers[m], f + "." + indexed("markers", m));
  }
}

template <typename T>
void checkTimeline(const std::vector<T>& entries, const std::string& name, const Checker& c) {
  for (std::size_t i = 0; i < entries.size(); ++i) {
    c.finite(entries[i].time, indexed(name, i) + ".time");
    if (i > 0 && entries[i].time < entries[i - 1].time)
      c.fail(indexed(name, i) + ".time", "times must not decrease");
  }
}

// ---- encoding ------------------------------------------------------------------------------------
std::string encodeSection(int section, const Recording& r) {
  Writer w;
  switch (section) {
    case Head:
      w.f64(r.frame_rate);
      w.str(r.robot_name);
      w.str(r.world_name);
      break;
    case Scene: {
      const auto& s = r.scene;
      w.u8(s.ground_enabled ? 1 : 0);
      w.f64(s.ground_height);
      w.count(s.boxes.size());
      for (const auto& b : s.boxes) {
        w.str(b.name);
        w.u8(static_cast<std::uint8_t>(b.kind));
        w.vec3(b.center);
        w.vec3(b.size);
        w.f64(b.yaw);
        w.f64(b.pitch);
      }
      w.count(s.water.size());
      for (const auto& x : s.water) {
        w.str(x.name);
        w.u8(x.kind == WaterSpec::Kind::Water ? 0 : 1);
        w.f64(x.area.min.x()), w.f64(x.area.min.y()), w.f64(x.area.max.x()), w.f64(x.area.max.y());
        w.f64(x.depth);
      }
      w.count(s.heightfields.size());
      for (const auto& h : s.heightfields) {
        w.str(h.name);
        w.u32(static_cast<std::uint32_t>(h.nx));
        w.u32(static_cast<std::uint32_t>(h.ny));
        w.f64(h.cell);
        w.f64(h.origin.x()), w.f64(h.origin.y());
        for (float v : h.heights) w.f32(v);
      }
      w.count(s.branches.size());
      for (const auto& b : s.branches) {
        w.str(b.name);
        w.vec3(b.center);
        w.vec3(b.direction);
        w.f64(b.length);
        w.f64(b.radius);
      }
      break;
    }
    case Bodies:
      w.count(r.bodies.size());
      for (const auto& b : r.bodies) {
        w.str(b.name);
        w.count(b.shapes.size());
        for (const auto& s : b.shapes) {
          w.u8(static_cast<std::uint8_t>(s.kind));
          w.vec3(s.size);
          w.vec3(s.X_BS.position);
          const auto& q = s.X_BS.orientation;
          w.f64(q.w()), w.f64(q.x()), w.f64(q.y()), w.f64(q.z());
          w.f32(s.colour.r), w.f32(s.colour.g), w.f32(s.colour.b);
        }
      }
      break;
    case Markers:
      w.count(r.marker_names.size());
      for (const auto& m : r.marker_names) w.str(m);
      break;
    case Frames:
      w.count(r.bodies.size());
      w.count(r.marker_names.size());
      w.count(r.frames.size());
      for (const auto& f : r.frames) {
        w.f64(f.time);
        for (const auto& p : f.bodies) {
          w.f32(p.position.x()), w.f32(p.position.y()), w.f32(p.position.z());
          const auto& q = p.orientation;
          w.f32(q.w()), w.f32(q.x()), w.f32(q.y()), w.f32(q.z());
        }
        for (const auto& m : f.markers) w.f32(m.x()), w.f32(m.y()), w.f32(m.z());
      }
      break;
    case Events:
      w.count(r.events.size());
      for (const auto& e : r.events) {
        w.f64(e.time);
        w.u8(static_cast<std::uint8_t>(e.kind));
        w.str(e.text);
      }
      break;
    case Modes:
      w.count(r.modes.size());
      for (const auto& m : r.modes) {
        w.f64(m.time);
        w.str(m.mode);
      }
      break;
  }
  return w.bytes();
}

// ---- decoding ------------------------------------------------------------------------------------
void decodeSection(int section, Reader& in, Recording& r, std::uint32_t version) {
  switch (section) {
    case Head:
      r.frame_rate = in.f64("frame_rate");
      r.robot_name = in.str("robot_name");
      r.world_name = in.str("world_name");
      break;
    case Scene: {
      auto& s = r.scene;
      s.ground_enabled = in.u8("ground_enabled") != 0;
      s.ground_height = in.f64("ground_height");
      s.boxes.resize(in.count("boxes", 4 + 1 + (version >= 2 ? 64 : 56)));
      for (std::size_t i = 0; i < s.boxes.size(); ++i) {
        auto& b = s.boxes[i];
        const std::string f = indexed("boxes", i);
        b.name = in.str(f + ".name");
        b.kind = enumValue<RecordedBox::Kind>(in.u8(f + ".kind"), 3, in, f + ".kind");
        b.center = in.vec3(f + ".center");
        b.size = in.vec3(f + ".size");
        b.yaw = in.f64(f + ".yaw");
        if (version >= 2) b.pitch = in.f64(f + ".pitch");
      }
      s.water.resize(in.count("water", 4 + 1 + 40));
      for (std::size_t i = 0; i < s.water.size(); ++i) {
        auto& x = s.water[i];
        const std::string f = indexed("water", i);
        x.name = in.str(f + ".name");
        x.kind = in.u8(f + ".kind") == 0 ? WaterSpec::Kind::Water : WaterSpec::Kind::Gap;
        x.area.min.x() = in.f64(f + ".area");
        x.area.min.y() = in.f64(f + ".area");
        x.area.max.x() = in.f64(f + ".area");
        x.area.max.y() = in.f64(f + ".area");
        x.depth = in.f64(f + ".depth");
      }
      s.heightfields.resize(in.count("heightfields", 4 + 8 + 24));
      for (std::size_t i = 0; i < s.heightfields.size(); ++i) {
        auto& h = s.heightfields[i];
        const std::string f = indexed("heightfields", i);
        h.name = in.str(f + ".name");
        const std::uint32_t nx = in.u32(f + ".nx");
        const std::uint32_t ny = in.u32(f + ".ny");
        if (nx > 1000000 || ny > 1000000)
          in.fail(f + ": grid size " + std::to_string(nx) + " x " + std::to_string(ny) + " is implausible");
        h.nx = static_cast<int>(nx);
        h.ny = static_cast<int>(ny);
        h.cell = in.f64(f + ".cell");
        h.origin.x() = in.f64(f + ".origin");
        h.origin.y() = in.f64(f + ".origin");
        const std::uint64_t n = std::uint64_t(nx) * ny;
        in.need(n * 4, f + ".heights");
        h.heights.resize(n);
        for (auto& v : h.heights) v = in.f32(f + ".heights");
      }
      s.branches.resize(in.count("branches", 4 + 64));
      for (std::size_t i = 0; i < s.branches.size(); ++i) {
        auto& b = s.branches[i];
        const std::string f = indexed("branches", i);
        b.name = in.str(f + ".name");
        b.center = in.vec3(f + ".center");
        b.direction = in.vec3(f + ".direction");
        b.length = in.f64(f + ".length");
        b.radius = in.f64(f + ".radius");
      }
      break;
    }
    case Bodies:
      r.bodies.resize(in.count("bodies", 8));
      for (std::size_t i = 0; i < r.bodies.size(); ++i) {
        auto& b = r.bodies[i];
        const std::string f = indexed("bodies", i);
        b.name = in.str(f + ".name");
        b.shapes.resize(in.count(f + ".shapes", 1 + 80 + 12));
        for (std::size_t k = 0; k < b.shapes.size(); ++k) {
          auto& s = b.shapes[k];
          const std::string g = f + "." + indexed("shapes", k);
          s.kind = enumValue<RecordedShape::Kind>(in.u8(g + ".kind"), 2, in, g + ".kind");
          s.size = in.vec3(g + ".size");
          s.X_BS.position = in.vec3(g + ".X_BS.position");
          const double qw = in.f64(g + ".X_BS.orientation");
          const double qx = in.f64(g + ".X_BS.orientation");
          const double qy = in.f64(g + ".X_BS.orientation");
          const double qz = in.f64(g + ".X_BS.orientation");
          s.X_BS.orientation = Eigen::Quaterniond(qw, qx, qy, qz);
          s.colour.r = in.f32(g + ".colour");
          s.colour.g = in.f32(g + ".colour");
          s.colour.b = in.f32(g + ".colour");
        }
      }
      break;
    case Markers:
      r.marker_names.resize(in.count("markers", 4));
      for (std::size_t i = 0; i < r.marker_names.size(); ++i)
        r.marker_names[i] = in.str(indexed("markers", i));
      break;
    case Frames: {
      const std::size_t bodies = in.u32("body count");
      const std::size_t markers = in.u32("marker count");
      if (bodies != r.bodies.size())
        in.fail("body count " + std::to_string(bodies) + " differs from the " +
                std::to_string(r.bodies.size()) + " bodies declared");
      if (markers != r.marker_names.size())
        in.fail("marker count " + std::to_string(markers) + " differs from the " +
                std::to_string(r.marker_names.size()) + " markers declared");
      const std::size_t per_frame = frameBytes(bodies, markers);
      const std::size_t count = in.u32("frame count");
      // Division, not count * per_frame: the product of two counts read from the file may overflow.
      if (in.remaining() % per_frame != 0 || in.remaining() / per_frame != count)
        in.fail("holds " + std::to_string(in.remaining()) + " bytes of frame data, expected " +
                std::to_string(count) + " frames x " + std::to_string(per_frame) +
                " bytes = " + std::to_string(count * per_frame));
      r.frames.resize(count);
      for (auto& f : r.frames) {
        f.time = in.f64("time");
        f.bodies.resize(bodies);
        for (auto& p : f.bodies) {
          for (int k = 0; k < 3; ++k) p.position[k] = in.f32("position");
          const double qw = in.f32("orientation");
          const double qx = in.f32("orientation");
          const double qy = in.f32("orientation");
          const double qz = in.f32("orientation");
          p.orientation = Eigen::Quaterniond(qw, qx, qy, qz);
          // float32 storage leaves |q| within ~1e-7 of 1; renormalise so consumers get unit quaternions.
          if (std::abs(p.orientation.norm() - 1.0) <= 1e-3) p.orientation.normalize();
        }
        f.markers.resize(markers);
        for (auto& m : f.markers)
          for (int k = 0; k < 3; ++k) m[k] = in.f32("marker");
      }
      break;
    }
    case Events:
      r.events.resize(in.count("events", 8 + 1 + 4));
      for (std::size_t i = 0; i < r.events.size(); ++i) {
        auto& e = r.events[i];
        const std::string f = indexed("events", i);
        e.time = in.f64(f + ".time");
        e.kind = enumValue<EventKind>(in.u8(f + ".kind"), 5, in, f + ".kind");
        e.text = in.str(f + ".text");
      }
      break;
    case Modes:
      r.modes.resize(in.count("modes", 8 + 4));
      for (std::size_t i = 0; i < r.modes.size(); ++i) {
        r.modes[i].time = in.f64(indexed("modes", i) + ".time");
        r.modes[i].mode = in.str(indexed("modes", i) + ".mode");
      }
      break;
  }
  in.expectEnd();
}

}  // namespace

const char* eventKindName(EventKind kind) {
  switch (kind) {
    case EventKind::Grasp:
      return "grasp";
    case EventKind::Release:
      return "release";
    case EventKind::ModeChange:
      return "mode_change";
    case EventKind::Fall:
      return "fall";
    case EventKind::Diverged:
      return "diverged";
    case EventKind::Note:
      return "note";
  }
  return "note";
}

int Recording::findBody(const std::string& name) const {
  for (std::size_t i = 0; i < bodies.size(); ++i)
    if (bodies[i].name == name) return static_cast<int>(i);
  return -1;
}

int Recording::findMarker(const std::string& name) const {
  for (std::size_t i = 0; i < marker_names.size(); ++i)
    if (marker_names[i] == name) return static_cast<int>(i);
  return -1;
}

std::string Recording::modeAt(double t) const {
  std::string mode;
  for (const auto& m : modes) {
    if (m.time > t) break;
    mode = m.mode;
  }
  return mode;
}

RecordedScene sceneFromWorld(const WorldSpec& spec) {
  RecordedScene scene;
  scene.ground_enabled = spec.ground.enabled;
  scene.ground_height = spec.ground.height;
  // Ramps first: a patch drawn after them hides the part of a slab that reaches into it.
  for (const auto& ramp : spec.ramps) {
    const RampSlab slab = rampSlab(ramp, rampBase(spec, ramp));
    RecordedBox box;
    box.name = ramp.name;
    box.kind = RecordedBox::Kind::Ramp;
    box.center = slab.center;
    box.size = slab.size;
    box.yaw = slab.yaw;
    box.pitch = slab.pitch;
    scene.boxes.push_back(box);
  }
  for (const auto& p : spec.patches) {
    RecordedBox box;
    box.name = p.name;
    box.kind = RecordedBox::Kind::Patch;
    const Eigen::Vector2d c = 0.5 * (p.area.min + p.area.max);
    const Eigen::Vector2d e = p.area.max - p.area.min;
    const double bottom = spec.ground.height;
    const double height = std::max(p.top - bottom, 1e-3);
    box.center = {c.x(), c.y(), bottom + 0.5 * height};
    box.size = {std::max(e.x(), 1e-3), std::max(e.y(), 1e-3), height};
    scene.boxes.push_back(box);
  }
  for (const auto& w : spec.walls) {
    RecordedBox box;
    box.name = w.name;
    box.kind = RecordedBox::Kind::Wall;
    const Eigen::Vector2d d = w.to - w.from;
    const Eigen::Vector2d c = 0.5 * (w.from + w.to);
    box.center = {c.x(), c.y(), spec.ground.height + 0.5 * w.height};
    box.size = {std::max(w.boxLength(), 1e-3), w.thickness, w.height};
    box.yaw = std::atan2(d.y(), d.x());
    scene.boxes.push_back(box);
  }
  for (const auto& w : spec.water) {
    RecordedWater water;
    water.name = w.name;
    water.kind = w.kind;
    water.area = w.area;
    water.depth = w.depth;
    scene.water.push_back(water);
  }
  for (const auto& b : spec.branches) {
    RecordedBranch branch;
    branch.name = b.name;
    branch.center = b.center;
    branch.direction = b.direction.normalized();
    branch.length = b.length;
    branch.radius = b.radius;
    scene.branches.push_back(branch);
  }
  return scene;
}

void validateRecording(const Recording& r, const std::string& source) {
  const Checker c(source);
  if (!std::isfinite(r.frame_rate) || r.frame_rate <= 0.0 || r.frame_rate > 100000.0)
    c.fail("header.frame_rate", "must lie in (0, 100000] Hz, is " + std::to_string(r.frame_rate));
  c.name(r.robot_name, "header.robot_name");
  c.name(r.world_name, "header.world_name");
  checkScene(r.scene, c);
  checkBodies(r.bodies, c);
  for (std::size_t i = 0; i < r.marker_names.size(); ++i) c.name(r.marker_names[i], indexed("markers", i));
  checkFrames(r, c);
  checkTimeline(r.events, "events", c);
  for (std::size_t i = 0; i < r.events.size(); ++i) c.name(r.events[i].text, indexed("events", i) + ".text");
  checkTimeline(r.modes, "modes", c);
  for (std::size_t i = 0; i < r.modes.size(); ++i)
    if (r.modes[i].mode.empty())
      c.fail(indexed("modes", i) + ".mode", "is empty");
    else
      c.name(r.modes[i].mode, indexed("modes", i) + ".mode");
}

std::string encodeRecording(const Recording& r) {
  validateRecording(r, "<recording being written>");
  Writer w;
  w.raw(std::string(kMagic, 8));
  w.u32(kVersion);
  w.count(kSections.size());
  for (std::size_t s = 0; s < kSections.size(); ++s) {
    const std::string payload = encodeSection(static_cast<int>(s), r);
    w.raw(std::string(kSections[s].tag, 4));
    w.u64(payload.size());
    w.raw(payload);
    w.u32(crc32(payload));
  }
  return w.bytes();
}

Recording decodeRecording(const std::string& bytes, const std::string& source) {
  Reader file(bytes, source, "header");
  file.need(8, "magic");
  if (bytes.compare(0, 8, kMagic, 8) != 0)
    file.fail("not an mloco recording (bad magic; expected \"MLOCOREC\")");
  file.u64("magic");
  const std::uint32_t version = file.u32("version");
  if (version < kOldestVersion || version > kVersion)
    file.fail("unsupported format version " + std::to_string(version) + " (this mloco reads versions " +
              std::to_string(kOldestVersion) + " to " + std::to_string(kVersion) + ")");
  const std::uint32_t sections = file.u32("section count");
  if (sections != kSections.size())
    file.fail("has " + std::to_string(sections) + " sections, version " + std::to_string(version) + " has " +
              std::to_string(kSections.size()));

  Recording r;
  std::size_t pos = file.position();
  for (std::size_t s = 0; s < kSections.size(); ++s) {
    const std::string field = std::string("section ") + kSections[s].tag + " (" + kSections[s].name + ")";
    Reader head(bytes, source, field);
    const auto fail = [&](const std::string& reason) { throw InputError(source, field, reason); };
    if (bytes.size() - pos < 12)
      fail("truncated: file ends at byte " + std::to_string(bytes.size()) + " before this section's header");
    if (bytes.compare(pos, 4, kSections[s].tag, 4) != 0)
      fail("missing: found tag \"" + bytes.substr(pos, 4) + "\" at offset " + std::to_string(pos));
    std::uint64_t size = 0;
    for (int i = 0; i < 8; ++i)
      size |= std::uint64_t(static_cast<unsigned char>(bytes[pos + 4 + i])) << (8 * i);
    pos += 12;
    if (size > bytes.size() - pos || bytes.size() - pos - size < 4)
      fail("truncated: declares " + std::to_string(size) + " bytes plus a 4-byte checksum, only " +
           std::to_string(bytes.size() - pos) + " left in the file");
    const std::string payload = bytes.substr(pos, size);
    pos += size;
    std::uint32_t stored = 0;
    for (int i = 0; i < 4; ++i)
      stored |= std::uint32_t(static_cast<unsigned char>(bytes[pos + i])) << (8 * i);
    pos += 4;
    const std::uint32_t computed = crc32(payload);
    if (stored != computed)
      fail("checksum mismatch (stored " + hex(stored) + ", computed " + hex(computed) +
           "): the file is corrupt");
    Reader in(payload, source, field);
    decodeSection(static_cast<int>(s), in, r, version);
  }
  if (pos != bytes.size())
    throw InputError(source, "end",
                     std::to_string(bytes.size() - pos) + " unexpected bytes after the last section");
  validateRecording(r, source);
  return r;
}

void writeFileAtomically(const std::string& path, const std::string& bytes) {
  core::writeOutputFile(path, bytes);
}

void writeRecording(const Recording& recording, const std::string& path) {
  std::string bytes;
  try {
    bytes = encodeRecording(recording);
  } catch (const InputError& e) {
    throw InputError(path, e.field(), e.reason());
  }
  core::writeOutputFile(path, bytes);
}

Recording readRecording(const std::string& path) {
  const std::string bytes =
      core::readInputFile(path, core::limits().recording_bytes, "recording", "--limit-recording-mb");
  return decodeRecording(bytes, path);
}

// ---- Recorder ------------------------------------------------------------------------------------
Recorder::Recorder(Recording header) : recording_(std::move(header)) {
  if (!(recording_.frame_rate > 0.0) || !std::isfinite(recording_.frame_rate))
    throw core::Error(core::ExitCode::Internal, "Recorder: frame rate must be positive");
  if (!recording_.frames.empty()) first_time_ = recording_.frames.front().time;
}

bool Recorder::due(double t) const {
  if (recording_.frames.empty()) return true;
  const double next = first_time_ + static_cast<double>(recording_.frames.size()) / recording_.frame_rate;
  return t >= next - 1e-9 && t > recording_.frames.back().time;
}

void Recorder::addFrame(double t, const std::vector<Pose>& X_WB,
                        const std::vector<Eigen::Vector3d>& markers) {
  using core::Error;
  using core::ExitCode;
  if (X_WB.size() != recording_.bodies.size())
    throw Error(ExitCode::Internal, "Recorder::addFrame: " + std::to_string(X_WB.size()) + " poses for " +
                                        std::to_string(recording_.bodies.size()) + " bodies");
  if (markers.size() != recording_.marker_names.size())
    throw Error(ExitCode::Internal, "Recorder::addFrame: " + std::to_string(markers.size()) +
                                        " markers for " + std::to_string(recording_.marker_names.size()) +
                                        " names");
  if (!recording_.frames.empty() && !(t > recording_.frames.back().time))
    throw Error(ExitCode::Internal, "Recorder::addFrame: time " + std::to_string(t) + " does not increase");
  if (recording_.frames.empty()) first_time_ = t;
  recording_.frames.push_back(RecordingFrame{t, X_WB, markers});
}

void Recorder::addEvent(double t, EventKind kind, const std::string& text) {
  recording_.events.push_back(RecordedEvent{t, kind, text});
}

void Recorder::setMode(double t, const std::string& mode) {
  if (!recording_.modes.empty() && recording_.modes.back().mode == mode) return;
  if (!recording_.modes.empty())
    recording_.events.push_back(
        RecordedEvent{t, EventKind::ModeChange, recording_.modes.back().mode + " -> " + mode});
  recording_.modes.push_back(ModeEntry{t, mode});
}

}  // namespace mloco::world
