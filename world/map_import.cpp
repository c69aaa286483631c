#include "world/map_import.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/errors.hpp"
#include "core/yaml_node.hpp"

namespace mloco::world {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// Regular files only (a FIFO or a device would block or never end), at most `max_bytes`.
std::string readAll(const std::string& path, std::int64_t max_bytes) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_directory(path, ec) &&
      !std::filesystem::is_regular_file(path, ec))
    throw core::InputError(path, "",
                           "is not a regular file (a device, FIFO or socket cannot be read as a map)");
  core::requireReadableFile(path);
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && std::int64_t(size) > max_bytes)
    throw core::InputError(path, "",
                           "is " + std::to_string(size) + " bytes, more than the " +
                               std::to_string(max_bytes) + " read for the cell budget (--max-cells)");
  std::ifstream in(path, std::ios::binary);
  std::string out(std::size_t(ec ? 0 : size), '\0');
  in.read(out.data(), std::streamsize(out.size()));
  out.resize(std::size_t(in.gcount()));
  return out;
}

// `text` for a message: at most 40 characters, anything unprintable as \xNN.
std::string printable(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size() && i < 40; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 32 && c < 127) {
      out += char(c);
    } else {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\x%02x", c);
      out += buffer;
    }
  }
  if (text.size() > 40) out += "...";
  return out;
}

