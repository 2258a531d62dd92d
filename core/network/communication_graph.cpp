#include "core/network/communication_graph.hpp"

#include <algorithm>
#include <deque>
#include <map>
#include <stdexcept>

namespace cti {

void CommunicationGraph::link(int a, int b) {
  if (a == b || a < 0 || b < 0 || a >= size() || b >= size())
    throw std::invalid_argument("CommunicationGraph::link: bad pair");
  for (auto [x, y] : {std::pair{a, b}, std::pair{b, a}}) {
    std::vector<int>& n = neighbours_[static_cast<size_t>(x)];
    const auto it = std::lower_bound(n.begin(), n.end(), y);
    if (it == n.end() || *it != y) n.insert(it, y);
  }
}

bool CommunicationGraph::linked(int a, int b) const {
  const std::vector<int>& n = neighbours(a);
  return std::binary_search(n.begin(), n.end(), b);
}

std::vector<std::vector<int>> CommunicationGraph::components() const {
  std::vector<int> label(neighbours_.size(), -1);
  std::vector<std::vector<int>> out;
  for (int s = 0; s < size(); ++s) {
    if (label[static_cast<size_t>(s)] >= 0) continue;
    std::vector<int> group{s};
    label[static_cast<size_t>(s)] = static_cast<int>(out.size());
    for (size_t k = 0; k < group.size(); ++k)
      for (int w : neighbours(group[k]))
        if (label[static_cast<size_t>(w)] < 0) label[static_cast<size_t>(w)] = static_cast<int>(out.size()), group.push_back(w);
    std::sort(group.begin(), group.end());
    out.push_back(std::move(group));
  }
  return out;
}

void CommunicationGraph::breadth_first(int root, std::vector<int>& parent, std::vector<int>& hops) const {
  parent.assign(neighbours_.size(), -1);
  hops.assign(neighbours_.size(), -1);
  std::deque<int> queue{root};
  hops[static_cast<size_t>(root)] = 0;
  while (!queue.empty()) {
    const int v = queue.front();
    queue.pop_front();
    for (int w : neighbours(v))
      if (hops[static_cast<size_t>(w)] < 0) {
        hops[static_cast<size_t>(w)] = hops[static_cast<size_t>(v)] + 1;
        parent[static_cast<size_t>(w)] = v;
        queue.push_back(w);
      }
  }
}

std::vector<int> CommunicationGraph::parents(int root) const {
  std::vector<int> parent, hops;
  breadth_first(root, parent, hops);
  return parent;
}

int CommunicationGraph::eccentricity(int v) const {
  std::vector<int> parent, hops;
  breadth_first(v, parent, hops);
  return *std::max_element(hops.begin(), hops.end());
}

CommunicationGraph communication_graph(const NetworkOptions& network, const std::vector<VehicleSpec>& vehicles,
                                       const std::vector<Vec2>& positions) {
  const int n = static_cast<int>(vehicles.size());
  CommunicationGraph g(n);
  switch (network.topology) {
    case NetworkTopology::AllToAll:
      for (int a = 0; a < n; ++a)
        for (int b = a + 1; b < n; ++b) g.link(a, b);
      break;
    case NetworkTopology::Range:
      if (positions.size() != vehicles.size())
        throw std::invalid_argument("communication_graph: one position per vehicle is needed");
      for (int a = 0; a < n; ++a)
        for (int b = a + 1; b < n; ++b)
          if ((positions[static_cast<size_t>(a)] - positions[static_cast<size_t>(b)]).norm() <= network.range) g.link(a, b);
      break;
    case NetworkTopology::Edges: {
      std::map<std::string, int> index;
      for (int i = 0; i < n; ++i) index[vehicles[static_cast<size_t>(i)].id] = i;
      for (const auto& [a, b] : network.edges) {
        const auto ia = index.find(a), ib = index.find(b);
        if (ia != index.end() && ib != index.end() && ia->second != ib->second) g.link(ia->second, ib->second);
      }
      break;
    }
  }
  return g;
}

std::string describe_components(const std::vector<std::vector<int>>& components,
                                const std::vector<std::string>& names) {
  std::string out;
  for (const std::vector<int>& c : components) {
    out += out.empty() ? "{" : " | {";
    for (size_t k = 0; k < c.size(); ++k)
      out += (k ? ", " : "") + (static_cast<size_t>(c[k]) < names.size() ? names[static_cast<size_t>(c[k])] : std::to_string(c[k]));
    out += "}";
  }
  return out;
}

}  // namespace cti
