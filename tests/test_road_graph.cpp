// The Voronoi road graph: vertices and edges checked against brute-force oracles (empty
// circles, nearest threats, clearances), degenerate threat sets, edge costs and attachment.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <queue>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/threats/exposure.hpp"
#include "core/graph/k_best_paths.hpp"
#include "core/graph/road_graph.hpp"
#include "core/graph/road_graph_boost.hpp"

namespace cti {
namespace {

const Rect kField{0.0, 0.0, 100.0, 100.0};
const double kTol = 1e-9 * kField.diagonal();

EdgeCostModel test_cost() {
  EdgeCostModel c;
  c.w_L = 0.25;
  c.w_T = 2.0;
  c.w_F = 0.5;
  c.distance_floor = 0.1;
  return c;
}

Threat make_threat(double x, double y, double lethal = 0.0, double strength = 1.0) {
  Threat t;
  t.position = Vec2(x, y);
  t.lethal_radius = lethal;
  t.strength = strength;
  return t;
}

std::vector<Threat> random_threats(int n, unsigned seed, double lethal_max = 0.0,
                                   const Rect& field = kField) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(field.x_min, field.x_max), uy(field.y_min, field.y_max);
  std::uniform_real_distribution<double> ur(0.0, lethal_max), us(0.5, 2.0);
  std::vector<Threat> threats;
  for (int j = 0; j < n; ++j) {
    Threat t = make_threat(ux(rng), uy(rng), 0.0, us(rng));
    t.lethal_radius = lethal_max > 0.0 ? ur(rng) : 0.0;
    t.id = "t" + std::to_string(j);
    threats.push_back(t);
  }
  return threats;
}

std::string describe(const std::vector<Threat>& threats) {
  std::ostringstream os;
  os.precision(17);
  os << threats.size() << " threats:";
  for (const Threat& t : threats)
    os << " (" << t.position.x() << ", " << t.position.y() << ", r=" << t.lethal_radius << ")";
  return os.str();
}

std::string describe(const Vec2& p) {
  std::ostringstream os;
  os.precision(17);
  os << "(" << p.x() << ", " << p.y() << ")";
  return os.str();
}

double boundary_distance(const Rect& f, const Vec2& p) {
  return std::min({std::abs(p.x() - f.x_min), std::abs(p.x() - f.x_max),
                   std::abs(p.y() - f.y_min), std::abs(p.y() - f.y_max)});
}
bool on_boundary(const Rect& f, const Vec2& p) { return boundary_distance(f, p) <= kTol; }
bool is_corner(const Rect& f, const Vec2& p) {
  const bool x = std::abs(p.x() - f.x_min) <= kTol || std::abs(p.x() - f.x_max) <= kTol;
  const bool y = std::abs(p.y() - f.y_min) <= kTol || std::abs(p.y() - f.y_max) <= kTol;
  return x && y;
}

// Which sides (bitmask) a point lies on.
int sides_of(const Rect& f, const Vec2& p) {
  int s = 0;
  if (std::abs(p.x() - f.x_min) <= kTol) s |= 1;
  if (std::abs(p.x() - f.x_max) <= kTol) s |= 2;
  if (std::abs(p.y() - f.y_min) <= kTol) s |= 4;
  if (std::abs(p.y() - f.y_max) <= kTol) s |= 8;
  return s;
}
// A border edge has both ends on a common side of the field.
bool is_border_edge(const Rect& f, const Vec2& a, const Vec2& b) {
  return (sides_of(f, a) & sides_of(f, b)) != 0;
}

// Distances from p to every threat, ascending.
std::vector<double> sorted_distances(const std::vector<Threat>& threats, const Vec2& p) {
  std::vector<double> d;
  for (const Threat& t : threats) d.push_back((t.position - p).norm());
  std::sort(d.begin(), d.end());
  return d;
}

double brute_clearance(const std::vector<Threat>& threats, const Vec2& a, const Vec2& b) {
  double c = std::numeric_limits<double>::infinity();
  for (const Threat& t : threats)
    c = std::min(c, point_segment_distance(t.position, a, b) - t.lethal_radius);
  return c;
}

bool connected(const RoadGraphBase& g, RoadVertexId s, RoadVertexId t) {
  std::vector<char> seen(boost::num_vertices(g), 0);
  std::queue<RoadVertexId> q;
  q.push(s);
  seen[s] = 1;
  while (!q.empty()) {
    const RoadVertexId u = q.front();
    q.pop();
    if (u == t) return true;
    for (auto [it, end] = boost::adjacent_vertices(u, g); it != end; ++it) {
      if (!seen[*it]) {
        seen[*it] = 1;
        q.push(*it);
      }
    }
  }
  return false;
}

size_t reachable_count(const RoadGraphBase& g, RoadVertexId s) {
  size_t n = 0;
  for (RoadVertexId v = 0; v < boost::num_vertices(g); ++v) n += connected(g, s, v) ? 1 : 0;
  return n;
}

bool has_direct_edge(const RoadGraph& rg, const VehicleAttachment& att) {
  const auto [e, found] = boost::edge(att.start, att.target, boost_graph(rg));
  return found && boost_graph(rg)[e].direct;
}

struct EdgeCounts {
  size_t voronoi = 0, border = 0;
};
EdgeCounts count_shared_edges(const RoadGraph& rg) {
  EdgeCounts c;
  const RoadGraphBase& g = boost_graph(rg);
  for (auto [it, end] = boost::edges(g); it != end; ++it) {
    const RoadVertexId u = boost::source(*it, g), v = boost::target(*it, g);
    if (u >= rg.shared_vertex_count() || v >= rg.shared_vertex_count()) continue;
    if (is_border_edge(rg.field(), g[u].position, g[v].position))
      ++c.border;
    else
      ++c.voronoi;
  }
  return c;
}

// ---------------------------------------------------------------------------------------
// Random sites: geometry against brute force.

class RandomSites : public ::testing::TestWithParam<int> {};

TEST_P(RandomSites, VoronoiVerticesAreEquidistantFromTheirThreeNearestThreats) {
  const int n = GetParam();
  const std::vector<Threat> threats = random_threats(n, 1000u + n);
  SCOPED_TRACE(describe(threats));
  const RoadGraph rg = RoadGraph::build(kField, threats, test_cost());
  const RoadGraphBase& g = boost_graph(rg);
  ASSERT_EQ(rg.shared_vertex_count(), boost::num_vertices(g));
  ASSERT_EQ(rg.stats().voronoi_vertices, rg.shared_vertex_count());
  EXPECT_EQ(rg.stats().threats, static_cast<size_t>(n));
  size_t interior = 0;
  for (RoadVertexId v = 0; v < rg.shared_vertex_count(); ++v) {
    const Vec2& p = g[v].position;
    SCOPED_TRACE("vertex " + std::to_string(v) + " at " + describe(p));
    EXPECT_EQ(g[v].kind, VertexKind::Voronoi);
    EXPECT_TRUE(kField.contains(p, kTol));
    const std::vector<double> d = sorted_distances(threats, p);
    if (on_boundary(kField, p)) {
      // A crossing of a bisector with the border (corners excepted): two nearest threats.
      if (!is_corner(kField, p)) {
        EXPECT_NEAR(d[0], d[1], 1e-9 * d[1]);
      }
      continue;
    }
    ++interior;
    // The three nearest are equidistant; sorting puts any nearer threat first, so d[0] is
    // the brute-force nearest over all threats.
    EXPECT_NEAR(d[0], d[2], 1e-9 * d[2]);
    if (d.size() > 3) {
      EXPECT_GT(d[3] - d[2], 1e-9 * d[2]) << "cocircular input";
    }
  }
  EXPECT_GT(interior, static_cast<size_t>(n));  // ~2n Voronoi vertices for n random sites
}

TEST_P(RandomSites, VoronoiEdgesLieOnBisectorsAndBorderEdgesOnTheBorder) {
  const int n = GetParam();
  const std::vector<Threat> threats = random_threats(n, 2000u + n);
  SCOPED_TRACE(describe(threats));
  const RoadGraph rg = RoadGraph::build(kField, threats, test_cost());
  const RoadGraphBase& g = boost_graph(rg);
  double border_length = 0.0;
  for (auto [it, end] = boost::edges(g); it != end; ++it) {
    const Vec2& a = g[boost::source(*it, g)].position;
    const Vec2& b = g[boost::target(*it, g)].position;
    SCOPED_TRACE("edge " + describe(a) + " - " + describe(b));
    EXPECT_GT(g[*it].length, 0.0);
    if (is_border_edge(kField, a, b)) {
      border_length += g[*it].length;
      continue;
    }
    for (double s : {0.25, 0.5, 0.75}) {
      const std::vector<double> d = sorted_distances(threats, a + s * (b - a));
      EXPECT_NEAR(d[0], d[1], 1e-9 * d[1]) << "at s = " << s;
      EXPECT_GT(d[2] - d[1], 1e-9 * d[1]) << "at s = " << s;
    }
  }
  // No lethal radii: nothing is blocked, so the border edges tile the whole perimeter.
  EXPECT_NEAR(border_length, 2.0 * (kField.width() + kField.height()), 1e-9);
  EXPECT_EQ(rg.stats().boundary_edges, count_shared_edges(rg).border);
  EXPECT_EQ(rg.stats().voronoi_edges, count_shared_edges(rg).voronoi);
}

TEST_P(RandomSites, DegreesAreThoseOfAGenericDiagramAndTheSharedGraphIsConnected) {
  const int n = GetParam();
  const std::vector<Threat> threats = random_threats(n, 3000u + n);
  SCOPED_TRACE(describe(threats));
  const RoadGraph rg = RoadGraph::build(kField, threats, test_cost());
  const RoadGraphBase& g = boost_graph(rg);
  for (RoadVertexId v = 0; v < rg.shared_vertex_count(); ++v) {
    const Vec2& p = g[v].position;
    SCOPED_TRACE("vertex " + std::to_string(v) + " at " + describe(p));
    // Interior: three Voronoi edges. Border crossing: one Voronoi + two border. Corner: two.
    EXPECT_EQ(boost::out_degree(v, g), is_corner(kField, p) ? 2u : 3u);
  }
  EXPECT_EQ(reachable_count(g, 0), rg.shared_vertex_count());
}

INSTANTIATE_TEST_SUITE_P(Counts, RandomSites, ::testing::Values(50, 300));

// Independent oracle: a circumcentre of three sites is a Voronoi vertex iff no site lies
// strictly inside the circle.
TEST(RoadGraph, InteriorVerticesMatchTheEmptyCircleOracle) {
  const std::vector<Threat> threats = random_threats(50, 77u);
  SCOPED_TRACE(describe(threats));
  std::vector<Vec2> oracle;
  const size_t n = threats.size();
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      for (size_t k = j + 1; k < n; ++k) {
        const Vec2 a = threats[i].position, b = threats[j].position, c = threats[k].position;
        const double D = 2.0 * (a.x() * (b.y() - c.y()) + b.x() * (c.y() - a.y()) +
                                c.x() * (a.y() - b.y()));
        if (std::abs(D) < 1e-12) continue;
        const Vec2 o((a.squaredNorm() * (b.y() - c.y()) + b.squaredNorm() * (c.y() - a.y()) +
                      c.squaredNorm() * (a.y() - b.y())) / D,
                     (a.squaredNorm() * (c.x() - b.x()) + b.squaredNorm() * (a.x() - c.x()) +
                      c.squaredNorm() * (b.x() - a.x())) / D);
        if (!(o.x() > kField.x_min && o.x() < kField.x_max && o.y() > kField.y_min &&
              o.y() < kField.y_max))
          continue;
        const double r = (o - a).norm();
        bool empty = true;
        for (size_t l = 0; l < n && empty; ++l)
          if (l != i && l != j && l != k && (threats[l].position - o).norm() < r * (1 - 1e-12))
            empty = false;
        if (empty) oracle.push_back(o);
      }
    }
  }
  const RoadGraph rg = RoadGraph::build(kField, threats, test_cost());
  std::vector<Vec2> interior;
  for (RoadVertexId v = 0; v < rg.shared_vertex_count(); ++v)
    if (!on_boundary(kField, boost_graph(rg)[v].position)) interior.push_back(boost_graph(rg)[v].position);
  ASSERT_EQ(interior.size(), oracle.size());
  for (const Vec2& o : oracle) {
    double best = std::numeric_limits<double>::infinity();
    for (const Vec2& p : interior) best = std::min(best, (p - o).norm());
    EXPECT_LT(best, 1e-9) << "oracle vertex " << describe(o) << " missing";
  }
}

