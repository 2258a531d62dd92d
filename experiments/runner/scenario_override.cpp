#include "experiments/runner/scenario_override.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "core/model/number_text.hpp"

namespace cti {

namespace {

void set_key_path(YAML::Node node, const std::vector<KeySegment>& segs, size_t i, const YAML::Node& value) {
  const KeySegment& seg = segs[i];
  const bool last = i + 1 == segs.size();
  const std::string here = [&] {
    std::string s;
    for (size_t j = 0; j <= i; ++j) s += (j ? "." : "") + segs[j].name;
    return s;
  }();
  if (!node.IsMap()) throw std::invalid_argument(fmt::format("'{}' is not inside a mapping", here));
  if (seg.index == KeySegment::kNone) {
    if (last) {
      node[seg.name] = YAML::Clone(value);
      return;
    }
    YAML::Node child = node[seg.name];
    if (!child || child.IsNull()) {
      node[seg.name] = YAML::Node(YAML::NodeType::Map);
      child = node[seg.name];
    }
    if (!child.IsMap()) throw std::invalid_argument(fmt::format("'{}' is not a mapping, so it has no key '{}'", here, segs[i + 1].name));
    set_key_path(child, segs, i + 1, value);
    return;
  }
  YAML::Node list = node[seg.name];
  if (!list || !list.IsSequence()) throw std::invalid_argument(fmt::format("'{}' is not a list in the scenario", here));
  auto apply = [&](size_t k) {
    if (last) {
      list[k] = YAML::Clone(value);
    } else {
      set_key_path(list[k], segs, i + 1, value);
    }
  };
  if (seg.index == KeySegment::kAll) {
    for (size_t k = 0; k < list.size(); ++k) apply(k);
  } else {
    if (static_cast<size_t>(seg.index) >= list.size())
      throw std::invalid_argument(fmt::format("index {} is out of range: '{}' has {} entries", seg.index, here, list.size()));
    apply(static_cast<size_t>(seg.index));
  }
}

}  // namespace

void set_key_path(YAML::Node doc, const std::vector<KeySegment>& segs, const YAML::Node& value) {
  set_key_path(doc, segs, 0, value);
}

void apply_override(YAML::Node doc, const ScenarioOverride& o) {
  if (o.key == "simulation.latency" && o.value.IsScalar()) {
    const std::string t = o.value.Scalar();
    if (parse_number(t)) {
      set_key_path(doc, parse_key_path("simulation.latency"), YAML::Node("fixed"));
      set_key_path(doc, parse_key_path("simulation.latency_s"), o.value);
      return;
    }
    if (t.rfind("measured:", 0) == 0) {
      set_key_path(doc, parse_key_path("simulation.latency"), YAML::Node("measured"));
      set_key_path(doc, parse_key_path("simulation.latency_factor"), YAML::Node(t.substr(9)));
      return;
    }
  }
  set_key_path(doc, parse_key_path(o.key), o.value);
}

bool key_matches(const std::string& pattern, const std::string& key, bool sibling) {
  std::vector<KeySegment> p, k;
  try {
    p = parse_key_path(pattern);
    k = parse_key_path(key);
  } catch (const std::invalid_argument&) {
    return false;
  }
  if (sibling) {
    if (p.size() < 2 || p.size() != k.size()) return false;
    p.pop_back(), k.pop_back();
  }
  if (p.size() > k.size()) return false;
  for (size_t i = 0; i < p.size(); ++i) {
    if (p[i].name != k[i].name) return false;
    if (p[i].index == KeySegment::kAll || p[i].index == k[i].index) continue;
    if (i + 1 == p.size() && p[i].index == KeySegment::kNone) continue;  // "vehicles" covers "vehicles[2]"
    return false;
  }
  return true;
}

}  // namespace cti
