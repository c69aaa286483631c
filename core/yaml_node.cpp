#include "core/yaml_node.hpp"

#include "core/errors.hpp"
#include "core/input_file.hpp"
#include "core/limits.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace mloco::core {
namespace {

/// Edit distance between two short keys, for "did you mean" suggestions.
std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      const std::size_t substitute = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitute});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

}  // namespace

YamlNode::YamlNode(YAML::Node node, std::string source, std::string path)
    : node_(std::move(node)), source_(std::move(source)), path_(std::move(path)) {}

YamlNode YamlNode::loadFile(const std::string& path) {
  // Regular files only, with a size limit: a FIFO or /dev/zero is refused at once.
  return parse(readInputFile(path, limits().text_bytes, "YAML file", "--limit-text-mb"), path);
}

YamlNode YamlNode::parse(const std::string& text, const std::string& source) {
  try {
    return YamlNode(YAML::Load(text), source, "");
  } catch (const YAML::Exception& e) {
    std::string reason = "YAML syntax error";
    if (!e.mark.is_null())
      reason +=
          " at line " + std::to_string(e.mark.line + 1) + ", column " + std::to_string(e.mark.column + 1);
    throw InputError(source, "", reason + ": " + e.msg);
  }
}

int YamlNode::line() const {
  const YAML::Mark mark = node_.Mark();
  return mark.is_null() ? 0 : mark.line + 1;
}

void YamlNode::fail(const std::string& reason) const {
  const int at_line = line();
  throw InputError(source_, path_, at_line > 0 ? reason + " (line " + std::to_string(at_line) + ")" : reason);
}

YamlNode YamlNode::child(const YAML::Node& node, const std::string& path) const {
  return YamlNode(node, source_, path);
}