// Identical inputs give identical graphs, bit for bit, whatever ran before.
TEST(RoadGraph, BuildIsReproducible) {
  const std::vector<Threat> threats = random_threats(200, 55u);
  const RoadGraph first = RoadGraph::build(kField, threats, test_cost());
  for (int other : {10, 500}) RoadGraph::build(kField, random_threats(other, 56u), test_cost());
  const RoadGraph again = RoadGraph::build(kField, threats, test_cost());
  ASSERT_EQ(boost::num_vertices(boost_graph(first)), boost::num_vertices(boost_graph(again)));
  ASSERT_EQ(boost::num_edges(boost_graph(first)), boost::num_edges(boost_graph(again)));
  for (RoadVertexId v = 0; v < boost::num_vertices(boost_graph(first)); ++v)
    EXPECT_EQ(boost_graph(first)[v].position, boost_graph(again)[v].position) << "vertex " << v;
  auto e1 = boost::edges(boost_graph(first)).first;
  auto e2 = boost::edges(boost_graph(again)).first;
  for (size_t k = 0; k < boost::num_edges(boost_graph(first)); ++k, ++e1, ++e2) {
    EXPECT_EQ(boost::source(*e1, boost_graph(first)), boost::source(*e2, boost_graph(again)));
    EXPECT_EQ(boost::target(*e1, boost_graph(first)), boost::target(*e2, boost_graph(again)));
    EXPECT_EQ(boost_graph(first)[*e1].weight, boost_graph(again)[*e2].weight);
  }
}

