#include "core/k_best_paths.hpp"

#include <algorithm>
#include <boost/graph/dijkstra_shortest_paths.hpp>
#include <boost/graph/filtered_graph.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

// Paths are vertex sequences: between two vertices only the cheapest of any parallel edges
// counts, so two paths differing only in which parallel edge they take are the same path.
// Edge weights must be finite and non-negative.

namespace cti {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void check_vertex(const RoadGraphBase& g, RoadVertexId v, const char* role) {
  if (v >= boost::num_vertices(g))
    throw std::invalid_argument(std::string(role) + " vertex " + std::to_string(v) +
                                " is not in the graph (" +
                                std::to_string(boost::num_vertices(g)) + " vertices)");
}

void check_weights(const RoadGraphBase& g) {
  for (auto [e, end] = boost::edges(g); e != end; ++e) {
    const double w = g[*e].weight;
    if (!(w >= 0.0) || !std::isfinite(w))
      throw std::invalid_argument("edge (" + std::to_string(boost::source(*e, g)) + ", " +
                                  std::to_string(boost::target(*e, g)) + ") has weight " +
                                  std::to_string(w) +
                                  ": edge weights must be finite and non-negative");
  }
}

std::vector<char> usable_mask(const RoadGraphBase& g,
                              const std::function<bool(RoadVertexId)>& usable) {
  const size_t n = boost::num_vertices(g);
  std::vector<char> mask(n, 1);
  if (usable)
    for (RoadVertexId v = 0; v < n; ++v) mask[v] = usable(v) ? 1 : 0;
  return mask;
}

// Vertex filter of the Boost.Graph view that hides unusable vertices.
struct MaskFilter {
  const std::vector<char>* mask = nullptr;
  bool operator()(RoadVertexId v) const { return (*mask)[v] != 0; }
};
using UsableGraph = boost::filtered_graph<RoadGraphBase, boost::keep_all, MaskFilter>;

struct TargetReached {};

// Stops Dijkstra once the target's distance is final.
struct StopAtTarget : boost::default_dijkstra_visitor {
  RoadVertexId target = 0;
  explicit StopAtTarget(RoadVertexId t) : target(t) {}
  void examine_vertex(RoadVertexId v, const UsableGraph&) const {
    if (v == target) throw TargetReached{};
  }
};

// Cheapest edge weight between u and v, infinity if they are not adjacent.
double cheapest_edge(const RoadGraphBase& g, RoadVertexId u, RoadVertexId v) {
  double best = kInf;
  for (auto [e, end] = boost::out_edges(u, g); e != end; ++e)
    if (boost::target(*e, g) == v) best = std::min(best, g[*e].weight);
  return best;
}

// Compact adjacency of the vertices that can reach the target (finite heuristic): sorted
// neighbours, one entry per neighbour with the cheapest parallel edge, no self-loops.
// Sorted neighbours make the first admissible neighbour the lexicographically smallest.
struct Adjacency {
  std::vector<size_t> offset;
  std::vector<RoadVertexId> neighbor;
  std::vector<double> weight;

  Adjacency(const RoadGraphBase& g, const std::vector<double>& h) {
    const size_t n = boost::num_vertices(g);
    offset.assign(n + 1, 0);
    std::vector<std::pair<RoadVertexId, double>> row;
    for (RoadVertexId u = 0; u < n; ++u) {
      offset[u] = neighbor.size();
      if (h[u] == kInf) continue;
      row.clear();
      for (auto [e, end] = boost::out_edges(u, g); e != end; ++e) {
        const RoadVertexId v = boost::target(*e, g);
        if (v != u && h[v] != kInf) row.emplace_back(v, g[*e].weight);
      }
      std::sort(row.begin(), row.end());
      for (size_t i = 0; i < row.size(); ++i) {
        if (i > 0 && row[i].first == row[i - 1].first) continue;  // cheapest comes first
        neighbor.push_back(row[i].first);
        weight.push_back(row[i].second);
      }
    }
    offset[n] = neighbor.size();
  }

  double weight_between(RoadVertexId u, RoadVertexId v) const {
    const auto first = neighbor.begin() + static_cast<std::ptrdiff_t>(offset[u]);
    const auto last = neighbor.begin() + static_cast<std::ptrdiff_t>(offset[u + 1]);
    const auto it = std::lower_bound(first, last, v);
    if (it == last || *it != v) return kInf;
    return weight[static_cast<size_t>(it - neighbor.begin())];
  }
};

// A* from a spur vertex to the target over the compact adjacency, with the exact
// distance-to-target of the unrestricted graph as heuristic. Among the cheapest paths it
// returns the lexicographically smallest vertex sequence. All per-vertex state is
// generation-stamped, so a search costs only what it touches.
class SpurSearch {
 public:
  SpurSearch(const Adjacency& adj, const std::vector<double>& h, RoadVertexId target)
      : adj_(adj), h_(h), target_(target), n_(h.size()), g_(n_, kInf), pred_(n_, 0),
        seen_(n_, 0), marked_(n_, 0), blocked_(n_, 0) {}

