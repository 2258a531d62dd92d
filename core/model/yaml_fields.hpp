#pragma once
// Strict, self-describing reading of YAML mappings: every key read is remembered so that
// unknown keys (typos) are reported instead of silently ignored, and every error carries the
// file, line and full key path.
#include <yaml-cpp/yaml.h>

#include <functional>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/model/geometry.hpp"
#include "core/model/input_error.hpp"

namespace cti {

class YamlMap {
 public:
  // `path` is the key path of this mapping ("" for the document root).
  YamlMap(const YAML::Node& node, std::string file, std::string path);

  bool has(const std::string& key) const;
  double number(const std::string& key) const;                      // required, finite
  double number_or(const std::string& key, double fallback) const;  // optional, finite
  std::optional<double> optional_number(const std::string& key) const;
  int integer(const std::string& key) const;
  int integer_or(const std::string& key, int fallback) const;
  bool boolean_or(const std::string& key, bool fallback) const;
  std::string string(const std::string& key) const;
  std::string string_or(const std::string& key, const std::string& fallback) const;
  Vec2 point(const std::string& key) const;  // [x, y]
  YamlMap map(const std::string& key) const;
  std::optional<YamlMap> optional_map(const std::string& key) const;
  // Each element of a required sequence of mappings.
  std::vector<YamlMap> sequence_of_maps(const std::string& key, bool allow_missing = false) const;
  YAML::Node raw(const std::string& key) const;  // marks the key as used

  // Throws for the first key that was never read, suggesting the nearest known one.
  void reject_unknown_keys() const;

  [[noreturn]] void fail(const std::string& key, const std::string& problem) const;
  std::string key_path(const std::string& key) const;
  const std::string& file() const { return file_; }
  int line() const;
  int line_of(const std::string& key) const;

 private:
  YAML::Node child(const std::string& key) const;  // required; marks used
  YAML::Node node_;
  std::string file_, path_;
  mutable std::set<std::string> used_;
};

// Parses a YAML file (or text, when `text` is given) into a root mapping; malformed YAML is an
// InputError with the parser's line.
YAML::Node parse_yaml_file(const std::string& file);
YAML::Node parse_yaml_text(const std::string& text, const std::string& name);

// The line of the deepest node a key path ("vehicles[1].start", "field.x_max") reaches from
// `root`, or `fallback` when it reaches none.
int line_of_key_path(const YAML::Node& root, const std::string& key, int fallback = 0);

}  // namespace cti