// ---------------------------------------------------------------------------------------
// Lethal radii: blocked corridors and clearances.

TEST(RoadGraph, EdgesCrossingALethalRadiusAreDroppedAndNoOthers) {
  RoadGraphOptions paper;
  paper.repair_edges = false;
  for (unsigned seed : {11u, 12u, 13u}) {
    std::vector<Threat> threats = random_threats(120, seed, 6.0);
    SCOPED_TRACE("seed " + std::to_string(seed) + ": " + describe(threats));
    std::vector<Threat> harmless = threats;
    for (Threat& t : harmless) t.lethal_radius = 0.0;
    const RoadGraph full = RoadGraph::build(kField, harmless, test_cost(), paper);
    const RoadGraph rg = RoadGraph::build(kField, threats, test_cost(), paper);

    // Edges by endpoint positions (both builds compute the same geometry).
    auto key = [](const Vec2& a, const Vec2& b) {
      std::pair<double, double> p(a.x(), a.y()), q(b.x(), b.y());
      return p < q ? std::make_pair(p, q) : std::make_pair(q, p);
    };
    std::set<std::pair<std::pair<double, double>, std::pair<double, double>>> kept;
    const RoadGraphBase& g = boost_graph(rg);
    for (auto [it, end] = boost::edges(g); it != end; ++it) {
      const Vec2& a = g[boost::source(*it, g)].position;
      const Vec2& b = g[boost::target(*it, g)].position;
      const double c = brute_clearance(threats, a, b);
      EXPECT_GE(g[*it].clearance, 0.0);
      EXPECT_NEAR(g[*it].clearance, c, 1e-9) << describe(a) << " - " << describe(b);
      kept.insert(key(a, b));
    }
    size_t blocked = 0;
    const RoadGraphBase& gf = boost_graph(full);
    for (auto [it, end] = boost::edges(gf); it != end; ++it) {
      const Vec2& a = gf[boost::source(*it, gf)].position;
      const Vec2& b = gf[boost::target(*it, gf)].position;
      const bool open = brute_clearance(threats, a, b) >= 0.0;
      blocked += open ? 0 : 1;
      EXPECT_EQ(kept.count(key(a, b)) == 1, open) << describe(a) << " - " << describe(b);
    }
    EXPECT_GT(blocked, 0u);  // the seeds must exercise the rule
    EXPECT_EQ(boost::num_edges(g) + blocked, boost::num_edges(gf));
    // No isolated shared vertices remain.
    for (RoadVertexId v = 0; v < rg.shared_vertex_count(); ++v)
      EXPECT_GT(boost::out_degree(v, g), 0u) << describe(g[v].position);
  }
}