  // Starts a new root: no vertex blocked.
  void clear_blocked() { block_gen_ = next_generation(blocked_, block_gen_); }
  void block(RoadVertexId v) { blocked_[v] = block_gen_; }

  // Cheapest path from `spur` to the target avoiding blocked vertices and the edges from
  // `spur` to `banned_next`, with cost <= bound (relative to spur). False if none.
  bool run(RoadVertexId spur, const std::vector<RoadVertexId>& banned_next, double bound,
           std::vector<RoadVertexId>* path, size_t* expanded) {
    gen_ = next_generation(seen_, gen_);
    mark_gen_ = next_generation(marked_, mark_gen_);
    if (h_[spur] > bound || is_blocked(spur)) return false;
    spur_ = spur;
    banned_ = &banned_next;
    heap_.clear();
    relax(spur, 0.0, spur);
    double best = kInf;
    while (!heap_.empty()) {
      const Entry top = heap_.front();
      if (top.f > best) break;  // every vertex with f <= best is settled: ties are complete
      std::pop_heap(heap_.begin(), heap_.end(), Later{});
      heap_.pop_back();
      if (top.g != g_[top.v]) continue;  // superseded entry
      ++*expanded;
      if (top.v == target_) {
        best = std::min(best, top.g);
        continue;  // a loopless path ends at the target
      }
      for (size_t i = adj_.offset[top.v]; i < adj_.offset[top.v + 1]; ++i) {
        const RoadVertexId u = adj_.neighbor[i];
        if (!allowed_step(top.v, u)) continue;
        const double ng = top.g + adj_.weight[i];
        if (seen_[u] == gen_ && ng >= g_[u]) continue;
        if (ng + h_[u] > bound) continue;
        relax(u, ng, top.v);
      }
    }
    if (best == kInf) return false;
    extract_path(path);
    return true;
  }

 private:
  struct Entry {
    double f, g;
    RoadVertexId v;
  };
  // Heap order: smallest f first; among equal f the deepest (largest g) first.
  struct Later {
    bool operator()(const Entry& a, const Entry& b) const {
      if (a.f != b.f) return a.f > b.f;
      if (a.g != b.g) return a.g < b.g;
      return a.v > b.v;
    }
  };

  static uint32_t next_generation(std::vector<uint32_t>& stamps, uint32_t gen) {
    if (++gen == 0) {  // wrapped around: old stamps could alias
      std::fill(stamps.begin(), stamps.end(), 0u);
      gen = 1;
    }
    return gen;
  }

  bool is_blocked(RoadVertexId v) const { return blocked_[v] == block_gen_; }
  bool is_banned(RoadVertexId v) const {
    return std::find(banned_->begin(), banned_->end(), v) != banned_->end();
  }
  bool allowed_step(RoadVertexId from, RoadVertexId to) const {
    return !is_blocked(to) && !(from == spur_ && is_banned(to));
  }

  void relax(RoadVertexId v, double g, RoadVertexId pred) {
    seen_[v] = gen_;
    g_[v] = g;
    pred_[v] = pred;
    heap_.push_back({g + h_[v], g, v});
    std::push_heap(heap_.begin(), heap_.end(), Later{});
  }

  // Marks every vertex on a cheapest spur-target path (walking back from the target along
  // tight edges), then walks forward from the spur taking the smallest tight neighbour.
  void extract_path(std::vector<RoadVertexId>* path) {
    stack_.clear();
    stack_.push_back(target_);
    marked_[target_] = mark_gen_;
    while (!stack_.empty()) {
      const RoadVertexId v = stack_.back();
      stack_.pop_back();
      for (size_t i = adj_.offset[v]; i < adj_.offset[v + 1]; ++i) {
        const RoadVertexId u = adj_.neighbor[i];
        if (marked_[u] == mark_gen_ || seen_[u] != gen_ || !allowed_step(u, v)) continue;
        if (g_[u] + adj_.weight[i] == g_[v]) {
          marked_[u] = mark_gen_;
          stack_.push_back(u);
        }
      }
    }
    // A second mark generation records the vertices already on the forward walk.
    const uint32_t walk_gen = mark_gen_ = next_generation(marked_, mark_gen_);
    const uint32_t dag_gen = walk_gen - 1;
    path->clear();
    path->push_back(spur_);
    RoadVertexId u = spur_;
    bool complete = dag_gen != 0;  // a wrap-around lost the marks: use the tree instead
    while (complete && u != target_) {
      marked_[u] = walk_gen;
      RoadVertexId next = u;
      for (size_t i = adj_.offset[u]; i < adj_.offset[u + 1]; ++i) {
        const RoadVertexId v = adj_.neighbor[i];
        if (marked_[v] == dag_gen && allowed_step(u, v) && g_[u] + adj_.weight[i] == g_[v]) {
          next = v;
          break;
        }
      }
      if (next == u) complete = false;  // only with zero-weight cycles
      else {
        path->push_back(next);
        u = next;
      }
    }
    if (!complete) {  // the search tree always holds a loopless cheapest path
      path->clear();
      for (RoadVertexId v = target_; v != spur_; v = pred_[v]) path->push_back(v);
      path->push_back(spur_);
      std::reverse(path->begin(), path->end());
    }
  }

