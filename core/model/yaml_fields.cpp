#include "core/model/yaml_fields.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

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

const char* type_name(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null: return "null";
    case YAML::NodeType::Scalar: return "a scalar";
    case YAML::NodeType::Sequence: return "a sequence";
    case YAML::NodeType::Map: return "a mapping";
    default: return "undefined";
  }
}

}  // namespace

YamlMap::YamlMap(const YAML::Node& node, std::string file, std::string path)
    : node_(node), file_(std::move(file)), path_(std::move(path)) {
  if (!node_.IsMap())
    throw InputError(file_, line(), path_.empty() ? "(document)" : path_,
                     fmt::format("expected a mapping, got {}", type_name(node_)));
}

int YamlMap::line() const { return node_.Mark().line >= 0 ? node_.Mark().line + 1 : 0; }

int YamlMap::line_of(const std::string& key) const {
  const YAML::Node n = node_[key];
  if (n && n.Mark().line >= 0) return n.Mark().line + 1;
  return line();
}

std::string YamlMap::key_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void YamlMap::fail(const std::string& key, const std::string& problem) const {
  throw InputError(file_, line_of(key), key_path(key), problem);
}

bool YamlMap::has(const std::string& key) const {
  const YAML::Node n = node_[key];
  return n && !n.IsNull();
}

YAML::Node YamlMap::child(const std::string& key) const {
  used_.insert(key);
  const YAML::Node n = node_[key];
  if (!n || n.IsNull()) throw InputError(file_, line(), key_path(key), "missing required key");
  return n;
}

YAML::Node YamlMap::raw(const std::string& key) const {
  used_.insert(key);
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

double to_number(const YamlMap& m, const std::string& key, const YAML::Node& n) {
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
  used_.insert(key);
  return has(key) ? number(key) : fallback;
}

std::optional<double> YamlMap::optional_number(const std::string& key) const {
  used_.insert(key);
  if (!has(key)) return std::nullopt;
  return number(key);
}

int YamlMap::integer(const std::string& key) const {
  const YAML::Node n = child(key);
  const double v = to_number(*this, key, n);
  if (v != std::floor(v) || std::abs(v) > 1e9)
    fail(key, fmt::format("expected an integer, got '{}'", n.Scalar()));
  return static_cast<int>(v);
}

int YamlMap::integer_or(const std::string& key, int fallback) const {
  used_.insert(key);
  return has(key) ? integer(key) : fallback;
}

bool YamlMap::boolean_or(const std::string& key, bool fallback) const {
  used_.insert(key);
  if (!has(key)) return fallback;
  const YAML::Node n = child(key);
  bool b = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, b))
    fail(key, fmt::format("expected true or false, got '{}'", n.IsScalar() ? n.Scalar() : type_name(n)));
  return b;
}

std::string YamlMap::string(const std::string& key) const {
  const YAML::Node n = child(key);
  if (!n.IsScalar()) fail(key, fmt::format("expected a string, got {}", type_name(n)));
  return n.Scalar();
}

std::string YamlMap::string_or(const std::string& key, const std::string& fallback) const {
  used_.insert(key);
  return has(key) ? string(key) : fallback;
}

Vec2 YamlMap::point(const std::string& key) const {
  const YAML::Node n = child(key);
  if (!n.IsSequence() || n.size() != 2)
    fail(key, fmt::format("expected a point [x, y], got {}", n.IsSequence()
                                                                  ? fmt::format("{} values", n.size())
                                                                  : type_name(n)));
  Vec2 p;
  for (int i = 0; i < 2; ++i) {
    const YAML::Node c = n[i];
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
  used_.insert(key);
  if (!has(key)) return std::nullopt;
  return map(key);
}

std::vector<YamlMap> YamlMap::sequence_of_maps(const std::string& key, bool allow_missing) const {
  used_.insert(key);
  if (allow_missing && !has(key)) return {};
  const YAML::Node n = child(key);
  if (!n.IsSequence()) fail(key, fmt::format("expected a sequence, got {}", type_name(n)));
  std::vector<YamlMap> out;
  for (size_t i = 0; i < n.size(); ++i)
    out.emplace_back(n[i], file_, fmt::format("{}[{}]", key_path(key), i));
  return out;
}

void YamlMap::reject_unknown_keys() const {
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    if (used_.count(key)) continue;
    // Suggest only close matches.
    const std::string best = nearest_name(key, std::vector<std::string>(used_.begin(), used_.end()), 3);
    const int ln = kv.first.Mark().line >= 0 ? kv.first.Mark().line + 1 : line();
    throw InputError(file_, ln, key_path(key),
                     best.empty() ? "unknown key"
                                  : fmt::format("unknown key (did you mean '{}'?)", best));
  }
}