// Repairs (planner.repair_edges): every edge of the repaired graph is clear of every lethal radius
// (brute force) and inside the field, the paper's graph is part of it, and where an edge was
// dropped, detours around the disc are added, on random threats of unequal lethal radii.
TEST(RoadGraph, RepairedGraphHasThePapersEdgesPlusClearDetours) {
  RoadGraphOptions paper, repair;
  paper.repair_edges = false;
  repair.repair_edges = true;
  size_t repaired = 0;
  for (unsigned seed : {11u, 12u, 13u, 14u}) {
    std::vector<Threat> threats = random_threats(120, seed, 6.0);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.2, 1.8);
    for (Threat& t : threats) t.lethal_radius *= u(rng);
    SCOPED_TRACE("seed " + std::to_string(seed) + ": " + describe(threats));
    const RoadGraph plain = RoadGraph::build(kField, threats, test_cost(), paper);
    const RoadGraph rg = RoadGraph::build(kField, threats, test_cost(), repair);
    auto key = [](const Vec2& a, const Vec2& b) {
      std::pair<double, double> p(a.x(), a.y()), q(b.x(), b.y());
      return p < q ? std::make_pair(p, q) : std::make_pair(q, p);
    };
    std::set<std::pair<std::pair<double, double>, std::pair<double, double>>> edges;
    const RoadGraphBase& g = boost_graph(rg);
    for (auto [it, end] = boost::edges(g); it != end; ++it) {
      const Vec2& a = g[boost::source(*it, g)].position;
      const Vec2& b = g[boost::target(*it, g)].position;
      EXPECT_GE(brute_clearance(threats, a, b), 0.0) << describe(a) << " - " << describe(b);
      EXPECT_NEAR(g[*it].clearance, brute_clearance(threats, a, b), 1e-9) << describe(a) << " - " << describe(b);
      EXPECT_TRUE(kField.contains(a, kTol) && kField.contains(b, kTol)) << describe(a) << " - " << describe(b);
      edges.insert(key(a, b));
    }
    const RoadGraphBase& gp = boost_graph(plain);
    for (auto [it, end] = boost::edges(gp); it != end; ++it)
      EXPECT_EQ(edges.count(key(gp[boost::source(*it, gp)].position, gp[boost::target(*it, gp)].position)), 1u);
    EXPECT_EQ(plain.stats().repaired_edges, 0u);
    EXPECT_GT(boost::num_edges(g), boost::num_edges(gp));
    repaired += rg.stats().repaired_edges;
  }
  EXPECT_GT(repaired, 4u);  // the seeds must exercise the repair
}

// Two threats whose plain bisector (x = 4) runs through the larger disc: the paper's graph has
// no edge there; the repaired one goes around the larger disc (at 1.25 times its lethal radius,
// 5.6 m), on both sides, one of them between the two discs.
TEST(RoadGraph, ABisectorThroughALargerDiscIsRepairedBetweenTheDiscs) {
  const Rect field{-10.0, -10.0, 20.0, 10.0};
  const std::vector<Threat> threats = {make_threat(0, 0, 1.0), make_threat(8, 0, 4.5)};
  RoadGraphOptions paper, repair;
  paper.repair_edges = false;
  repair.repair_edges = true;
  const RoadGraph plain = RoadGraph::build(field, threats, test_cost(), paper);
  const RoadGraph rg = RoadGraph::build(field, threats, test_cost(), repair);
  EXPECT_EQ(plain.edge_count(), plain.stats().boundary_edges);  // the bisector is gone
  EXPECT_EQ(rg.stats().repaired_edges, 2u);                     // around B on both sides
  // Between the discs: some vertex with 1 < x < 2.4 (B's detour keeps 5.6 m from x = 8).
  bool between = false;
  for (RoadVertexId v = 0; v < rg.shared_vertex_count(); ++v) {
    const Vec2& p = rg.vertex(v).position;
    between = between || (p.x() > 1.0 && p.x() < 2.4 && std::abs(p.y()) < 3.0);
  }
  EXPECT_TRUE(between);
}

// A far threat with a large lethal radius blocks an edge its two sites leave open.
TEST(RoadGraph, ALargerFartherLethalRadiusAlsoBlocks) {
  // Sites 0 and 1 define the bisector x = 50 near y = 50; threat 2 sits beside it.
  std::vector<Threat> threats = {make_threat(40, 50, 1.0), make_threat(60, 50, 1.0),
                                 make_threat(50, 90, 0.0)};
  const RoadGraph open = RoadGraph::build(kField, threats, test_cost(), RoadGraphOptions{false});
  threats[2].lethal_radius = 30.0;  // reaches the edge below it
  const RoadGraph blocked =
      RoadGraph::build(kField, threats, test_cost(), RoadGraphOptions{false});
  SCOPED_TRACE(describe(threats));
  auto has_edge_through = [](const RoadGraph& rg, const Vec2& p) {
    const RoadGraphBase& g = boost_graph(rg);
    for (auto [it, end] = boost::edges(g); it != end; ++it)
      if (point_segment_distance(p, g[boost::source(*it, g)].position,
                                 g[boost::target(*it, g)].position) < 1e-9)
        return true;
    return false;
  };
  EXPECT_TRUE(has_edge_through(open, Vec2(50, 50)));
  EXPECT_FALSE(has_edge_through(blocked, Vec2(50, 50)));
}