// A decimal count of at most 15 digits (so that it converts to double exactly), or -1.
double parseCount(const std::string& t) {
  if (t.empty() || t.size() > 15 ||
      !std::all_of(t.begin(), t.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return -1.0;
  return std::stod(t);
}

std::string trimCr(std::string line) {
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.pop_back();
  return line;
}

double headerNumber(const std::string& source, const std::string& line, const std::string& key) {
  std::istringstream ss(line);
  std::string word, value, rest;
  const bool ok = (ss >> word) && word == key && (ss >> value) && !(ss >> rest);
  const double n = ok ? parseCount(value) : -1.0;
  if (!(n > 0.0))
    throw core::InputError(source, "header",
                           "expected '" + key + " N' with a whole N > 0, found '" + printable(line) + "'");
  return n;
}

}  // namespace

std::int64_t maxFileBytes(std::int64_t max_cells) {
  return 8 * max_cells + (std::int64_t(1) << 20);
}

EnvironmentMap parseMovingAiMap(const std::string& text, const std::string& source, double resolution,
                                const Eigen::Vector2d& origin, std::int64_t max_cells, const StopFn& stop) {
  std::istringstream in(text);
  std::string line;
  auto next = [&](const char* what) {
    if (!std::getline(in, line)) throw core::InputError(source, "header", std::string("ends before ") + what);
    line = trimCr(line);
  };
  next("the 'type' line");
  if (line.rfind("type ", 0) != 0)
    throw core::InputError(source, "header",
                           "first line must be 'type octile', found '" + printable(line) + "'");
  next("the 'height' line");
  const double h = headerNumber(source, line, "height");
  next("the 'width' line");
  const double w = headerNumber(source, line, "width");
  requireCellBudget(source, "header", w, h, max_cells);
  requireResolution(source, "resolution", resolution);
  const int height = int(h);
  const int width = int(w);
  next("the 'map' line");
  if (line != "map")
    throw core::InputError(source, "header", "expected the line 'map', found '" + printable(line) + "'");

  EnvironmentMap map(resolution, origin, width, height, source);
  auto& elevation = map.addLayer(layers::kElevation, 0.0f, stop);
  auto& cls = map.addLayer(layers::kTerrainClass, float(TerrainClass::Ground), stop);
  map.addLayer(layers::kRoughness, 0.0f, stop);
  for (int row = 0; row < height; ++row) {
    pollStop(stop);
    if (!std::getline(in, line))
      throw core::InputError(source, "row " + std::to_string(row + 1),
                             "missing: the header says height " + std::to_string(height));
    line = trimCr(line);
    if (int(line.size()) != width)
      throw core::InputError(source, "row " + std::to_string(row + 1),
                             "has " + std::to_string(line.size()) + " cells, the header says width " +
                                 std::to_string(width) + " (ragged rows)");
    const int iy = height - 1 - row;
    for (int x = 0; x < width; ++x) {
      TerrainClass c;
      switch (line[x]) {
        case '.':
        case 'G':
          c = TerrainClass::Ground;
          break;
        case 'S':
          c = TerrainClass::Rough;
          break;
        case 'W':
          c = TerrainClass::Water;
          break;
        case 'T':
          c = TerrainClass::Obstacle;
          break;
        case '@':
        case 'O':
          c = TerrainClass::OutOfBounds;
          break;
        default:
          throw core::InputError(
              source, "row " + std::to_string(row + 1) + " column " + std::to_string(x + 1),
              "unknown symbol '" + printable(std::string(1, line[x])) + "' (expected . G S W T @ O)");
      }
      cls[map.linear(x, iy)] = float(c);
      if (c == TerrainClass::Water) elevation[map.linear(x, iy)] = -1.0f;
    }
  }
  while (std::getline(in, line))
    if (!trimCr(line).empty())
      throw core::InputError(source, "row " + std::to_string(height + 1),
                             "extra row after the " + std::to_string(height) + " the header announces");
  map.validate();
  map.updateClearance(stop);
  return map;
}

EnvironmentMap loadMovingAiMap(const std::string& path, double resolution, const Eigen::Vector2d& origin,
                               std::int64_t max_cells, const StopFn& stop) {
  return parseMovingAiMap(readAll(path, maxFileBytes(max_cells)), path, resolution, origin, max_cells, stop);
}

Eigen::Vector2d movingAiCellCenter(const EnvironmentMap& map, int x, int y) {
  return map.cellCenter(x, map.sizeY() - 1 - y);
}

namespace {

/// One scenario line: nine whitespace-separated fields, each checked, the bad one named.
MovingAiScenario parseScenarioLine(const std::string& line, const std::string& path,
                                   const std::string& where) {
  static const char* const kNames[] = {"bucket", "map", "width", "height", "sx", "sy", "gx", "gy", "length"};
  std::istringstream ss(line);
  std::vector<std::string> f;
  for (std::string t; ss >> t;) f.push_back(t);
  if (f.size() != 9)
    throw core::InputError(
        path, where,
        "expected 9 fields: bucket map width height sx sy gx gy length, found " + std::to_string(f.size()));
  double v[9] = {};
  for (int i = 0; i < 9; ++i) {
    if (i == 1) continue;
    const bool integer = i != 8;
    char* end = nullptr;
    v[i] = std::strtod(f[std::size_t(i)].c_str(), &end);
    const bool ok = end && *end == '\0' && std::isfinite(v[i]) && v[i] >= 0.0 && v[i] < 1e9 &&
                    (!integer || v[i] == std::floor(v[i]));
    if (!ok)
      throw core::InputError(path, where + " " + kNames[i],
                             "'" + printable(f[std::size_t(i)]) + "' is not " +
                                 (integer ? "a whole number >= 0" : "a finite length >= 0"));
  }
  for (int i = 4; i < 8; ++i) {
    const double size = v[i % 2 == 0 ? 2 : 3];
    if (v[i] >= size)
      throw core::InputError(path, where + " " + kNames[i],
                             f[std::size_t(i)] + " lies outside the map's " + f[2] + " x " + f[3] + " cells");
  }
  MovingAiScenario s;
  s.bucket = int(v[0]);
  s.map = f[1];
  s.width = int(v[2]);
  s.height = int(v[3]);
  s.start = {int(v[4]), int(v[5])};
  s.goal = {int(v[6]), int(v[7])};
  s.optimal_length = v[8];
  return s;
}

}  // namespace

std::vector<MovingAiScenario> loadMovingAiScenarios(const std::string& path) {
  std::istringstream in(readAll(path, maxFileBytes(limits::kDefaultMaxCells)));
  std::string line;
  std::vector<MovingAiScenario> out;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    line = trimCr(line);
    if (line.empty() || line.rfind("version", 0) == 0) continue;
    out.push_back(parseScenarioLine(line, path, "line " + std::to_string(n)));
  }
  return out;
}

