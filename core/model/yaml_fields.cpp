#include "core/model/yaml_fields.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>

#include "core/model/nearest_name.hpp"
#include "core/model/number_text.hpp"

namespace cti {

std::string input_message(const std::string& file, int line, const std::string& key, const std::string& problem) {
  return fmt::format("{}{}: {}{}", file, line > 0 ? fmt::format(":{}", line) : "", key.empty() ? "" : key + ": ",
                     problem);
}

InputError::InputError(std::string file, int line, std::string key, std::string problem)
    : std::runtime_error(input_message(file, line, key, problem)),
      file_(std::move(file)),
      key_(std::move(key)),
      problem_(std::move(problem)),
      line_(line) {}

namespace {

const char* type_name(const YamlNode& n) {
  switch (n.kind()) {
    case YamlNode::Kind::Null: return "null";
    case YamlNode::Kind::Scalar: return "a scalar";
    case YamlNode::Kind::Sequence: return "a sequence";
    case YamlNode::Kind::Map: return "a mapping";
    default: return "undefined";
  }
}

// YAML 1.1's booleans as yaml-cpp reads them: y/yes/true/on and n/no/false/off, each in lower
// case, upper case or capitalised.
std::optional<bool> to_boolean(std::string_view t) {
  if (t.empty()) return std::nullopt;
  std::string lower(t);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  std::string capital = lower, upper = lower;
  capital[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(capital[0])));
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (t != lower && t != capital && t != upper) return std::nullopt;
  for (const char* yes : {"y", "yes", "true", "on"})
    if (lower == yes) return true;
  for (const char* no : {"n", "no", "false", "off"})
    if (lower == no) return false;
  return std::nullopt;
}

}  // namespace

YamlMap::YamlMap(const YamlNode& node, std::string file, std::string path)
    : YamlMap(node, std::make_shared<const std::string>(std::move(file)), std::move(path)) {}

YamlMap::YamlMap(const YamlNode& node, std::shared_ptr<const std::string> file, std::string path)
    : node_(node), file_(std::move(file)), path_(std::move(path)) {
  used_.reserve(8);
  if (!node_.IsMap())
    throw InputError(*file_, line(), path_.empty() ? "(document)" : path_,
                     fmt::format("expected a mapping, got {}", type_name(node_)));
}

int YamlMap::line() const { return node_.line(); }

int YamlMap::line_of(const std::string& key) const {
  const YamlNode n = node_[key];
  if (n && n.line() > 0) return n.line();
  return line();
}

std::string YamlMap::key_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void YamlMap::fail(const std::string& key, const std::string& problem) const {
  throw InputError(*file_, line_of(key), key_path(key), problem);
}

bool YamlMap::has(const std::string& key) const {
  const YamlNode n = node_[key];
  return n && !n.IsNull();
}

YamlNode YamlMap::child(const std::string& key) const {
  use(key);
  const YamlNode n = node_[key];
  if (!n || n.IsNull()) throw InputError(*file_, line(), key_path(key), "missing required key");
  return n;
}

YamlNode YamlMap::raw(const std::string& key) const {
  use(key);
  return node_[key];
}

namespace {
// YAML's (and C's) spellings of infinity and NaN: numbers, but not ones a value may take.
bool spells_non_finite(std::string t) {
  if (!t.empty() && (t[0] == '+' || t[0] == '-')) t.erase(0, 1);
  if (!t.empty() && t[0] == '.') t.erase(0, 1);
  for (char& c : t) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return t == "inf" || t == "infinity" || t == "nan";
}

double to_number(const YamlMap& m, const std::string& key, const YamlNode& n) {
  if (!n.IsScalar()) m.fail(key, fmt::format("expected a number, got {}", type_name(n)));
  const std::optional<double> v = parse_number(n.Scalar());
  if (!v) {
    if (spells_non_finite(n.Scalar())) m.fail(key, fmt::format("must be finite, got '{}'", n.Scalar()));
    m.fail(key, fmt::format("expected a number, got '{}'", n.Scalar()));
  }
  return *v;
}
}  // namespace

double YamlMap::number(const std::string& key) const { return to_number(*this, key, child(key)); }

double YamlMap::number_or(const std::string& key, double fallback) const {
  use(key);
  return has(key) ? number(key) : fallback;
}

std::optional<double> YamlMap::optional_number(const std::string& key) const {
  use(key);
  if (!has(key)) return std::nullopt;
  return number(key);
}

int YamlMap::integer(const std::string& key) const {
  const YamlNode n = child(key);
  const double v = to_number(*this, key, n);
  if (v != std::floor(v) || std::abs(v) > 1e9)
    fail(key, fmt::format("expected an integer, got '{}'", n.Scalar()));
  return static_cast<int>(v);
}