// ---------------------------------------------------------------------------------------
// Degenerate threat sets.

TEST(RoadGraph, NoThreatsGivesAnEmptyGraphUntilAttach) {
  RoadGraph rg = RoadGraph::build(kField, {}, test_cost());
  EXPECT_EQ(boost::num_vertices(boost_graph(rg)), 0u);
  EXPECT_EQ(boost::num_edges(boost_graph(rg)), 0u);
  EXPECT_EQ(rg.stats().threats, 0u);
  const VehicleAttachment att = rg.attach(0, Vec2(10, 10), Vec2(90, 80), 3);
  EXPECT_EQ(boost::num_vertices(boost_graph(rg)), 2u);
  EXPECT_EQ(boost::num_edges(boost_graph(rg)), 1u);
  EXPECT_TRUE(connected(boost_graph(rg), att.start, att.target));
  EXPECT_TRUE(has_direct_edge(rg, att));
  EXPECT_EQ(boost_graph(rg)[att.start].kind, VertexKind::Start);
  EXPECT_EQ(boost_graph(rg)[att.target].kind, VertexKind::Target);
  EXPECT_EQ(boost_graph(rg)[att.start].vehicle, 0);
}

// Threats at one point have no Voronoi edges of their own; the field's corners as helper
// sites give a ring of roads around the point, where every vertex and edge is at least half
// the distance from the point to the nearest corner.
void expect_ring_around(const RoadGraph& rg, const Vec2& centre) {
  const double corner = std::min({(centre - Vec2(kField.x_min, kField.y_min)).norm(),
                                  (centre - Vec2(kField.x_max, kField.y_min)).norm(),
                                  (centre - Vec2(kField.x_max, kField.y_max)).norm(),
                                  (centre - Vec2(kField.x_min, kField.y_max)).norm()});
  ASSERT_GE(rg.shared_vertex_count(), 4u);
  ASSERT_GE(rg.stats().voronoi_edges, 4u);
  for (const RoadGraphEdge& e : rg.edges()) {
    const Vec2 a = boost_graph(rg)[e.u].position, b = boost_graph(rg)[e.v].position;
    EXPECT_GE(point_segment_distance(centre, a, b), 0.5 * corner - 1e-9) << describe(a) << " - " << describe(b);
  }
}

TEST(RoadGraph, OneThreatGetsARingOfRoadsAroundIt) {
  RoadGraph rg = RoadGraph::build(kField, {make_threat(50, 50, 5.0)}, test_cost());
  EXPECT_EQ(rg.stats().threats, 1u);
  expect_ring_around(rg, Vec2(50, 50));
  // The direct segment passes through the threat; the ring gives a way around it.
  const VehicleAttachment att = rg.attach(0, Vec2(10, 10), Vec2(90, 90), 3);
  EXPECT_TRUE(has_direct_edge(rg, att));
  const GraphPath best = shortest_path(boost_graph(rg), att.start, att.target);
  ASSERT_GT(best.vertices.size(), 2u);
  for (size_t i = 1; i < best.vertices.size(); ++i)
    EXPECT_GT(point_segment_distance(Vec2(50, 50), boost_graph(rg)[best.vertices[i - 1]].position,
                                     boost_graph(rg)[best.vertices[i]].position),
              5.0);
}

TEST(RoadGraph, TwoThreatsGiveTheirBisectorClippedToTheField) {
  for (bool join : {false, true}) {
    SCOPED_TRACE(join ? "border joined" : "border not joined");
    // Bisector of (30, 40) and (70, 60): the line 2x + y = 150, from (50, 50) along (1, -2).
    RoadGraph rg = RoadGraph::build(kField, {make_threat(30, 40), make_threat(70, 60)},
                                    test_cost(), RoadGraphOptions{join});
    const RoadGraphBase& g = boost_graph(rg);
    std::vector<RoadVertexId> crossings;
    for (RoadVertexId v = 0; v < rg.shared_vertex_count(); ++v) {
      EXPECT_TRUE(on_boundary(kField, g[v].position)) << describe(g[v].position);
      if (std::abs(2 * g[v].position.x() + g[v].position.y() - 150.0) < 1e-9)
        crossings.push_back(v);
    }
    ASSERT_EQ(crossings.size(), 2u);
    EXPECT_TRUE(boost::edge(crossings[0], crossings[1], g).second);
    EXPECT_EQ(rg.stats().voronoi_edges, 1u);
    // Crossings at (25, 100) and (75, 0), plus the four corners when joined.
    EXPECT_EQ(rg.shared_vertex_count(), join ? 6u : 2u);
    EXPECT_EQ(rg.stats().boundary_edges, join ? 6u : 0u);
    const VehicleAttachment att = rg.attach(0, Vec2(5, 5), Vec2(95, 95), 3);
    EXPECT_TRUE(connected(g, att.start, att.target));
    EXPECT_TRUE(has_direct_edge(rg, att));
  }
}

