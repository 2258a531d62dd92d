#include "core/model/yaml_document.hpp"

#include <fmt/format.h>
#include <yaml.h>

#include <algorithm>
#include <fstream>
#include <functional>

#include "core/model/input_error.hpp"

namespace cti {

// Nodes in one array; a container's children are a slice of `kids` (a mapping's alternate key,
// value), a scalar's text a slice of `text`.
class YamlDocument {
 public:
  struct Slot {
    std::uint32_t a = 0, b = 0;  // scalar: text offset, length; container: kids offset, count
    std::uint32_t line = 0;
    YamlNode::Kind kind = YamlNode::Kind::Null;
    bool quoted = false;
  };
  std::vector<Slot> nodes;
  std::vector<std::uint32_t> kids;
  std::string text;

  std::string_view scalar(std::uint32_t i) const {
    const Slot& s = nodes[i];
    return s.kind == YamlNode::Kind::Scalar ? std::string_view(text).substr(s.a, s.b) : std::string_view();
  }
};

YamlNode::Kind YamlNode::kind() const { return doc_ ? doc_->nodes[index_].kind : Kind::Undefined; }

std::string_view YamlNode::scalar_view() const { return doc_ ? doc_->scalar(index_) : std::string_view(); }

bool YamlNode::quoted() const { return doc_ && doc_->nodes[index_].quoted; }

int YamlNode::line() const { return doc_ ? static_cast<int>(doc_->nodes[index_].line) : 0; }

std::size_t YamlNode::size() const {
  if (!doc_) return 0;
  const YamlDocument::Slot& s = doc_->nodes[index_];
  if (s.kind == Kind::Sequence) return s.b;
  if (s.kind == Kind::Map) return s.b / 2;
  return 0;
}

YamlNode YamlNode::operator[](std::size_t index) const {
  if (!IsSequence() || index >= size()) return {};
  return YamlNode(doc_, doc_->kids[doc_->nodes[index_].a + index]);
}

YamlNode YamlNode::operator[](std::string_view key) const {
  if (!IsMap()) return {};
  const YamlDocument::Slot& s = doc_->nodes[index_];
  for (std::uint32_t i = 0; i < s.b; i += 2)
    if (doc_->scalar(doc_->kids[s.a + i]) == key) return YamlNode(doc_, doc_->kids[s.a + i + 1]);
  return {};
}

YamlNode::Entry YamlNode::entry(std::size_t i) const {
  if (!IsMap() || i >= size()) return {};
  const std::uint32_t at = doc_->nodes[index_].a + 2 * static_cast<std::uint32_t>(i);
  return {YamlNode(doc_, doc_->kids[at]), YamlNode(doc_, doc_->kids[at + 1])};
}

YamlNode::Entry YamlNode::EntryIterator::operator*() const { return map_->entry(i_); }

YamlDocumentBuilder::YamlDocumentBuilder(std::string name, YamlLimits limits)
    : name_(std::move(name)), limits_(limits), doc_(std::make_shared<YamlDocument>()) {}

YamlDocumentBuilder::~YamlDocumentBuilder() = default;

std::uint32_t YamlDocumentBuilder::add(YamlNode::Kind kind, int line) {
  if (doc_->nodes.size() >= limits_.max_nodes)
    throw InputError(name_, line, "",
                     fmt::format("the document has more than {} values; scenario and experiment files are "
                                 "limited to that many",
                                 limits_.max_nodes));
  if (open_.empty() && has_root_) throw InputError(name_, line, "", "a second top-level value");
  const auto index = static_cast<std::uint32_t>(doc_->nodes.size());
  YamlDocument::Slot s;
  s.kind = kind;
  s.line = static_cast<std::uint32_t>(std::max(line, 0));
  doc_->nodes.push_back(s);
  if (open_.empty()) has_root_ = true;
  else pending_.push_back(index);
  return index;
}

void YamlDocumentBuilder::scalar(std::string_view text, bool quoted, int line) {
  const std::uint32_t i = add(YamlNode::Kind::Scalar, line);
  YamlDocument::Slot& s = doc_->nodes[i];
  s.a = static_cast<std::uint32_t>(doc_->text.size());
  s.b = static_cast<std::uint32_t>(text.size());
  s.quoted = quoted;
  doc_->text.append(text);
}

void YamlDocumentBuilder::reserve(size_t nodes, size_t text) {
  doc_->nodes.reserve(nodes);
  doc_->kids.reserve(nodes);
  pending_.reserve(nodes);
  doc_->text.reserve(text);
}

void YamlDocumentBuilder::null(int line) { add(YamlNode::Kind::Null, line); }

void YamlDocumentBuilder::begin_sequence(int line) {
  if (static_cast<int>(open_.size()) >= limits_.max_depth)
    throw InputError(name_, line, "", fmt::format("nested deeper than {} levels", limits_.max_depth));
  const std::uint32_t i = add(YamlNode::Kind::Sequence, line);
  open_.push_back({i, pending_.size()});
}

void YamlDocumentBuilder::begin_map(int line) {
  if (static_cast<int>(open_.size()) >= limits_.max_depth)
    throw InputError(name_, line, "", fmt::format("nested deeper than {} levels", limits_.max_depth));
  const std::uint32_t i = add(YamlNode::Kind::Map, line);
  open_.push_back({i, pending_.size()});
}

void YamlDocumentBuilder::end() {
  const Open o = open_.back();
  open_.pop_back();
  YamlDocument::Slot& s = doc_->nodes[o.node];
  s.a = static_cast<std::uint32_t>(doc_->kids.size());
  s.b = static_cast<std::uint32_t>(pending_.size() - o.first_pending);
  doc_->kids.insert(doc_->kids.end(), pending_.begin() + static_cast<long>(o.first_pending), pending_.end());
  pending_.resize(o.first_pending);
  if (s.kind == YamlNode::Kind::Map) check_keys(o.node);
}

void YamlDocumentBuilder::append(const YamlNode& node) {
  switch (node.kind()) {
    case YamlNode::Kind::Scalar: scalar(node.scalar_view(), node.quoted(), node.line()); break;
    case YamlNode::Kind::Sequence:
      begin_sequence(node.line());
      for (size_t i = 0; i < node.size(); ++i) append(node[i]);
      end();
      break;
    case YamlNode::Kind::Map:
      begin_map(node.line());
      for (const auto& kv : node) {
        append(kv.first);
        append(kv.second);
      }
      end();
      break;
    default: null(node.line()); break;
  }
}

// The key path of the container last added to the innermost open one ("" for the root).
std::string YamlDocumentBuilder::path_of_open_containers() const {
  std::string path;
  for (size_t j = 0; j < open_.size(); ++j) {
    const size_t child = j + 1 < open_.size() ? open_[j + 1].first_pending - 1 : pending_.size() - 1;
    const YamlDocument::Slot& s = doc_->nodes[open_[j].node];
    if (s.kind == YamlNode::Kind::Map) {
      const std::string key(doc_->scalar(pending_[child - 1]));
      path += path.empty() ? key : "." + key;
    } else {
      path += fmt::format("[{}]", child - open_[j].first_pending);
    }
  }
  return path;
}

// A repeated key would silently lose one of its values: refused, naming both lines.
void YamlDocumentBuilder::check_keys(std::uint32_t map) const {
  const YamlDocument::Slot& s = doc_->nodes[map];
  const std::uint32_t n = s.b / 2;
  auto key = [&](std::uint32_t i) { return doc_->scalar(doc_->kids[s.a + 2 * i]); };
  auto fail = [&](std::uint32_t first, std::uint32_t second) {
    const std::string path = path_of_open_containers();
    const std::string k(key(second));
    const int first_line = static_cast<int>(doc_->nodes[doc_->kids[s.a + 2 * first]].line);
    throw InputError(name_, static_cast<int>(doc_->nodes[doc_->kids[s.a + 2 * second]].line),
                     path.empty() ? k : path + "." + k,
                     first_line > 0 ? fmt::format("duplicate key (first given on line {})", first_line)
                                    : std::string("duplicate key"));
  };
  if (n <= 16) {
    for (std::uint32_t j = 1; j < n; ++j)
      for (std::uint32_t i = 0; i < j; ++i)
        if (key(i) == key(j)) fail(i, j);
    return;
  }
  // Open addressing over the entries' indices: 8 bytes per entry, where a node-based map
  // would take 40 (a 20 MB file can hold a mapping of 10^6 keys).
  std::size_t cap = 64;
  while (cap < 2 * static_cast<std::size_t>(n)) cap *= 2;
  std::vector<std::uint32_t> slots(cap, 0);  // entry + 1; 0 is empty
  const std::hash<std::string_view> hash;
  for (std::uint32_t j = 0; j < n; ++j) {
    for (std::size_t h = hash(key(j)) & (cap - 1);; h = (h + 1) & (cap - 1)) {
      if (slots[h] == 0) {
        slots[h] = j + 1;
        break;
      }
      if (key(slots[h] - 1) == key(j)) fail(slots[h] - 1, j);
    }
  }
}

YamlNode YamlDocumentBuilder::finish() {
  if (!open_.empty()) throw InputError(name_, 0, "", "the document ends inside a sequence or mapping");
  if (!has_root_) null(0);
  return YamlNode(doc_, 0);
}

namespace {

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

// YAML's spellings of null, for a plain (unquoted) scalar.
bool is_null_text(std::string_view t) { return t.empty() || t == "~" || t == "null" || t == "Null" || t == "NULL"; }

struct Parser {
  yaml_parser_t p;
  yaml_event_t e;
  bool has_event = false;
  Parser() { yaml_parser_initialize(&p); }
  ~Parser() {
    if (has_event) yaml_event_delete(&e);
    yaml_parser_delete(&p);
  }
};

}  // namespace

YamlNode parse_yaml_text(const std::string& text, const std::string& name, const YamlLimits& limits) {
  if (const size_t bad = first_invalid_utf8(text); bad != std::string::npos) {
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(bad), '\n'));
    throw InputError(name, line, "",
                     fmt::format("byte {} (0x{:02X}) is not valid UTF-8; YAML files must be UTF-8 text", bad,
                                 static_cast<unsigned>(static_cast<unsigned char>(text[bad]))));
  }
  YamlDocumentBuilder b(name, limits);
  // Every node takes at least one byte of text: room reserved, never moved (pages that are
  // never written take no memory).
  b.reserve(std::min(limits.max_nodes, text.size() + 2), text.size());
  Parser parser;
  yaml_parser_set_input_string(&parser.p, reinterpret_cast<const unsigned char*>(text.data()), text.size());
  // Which open containers are mappings, and whether the next child of each is a key.
  std::vector<bool> in_map, at_key;
  auto key_position = [&] { return !in_map.empty() && in_map.back() && at_key.back(); };
  auto added = [&] {
    if (!in_map.empty() && in_map.back()) at_key.back() = !at_key.back();
  };
  bool done = false;
  while (!done) {
    if (!yaml_parser_parse(&parser.p, &parser.e)) {
      const yaml_parser_t& p = parser.p;
      std::string problem = p.problem ? p.problem : "unreadable";
      if (p.context)
        problem += fmt::format(" ({} that starts on line {})", p.context, p.context_mark.line + 1);
      throw InputError(name, static_cast<int>(p.problem_mark.line) + 1, "", "malformed YAML: " + problem);
    }
    parser.has_event = true;
    const yaml_event_t& e = parser.e;
    const int line = static_cast<int>(e.start_mark.line) + 1;
    switch (e.type) {
      case YAML_SCALAR_EVENT: {
        const std::string_view t(reinterpret_cast<const char*>(e.data.scalar.value), e.data.scalar.length);
        const bool plain = e.data.scalar.style == YAML_PLAIN_SCALAR_STYLE;
        if (plain && !key_position() && is_null_text(t)) b.null(line);
        else b.scalar(t, !plain, line);
        added();
        break;
      }
      case YAML_SEQUENCE_START_EVENT:
      case YAML_MAPPING_START_EVENT:
        if (key_position()) throw InputError(name, line, "", "a mapping key must be a name, not a sequence or mapping");
        if (e.type == YAML_SEQUENCE_START_EVENT) b.begin_sequence(line);
        else b.begin_map(line);
        in_map.push_back(e.type == YAML_MAPPING_START_EVENT);
        at_key.push_back(true);
        break;
      case YAML_SEQUENCE_END_EVENT:
      case YAML_MAPPING_END_EVENT:
        b.end();
        in_map.pop_back();
        at_key.pop_back();
        added();
        break;
      case YAML_ALIAS_EVENT:
        // An alias shares a subtree, and every walk over it visits it once per alias: ten levels
        // of nine aliases make 9^10 visits of a 1 kB file. These files have no use for them.
        throw InputError(name, line, "",
                         "aliases (*name) are not allowed in scenario and experiment files; write the value out");
      case YAML_DOCUMENT_END_EVENT:  // like yaml-cpp's Load: the first document only
      case YAML_STREAM_END_EVENT: done = true; break;
      default: break;
    }
    yaml_event_delete(&parser.e);
    parser.has_event = false;
  }
  return b.finish();
}

YamlNode parse_yaml_file(const std::string& file, const YamlLimits& limits) {
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  if (!in) throw InputError(file, 0, "", "cannot open file");
  // Read in one piece: a stringstream would hold two more copies of a large file.
  std::string text(static_cast<size_t>(std::max<std::streamoff>(in.tellg(), 0)), '\0');
  in.seekg(0);
  if (!in.read(text.data(), static_cast<std::streamsize>(text.size())))
    throw InputError(file, 0, "", "cannot read file");
  return parse_yaml_text(text, file, limits);
}

}  // namespace cti