PgmImage loadPgm(const std::string& path, std::int64_t max_pixels) {
  const std::string data = readAll(path, maxFileBytes(max_pixels));
  std::size_t pos = 0;
  auto token = [&]() {
    while (pos < data.size()) {
      if (data[pos] == '#') {
        while (pos < data.size() && data[pos] != '\n') ++pos;
      } else if (std::isspace(static_cast<unsigned char>(data[pos]))) {
        ++pos;
      } else {
        break;
      }
    }
    const std::size_t start = pos;
    while (pos < data.size() && !std::isspace(static_cast<unsigned char>(data[pos]))) ++pos;
    return data.substr(start, pos - start);
  };
  auto number = [&](const char* what) {
    const std::string t = token();
    const double v = parseCount(t);
    if (v < 0.0)
      throw core::InputError(path, "header", std::string("bad ") + what + " '" + printable(t) + "'");
    return v;
  };
  const std::string magic = token();
  if (magic != "P2" && magic != "P5")
    throw core::InputError(path, "header",
                           "not a PGM image: expected magic P2 or P5, found '" + printable(magic) + "'");
  PgmImage img;
  const double w = number("width");
  const double h = number("height");
  requireCellBudget(path, "header", w, h, max_pixels);
  const double max_value = number("maximum value");
  if (max_value <= 0.0 || max_value > 65535.0)
    throw core::InputError(path, "header",
                           "the maximum value must be 1..65535, found " + std::to_string(max_value));
  img.width = int(w);
  img.height = int(h);
  img.max_value = int(max_value);
  const std::size_t count = std::size_t(img.width) * img.height;
  img.pixels.resize(count);
  if (magic == "P2") {
    for (std::size_t i = 0; i < count; ++i) {
      const std::string t = token();
      if (t.empty())
        throw core::InputError(
            path, "pixels", "ends after " + std::to_string(i) + " of " + std::to_string(count) + " values");
      const double v = parseCount(t);
      if (v < 0.0 || v > 65535.0)
        throw core::InputError(
            path, "pixels",
            "value " + std::to_string(i + 1) + " is '" + printable(t) + "', not a whole number 0..65535");
      img.pixels[i] = int(v);
    }
  } else {
    ++pos;  // the single whitespace after the maximum value
    const int bytes = img.max_value > 255 ? 2 : 1;
    if (data.size() < pos + count * bytes)
      throw core::InputError(path, "pixels",
                             "holds " + std::to_string((data.size() - std::min(pos, data.size())) / bytes) +
                                 " of the " + std::to_string(count) + " pixels the header announces");
    for (std::size_t i = 0; i < count; ++i) {
      const auto* p = reinterpret_cast<const unsigned char*>(data.data() + pos + i * bytes);
      img.pixels[i] = bytes == 2 ? (p[0] << 8) | p[1] : p[0];
    }
  }
  for (int v : img.pixels)
    if (v > img.max_value)
      throw core::InputError(
          path, "pixels",
          "value " + std::to_string(v) + " exceeds the maximum " + std::to_string(img.max_value));
  return img;
}

void writePgm(const std::string& path, const PgmImage& image) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw core::InputError(path, "", "cannot be opened for writing", core::ExitCode::MissingFile);
  out << "P5\n" << image.width << " " << image.height << "\n" << image.max_value << "\n";
  for (int v : image.pixels) {
    if (image.max_value > 255) out.put(char((v >> 8) & 0xff));
    out.put(char(v & 0xff));
  }
}