TEST(RoadGraph, CollinearThreatsGiveParallelLines) {
  struct Case {
    std::string name;
    std::vector<Threat> threats;
    Vec2 direction;  // of the threat line
  };
  std::vector<Case> cases;
  Case horizontal{"horizontal", {}, Vec2(1, 0)};
  for (double x : {10.0, 30.0, 50.0, 70.0, 90.0}) horizontal.threats.push_back(make_threat(x, 50));
  cases.push_back(horizontal);
  Case diagonal{"diagonal", {}, Vec2(1, 1).normalized()};
  for (double s : {20.0, 35.0, 50.0, 65.0, 80.0}) diagonal.threats.push_back(make_threat(s, s));
  cases.push_back(diagonal);
  Case unsorted{"unsorted, with one far outside", {}, Vec2(0, 1)};
  for (double y : {70.0, 10.0, 50.0, 30.0, 400.0}) unsorted.threats.push_back(make_threat(20, y));
  cases.push_back(unsorted);
  const size_t expected_lines[] = {4, 4, 3};  // the 200-line of the last case misses the field

  for (size_t c = 0; c < cases.size(); ++c) {
    SCOPED_TRACE(cases[c].name + ": " + describe(cases[c].threats));
    for (bool join : {false, true}) {
      RoadGraph rg = RoadGraph::build(kField, cases[c].threats, test_cost(), RoadGraphOptions{join});
      const RoadGraphBase& g = boost_graph(rg);
      EXPECT_EQ(rg.stats().threats, 5u);
      EXPECT_EQ(rg.stats().voronoi_edges, expected_lines[c]);
      size_t lines = 0;
      for (auto [it, end] = boost::edges(g); it != end; ++it) {
        const Vec2& a = g[boost::source(*it, g)].position;
        const Vec2& b = g[boost::target(*it, g)].position;
        EXPECT_TRUE(on_boundary(kField, a) && on_boundary(kField, b));
        if (is_border_edge(kField, a, b)) continue;
        ++lines;
        EXPECT_NEAR((b - a).normalized().dot(cases[c].direction), 0.0, 1e-12)
            << describe(a) << " - " << describe(b);
      }
      EXPECT_EQ(lines, expected_lines[c]);
      EXPECT_EQ(rg.shared_vertex_count(), 2 * expected_lines[c] + (join ? 4 : 0));
      const VehicleAttachment att = rg.attach(0, Vec2(1, 99), Vec2(99, 1), 3);
      EXPECT_TRUE(connected(g, att.start, att.target));
      EXPECT_TRUE(has_direct_edge(rg, att));
    }
  }
}

TEST(RoadGraph, DuplicateThreatsCollapse) {
  const std::vector<Threat> distinct = random_threats(40, 5u);
  std::vector<Threat> doubled = distinct;
  for (size_t j = 0; j < distinct.size(); j += 3) doubled.push_back(distinct[j]);
  SCOPED_TRACE(describe(doubled));
  const RoadGraph a = RoadGraph::build(kField, distinct, test_cost());
  const RoadGraph b = RoadGraph::build(kField, doubled, test_cost());
  EXPECT_EQ(b.stats().threats, distinct.size());
  ASSERT_EQ(a.shared_vertex_count(), b.shared_vertex_count());
  EXPECT_EQ(boost::num_edges(boost_graph(a)), boost::num_edges(boost_graph(b)));
  // Same geometry (up to rounding: the insertion order differs).
  for (RoadVertexId v = 0; v < a.shared_vertex_count(); ++v) {
    double best = std::numeric_limits<double>::infinity();
    for (RoadVertexId w = 0; w < b.shared_vertex_count(); ++w)
      best = std::min(best, (boost_graph(a)[v].position - boost_graph(b)[w].position).norm());
    EXPECT_LT(best, 1e-9) << describe(boost_graph(a)[v].position);
  }

  for (int copies : {2, 3}) {
    std::vector<Threat> same(copies, make_threat(50, 50, 2.0));
    RoadGraph one = RoadGraph::build(kField, same, test_cost());
    EXPECT_EQ(one.stats().threats, 1u);
    expect_ring_around(one, Vec2(50, 50));
    EXPECT_EQ(one.shared_vertex_count(), RoadGraph::build(kField, {same[0]}, test_cost()).shared_vertex_count());
    const VehicleAttachment att = one.attach(0, Vec2(5, 5), Vec2(95, 95), 3);
    EXPECT_TRUE(connected(boost_graph(one), att.start, att.target));
    EXPECT_TRUE(has_direct_edge(one, att));
  }
  // Two distinct positions, each twice: one bisector.
  RoadGraph two = RoadGraph::build(
      kField, {make_threat(20, 50), make_threat(80, 50), make_threat(20, 50), make_threat(80, 50)},
      test_cost(), RoadGraphOptions{false});
  EXPECT_EQ(two.stats().threats, 2u);
  EXPECT_EQ(two.stats().voronoi_edges, 1u);
  EXPECT_EQ(two.shared_vertex_count(), 2u);
}

