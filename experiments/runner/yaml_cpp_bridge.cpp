#include "experiments/runner/yaml_cpp_bridge.hpp"
#include "core/model/input_error.hpp"

namespace cti {

YAML::Node to_yaml_cpp(const YamlNode& node) {
  switch (node.kind()) {
    case YamlNode::Kind::Scalar: return YAML::Node(node.Scalar());
    case YamlNode::Kind::Sequence: {
      YAML::Node out(YAML::NodeType::Sequence);
      for (size_t i = 0; i < node.size(); ++i) out.push_back(to_yaml_cpp(node[i]));
      return out;
    }
    case YamlNode::Kind::Map: {
      YAML::Node out(YAML::NodeType::Map);
      for (const auto& kv : node) out[kv.first.Scalar()] = to_yaml_cpp(kv.second);
      return out;
    }
    case YamlNode::Kind::Null: return YAML::Node(YAML::NodeType::Null);
    default: return YAML::Node();
  }
}

void copy_into(YamlDocumentBuilder& b, const YAML::Node& node) {
  const int line = node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
  switch (node.Type()) {
    case YAML::NodeType::Scalar: b.scalar(node.Scalar(), node.Tag() == "!", line); break;
    case YAML::NodeType::Sequence:
      b.begin_sequence(line);
      for (const YAML::Node& e : node) copy_into(b, e);
      b.end();
      break;
    case YAML::NodeType::Map:
      b.begin_map(line);
      for (const auto& kv : node) {
        copy_into(b, kv.first);
        copy_into(b, kv.second);
      }
      b.end();
      break;
    default: b.null(line); break;
  }
}

YamlNode from_yaml_cpp(const YAML::Node& node, const std::string& name) {
  YamlDocumentBuilder b(name);
  copy_into(b, node);
  return b.finish();
}

YAML::Node parse_editable_yaml(const std::string& text, const std::string& name) {
  parse_yaml_text(text, name);
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    // libyaml accepted what yaml-cpp does not: rare corners of the grammar.
    throw InputError(name, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "malformed YAML: " + e.msg);
  }
}

}  // namespace cti
