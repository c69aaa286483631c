#include "world/map_import.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/errors.hpp"
#include "core/yaml_node.hpp"

namespace mloco::world {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

std::string readAll(const std::string& path) {
  core::requireReadableFile(path);
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string trimCr(std::string line) {
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.pop_back();
  return line;
}

int headerNumber(const std::string& source, const std::string& line, const std::string& key) {
  std::istringstream ss(line);
  std::string word;
  long value = 0;
  if (!(ss >> word) || word != key || !(ss >> value) || value <= 0 || value > 100000)
    throw core::InputError(source, "header", "expected '" + key + " N' with N > 0, found '" + line + "'");
  return int(value);
}

}  // namespace

EnvironmentMap parseMovingAiMap(const std::string& text, const std::string& source, double resolution,
                                const Eigen::Vector2d& origin) {
  std::istringstream in(text);
  std::string line;
  auto next = [&](const char* what) {
    if (!std::getline(in, line)) throw core::InputError(source, "header", std::string("ends before ") + what);
    line = trimCr(line);
  };
  next("the 'type' line");
  if (line.rfind("type ", 0) != 0)
    throw core::InputError(source, "header", "first line must be 'type octile', found '" + line + "'");
  next("the 'height' line");
  const int height = headerNumber(source, line, "height");
  next("the 'width' line");
  const int width = headerNumber(source, line, "width");
  next("the 'map' line");
  if (line != "map") throw core::InputError(source, "header", "expected the line 'map', found '" + line + "'");

  EnvironmentMap map(resolution, origin, width, height);
  map.source = source;
  auto& elevation = map.addLayer(layers::kElevation, 0.0f);
  auto& cls = map.addLayer(layers::kTerrainClass, float(TerrainClass::Ground));
  map.addLayer(layers::kRoughness, 0.0f);
  for (int row = 0; row < height; ++row) {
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
        case '.': case 'G': c = TerrainClass::Ground; break;
        case 'S': c = TerrainClass::Rough; break;
        case 'W': c = TerrainClass::Water; break;
        case 'T': c = TerrainClass::Obstacle; break;
        case '@': case 'O': c = TerrainClass::OutOfBounds; break;
        default:
          throw core::InputError(source, "row " + std::to_string(row + 1) + " column " + std::to_string(x + 1),
                                 std::string("unknown symbol '") + line[x] + "' (expected . G S W T @ O)");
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
  map.updateClearance();
  return map;
}

EnvironmentMap loadMovingAiMap(const std::string& path, double resolution, const Eigen::Vector2d& origin) {
  return parseMovingAiMap(readAll(path), path, resolution, origin);
}

Eigen::Vector2d movingAiCellCenter(const EnvironmentMap& map, int x, int y) {
  return map.cellCenter(x, map.sizeY() - 1 - y);
}

std::vector<MovingAiScenario> loadMovingAiScenarios(const std::string& path) {
  std::istringstream in(readAll(path));
  std::string line;
  std::vector<MovingAiScenario> out;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    line = trimCr(line);
    if (line.empty() || line.rfind("version", 0) == 0) continue;
    std::istringstream ss(line);
    MovingAiScenario s;
    if (!(ss >> s.bucket >> s.map >> s.width >> s.height >> s.start.x() >> s.start.y() >> s.goal.x() >>
          s.goal.y() >> s.optimal_length))
      throw core::InputError(path, "line " + std::to_string(n), "expected 9 fields: bucket map width height sx sy gx gy length");
    out.push_back(s);
  }
  return out;
}

PgmImage loadPgm(const std::string& path) {
  const std::string data = readAll(path);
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
    char* end = nullptr;
    const long v = std::strtol(t.c_str(), &end, 10);
    if (t.empty() || *end != '\0' || v < 0)
      throw core::InputError(path, "header", std::string("bad ") + what + " '" + t + "'");
    return int(v);
  };
  const std::string magic = token();
  if (magic != "P2" && magic != "P5")
    throw core::InputError(path, "header", "not a PGM image: expected magic P2 or P5, found '" + magic + "'");
  PgmImage img;
  img.width = number("width");
  img.height = number("height");
  img.max_value = number("maximum value");
  if (img.width <= 0 || img.height <= 0 || img.max_value <= 0 || img.max_value > 65535)
    throw core::InputError(path, "header", "width, height must be > 0 and the maximum value 1..65535");
  const std::size_t count = std::size_t(img.width) * img.height;
  img.pixels.resize(count);
  if (magic == "P2") {
    for (std::size_t i = 0; i < count; ++i) {
      const std::string t = token();
      if (t.empty())
        throw core::InputError(path, "pixels", "ends after " + std::to_string(i) + " of " + std::to_string(count) + " values");
      img.pixels[i] = std::atoi(t.c_str());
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
      throw core::InputError(path, "pixels", "value " + std::to_string(v) + " exceeds the maximum " + std::to_string(img.max_value));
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

EnvironmentMap loadRasterMap(const std::string& yaml_path) {
  const core::YamlNode root = core::YamlNode::loadFile(yaml_path);
  root.allowKeys({"resolution", "origin", "layers"});
  const double resolution = root.at("resolution").asPositive();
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
  if (!layer_nodes.isMap() || layer_nodes.size() == 0) layer_nodes.fail("expected a map of layer name -> image");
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
    loaded.push_back({name, *node, loadPgm(image_path.string())});
  }
  const int width = loaded.front().image.width;
  const int height = loaded.front().image.height;
  for (const auto& l : loaded)
    if (l.image.width != width || l.image.height != height)
      l.node.at("image").fail("is " + std::to_string(l.image.width) + "x" + std::to_string(l.image.height) +
                              " pixels, layer '" + loaded.front().name + "' is " + std::to_string(width) + "x" +
                              std::to_string(height));
  bool has_class = false;
  for (const auto& l : loaded) has_class |= (l.name == "terrain_class" || l.name == "occupancy");
  if (!has_class) layer_nodes.fail("needs a 'terrain_class' or an 'occupancy' layer");

  EnvironmentMap map(resolution, origin, width, height);
  map.source = yaml_path;
  auto& cls = map.addLayer(layers::kTerrainClass, kNaN);
  bool has_elevation = false;
  for (const auto& l : loaded) {
    const auto pixel = [&](int ix, int iy) { return l.image.pixels[std::size_t(height - 1 - iy) * width + ix]; };
    const long unknown = l.node.integer("unknown", -1);
    if (l.name == "terrain_class") {
      for (int iy = 0; iy < height; ++iy)
        for (int ix = 0; ix < width; ++ix) {
          const int v = pixel(ix, iy);
          if (v == unknown) continue;
          if (v >= kTerrainClassCount)
            l.node.at("image").fail("pixel (" + std::to_string(ix) + ", " + std::to_string(height - 1 - iy) +
                                    ") holds " + std::to_string(v) + ", which is no terrain class code (0..4)");
          cls[map.linear(ix, iy)] = float(v);
        }
    } else if (l.name == "occupancy") {
      if (loaded.end() != std::find_if(loaded.begin(), loaded.end(), [](const Loaded& o) { return o.name == "terrain_class"; }))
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
          if (p > occupied) c = float(TerrainClass::Obstacle);
          else if (p < free) c = float(TerrainClass::Ground);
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

EnvironmentMap loadMapFile(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".map") return loadMovingAiMap(path);
  if (ext == ".yaml" || ext == ".yml") return loadRasterMap(path);
  throw core::InputError(path, "", "unknown map format: expected a Moving AI '.map' or a raster '.yaml' header");
}

}  // namespace mloco::world
