#pragma once
// The experiment runner edits scenario documents (the swept values written in) with yaml-cpp,
// and reads them, like every file, through cti's own tree (core/model/yaml_document.hpp).
// These convert between the two, keeping each node's line where the source has one.
#include <yaml-cpp/yaml.h>

#include <string>

#include "core/model/yaml_document.hpp"

namespace cti {

YAML::Node to_yaml_cpp(const YamlNode& node);
YamlNode from_yaml_cpp(const YAML::Node& node, const std::string& name);
// Appends `node` (and everything under it) to the open container of `b`, or as its root.
void copy_into(YamlDocumentBuilder& b, const YAML::Node& node);

// A document to edit: checked as strictly as any file (parse_yaml_text's errors), then loaded
// by yaml-cpp, whose nodes keep the lines of `text`.
YAML::Node parse_editable_yaml(const std::string& text, const std::string& name);

}  // namespace cti