  const Adjacency& adj_;
  const std::vector<double>& h_;
  RoadVertexId target_;
  size_t n_;
  std::vector<double> g_;
  std::vector<RoadVertexId> pred_;
  std::vector<uint32_t> seen_, marked_, blocked_;
  uint32_t gen_ = 0, mark_gen_ = 0, block_gen_ = 0;
  RoadVertexId spur_ = 0;
  const std::vector<RoadVertexId>* banned_ = nullptr;
  std::vector<Entry> heap_;
  std::vector<RoadVertexId> stack_;
};

// Prefix tree of the accepted paths: the children of a root prefix are the next vertices
// that the spur search from that prefix must not take.
class PrefixTree {
 public:
  explicit PrefixTree(RoadVertexId source) { nodes_.push_back({source, {}}); }

  // Inserts a path (starting at the source) and returns its node for every prefix.
  std::vector<size_t> insert(const std::vector<RoadVertexId>& path) {
    std::vector<size_t> chain{0};
    for (size_t i = 1; i < path.size(); ++i) {
      const size_t parent = chain.back();
      size_t child = kNone;
      for (size_t c : nodes_[parent].children)
        if (nodes_[c].vertex == path[i]) child = c;
      if (child == kNone) {
        child = nodes_.size();
        nodes_.push_back({path[i], {}});
        nodes_[parent].children.push_back(child);
      }
      chain.push_back(child);
    }
    return chain;
  }

  void next_vertices(size_t node, std::vector<RoadVertexId>* out) const {
    out->clear();
    for (size_t c : nodes_[node].children) out->push_back(nodes_[c].vertex);
  }

 private:
  static constexpr size_t kNone = std::numeric_limits<size_t>::max();
  struct Node {
    RoadVertexId vertex;
    std::vector<size_t> children;
  };
  std::vector<Node> nodes_;
};

struct Candidate {
  GraphPath path;
  mutable size_t deviation = 0;  // index of the spur vertex it was found from
};

struct CandidateOrder {
  bool operator()(const Candidate& a, const Candidate& b) const {
    if (a.path.cost != b.path.cost) return a.path.cost < b.path.cost;
    return a.path.vertices < b.path.vertices;
  }
};

// Cost of a path from its first vertex, and of each prefix (prefix[i] = cost to vertex i).
std::vector<double> prefix_costs(const Adjacency& adj, const std::vector<RoadVertexId>& path) {
  std::vector<double> prefix(path.size(), 0.0);
  for (size_t i = 1; i < path.size(); ++i)
    prefix[i] = prefix[i - 1] + adj.weight_between(path[i - 1], path[i]);
  return prefix;
}

}  // namespace

GraphPath shortest_path(const RoadGraphBase& g, RoadVertexId source, RoadVertexId target,
                        const std::function<bool(RoadVertexId)>& usable) {
  check_vertex(g, source, "source");
  check_vertex(g, target, "target");
  const std::vector<char> mask = usable_mask(g, usable);
  if (!mask[source] || !mask[target]) return {};
  if (source == target) return GraphPath{{source}, 0.0};
  check_weights(g);

  const size_t n = boost::num_vertices(g);
  std::vector<double> dist(n, kInf);
  std::vector<RoadVertexId> pred(n);
  for (RoadVertexId v = 0; v < n; ++v) pred[v] = v;
  const UsableGraph view(g, boost::keep_all{}, MaskFilter{&mask});
  const auto index = boost::get(boost::vertex_index, g);
  try {
    boost::dijkstra_shortest_paths(
        view, source,
        boost::distance_map(boost::make_iterator_property_map(dist.begin(), index))
            .predecessor_map(boost::make_iterator_property_map(pred.begin(), index))
            .weight_map(boost::get(&RoadEdge::weight, g))
            .distance_inf(kInf)
            .distance_zero(0.0)
            .visitor(StopAtTarget(target)));
  } catch (const TargetReached&) {
  }
  if (dist[target] == kInf) return {};

  GraphPath result;
  for (RoadVertexId v = target; v != source; v = pred[v]) result.vertices.push_back(v);
  result.vertices.push_back(source);
  std::reverse(result.vertices.begin(), result.vertices.end());
  for (size_t i = 1; i < result.vertices.size(); ++i)
    result.cost += cheapest_edge(g, result.vertices[i - 1], result.vertices[i]);
  return result;
}

