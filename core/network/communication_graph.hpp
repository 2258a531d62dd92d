#pragma once
// Who can hear whom when the team coordinates: an undirected graph over the vehicles being
// planned, from the scenario's network topology and the vehicles' positions.
#include <string>
#include <vector>

#include "core/model/scenario.hpp"

namespace cti {

class CommunicationGraph {
 public:
  CommunicationGraph() = default;
  explicit CommunicationGraph(int vehicles) : neighbours_(static_cast<size_t>(vehicles)) {}
  void link(int a, int b);  // idempotent; a != b

  int size() const { return static_cast<int>(neighbours_.size()); }
  const std::vector<int>& neighbours(int v) const { return neighbours_[static_cast<size_t>(v)]; }  // sorted
  bool linked(int a, int b) const;
  // The connected groups, each sorted, in order of their lowest member.
  std::vector<std::vector<int>> components() const;
  // Each vehicle's next hop towards `root` on a shortest path (lowest index first on ties);
  // -1 for the root and for vehicles that cannot reach it.
  std::vector<int> parents(int root) const;
  // The most hops from v to a vehicle it can reach.
  int eccentricity(int v) const;

 private:
  // Shortest-path tree from root (neighbours in index order): each vehicle's predecessor and
  // hop count, -1 where unreachable.
  void breadth_first(int root, std::vector<int>& parent, std::vector<int>& hops) const;
  std::vector<std::vector<int>> neighbours_;
};

// The graph over `vehicles` (their order) at `positions`: every pair, the pairs within
// network.range of each other, or the listed edges (pairs naming a vehicle not in `vehicles`,
// one that has arrived, say, are left out).
CommunicationGraph communication_graph(const NetworkOptions& network, const std::vector<VehicleSpec>& vehicles,
                                       const std::vector<Vec2>& positions);

// "{A, B} | {C}": the groups by vehicle id.
std::string describe_components(const std::vector<std::vector<int>>& components,
                                const std::vector<std::string>& names);

}  // namespace cti