namespace {

// yaml-cpp keeps both entries of a repeated key and lookups find the first, so a repeated
// key (or section) would silently lose one of its values: reject it, naming both lines.
void reject_duplicate_keys(const YAML::Node& node, const std::string& name, const std::string& path) {
  if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i)
      reject_duplicate_keys(node[i], name, fmt::format("{}[{}]", path, i));
    return;
  }
  if (!node.IsMap()) return;
  std::map<std::string, int> first_line;
  for (const auto& kv : node) {
    const int ln = kv.first.Mark().line >= 0 ? kv.first.Mark().line + 1 : 0;
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : YAML::Dump(kv.first);
    const std::string key_path = path.empty() ? key : path + "." + key;
    const auto [it, inserted] = first_line.emplace(key, ln);
    if (!inserted)
      throw InputError(name, ln, key_path,
                       it->second > 0 ? fmt::format("duplicate key (first given on line {})", it->second)
                                      : std::string("duplicate key"));
    reject_duplicate_keys(kv.second, name, key_path);
  }
}

// yaml-cpp shares an aliased node instead of copying it, but every walk over the tree (the
// duplicate-key check, the readers) visits it once per alias: ten levels of nine aliases
// make 9^10 visits of a 1 kB file. Scenario and experiment files have no use for aliases, so
// the first one is refused, from the parser's events, before any tree is built.
struct AliasFound {
  YAML::Mark mark;
};

class AliasRefuser : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { throw AliasFound{mark}; }
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

void reject_aliases(const std::string& text, const std::string& name) {
  // An alias is written with '*': text without one has none, and skips the second parse.
  if (text.find('*') == std::string::npos) return;
  std::istringstream in(text);
  YAML::Parser parser(in);
  AliasRefuser refuser;
  try {
    parser.HandleNextDocument(refuser);
  } catch (const AliasFound& a) {
    throw InputError(name, a.mark.line >= 0 ? a.mark.line + 1 : 0, "",
                     "aliases (*name) are not allowed in scenario and experiment files; write the value out");
  } catch (const YAML::ParserException&) {
    // Malformed text: YAML::Load reports it with its line.
  }
}

// The byte offset of the first byte that is not part of well-formed UTF-8 (no overlong
// forms, surrogates or code points beyond U+10FFFF), or npos. YAML text is Unicode, and ids and
// names go into JSON, which has no way to carry such bytes.
size_t first_invalid_utf8(const std::string& s) {
  size_t i = 0;
  const size_t n = s.size();
  while (i < n) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    size_t len;
    unsigned lo = 0x80, hi = 0xBF;  // the allowed range of the second byte
    if (c < 0x80) len = 1;
    else if (c >= 0xC2 && c <= 0xDF) len = 2;
    else if (c == 0xE0) len = 3, lo = 0xA0;
    else if (c >= 0xE1 && c <= 0xEC) len = 3;
    else if (c == 0xED) len = 3, hi = 0x9F;
    else if (c >= 0xEE && c <= 0xEF) len = 3;
    else if (c == 0xF0) len = 4, lo = 0x90;
    else if (c >= 0xF1 && c <= 0xF3) len = 4;
    else if (c == 0xF4) len = 4, hi = 0x8F;
    else return i;
    if (i + len > n) return i;
    for (size_t k = 1; k < len; ++k) {
      const unsigned char b = static_cast<unsigned char>(s[i + k]);
      if (b < (k == 1 ? lo : 0x80) || b > (k == 1 ? hi : 0xBF)) return i;
    }
    i += len;
  }
  return std::string::npos;
}

}  // namespace

YAML::Node parse_yaml_text(const std::string& text, const std::string& name) {
  if (const size_t bad = first_invalid_utf8(text); bad != std::string::npos) {
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(bad), '\n'));
    throw InputError(name, line, "",
                     fmt::format("byte {} (0x{:02X}) is not valid UTF-8; YAML files must be UTF-8 text", bad,
                                 static_cast<unsigned>(static_cast<unsigned char>(text[bad]))));
  }
  reject_aliases(text, name);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(name, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "malformed YAML: " + e.msg);
  }
  reject_duplicate_keys(root, name, "");
  return root;
}

int line_of_key_path(const YAML::Node& root, const std::string& key, int fallback) {
  int line = fallback;
  // A YAML::Node is a reference: `node = child` would write child into the tree; reset() rebinds.
  YAML::Node node;
  node.reset(root);
  size_t pos = 0;
  while (pos < key.size() && node && node.IsMap()) {
    const size_t end = key.find_first_of(".[", pos);
    const YAML::Node& here = node;  // const lookups never add the key
    const YAML::Node child = here[key.substr(pos, end == std::string::npos ? std::string::npos : end - pos)];
    if (!child) break;
    node.reset(child);
    if (node.Mark().line >= 0) line = node.Mark().line + 1;
    pos = end == std::string::npos ? key.size() : end;
    while (pos < key.size() && key[pos] == '[') {
      const size_t close = key.find(']', pos);
      const size_t idx = std::stoul(key.substr(pos + 1, close - pos - 1));
      if (!node.IsSequence() || idx >= node.size()) {
        pos = key.size();
        break;
      }
      node.reset(static_cast<const YAML::Node&>(node)[idx]);
      if (node.Mark().line >= 0) line = node.Mark().line + 1;
      pos = close + 1;
    }
    if (pos < key.size() && key[pos] == '.') ++pos;
  }
  return line;
}

YAML::Node parse_yaml_file(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file, 0, "", "cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_yaml_text(ss.str(), file);
}

}  // namespace cti
