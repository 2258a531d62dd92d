#include "core/graph/k_best_paths.hpp"

#include <algorithm>
#include <boost/graph/dijkstra_shortest_paths.hpp>
#include <boost/graph/filtered_graph.hpp>
#include <boost/property_map/function_property_map.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

// Paths are vertex sequences: between two vertices only the cheapest of any parallel edges
// counts, so two paths differing only in which parallel edge they take are the same path.
// Edge weights must be finite and non-negative (checked on the edges the searches touch).
// An unusable source or target gives no path.

namespace cti {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void check_vertex(const RoadGraphBase& g, RoadVertexId v, const char* role) {
  if (v >= boost::num_vertices(g))
    throw std::invalid_argument(std::string(role) + " vertex " + std::to_string(v) +
                                " is not in the graph (" +
                                std::to_string(boost::num_vertices(g)) + " vertices)");
}

[[noreturn]] void throw_bad_weight(const RoadGraphBase& g, RoadEdgeId e) {
  throw std::invalid_argument("edge (" + std::to_string(boost::source(e, g)) + ", " +
                              std::to_string(boost::target(e, g)) + ") has weight " +
                              std::to_string(g[e].weight) +
                              ": edge weights must be finite and non-negative");
}

// An edge's weight, checked where it is used (searches touch only part of the graph).
inline double edge_weight(const RoadGraphBase& g, RoadEdgeId e) {
  const double w = g[e].weight;
  if (!(w >= 0.0) || w == kInf) throw_bad_weight(g, e);
  return w;
}

struct CheckedWeight {
  const RoadGraphBase* g = nullptr;
  double operator()(RoadEdgeId e) const { return edge_weight(*g, e); }
};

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

struct StopVertexReached {};

// Stops Dijkstra when `stop` is examined: its distance and every smaller one are final.
struct StopAt : boost::default_dijkstra_visitor {
  RoadVertexId stop = 0;
  explicit StopAt(RoadVertexId v) : stop(v) {}
  void examine_vertex(RoadVertexId v, const UsableGraph&) const {
    if (v == stop) throw StopVertexReached{};
  }
};

// Dijkstra over the usable vertices from `from`, stopped once `stop` is settled. Returns
// false if `stop` is unreachable.
bool dijkstra_until(const RoadGraphBase& g, const std::vector<char>& mask, RoadVertexId from,
                    RoadVertexId stop, std::vector<double>* dist,
                    std::vector<RoadVertexId>* pred) {
  const size_t n = boost::num_vertices(g);
  dist->assign(n, kInf);
  const UsableGraph view(g, boost::keep_all{}, MaskFilter{&mask});
  const auto index = boost::get(boost::vertex_index, g);
  const auto weight = boost::make_function_property_map<RoadEdgeId>(CheckedWeight{&g});
  const auto dist_map = boost::make_iterator_property_map(dist->begin(), index);
  try {
    if (pred) {
      pred->resize(n);
      boost::dijkstra_shortest_paths(
          view, from,
          boost::distance_map(dist_map)
              .predecessor_map(boost::make_iterator_property_map(pred->begin(), index))
              .weight_map(weight)
              .distance_inf(kInf)
              .distance_zero(0.0)
              .visitor(StopAt(stop)));
    } else {
      boost::dijkstra_shortest_paths(
          view, from,
          boost::distance_map(dist_map).weight_map(weight).distance_inf(kInf).distance_zero(
              0.0).visitor(StopAt(stop)));
    }
  } catch (const StopVertexReached&) {
    return true;
  }
  return false;  // the search ran out of vertices without reaching `stop`
}

// Cheapest edge weight between u and v, infinity if they are not adjacent.
double cheapest_edge(const RoadGraphBase& g, RoadVertexId u, RoadVertexId v) {
  double best = kInf;
  for (auto [e, end] = boost::out_edges(u, g); e != end; ++e)
    if (boost::target(*e, g) == v) best = std::min(best, edge_weight(g, *e));
  return best;
}

// Cost of each prefix of a path (prefix[i] = cost to vertex i), summed in path order.
std::vector<double> prefix_costs(const RoadGraphBase& g, const std::vector<RoadVertexId>& path) {
  std::vector<double> prefix(path.size(), 0.0);
  for (size_t i = 1; i < path.size(); ++i)
    prefix[i] = prefix[i - 1] + cheapest_edge(g, path[i - 1], path[i]);
  return prefix;
}

// A* from a spur vertex to the target over the graph's adjacency, guided by the heuristic
// h (infinite on vertices that may not be used). Among the cheapest paths it returns the
// lexicographically smallest vertex sequence. All per-vertex state is generation-stamped,
// so a search costs only what it touches.
class SpurSearch {
 public:
  SpurSearch(const RoadGraphBase& g, const std::vector<double>& h, RoadVertexId target)
      : graph_(g), h_(h), target_(target), g_(h.size(), kInf), pred_(h.size(), 0),
        seen_(h.size(), 0), marked_(h.size(), 0), blocked_(h.size(), 0) {}

  // Starts a new root: no vertex blocked.
  void clear_blocked() { block_gen_ = next_generation(blocked_, block_gen_); }
  void block(RoadVertexId v) { blocked_[v] = block_gen_; }