TEST(RoadGraph, CocircularSitesShareOneVertex) {
  // Square: one circumcentre (50, 50) from two triangles, four bisector rays to the border.
  RoadGraph square = RoadGraph::build(
      kField, {make_threat(25, 25), make_threat(75, 25), make_threat(75, 75), make_threat(25, 75)},
      test_cost(), RoadGraphOptions{false});
  const RoadGraphBase& g = boost_graph(square);
  ASSERT_EQ(square.shared_vertex_count(), 5u);
  size_t centre_count = 0;
  for (RoadVertexId v = 0; v < square.shared_vertex_count(); ++v) {
    if ((g[v].position - Vec2(50, 50)).norm() < kTol) {
      ++centre_count;
      EXPECT_EQ(boost::out_degree(v, g), 4u);
    } else {
      EXPECT_TRUE(on_boundary(kField, g[v].position)) << describe(g[v].position);
    }
  }
  EXPECT_EQ(centre_count, 1u);
  EXPECT_EQ(boost::num_edges(g), 4u);

  // Regular hexagon at an odd angle: four triangles whose circumcentres differ by rounding
  // only, merged into one vertex with six rays.
  std::vector<Threat> hexagon;
  for (int k = 0; k < 6; ++k) {
    const double a = 0.3 + k * M_PI / 3.0;
    hexagon.push_back(make_threat(50.0 + 30.0 * std::cos(a), 50.0 + 30.0 * std::sin(a)));
  }
  RoadGraph hex = RoadGraph::build(kField, hexagon, test_cost(), RoadGraphOptions{false});
  SCOPED_TRACE(describe(hexagon));
  size_t interior = 0;
  for (RoadVertexId v = 0; v < hex.shared_vertex_count(); ++v) {
    if (on_boundary(kField, boost_graph(hex)[v].position)) continue;
    ++interior;
    EXPECT_LT((boost_graph(hex)[v].position - Vec2(50, 50)).norm(), 1e-9);
    EXPECT_EQ(boost::out_degree(v, boost_graph(hex)), 6u);
  }
  EXPECT_EQ(interior, 1u);
  EXPECT_EQ(boost::num_edges(boost_graph(hex)), 6u);

  // 4 x 4 grid of sites: the 3 x 3 inner grid points are each one shared vertex.
  std::vector<Threat> lattice;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) lattice.push_back(make_threat(12.5 + 25 * i, 12.5 + 25 * j));
  RoadGraph grid = RoadGraph::build(kField, lattice, test_cost(), RoadGraphOptions{false});
  // 9 inner points + 12 border crossings; 12 inner + 12 border-reaching edges.
  EXPECT_EQ(grid.shared_vertex_count(), 21u);
  EXPECT_EQ(boost::num_edges(boost_graph(grid)), 24u);
}

// ---------------------------------------------------------------------------------------
// Edge costs and attachment.

TEST(RoadGraph, EdgePropertiesAreRecomputable) {
  for (ExposureRule rule : {ExposureRule::ThreePoint, ExposureRule::GaussLegendre}) {
    EdgeCostModel cost = test_cost();
    cost.exposure.rule = rule;
    const std::vector<Threat> threats = random_threats(60, 21u, 3.0);
    SCOPED_TRACE(describe(threats));
    RoadGraph rg = RoadGraph::build(kField, threats, cost);
    rg.attach(0, Vec2(2, 3), Vec2(97, 95), 3);
    rg.attach(1, Vec2(98, 4), Vec2(3, 96), 4);
    // Every threat summed: the graph's sums may leave far ones out to tail_tol.
    const ThreatField field(threats, cost.distance_floor, 0.0);
    const double tol = cost.exposure.tail_tol;
    const RoadGraphBase& g = boost_graph(rg);
    size_t direct = 0;
    for (auto [it, end] = boost::edges(g); it != end; ++it) {
      const Vec2& a = g[boost::source(*it, g)].position;
      const Vec2& b = g[boost::target(*it, g)].position;
      const RoadEdge& e = g[*it];
      SCOPED_TRACE(describe(a) + " - " + describe(b));
      EXPECT_NEAR(e.length, (b - a).norm(), 1e-12 * e.length);
      const double E = segment_exposure(field, a, b, cost.exposure);
      EXPECT_LE(e.exposure, E * (1.0 + 1e-12));
      EXPECT_GE(e.exposure, E * (1.0 - tol) * (1.0 - 1e-12));
      EXPECT_NEAR(e.weight, cost.weight(e.length, e.exposure), 1e-12 * e.weight);
      EXPECT_NEAR(e.clearance, brute_clearance(threats, a, b), 1e-9);
      direct += e.direct ? 1 : 0;
    }
    EXPECT_EQ(direct, 2u);
  }
}

TEST(RoadGraph, AttachJoinsTheMNearestSharedVertices) {
  const std::vector<Threat> threats = random_threats(40, 31u);
  SCOPED_TRACE(describe(threats));
  const RoadGraph base = RoadGraph::build(kField, threats, test_cost());
  const size_t shared = base.shared_vertex_count();
  std::mt19937 rng(32u);
  std::uniform_real_distribution<double> u(0.0, 100.0);
  for (int m : {0, 1, 3, 5, static_cast<int>(shared) + 7}) {
    RoadGraph rg = base;
    const int vehicles = 3;
    for (int i = 0; i < vehicles; ++i) {
      const Vec2 s(u(rng), u(rng)), t(u(rng), u(rng));
      SCOPED_TRACE("m = " + std::to_string(m) + ", vehicle " + std::to_string(i) + " from " +
                   describe(s) + " to " + describe(t));
      const VehicleAttachment att = rg.attach(i, s, t, m);
      const RoadGraphBase& g = boost_graph(rg);
      for (const auto& [vid, p] : {std::make_pair(att.start, s), std::make_pair(att.target, t)}) {
        // Oracle: distances to every shared vertex, sorted.
        std::vector<std::pair<double, RoadVertexId>> order;
        for (RoadVertexId v = 0; v < shared; ++v)
          order.emplace_back((g[v].position - p).norm(), v);
        std::sort(order.begin(), order.end());
        const size_t want = std::min(static_cast<size_t>(m), shared);
        std::set<RoadVertexId> expected, actual;
        for (size_t k = 0; k < want; ++k) expected.insert(order[k].second);
        for (auto [it, end] = boost::adjacent_vertices(vid, g); it != end; ++it) {
          if (*it < shared)
            actual.insert(*it);
          else
            EXPECT_TRUE(*it == att.start || *it == att.target) << "joined another vehicle";
        }
        EXPECT_EQ(actual, expected);
        EXPECT_EQ(boost::out_degree(vid, g), want + 1);  // plus the direct edge
      }
      EXPECT_TRUE(has_direct_edge(rg, att));
      EXPECT_TRUE(connected(g, att.start, att.target));
      EXPECT_TRUE(rg.usable_by(att.start, i));
      EXPECT_FALSE(rg.usable_by(att.start, i + 1));
      EXPECT_TRUE(rg.usable_by(0, i + 1));
    }
    EXPECT_EQ(rg.attachments().size(), static_cast<size_t>(vehicles));
    EXPECT_EQ(rg.shared_vertex_count(), shared);
  }
}