EnvironmentMap loadRasterMap(const std::string& yaml_path, std::int64_t max_cells) {
  readAll(yaml_path, maxFileBytes(0));  // a regular file of sane size, before the YAML reader sees it
  const core::YamlNode root = core::YamlNode::loadFile(yaml_path);
  root.allowKeys({"resolution", "origin", "layers"});
  const double resolution = root.at("resolution").asPositive();
  requireResolution(yaml_path, "resolution", resolution);
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  if (auto o = root.find("origin")) {
    // ROS writes [x, y, yaw]; a rotated raster is not supported.
    if (o->isSequence() && o->size() == 3) {
      const auto items = o->items();
      if (items[2].asNumber() != 0.0) items[2].fail("a rotated map (yaw != 0) is not supported");
      origin = Eigen::Vector2d(items[0].asNumber(), items[1].asNumber());
    } else {
      origin = o->asVec2();
    }
  }
  const core::YamlNode layer_nodes = root.at("layers");
  if (!layer_nodes.isMap() || layer_nodes.size() == 0)
    layer_nodes.fail("expected a map of layer name -> image");
  const std::filesystem::path folder = std::filesystem::path(yaml_path).parent_path();

  struct Loaded {
    std::string name;
    core::YamlNode node;
    PgmImage image;
  };
  std::vector<Loaded> loaded;
  layer_nodes.allowKeys({"terrain_class", "occupancy", "elevation", "roughness"});
  for (const char* name : {"terrain_class", "occupancy", "elevation", "roughness"}) {
    const auto node = layer_nodes.find(name);
    if (!node) continue;
    node->allowKeys({"image", "min", "max", "unknown", "negate", "occupied_thresh", "free_thresh"});
    const std::string image = node->at("image").asString();
    const std::filesystem::path image_path =
        std::filesystem::path(image).is_absolute() ? std::filesystem::path(image) : folder / image;
    loaded.push_back({name, *node, loadPgm(image_path.string(), max_cells)});
  }
  const int width = loaded.front().image.width;
  const int height = loaded.front().image.height;
  for (const auto& l : loaded)
    if (l.image.width != width || l.image.height != height)
      l.node.at("image").fail("is " + std::to_string(l.image.width) + "x" + std::to_string(l.image.height) +
                              " pixels, layer '" + loaded.front().name + "' is " + std::to_string(width) +
                              "x" + std::to_string(height));
  bool has_class = false;
  for (const auto& l : loaded) has_class |= (l.name == "terrain_class" || l.name == "occupancy");
  if (!has_class) layer_nodes.fail("needs a 'terrain_class' or an 'occupancy' layer");

  EnvironmentMap map(resolution, origin, width, height, yaml_path);
  auto& cls = map.addLayer(layers::kTerrainClass, kNaN);
  bool has_elevation = false;
  for (const auto& l : loaded) {
    const auto pixel = [&](int ix, int iy) {
      return l.image.pixels[std::size_t(height - 1 - iy) * width + ix];
    };
    const long unknown = l.node.integer("unknown", -1);
    if (l.name == "terrain_class") {
      for (int iy = 0; iy < height; ++iy)
        for (int ix = 0; ix < width; ++ix) {
          const int v = pixel(ix, iy);
          if (v == unknown) continue;
          if (v >= kTerrainClassCount)
            l.node.at("image").fail("pixel (" + std::to_string(ix) + ", " + std::to_string(height - 1 - iy) +
                                    ") holds " + std::to_string(v) +
                                    ", which is no terrain class code (0..4)");
          cls[map.linear(ix, iy)] = float(v);
        }
    } else if (l.name == "occupancy") {
      if (loaded.end() != std::find_if(loaded.begin(), loaded.end(),
                                       [](const Loaded& o) { return o.name == "terrain_class"; }))
        l.node.fail("give either 'occupancy' or 'terrain_class', not both");
      const bool negate = l.node.flag("negate", false);
      const double occupied = l.node.nonNegative("occupied_thresh", 0.65);
      const double free = l.node.nonNegative("free_thresh", 0.196);
      if (!(free < occupied) || occupied > 1.0) l.node.fail("needs 0 <= free_thresh < occupied_thresh <= 1");
      for (int iy = 0; iy < height; ++iy)
        for (int ix = 0; ix < width; ++ix) {
          const double v = double(pixel(ix, iy)) / l.image.max_value;
          const double p = negate ? v : 1.0 - v;  // probability occupied, as map_server reads it
          float c = kNaN;
          if (p > occupied)
            c = float(TerrainClass::Obstacle);
          else if (p < free)
            c = float(TerrainClass::Ground);
          cls[map.linear(ix, iy)] = c;
        }
    } else {
      const double lo = l.node.number("min", 0.0);
      const double hi = l.node.number("max", 1.0);
      auto& out = map.addLayer(l.name, kNaN);
      for (int iy = 0; iy < height; ++iy)
        for (int ix = 0; ix < width; ++ix) {
          const int v = pixel(ix, iy);
          if (v == unknown) continue;
          out[map.linear(ix, iy)] = float(lo + (hi - lo) * double(v) / l.image.max_value);
        }
      has_elevation |= l.name == layers::kElevation;
    }
  }
  if (!has_elevation) {
    auto& e = map.addLayer(layers::kElevation, 0.0f);
    for (int i = 0; i < map.cellCount(); ++i)
      if (std::isnan(cls[i])) e[i] = kNaN;
  }
  if (!map.hasLayer(layers::kRoughness)) map.addLayer(layers::kRoughness, 0.0f);
  map.validate();
  map.updateClearance();
  return map;
}

EnvironmentMap loadMapFile(const std::string& path, std::int64_t max_cells, double movingai_resolution,
                           const StopFn& stop) {
  const std::string ext = std::filesystem::path(path).extension().string();
  pollStop(stop);
  if (ext == ".map")
    return loadMovingAiMap(path, movingai_resolution, Eigen::Vector2d::Zero(), max_cells, stop);
  if (ext == ".yaml" || ext == ".yml") return loadRasterMap(path, max_cells);
  throw core::InputError(path, "",
                         "unknown map format: expected a Moving AI '.map' or a raster '.yaml' header");
}

}  // namespace mloco::world