  // Cheapest path from `spur` to the target avoiding blocked vertices and the edges from
  // `spur` to `banned_next`, with cost <= bound (relative to spur). False if none.
  bool run(RoadVertexId spur, const std::vector<RoadVertexId>& banned_next, double bound,
           std::vector<RoadVertexId>* path, size_t* expanded) {
    gen_ = next_generation(seen_, gen_);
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
      for (auto [e, end] = boost::out_edges(top.v, graph_); e != end; ++e) {
        const RoadVertexId u = boost::target(*e, graph_);
        if (h_[u] == kInf || !allowed_step(top.v, u)) continue;
        const double ng = top.g + edge_weight(graph_, *e);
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
  // True if some edge u-v (parallel edges included) lies on a cheapest path to v.
  bool tight(RoadEdgeId e, RoadVertexId u, RoadVertexId v) const {
    return g_[u] + edge_weight(graph_, e) == g_[v];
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
    const uint32_t dag_gen = mark_gen_ = next_generation(marked_, mark_gen_);
    stack_.clear();
    stack_.push_back(target_);
    marked_[target_] = dag_gen;
    while (!stack_.empty()) {
      const RoadVertexId v = stack_.back();
      stack_.pop_back();
      for (auto [e, end] = boost::out_edges(v, graph_); e != end; ++e) {
        const RoadVertexId u = boost::target(*e, graph_);
        if (marked_[u] == dag_gen || seen_[u] != gen_ || !allowed_step(u, v)) continue;
        if (tight(*e, u, v)) {
          marked_[u] = dag_gen;
          stack_.push_back(u);
        }
      }
    }
    // A second generation marks the vertices already on the forward walk.
    const uint32_t walk_gen = mark_gen_ = next_generation(marked_, mark_gen_);
    path->clear();
    path->push_back(spur_);
    RoadVertexId u = spur_;
    bool complete = walk_gen != 1;  // 1: the stamps wrapped and the marks are lost
    while (complete && u != target_) {
      marked_[u] = walk_gen;
      RoadVertexId next = u;
      for (auto [e, end] = boost::out_edges(u, graph_); e != end; ++e) {
        const RoadVertexId v = boost::target(*e, graph_);
        if ((next == u || v < next) && marked_[v] == dag_gen && allowed_step(u, v) &&
            tight(*e, u, v))
          next = v;
      }
      if (next == u) {
        complete = false;  // only with zero-weight cycles
      } else {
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

  const RoadGraphBase& graph_;
  const std::vector<double>& h_;
  RoadVertexId target_;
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

}  // namespace

GraphPath shortest_path(const RoadGraphBase& g, RoadVertexId source, RoadVertexId target,
                        const std::function<bool(RoadVertexId)>& usable) {
  check_vertex(g, source, "source");
  check_vertex(g, target, "target");
  const std::vector<char> mask = usable_mask(g, usable);
  if (!mask[source] || !mask[target]) return {};
  if (source == target) return GraphPath{{source}, 0.0};

  std::vector<double> dist;
  std::vector<RoadVertexId> pred;
  if (!dijkstra_until(g, mask, source, target, &dist, &pred)) return {};
  GraphPath result;
  for (RoadVertexId v = target; v != source; v = pred[v]) result.vertices.push_back(v);
  result.vertices.push_back(source);
  std::reverse(result.vertices.begin(), result.vertices.end());
  result.cost = prefix_costs(g, result.vertices).back();
  return result;
}

std::vector<GraphPath> k_best_paths(const RoadGraphBase& g, RoadVertexId source,
                                    RoadVertexId target, int k,
                                    const std::function<bool(RoadVertexId)>& usable,
                                    KBestStats* stats, const std::function<void()>& interrupt) {
  check_vertex(g, source, "source");
  check_vertex(g, target, "target");
  KBestStats local;
  KBestStats& st = stats ? *stats : local;
  st = KBestStats{};
  if (k <= 0) return {};
  const std::vector<char> mask = usable_mask(g, usable);
  if (!mask[source] || !mask[target]) return {};
  if (source == target) return {GraphPath{{source}, 0.0}};

  // Reverse shortest-path tree (the graph is undirected: distances from the target are
  // distances to it), grown only until the source is settled at radius R; beyond R the
  // heuristic is R itself, since min(dist, R) is still admissible and consistent. Unusable
  // vertices get h = inf and are never entered.
  std::vector<double> h;
  if (!dijkstra_until(g, mask, target, source, &h, nullptr)) return {};
  const double radius = h[source];
  for (RoadVertexId v = 0; v < h.size(); ++v) h[v] = mask[v] ? std::min(h[v], radius) : kInf;

  SpurSearch search(g, h, target);
  const std::vector<RoadVertexId> no_vertices;

  std::vector<GraphPath> accepted;
  std::vector<size_t> deviation;  // per accepted path
  {
    search.clear_blocked();
    GraphPath first;
    if (!search.run(source, no_vertices, kInf, &first.vertices, &st.vertices_expanded))
      return {};  // cannot happen: the reverse search reached the source
    first.cost = prefix_costs(g, first.vertices).back();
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
    const std::vector<double> prefix = prefix_costs(g, last);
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
      if (interrupt) interrupt();
      ++st.spur_searches;
      if (search.run(last[i], banned, bound, &spur_path, &st.vertices_expanded)) {
        Candidate c;
        c.path.vertices.assign(last.begin(), last.begin() + static_cast<std::ptrdiff_t>(i));
        c.path.vertices.insert(c.path.vertices.end(), spur_path.begin(), spur_path.end());
        c.path.cost = prefix[i];
        for (size_t j = i + 1; j < c.path.vertices.size(); ++j)
          c.path.cost += cheapest_edge(g, c.path.vertices[j - 1], c.path.vertices[j]);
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
