#pragma once
// A read-only YAML document tree built from libyaml's events: compact (every node is 16 bytes
// in one array, every scalar's text in one buffer), with each node's line, and without aliases
// (refused while parsing, so nothing is ever expanded). Scenario and experiment files are read
// through it; the experiment runner converts to yaml-cpp only where it edits documents.
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace cti {

class YamlDocument;
struct YamlEntry;

// A node of a YamlDocument: a cheap handle that keeps its document alive. A node that is not
// there (a missing key, an index past the end) is "undefined": false in a boolean context.
class YamlNode {
 public:
  enum class Kind : std::uint8_t { Undefined, Null, Scalar, Sequence, Map };

  YamlNode() = default;

  Kind kind() const;
  bool IsDefined() const { return kind() != Kind::Undefined; }
  bool IsNull() const { return kind() == Kind::Null; }
  bool IsScalar() const { return kind() == Kind::Scalar; }
  bool IsSequence() const { return kind() == Kind::Sequence; }
  bool IsMap() const { return kind() == Kind::Map; }
  explicit operator bool() const { return IsDefined(); }

  // The text of a scalar ("" for any other node).
  std::string Scalar() const { return std::string(scalar_view()); }
  std::string_view scalar_view() const;
  // A scalar written in quotes or as a block (so "null" or "~" in quotes is text, not null).
  bool quoted() const;
  // 1-based line of the node's first character; 0 when unknown.
  int line() const;

  // Elements of a sequence, entries of a mapping; 0 for any other node.
  std::size_t size() const;
  YamlNode operator[](std::size_t index) const;         // sequence element, or undefined
  YamlNode operator[](int index) const { return index < 0 ? YamlNode() : (*this)[static_cast<std::size_t>(index)]; }
  YamlNode operator[](std::string_view key) const;      // mapping value, or undefined
  YamlNode operator[](const char* key) const { return (*this)[std::string_view(key)]; }
  YamlNode operator[](const std::string& key) const { return (*this)[std::string_view(key)]; }

  // A mapping's entries in file order.
  using Entry = YamlEntry;
  class EntryIterator {
   public:
    EntryIterator(const YamlNode* map, std::size_t i) : map_(map), i_(i) {}
    Entry operator*() const;
    EntryIterator& operator++() {
      ++i_;
      return *this;
    }
    bool operator!=(const EntryIterator& o) const { return i_ != o.i_; }

   private:
    const YamlNode* map_;
    std::size_t i_;
  };
  EntryIterator begin() const { return {this, 0}; }
  EntryIterator end() const { return {this, IsMap() ? size() : 0}; }
  Entry entry(std::size_t i) const;

 private:
  friend class YamlDocument;
  friend class YamlDocumentBuilder;
  YamlNode(std::shared_ptr<const YamlDocument> doc, std::uint32_t index) : doc_(std::move(doc)), index_(index) {}
  std::shared_ptr<const YamlDocument> doc_;
  std::uint32_t index_ = 0;
};

struct YamlEntry {
  YamlNode first, second;
};

// How large a document may be: a file within these is parsed in well under a second and 200 MB.
struct YamlLimits {
  std::size_t max_nodes = 4'000'000;  // 16 bytes each, plus 8 while parsing (a 20 MB file of threats has 3 million)
  int max_depth = 200;                // nested sequences and mappings
};

// Parses the first document of `text` (UTF-8). Malformed YAML, an alias, a repeated key, a
// non-scalar key, invalid UTF-8 or a document past the limits is an InputError naming `name`,
// the line and, where there is one, the key path. Empty text is a null root.
YamlNode parse_yaml_text(const std::string& text, const std::string& name, const YamlLimits& limits = {});
YamlNode parse_yaml_file(const std::string& file, const YamlLimits& limits = {});

// The events a tree is built from, for documents that are not parsed from text (the
// experiment runner's edited yaml-cpp documents). Containers are opened, filled and closed;
// a mapping's children alternate key and value.
class YamlDocumentBuilder {
 public:
  explicit YamlDocumentBuilder(std::string name, YamlLimits limits = {});
  ~YamlDocumentBuilder();
  YamlDocumentBuilder(const YamlDocumentBuilder&) = delete;
  YamlDocumentBuilder& operator=(const YamlDocumentBuilder&) = delete;

  void reserve(std::size_t nodes, std::size_t text_bytes);
  void scalar(std::string_view text, bool quoted, int line);
  void null(int line);
  void begin_sequence(int line);
  void begin_map(int line);
  void end();  // closes the innermost open container
  void append(const YamlNode& node);  // a copy of `node` and everything under it
  // The root: the first node added. Throws if containers are still open.
  YamlNode finish();

 private:
  std::uint32_t add(YamlNode::Kind kind, int line);
  void check_keys(std::uint32_t map) const;
  std::string path_of_open_containers() const;
  std::string name_;
  YamlLimits limits_;
  std::shared_ptr<YamlDocument> doc_;
  struct Open {
    std::uint32_t node;
    std::size_t first_pending;
  };
  std::vector<Open> open_;
  std::vector<std::uint32_t> pending_;  // children of the open containers, innermost last
  bool has_root_ = false;
};

}  // namespace cti