TEST(RoadGraph, AttachSkipsBlockedCandidatesWhileClearOnesExist) {
  const std::vector<Threat> threats = random_threats(30, 41u, 9.0);
  SCOPED_TRACE(describe(threats));
  const RoadGraph base = RoadGraph::build(kField, threats, test_cost());
  const size_t shared = base.shared_vertex_count();
  std::mt19937 rng(42u);
  std::uniform_real_distribution<double> u(0.0, 100.0);
  const int m = 3;
  size_t skipped = 0;
  for (int trial = 0; trial < 40; ++trial) {
    RoadGraph rg = base;
    const Vec2 s(u(rng), u(rng)), t(u(rng), u(rng));
    SCOPED_TRACE("trial " + std::to_string(trial) + " from " + describe(s) + " to " +
                 describe(t));
    const VehicleAttachment att = rg.attach(0, s, t, m);
    const RoadGraphBase& g = boost_graph(rg);
    for (const auto& [vid, p] : {std::make_pair(att.start, s), std::make_pair(att.target, t)}) {
      std::vector<std::pair<double, RoadVertexId>> order;
      for (RoadVertexId v = 0; v < shared; ++v) order.emplace_back((g[v].position - p).norm(), v);
      std::sort(order.begin(), order.end());
      std::set<RoadVertexId> expected, actual;
      size_t blocked_here = 0;
      for (const auto& [d, v] : order) {
        if (expected.size() == static_cast<size_t>(m)) break;
        if (brute_clearance(threats, p, g[v].position) >= 0.0)
          expected.insert(v);
        else
          ++blocked_here;
      }
      if (expected.empty()) {  // every candidate blocked (p inside a lethal radius)
        for (int k = 0; k < m; ++k) expected.insert(order[k].second);
      } else {
        skipped += blocked_here;
      }
      for (auto [it, end] = boost::adjacent_vertices(vid, g); it != end; ++it)
        if (*it < shared) actual.insert(*it);
      EXPECT_EQ(actual, expected);
    }
    EXPECT_TRUE(has_direct_edge(rg, att));
  }
  EXPECT_GT(skipped, 0u);  // the seed must exercise the rule

  // A start inside a lethal radius still gets its m nearest vertices.
  const Threat& big = *std::max_element(
      threats.begin(), threats.end(),
      [](const Threat& l, const Threat& r) { return l.lethal_radius < r.lethal_radius; });
  RoadGraph rg = base;
  const Vec2 inside = big.position + Vec2(0.5 * big.lethal_radius, 0.0);
  const VehicleAttachment att = rg.attach(0, inside, Vec2(50, 50), m);
  EXPECT_EQ(boost::out_degree(att.start, boost_graph(rg)), static_cast<size_t>(m) + 1);
  EXPECT_TRUE(connected(boost_graph(rg), att.start, att.target));
}

TEST(RoadGraph, RejectsInvalidInput) {
  EXPECT_THROW(RoadGraph::build(Rect{0, 0, 0, 10}, {}, test_cost()), std::invalid_argument);
  EXPECT_THROW(RoadGraph::build(Rect{0, 0, 10, std::nan("")}, {}, test_cost()),
               std::invalid_argument);
  EXPECT_THROW(RoadGraph::build(kField, {make_threat(1, 1, -1.0)}, test_cost()),
               std::invalid_argument);
  EXPECT_THROW(RoadGraph::build(kField, {make_threat(std::nan(""), 1)}, test_cost()),
               std::invalid_argument);
  RoadGraph rg = RoadGraph::build(kField, random_threats(10, 1u), test_cost());
  EXPECT_THROW(rg.attach(0, Vec2(1, 1), Vec2(2, 2), -1), std::invalid_argument);
  EXPECT_THROW(rg.attach(-1, Vec2(1, 1), Vec2(2, 2), 3), std::invalid_argument);
  EXPECT_THROW(rg.add_costed_edge(0, boost::num_vertices(boost_graph(rg))), std::invalid_argument);
}

TEST(RoadGraph, CostModelFromScenario) {
  Scenario s;
  s.field = Rect{0, 0, 30, 40};
  s.weights.w_L = 0.5;
  s.weights.w_T = 3.0;
  s.weights.w_F = 0.25;
  s.planner.exposure.rule = ExposureRule::GaussLegendre;
  EdgeCostModel c = EdgeCostModel::from(s);
  EXPECT_EQ(c.w_L, 0.5);
  EXPECT_EQ(c.w_T, 3.0);
  EXPECT_EQ(c.w_F, 0.25);
  EXPECT_EQ(c.exposure.rule, ExposureRule::GaussLegendre);
  EXPECT_DOUBLE_EQ(c.distance_floor, 1e-3 * 50.0);
  EXPECT_DOUBLE_EQ(c.weight(2.0, 1.0), (0.5 + 0.25) * 2.0 + 3.0 * 1.0);
  s.planner.exposure.distance_floor = 0.2;
  EXPECT_EQ(EdgeCostModel::from(s).distance_floor, 0.2);
}

}  // namespace
}  // namespace cti