std::string YamlNode::childPath(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

std::string YamlNode::describe() const {
  if (node_.IsMap()) return "a map";
  if (node_.IsSequence()) return "a sequence";
  if (node_.IsNull()) return "nothing";
  return "'" + node_.Scalar() + "'";
}

bool YamlNode::has(const std::string& key) const {
  if (!node_.IsMap()) return false;
  const YAML::Node& self = node_;
  return static_cast<bool>(self[key]);
}

YamlNode YamlNode::at(const std::string& key) const {
  if (!node_.IsMap()) fail("expected a map with field '" + key + "', got " + describe());
  const YAML::Node& self = node_;
  const YAML::Node value = self[key];
  if (!value) {
    // The missing field is the path in the message; the line is that of the enclosing map.
    const int at_line = line();
    throw InputError(source_, childPath(key),
                     at_line > 0
                         ? "missing required field (in the map at line " + std::to_string(at_line) + ")"
                         : "missing required field");
  }
  return child(value, childPath(key));
}

std::optional<YamlNode> YamlNode::find(const std::string& key) const {
  if (node_.IsNull()) return std::nullopt;
  if (!node_.IsMap()) fail("expected a map, got " + describe());
  const YAML::Node& self = node_;
  const YAML::Node value = self[key];
  if (!value) return std::nullopt;
  return child(value, childPath(key));
}

std::vector<YamlNode> YamlNode::items() const {
  if (!node_.IsSequence()) fail("expected a sequence [...], got " + describe());
  std::vector<YamlNode> out;
  out.reserve(node_.size());
  for (std::size_t i = 0; i < node_.size(); ++i)
    out.push_back(child(node_[i], path_ + "[" + std::to_string(i) + "]"));
  return out;
}

std::vector<std::pair<std::string, YamlNode>> YamlNode::entries() const {
  if (node_.IsNull()) return {};
  if (!node_.IsMap()) fail("expected a map {...}, got " + describe());
  std::vector<std::pair<std::string, YamlNode>> out;
  for (const auto& entry : node_) {
    const std::string key = entry.first.as<std::string>();
    for (const auto& seen : out)
      if (seen.first == key) fail("duplicate field '" + key + "'");
    out.emplace_back(key, child(entry.second, childPath(key)));
  }
  return out;
}

double YamlNode::asNumber() const {
  if (!node_.IsScalar()) fail("expected a number, got " + describe());
  const std::string& text = node_.Scalar();
  const std::string lowered = lower(text);
  if (lowered == ".nan" || lowered == ".inf" || lowered == "-.inf" || lowered == "+.inf")
    fail("expected a finite number, got '" + text + "'");
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (first != last && *first == '+') ++first;
  double value = 0.0;
  const auto [end, ec] = std::from_chars(first, last, value);
  if (ec == std::errc::result_out_of_range && end == last)
    fail("expected a finite number, got '" + text + "' (out of range)");
  if (ec != std::errc() || end != last || first == last) fail("expected a number, got '" + text + "'");
  if (!std::isfinite(value)) fail("expected a finite number, got '" + text + "'");
  return value;
}

double YamlNode::asPositive() const {
  const double value = asNumber();
  if (!(value > 0.0)) fail("must be > 0, got " + node_.Scalar());
  return value;
}

double YamlNode::asNonNegative() const {
  const double value = asNumber();
  if (value < 0.0) fail("must be >= 0, got " + node_.Scalar());
  return value;
}

long YamlNode::asInteger() const {
  if (!node_.IsScalar()) fail("expected an integer, got " + describe());
  const std::string& text = node_.Scalar();
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (first != last && *first == '+') ++first;
  long value = 0;
  const auto [end, ec] = std::from_chars(first, last, value);
  if (ec == std::errc::result_out_of_range) fail("integer out of range: '" + text + "'");
  if (ec != std::errc() || end != last || first == last) fail("expected an integer, got '" + text + "'");
  return value;
}

bool YamlNode::asBool() const {
  bool value = false;
  if (!node_.IsScalar() || !YAML::convert<bool>::decode(node_, value))
    fail("expected true or false, got " + describe());
  return value;
}

std::string YamlNode::asString() const {
  if (!node_.IsScalar()) fail("expected a text value, got " + describe());
  return node_.Scalar();
}

Eigen::Vector2d YamlNode::asVec2() const {
  if (!node_.IsSequence() || node_.size() != 2)
    fail("expected a list of 2 numbers [x, y], got " + describe() +
         (node_.IsSequence() ? " of " + std::to_string(node_.size()) : std::string()));
  const auto elements = items();
  return {elements[0].asNumber(), elements[1].asNumber()};
}

Eigen::Vector3d YamlNode::asVec3() const {
  if (!node_.IsSequence() || node_.size() != 3)
    fail("expected a list of 3 numbers [x, y, z], got " + describe() +
         (node_.IsSequence() ? " of " + std::to_string(node_.size()) : std::string()));
  const auto elements = items();
  return {elements[0].asNumber(), elements[1].asNumber(), elements[2].asNumber()};
}

double YamlNode::number(const std::string& key, double fallback) const {
  const auto value = find(key);
  return value ? value->asNumber() : fallback;
}

double YamlNode::positive(const std::string& key, double fallback) const {
  const auto value = find(key);
  return value ? value->asPositive() : fallback;
}

double YamlNode::nonNegative(const std::string& key, double fallback) const {
  const auto value = find(key);
  return value ? value->asNonNegative() : fallback;
}

long YamlNode::integer(const std::string& key, long fallback) const {
  const auto value = find(key);
  return value ? value->asInteger() : fallback;
}

bool YamlNode::flag(const std::string& key, bool fallback) const {
  const auto value = find(key);
  return value ? value->asBool() : fallback;
}

std::string YamlNode::string(const std::string& key, const std::string& fallback) const {
  const auto value = find(key);
  return value ? value->asString() : fallback;
}

void YamlNode::allowKeys(std::initializer_list<const char*> allowed) const {
  if (node_.IsNull()) return;
  if (!node_.IsMap()) fail("expected a map, got " + describe());
  std::set<std::string> seen;
  for (const auto& entry : node_) {
    const YamlNode key(entry.first, source_, path_);
    if (!entry.first.IsScalar()) key.fail("a field name must be plain text, got " + key.describe());
    const std::string name = entry.first.Scalar();
    const YamlNode named(entry.first, source_, childPath(name));
    if (!seen.insert(name).second) named.fail("duplicate field '" + name + "'");
    bool known = false;
    std::string closest;
    std::size_t closest_distance = name.size() + 100;
    for (const char* candidate : allowed) {
      if (name == candidate) {
        known = true;
        break;
      }
      const std::size_t distance = editDistance(lower(name), lower(candidate));
      if (distance < closest_distance) {
        closest_distance = distance;
        closest = candidate;
      }
    }
    if (known) continue;
    // Suggest a near key (a typo or two, one for very short names); otherwise list what is allowed.
    const std::size_t tolerance = name.size() <= 3 ? 1 : std::max<std::size_t>(2, name.size() / 3);
    if (!closest.empty() && closest_distance <= tolerance)
      named.fail("unknown field '" + name + "' (did you mean '" + closest + "'?)");
    std::string list;
    for (const char* candidate : allowed) list += (list.empty() ? "" : ", ") + std::string(candidate);
    named.fail("unknown field '" + name + "' (allowed: " + list + ")");
  }
}

}  // namespace mloco::core
