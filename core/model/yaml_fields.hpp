#pragma once
// Strict, self-describing reading of YAML mappings: every key read is remembered so that
// unknown keys (typos) are reported instead of silently ignored, and every error carries the
// file, line and full key path.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/model/geometry.hpp"
#include "core/model/input_error.hpp"
#include "core/model/yaml_document.hpp"

namespace cti {

class YamlMap {
 public:
  // `path` is the key path of this mapping ("" for the document root).
  YamlMap(const YamlNode& node, std::string file, std::string path);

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
  // The same, one element at a time (a file of 10^5 threats needs no 10^5 readers at once).
  void for_each_map(const std::string& key, bool allow_missing,
                    const std::function<void(const YamlMap&, size_t)>& read) const;
  YamlNode raw(const std::string& key) const;  // marks the key as used

  // Throws for the first key that was never read, suggesting the nearest known one.
  void reject_unknown_keys() const;

  [[noreturn]] void fail(const std::string& key, const std::string& problem) const;
  std::string key_path(const std::string& key) const;
  const std::string& file() const { return *file_; }
  int line() const;
  int line_of(const std::string& key) const;

 private:
  YamlNode child(const std::string& key) const;  // required; marks used
  YamlNode node_;
  YamlMap(const YamlNode& node, std::shared_ptr<const std::string> file, std::string path);
  std::shared_ptr<const std::string> file_;  // shared by every mapping of the file
  std::string path_;
  void use(const std::string& key) const;
  mutable std::vector<std::string> used_;  // the keys asked for, in order (a few per mapping)
};

// The line of the deepest node a key path ("vehicles[1].start", "field.x_max") reaches from
// `root`, or `fallback` when it reaches none.
int line_of_key_path(const YamlNode& root, const std::string& key, int fallback = 0);

}  // namespace cti