int YamlMap::integer_or(const std::string& key, int fallback) const {
  use(key);
  return has(key) ? integer(key) : fallback;
}

bool YamlMap::boolean_or(const std::string& key, bool fallback) const {
  use(key);
  if (!has(key)) return fallback;
  const YamlNode n = child(key);
  const std::optional<bool> b = n.IsScalar() ? to_boolean(n.scalar_view()) : std::nullopt;
  if (!b) fail(key, fmt::format("expected true or false, got '{}'", n.IsScalar() ? n.Scalar() : type_name(n)));
  return *b;
}

std::string YamlMap::string(const std::string& key) const {
  const YamlNode n = child(key);
  if (!n.IsScalar()) fail(key, fmt::format("expected a string, got {}", type_name(n)));
  return n.Scalar();
}

std::string YamlMap::string_or(const std::string& key, const std::string& fallback) const {
  use(key);
  return has(key) ? string(key) : fallback;
}

Vec2 YamlMap::point(const std::string& key) const {
  const YamlNode n = child(key);
  if (!n.IsSequence() || n.size() != 2)
    fail(key, fmt::format("expected a point [x, y], got {}", n.IsSequence()
                                                                  ? fmt::format("{} values", n.size())
                                                                  : type_name(n)));
  Vec2 p;
  for (int i = 0; i < 2; ++i) {
    const YamlNode c = n[i];
    const std::optional<double> v = c.IsScalar() ? parse_number(c.Scalar()) : std::nullopt;
    if (!v && c.IsScalar() && spells_non_finite(c.Scalar()))
      fail(key, fmt::format("coordinate {} must be finite, got '{}'", i == 0 ? "x" : "y", c.Scalar()));
    if (!v) fail(key, fmt::format("coordinate {} is not a number", i == 0 ? "x" : "y"));
    p[i] = *v;
  }
  return p;
}

YamlMap YamlMap::map(const std::string& key) const {
  return YamlMap(child(key), file_, key_path(key));
}

std::optional<YamlMap> YamlMap::optional_map(const std::string& key) const {
  use(key);
  if (!has(key)) return std::nullopt;
  return map(key);
}

void YamlMap::for_each_map(const std::string& key, bool allow_missing,
                           const std::function<void(const YamlMap&, size_t)>& read) const {
  use(key);
  if (allow_missing && !has(key)) return;
  const YamlNode n = child(key);
  if (!n.IsSequence()) fail(key, fmt::format("expected a sequence, got {}", type_name(n)));
  const std::string path = key_path(key);
  for (size_t i = 0; i < n.size(); ++i) read(YamlMap(n[i], file_, fmt::format("{}[{}]", path, i)), i);
}

std::vector<YamlMap> YamlMap::sequence_of_maps(const std::string& key, bool allow_missing) const {
  std::vector<YamlMap> out;
  for_each_map(key, allow_missing, [&](const YamlMap& m, size_t) { out.push_back(m); });
  return out;
}

void YamlMap::use(const std::string& key) const {
  if (std::find(used_.begin(), used_.end(), key) == used_.end()) used_.push_back(key);
}

void YamlMap::reject_unknown_keys() const {
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    if (std::find(used_.begin(), used_.end(), key) != used_.end()) continue;
    // Suggest only close matches.
    std::vector<std::string> known = used_;
    std::sort(known.begin(), known.end());
    const std::string best = nearest_name(key, known, 3);
    const int ln = kv.first.line() > 0 ? kv.first.line() : line();
    throw InputError(*file_, ln, key_path(key),
                     best.empty() ? "unknown key"
                                  : fmt::format("unknown key (did you mean '{}'?)", best));
  }
}

int line_of_key_path(const YamlNode& root, const std::string& key, int fallback) {
  int line = fallback;
  YamlNode node = root;
  size_t pos = 0;
  while (pos < key.size() && node.IsMap()) {
    const size_t end = key.find_first_of(".[", pos);
    const YamlNode child = node[key.substr(pos, end == std::string::npos ? std::string::npos : end - pos)];
    if (!child) break;
    node = child;
    if (node.line() > 0) line = node.line();
    pos = end == std::string::npos ? key.size() : end;
    while (pos < key.size() && key[pos] == '[') {
      const size_t close = key.find(']', pos);
      const size_t idx = std::stoul(key.substr(pos + 1, close - pos - 1));
      if (!node.IsSequence() || idx >= node.size()) {
        pos = key.size();
        break;
      }
      node = node[idx];
      if (node.line() > 0) line = node.line();
      pos = close + 1;
    }
    if (pos < key.size() && key[pos] == '.') ++pos;
  }
  return line;
}

}  // namespace cti