std::vector<GraphPath> k_best_paths(const RoadGraphBase& g, RoadVertexId source,
                                    RoadVertexId target, int k,
                                    const std::function<bool(RoadVertexId)>& usable,
                                    KBestStats* stats) {
  check_vertex(g, source, "source");
  check_vertex(g, target, "target");
  KBestStats local;
  KBestStats& st = stats ? *stats : local;
  st = KBestStats{};
  if (k <= 0) return {};
  const std::vector<char> mask = usable_mask(g, usable);
  if (!mask[source] || !mask[target]) return {};
  if (source == target) return {GraphPath{{source}, 0.0}};
  check_weights(g);

  // Reverse shortest-path tree: the graph is undirected, so distances from the target are
  // distances to it. Vertices that cannot reach the target (h = inf) are dropped.
  const size_t n = boost::num_vertices(g);
  std::vector<double> h(n, kInf);
  const UsableGraph view(g, boost::keep_all{}, MaskFilter{&mask});
  boost::dijkstra_shortest_paths(
      view, target,
      boost::distance_map(
          boost::make_iterator_property_map(h.begin(), boost::get(boost::vertex_index, g)))
          .weight_map(boost::get(&RoadEdge::weight, g))
          .distance_inf(kInf)
          .distance_zero(0.0));
  if (h[source] == kInf) return {};

  const Adjacency adj(g, h);
  SpurSearch search(adj, h, target);
  const std::vector<RoadVertexId> no_vertices;

  std::vector<GraphPath> accepted;
  std::vector<size_t> deviation;  // per accepted path
  {
    search.clear_blocked();
    GraphPath first;
    search.run(source, no_vertices, kInf, &first.vertices, &st.vertices_expanded);
    first.cost = prefix_costs(adj, first.vertices).back();
    accepted.push_back(std::move(first));
    deviation.push_back(0);
  }

  const size_t wanted = static_cast<size_t>(k);
  PrefixTree tree(source);
  std::set<Candidate, CandidateOrder> candidates;
  std::vector<RoadVertexId> banned, spur_path;
  while (accepted.size() < wanted) {
    const std::vector<RoadVertexId>& last = accepted.back().vertices;
    const std::vector<size_t> chain = tree.insert(last);
    const std::vector<double> prefix = prefix_costs(adj, last);
    const size_t still_needed = wanted - accepted.size();

    // Lawler's refinement: prefixes shorter than the deviation point were searched with the
    // same removals when the parent path was accepted.
    search.clear_blocked();
    for (size_t i = 0; i < deviation.back(); ++i) search.block(last[i]);
    for (size_t i = deviation.back(); i + 1 < last.size(); ++i) {
      // Only candidates that can still make the first `still_needed` matter: a spur whose
      // best cost exceeds the worst of them cannot contribute (equal costs can, by order).
      double bound = kInf;
      if (candidates.size() >= still_needed) {
        const double worst = candidates.rbegin()->path.cost;
        bound = worst - prefix[i] + 1e-9 * std::max(1.0, std::abs(worst));
      }
      tree.next_vertices(chain[i], &banned);
      ++st.spur_searches;
      if (search.run(last[i], banned, bound, &spur_path, &st.vertices_expanded)) {
        Candidate c;
        c.path.vertices.assign(last.begin(), last.begin() + static_cast<std::ptrdiff_t>(i));
        c.path.vertices.insert(c.path.vertices.end(), spur_path.begin(), spur_path.end());
        c.path.cost = prefix[i];
        for (size_t j = i + 1; j < c.path.vertices.size(); ++j)
          c.path.cost += adj.weight_between(c.path.vertices[j - 1], c.path.vertices[j]);
        c.deviation = i;
        const auto [it, inserted] = candidates.insert(std::move(c));
        if (!inserted) it->deviation = std::min(it->deviation, i);
        while (candidates.size() > still_needed) candidates.erase(std::prev(candidates.end()));
      }
      search.block(last[i]);
    }
    if (candidates.empty()) break;
    auto best = candidates.begin();
    accepted.push_back(best->path);
    deviation.push_back(best->deviation);
    candidates.erase(best);
  }
  return accepted;
}

}  // namespace cti
