// k-best loopless paths checked against brute-force enumeration of all simple paths.
#include "core/graph/k_best_paths.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

namespace cti {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kCostTol = 1e-12;

struct WeightedEdge {
  size_t u, v;
  double w;
};

// A small graph kept both as a RoadGraphBase and as its edge list (for messages and the
// oracle, which is independent of Boost.Graph).
struct TestGraph {
  size_t n = 0;
  std::vector<WeightedEdge> edges;
  RoadGraphBase g;

  explicit TestGraph(size_t vertices) : n(vertices), g(vertices) {}
  void add(size_t u, size_t v, double w) {
    edges.push_back({u, v, w});
    const auto e = boost::add_edge(u, v, g).first;
    g[e].weight = w;
  }
  std::string describe() const {
    std::ostringstream os;
    os.precision(17);
    os << n << " vertices, edges (u v w):";
    for (const auto& e : edges) os << " (" << e.u << ' ' << e.v << ' ' << e.w << ')';
    return os.str();
  }
  // Cheapest edge between each pair (parallel edges collapse, self-loops never help).
  std::vector<std::vector<double>> weight_matrix() const {
    std::vector<std::vector<double>> m(n, std::vector<double>(n, kInf));
    for (const auto& e : edges) {
      if (e.u == e.v) continue;
      m[e.u][e.v] = std::min(m[e.u][e.v], e.w);
      m[e.v][e.u] = std::min(m[e.v][e.u], e.w);
    }
    return m;
  }
};

using Usable = std::function<bool(RoadVertexId)>;

// Every simple path from s to t over usable vertices, sorted by (cost, vertex sequence);
// costs summed from the source in path order, like the implementation's.
std::vector<GraphPath> all_simple_paths(const TestGraph& tg, size_t s, size_t t,
                                        const Usable& usable = {}) {
  const auto w = tg.weight_matrix();
  auto ok = [&](size_t v) { return !usable || usable(v); };
  std::vector<GraphPath> out;
  if (!ok(s) || !ok(t)) return out;
  std::vector<char> on_path(tg.n, 0);
  std::vector<RoadVertexId> path{s};
  std::vector<double> cost{0.0};
  on_path[s] = 1;
  // Recursive DFS written with an explicit lambda.
  std::function<void(size_t)> dfs = [&](size_t u) {
    if (u == t) {
      out.push_back({path, cost.back()});
      return;
    }
    for (size_t v = 0; v < tg.n; ++v) {
      if (w[u][v] == kInf || on_path[v] || !ok(v)) continue;
      on_path[v] = 1;
      path.push_back(v);
      cost.push_back(cost.back() + w[u][v]);
      dfs(v);
      cost.pop_back();
      path.pop_back();
      on_path[v] = 0;
    }
  };
  dfs(s);
  std::sort(out.begin(), out.end(), [](const GraphPath& a, const GraphPath& b) {
    return std::tie(a.cost, a.vertices) < std::tie(b.cost, b.vertices);
  });
  return out;
}

// (cost, vertices) pairs, comparable with ==.
std::vector<std::pair<double, std::vector<RoadVertexId>>> listing(
    const std::vector<GraphPath>& paths) {
  std::vector<std::pair<double, std::vector<RoadVertexId>>> out;
  for (const auto& p : paths) out.emplace_back(p.cost, p.vertices);
  return out;
}

std::string path_string(const GraphPath& p) {
  std::ostringstream os;
  os.precision(17);
  for (size_t i = 0; i < p.vertices.size(); ++i) os << (i ? "-" : "") << p.vertices[i];
  os << " (cost " << p.cost << ")";
  return os.str();
}

// Checks that do not need the oracle: each path is a valid loopless s-t path over usable
// vertices with its cost equal to its edge-weight sum; no path repeats; costs never drop.
void expect_valid_paths(const TestGraph& tg, size_t s, size_t t,
                        const std::vector<GraphPath>& paths, const Usable& usable = {}) {
  const auto w = tg.weight_matrix();
  std::set<std::vector<RoadVertexId>> distinct;
  for (size_t i = 0; i < paths.size(); ++i) {
    const GraphPath& p = paths[i];
    SCOPED_TRACE("path " + std::to_string(i) + ": " + path_string(p));
    ASSERT_FALSE(p.vertices.empty());
    EXPECT_EQ(p.vertices.front(), s);
    EXPECT_EQ(p.vertices.back(), t);
    EXPECT_EQ(std::set<RoadVertexId>(p.vertices.begin(), p.vertices.end()).size(),
              p.vertices.size())
        << "repeated vertex";
    double sum = 0.0;
    for (size_t j = 0; j < p.vertices.size(); ++j) {
      EXPECT_TRUE(!usable || usable(p.vertices[j])) << "unusable vertex " << p.vertices[j];
      if (j == 0) continue;
      const double wj = w[p.vertices[j - 1]][p.vertices[j]];
      EXPECT_LT(wj, kInf) << "not adjacent: " << p.vertices[j - 1] << ", " << p.vertices[j];
      sum += wj;
    }
    EXPECT_NEAR(p.cost, sum, kCostTol);
    EXPECT_TRUE(distinct.insert(p.vertices).second) << "duplicate path";
    if (i > 0) {
      EXPECT_LE(paths[i - 1].cost, p.cost + kCostTol) << "cost decreases";
    }
  }
}

// k-best must equal the first k of the oracle's list: same costs, and the same sequences
// (ties are ordered lexicographically on both sides).
void expect_matches_oracle(const std::vector<GraphPath>& got,
                           const std::vector<GraphPath>& all, int k) {
  const size_t expected = std::min(all.size(), static_cast<size_t>(k));
  ASSERT_EQ(got.size(), expected) << "k = " << k << ", simple paths in total: " << all.size();
  for (size_t i = 0; i < expected; ++i) {
    EXPECT_NEAR(got[i].cost, all[i].cost, kCostTol) << "k = " << k << ", rank " << i;
    EXPECT_EQ(got[i].vertices, all[i].vertices)
        << "k = " << k << ", rank " << i << ": got " << path_string(got[i]) << ", expected "
        << path_string(all[i]);
  }
}

// Random multigraph: edges with probability `density`, some parallel edges, a few
// self-loops; integer weights in {1, 2, 3} (many exact ties) or real weights.
TestGraph random_graph(unsigned seed, double density = 0.45) {
  std::mt19937 rng(seed);
  const size_t n = std::uniform_int_distribution<size_t>(5, 10)(rng);
  const bool integer_weights = seed % 2 == 0;
  std::uniform_int_distribution<int> int_w(1, 3);
  std::uniform_real_distribution<double> real_w(0.1, 5.0);
  std::uniform_real_distribution<double> coin(0.0, 1.0);
  auto weight = [&] { return integer_weights ? double(int_w(rng)) : real_w(rng); };
  TestGraph tg(n);
  for (size_t u = 0; u < n; ++u)
    for (size_t v = u + 1; v < n; ++v) {
      if (coin(rng) >= density) continue;
      // Random orientation so that the edge order in adjacency lists varies.
      if (coin(rng) < 0.5) tg.add(u, v, weight());
      else tg.add(v, u, weight());
      if (coin(rng) < 0.2) tg.add(u, v, weight());  // parallel edge
    }
  if (coin(rng) < 0.3) {
    const size_t v = std::uniform_int_distribution<size_t>(0, n - 1)(rng);
    tg.add(v, v, 0.5);  // a self-loop is never part of a loopless path
  }
  return tg;
}

std::pair<size_t, size_t> random_endpoints(unsigned seed, size_t n) {
  std::mt19937 rng(seed * 7919u + 1u);
  std::uniform_int_distribution<size_t> pick(0, n - 1);
  const size_t s = pick(rng);
  size_t t = pick(rng);
  while (t == s) t = pick(rng);
  return {s, t};
}

TEST(KBestPaths, MatchesBruteForceOnRandomGraphs) {
  size_t graphs_with_paths = 0, graphs_with_ties = 0;
  for (unsigned seed = 1; seed <= 100; ++seed) {
    const TestGraph tg = random_graph(seed);
    const auto [s, t] = random_endpoints(seed, tg.n);
    SCOPED_TRACE("seed " + std::to_string(seed) + ", s = " + std::to_string(s) + ", t = " +
                 std::to_string(t) + ", " + tg.describe());
    const auto all = all_simple_paths(tg, s, t);
    if (!all.empty()) ++graphs_with_paths;
    for (size_t i = 1; i < all.size(); ++i)
      if (all[i].cost == all[i - 1].cost) {
        ++graphs_with_ties;
        break;
      }
    const int total = static_cast<int>(all.size());
    for (int k : {1, 2, 3, 5, 10, total, total + 3}) {
      if (k <= 0) continue;
      const auto got = k_best_paths(tg.g, s, t, k);
      expect_valid_paths(tg, s, t, got);
      expect_matches_oracle(got, all, k);
    }
  }
  // The sample must exercise what it claims to.
  EXPECT_GE(graphs_with_paths, 80u);
  EXPECT_GE(graphs_with_ties, 20u);
}

TEST(KBestPaths, MatchesBruteForceOnDenserGraphs) {
  for (unsigned seed = 1000; seed < 1020; ++seed) {
    const TestGraph tg = random_graph(seed, 0.7);
    const auto [s, t] = random_endpoints(seed, tg.n);
    SCOPED_TRACE("seed " + std::to_string(seed) + ", s = " + std::to_string(s) + ", t = " +
                 std::to_string(t) + ", " + tg.describe());
    const auto all = all_simple_paths(tg, s, t);
    for (int k : {10, 50}) {
      const auto got = k_best_paths(tg.g, s, t, k);
      expect_valid_paths(tg, s, t, got);
      expect_matches_oracle(got, all, k);
    }
  }
}

TEST(KBestPaths, UsablePredicateExcludesVertices) {
  size_t restricted_differs = 0;
  for (unsigned seed = 200; seed < 300; ++seed) {
    const TestGraph tg = random_graph(seed, 0.55);
    const auto [s, t] = random_endpoints(seed, tg.n);
    std::mt19937 rng(seed);
    std::vector<char> mask(tg.n, 1);
    for (size_t v = 0; v < tg.n; ++v) mask[v] = std::bernoulli_distribution(0.75)(rng);
    if (seed % 10 != 0) mask[s] = mask[t] = 1;  // every tenth graph may hide an endpoint
    const Usable usable = [&mask](RoadVertexId v) { return mask[v] != 0; };
    std::ostringstream hidden;
    for (size_t v = 0; v < tg.n; ++v)
      if (!mask[v]) hidden << ' ' << v;
    SCOPED_TRACE("seed " + std::to_string(seed) + ", s = " + std::to_string(s) + ", t = " +
                 std::to_string(t) + ", unusable:" + hidden.str() + ", " + tg.describe());
    const auto all = all_simple_paths(tg, s, t, usable);
    if (all.size() != all_simple_paths(tg, s, t).size()) ++restricted_differs;
    for (int k : {1, 4, 10, 1000}) {
      const auto got = k_best_paths(tg.g, s, t, k, usable);
      expect_valid_paths(tg, s, t, got, usable);
      expect_matches_oracle(got, all, k);
    }
    const GraphPath sp = shortest_path(tg.g, s, t, usable);
    if (all.empty()) {
      EXPECT_TRUE(sp.vertices.empty());
    } else {
      EXPECT_NEAR(sp.cost, all.front().cost, kCostTol);
      expect_valid_paths(tg, s, t, {sp}, usable);
    }
  }
  EXPECT_GE(restricted_differs, 50u);
}

TEST(KBestPaths, UnreachableTargetGivesNoPaths) {
  TestGraph tg(6);  // two components: 0-1-2 and 3-4-5
  tg.add(0, 1, 1.0);
  tg.add(1, 2, 1.0);
  tg.add(0, 2, 3.0);
  tg.add(3, 4, 1.0);
  tg.add(4, 5, 1.0);
  EXPECT_TRUE(k_best_paths(tg.g, 0, 5, 10).empty());
  EXPECT_TRUE(shortest_path(tg.g, 0, 5).vertices.empty());
  // Hiding the only connecting vertex also disconnects.
  const Usable no_1 = [](RoadVertexId v) { return v != 1; };
  const auto via_direct = k_best_paths(tg.g, 0, 2, 10, no_1);
  ASSERT_EQ(via_direct.size(), 1u);
  EXPECT_EQ(via_direct[0].vertices, (std::vector<RoadVertexId>{0, 2}));
  EXPECT_DOUBLE_EQ(via_direct[0].cost, 3.0);
  const Usable no_4 = [](RoadVertexId v) { return v != 4; };
  EXPECT_TRUE(k_best_paths(tg.g, 3, 5, 10, no_4).empty());
  EXPECT_TRUE(shortest_path(tg.g, 3, 5, no_4).vertices.empty());
}

TEST(KBestPaths, SourceEqualsTargetGivesTrivialPath) {
  TestGraph tg(3);
  tg.add(0, 1, 1.0);
  tg.add(1, 2, 1.0);
  tg.add(0, 2, 1.0);
  const auto paths = k_best_paths(tg.g, 1, 1, 10);
  ASSERT_EQ(paths.size(), 1u);
  EXPECT_EQ(paths[0].vertices, (std::vector<RoadVertexId>{1}));
  EXPECT_EQ(paths[0].cost, 0.0);
  const GraphPath sp = shortest_path(tg.g, 1, 1);
  EXPECT_EQ(sp.vertices, (std::vector<RoadVertexId>{1}));
  EXPECT_EQ(sp.cost, 0.0);
}

TEST(KBestPaths, NonPositiveKGivesNoPaths) {
  TestGraph tg(2);
  tg.add(0, 1, 1.0);
  EXPECT_TRUE(k_best_paths(tg.g, 0, 1, 0).empty());
  EXPECT_TRUE(k_best_paths(tg.g, 0, 1, -3).empty());
}

TEST(KBestPaths, ParallelEdgesCountOnceAtTheirCheapest) {
  TestGraph tg(3);
  tg.add(0, 2, 5.0);
  tg.add(2, 0, 1.5);
  tg.add(0, 2, 2.0);
  tg.add(0, 1, 1.0);
  tg.add(1, 2, 1.0);
  tg.add(1, 2, 0.25);
  const auto paths = k_best_paths(tg.g, 0, 2, 10);
  ASSERT_EQ(paths.size(), 2u);
  EXPECT_EQ(paths[0].vertices, (std::vector<RoadVertexId>{0, 1, 2}));
  EXPECT_DOUBLE_EQ(paths[0].cost, 1.25);
  EXPECT_EQ(paths[1].vertices, (std::vector<RoadVertexId>{0, 2}));
  EXPECT_DOUBLE_EQ(paths[1].cost, 1.5);
  EXPECT_DOUBLE_EQ(shortest_path(tg.g, 0, 2).cost, 1.25);
}

TEST(KBestPaths, RejectsBadInput) {
  TestGraph tg(3);
  tg.add(0, 1, 1.0);
  tg.add(1, 2, -1.0);
  EXPECT_THROW(k_best_paths(tg.g, 0, 2, 3), std::invalid_argument);
  EXPECT_THROW(shortest_path(tg.g, 0, 2), std::invalid_argument);
  TestGraph nan_graph(3);
  nan_graph.add(0, 1, 1.0);
  nan_graph.add(1, 2, std::nan(""));
  EXPECT_THROW(k_best_paths(nan_graph.g, 0, 2, 3), std::invalid_argument);
  EXPECT_THROW(shortest_path(nan_graph.g, 0, 2), std::invalid_argument);
  EXPECT_THROW(k_best_paths(tg.g, 0, 7, 3), std::invalid_argument);
  EXPECT_THROW(shortest_path(tg.g, 9, 0), std::invalid_argument);
}

// rows x cols grid with unit weights; vertex r * cols + c. Edges are inserted in an order
// given by `order_seed` (0: row-major) so that adjacency order differs between copies.
TestGraph grid(size_t rows, size_t cols, unsigned order_seed) {
  std::vector<std::pair<size_t, size_t>> pairs;
  for (size_t r = 0; r < rows; ++r)
    for (size_t c = 0; c < cols; ++c) {
      const size_t v = r * cols + c;
      if (c + 1 < cols) pairs.emplace_back(v, v + 1);
      if (r + 1 < rows) pairs.emplace_back(v, v + cols);
    }
  if (order_seed != 0) {
    std::mt19937 rng(order_seed);
    std::shuffle(pairs.begin(), pairs.end(), rng);
    for (auto& p : pairs)
      if (rng() % 2) std::swap(p.first, p.second);
  }
  TestGraph tg(rows * cols);
  for (const auto& [u, v] : pairs) tg.add(u, v, 1.0);
  return tg;
}

TEST(KBestPaths, TiesOnAGridAreLexicographicAndRepeatable) {
  const TestGraph tg = grid(4, 4, 0);
  const size_t s = 0, t = 15;
  const auto all = all_simple_paths(tg, s, t);
  ASSERT_EQ(all.size(), 184u);  // simple corner-to-corner paths of a 4x4 grid

  const auto first = k_best_paths(tg.g, s, t, 30);
  expect_valid_paths(tg, s, t, first);
  expect_matches_oracle(first, all, 30);
  // The 20 = C(6, 3) monotone staircases all cost 6 and come first, in lexicographic order.
  for (size_t i = 0; i < 20; ++i) EXPECT_EQ(first[i].cost, 6.0) << "rank " << i;
  EXPECT_EQ(first[20].cost, 8.0);
  for (size_t i = 1; i < 20; ++i) EXPECT_LT(first[i - 1].vertices, first[i].vertices);

  EXPECT_EQ(listing(k_best_paths(tg.g, s, t, 30)), listing(first)) << "second run differs";
  for (unsigned order = 1; order <= 5; ++order) {
    const TestGraph shuffled = grid(4, 4, order);
    EXPECT_EQ(listing(k_best_paths(shuffled.g, s, t, 30)), listing(first))
        << "edge insertion order " << order;
  }
  expect_matches_oracle(k_best_paths(tg.g, s, t, 500), all, 500);

  // A larger grid: the first 300 of its 8512 corner-to-corner paths.
  const TestGraph big = grid(5, 5, 3);
  const auto all_big = all_simple_paths(big, 0, 24);
  ASSERT_EQ(all_big.size(), 8512u);
  const auto got_big = k_best_paths(big.g, 0, 24, 300);
  expect_valid_paths(big, 0, 24, got_big);
  expect_matches_oracle(got_big, all_big, 300);
}

// The best `keep` simple paths by (cost, vertex sequence), for graphs with too many simple
// paths to store them all.
std::vector<GraphPath> best_simple_paths(const TestGraph& tg, size_t s, size_t t,
                                         size_t keep) {
  const auto w = tg.weight_matrix();
  auto order = [](const GraphPath& a, const GraphPath& b) {
    return std::tie(a.cost, a.vertices) < std::tie(b.cost, b.vertices);
  };
  std::set<GraphPath, decltype(order)> best(order);
  std::vector<char> on_path(tg.n, 0);
  GraphPath path{{s}, 0.0};
  on_path[s] = 1;
  std::function<void(size_t)> dfs = [&](size_t u) {
    if (best.size() == keep && path.cost > std::prev(best.end())->cost) return;
    if (u == t) {
      best.insert(path);
      if (best.size() > keep) best.erase(std::prev(best.end()));
      return;
    }
    for (size_t v = 0; v < tg.n; ++v) {
      if (w[u][v] == kInf || on_path[v]) continue;
      on_path[v] = 1;
      path.vertices.push_back(v);
      const double before = path.cost;
      path.cost += w[u][v];
      dfs(v);
      path.cost = before;
      path.vertices.pop_back();
      on_path[v] = 0;
    }
  };
  dfs(s);
  return {best.begin(), best.end()};
}

TEST(KBestPaths, MatchesBruteForceOnWeightedGrids) {
  // 6 x 6 grids (1,262,816 corner-to-corner simple paths) with random weights: long paths
  // and deep spur searches, where pruning and the heuristic matter.
  for (unsigned seed = 1; seed <= 4; ++seed) {
    std::mt19937 rng(seed);
    const TestGraph plain = grid(6, 6, seed);
    TestGraph tg(plain.n);
    for (const auto& e : plain.edges) {
      const double w = seed % 2 == 0 ? double(std::uniform_int_distribution<int>(1, 2)(rng))
                                     : std::uniform_real_distribution<double>(0.5, 2.0)(rng);
      tg.add(e.u, e.v, w);
    }
    SCOPED_TRACE("seed " + std::to_string(seed) + ", " + tg.describe());
    const int k = 60;
    const auto oracle = best_simple_paths(tg, 0, 35, k);
    const auto got = k_best_paths(tg.g, 0, 35, k);
    expect_valid_paths(tg, 0, 35, got);
    expect_matches_oracle(got, oracle, k);
  }
}

TEST(KBestPaths, ShortestPathAgreesWithFirstKBestPath) {
  for (unsigned seed = 500; seed < 600; ++seed) {
    const TestGraph tg = random_graph(seed);
    const auto [s, t] = random_endpoints(seed, tg.n);
    SCOPED_TRACE("seed " + std::to_string(seed) + ", s = " + std::to_string(s) + ", t = " +
                 std::to_string(t) + ", " + tg.describe());
    const GraphPath sp = shortest_path(tg.g, s, t);
    const auto best = k_best_paths(tg.g, s, t, 1);
    if (best.empty()) {
      EXPECT_TRUE(sp.vertices.empty());
      continue;
    }
    ASSERT_EQ(best.size(), 1u);
    EXPECT_NEAR(sp.cost, best[0].cost, kCostTol);
    expect_valid_paths(tg, s, t, {sp});
  }
}

TEST(KBestPaths, StatsCountTheSearches) {
  const TestGraph tg = grid(4, 4, 0);
  KBestStats stats;
  stats.spur_searches = 12345;  // overwritten, not accumulated
  const auto one = k_best_paths(tg.g, 0, 15, 1, {}, &stats);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(stats.spur_searches, 0u);
  EXPECT_GE(stats.vertices_expanded, one[0].vertices.size());
  const auto ten = k_best_paths(tg.g, 0, 15, 10, {}, &stats);
  ASSERT_EQ(ten.size(), 10u);
  EXPECT_GE(stats.spur_searches, 9u);
  EXPECT_GT(stats.vertices_expanded, 0u);
}

}  // namespace
}  // namespace cti
