#pragma once
// A strict reader over yaml-cpp for mloco's input files. Every node remembers the file it came from and
// its path from the root ("branches[2].radius"), so that any rejected value becomes an InputError that
// names the file, the field and the reason. Numbers must be finite (.nan/.inf are refused), unknown keys
// are refused with a spelling suggestion, and where yaml-cpp knows it the reason ends with the line
// (" (line 12)", 1-based).
#include <yaml-cpp/yaml.h>
#include <Eigen/Core>

#include <initializer_list>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace mloco::core {

class YamlNode {
 public:
  /// Reads and parses `path`. Missing file -> InputError(path, "", ..., ExitCode::MissingFile);
  /// a YAML syntax error -> InputError naming its line and column.
  static YamlNode loadFile(const std::string& path);
  /// Parses `text`; `source` is the name used in error messages (a file name or e.g. "<default>").
  static YamlNode parse(const std::string& text, const std::string& source);

  const std::string& source() const { return source_; }
  /// Field path from the root, "" for the root itself.
  const std::string& path() const { return path_; }
  /// 1-based line of this node in its source, 0 if unknown.
  int line() const;

  bool isMap() const { return node_.IsMap(); }
  bool isSequence() const { return node_.IsSequence(); }
  bool isScalar() const { return node_.IsScalar(); }
  /// True for an empty value (`key:` with nothing after it, `~`, `null`) or an empty document.
  bool isNull() const { return node_.IsNull(); }

  /// True if this is a map holding `key`.
  bool has(const std::string& key) const;
  /// The value of a required key; fails with "missing required field" (or "expected a map").
  YamlNode at(const std::string& key) const;
  /// The value of an optional key, or nullopt if absent. Fails if this node is neither a map nor null.
  std::optional<YamlNode> find(const std::string& key) const;
  /// Elements of a sequence, with paths "key[i]"; fails unless this is a sequence.
  std::vector<YamlNode> items() const;
  /// Entries of a map in file order, each value with path "key"; {} for null; fails for
  /// sequences and scalars, and on a duplicate key.
  std::vector<std::pair<std::string, YamlNode>> entries() const;
  /// Number of elements of a sequence or entries of a map, 0 for scalars and null.
  std::size_t size() const { return node_.size(); }

  /// A finite number; "abc", .nan, .inf fail naming this path.
  double asNumber() const;
  double asPositive() const;     ///< finite and > 0
  double asNonNegative() const;  ///< finite and >= 0
  /// A whole number written without a fraction ("7", "-3"); "7.5" fails.
  long asInteger() const;
  /// true/false (also yes/no, on/off as YAML 1.1 allows).
  bool asBool() const;
  /// A scalar's text; fails for maps, sequences and empty values.
  std::string asString() const;
  Eigen::Vector2d asVec2() const;  ///< [x, y], finite
  Eigen::Vector3d asVec3() const;  ///< [x, y, z], finite

  // Optional keys of a map with a fallback when the key is absent; a present value gets the same
  // checks as the as*() functions.
  double number(const std::string& key, double fallback) const;
  double positive(const std::string& key, double fallback) const;
  double nonNegative(const std::string& key, double fallback) const;
  long integer(const std::string& key, long fallback) const;
  bool flag(const std::string& key, bool fallback) const;
  std::string string(const std::string& key, const std::string& fallback) const;

  /// Requires a map whose keys are all in `allowed` and appear once; otherwise fails with
  /// "unknown field 'radus' (did you mean 'radius'?)" or "duplicate field 'radius'".
  void allowKeys(std::initializer_list<const char*> allowed) const;

  /// Throws InputError(source(), path(), reason) (reason with the line appended when known).
  [[noreturn]] void fail(const std::string& reason) const;

 private:
  YamlNode(YAML::Node node, std::string source, std::string path);
  YamlNode child(const YAML::Node& node, const std::string& path) const;
  std::string childPath(const std::string& key) const;
  std::string describe() const;  ///< "a map", "a sequence", "nothing", "'text'" for messages

  YAML::Node node_;
  std::string source_;
  std::string path_;
};

}  // namespace mloco::core
