#include "core/graph/road_graph.hpp"

#include "core/graph/road_graph_boost.hpp"
#include "core/threats/threat_grid.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Spatial_sort_traits_adapter_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/hilbert_sort.h>
#include <CGAL/property_map.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <utility>

namespace cti {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<int, Kernel>;  // threat index
using FaceBase = CGAL::Triangulation_face_base_with_info_2<int, Kernel>;  // pool vertex or -1
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
using Delaunay = CGAL::Delaunay_triangulation_2<Kernel, Tds>;
using Point = Kernel::Point_2;

constexpr double kInf = std::numeric_limits<double>::infinity();

Vec2 to_vec(const Point& p) { return Vec2(p.x(), p.y()); }
Vec2 perp(const Vec2& v) { return Vec2(-v.y(), v.x()); }

// The circumcentre of a Delaunay face. A thin face (nearly collinear sites) has its centre far
// away, where the rounded construction can be off by more than the field or even land on the
// wrong side; such faces are constructed exactly and rounded once.
Vec2 face_circumcentre(const Point& a, const Point& b, const Point& c) {
  const double bx = b.x() - a.x(), by = b.y() - a.y(), cx = c.x() - a.x(), cy = c.y() - a.y();
  const double det = bx * cy - by * cx;
  if (std::abs(det) > 1e-6 * std::sqrt((bx * bx + by * by) * (cx * cx + cy * cy)))
    return to_vec(CGAL::circumcenter(a, b, c));
  using Exact = CGAL::Exact_predicates_exact_constructions_kernel;
  const Exact::Point_2 e = CGAL::circumcenter(Exact::Point_2(a.x(), a.y()), Exact::Point_2(b.x(), b.y()),
                                              Exact::Point_2(c.x(), c.y()));
  return Vec2(CGAL::to_double(e.x()), CGAL::to_double(e.y()));
}

// Candidate graph vertices, merged when closer than `tol` (cocircular sites give repeated
// circumcentres; several clipped edges can meet the border at one point).
class VertexPool {
 public:
  // Points are within the field (or on its border): cells are counted from its corner, so
  // that they stay far inside int64 for any field cti accepts.
  VertexPool(double tol, const Vec2& origin) : tol_(tol), origin_(origin) {}

  int add(const Vec2& p, bool boundary) {
    const int64_t ix = cell(p.x() - origin_.x()), iy = cell(p.y() - origin_.y());
    for (int64_t dx = -1; dx <= 1; ++dx) {
      for (int64_t dy = -1; dy <= 1; ++dy) {
        auto it = cells_.find(key(ix + dx, iy + dy));
        if (it == cells_.end()) continue;
        for (int id : it->second) {
          if ((positions[id] - p).norm() <= tol_) {
            if (boundary) on_boundary[id] = 1;
            return id;
          }
        }
      }
    }
    const int id = static_cast<int>(positions.size());
    positions.push_back(p);
    on_boundary.push_back(boundary ? 1 : 0);
    cells_[key(ix, iy)].push_back(id);
    return id;
  }

  std::vector<Vec2> positions;
  std::vector<char> on_boundary;

 private:
  int64_t cell(double v) const {
    const double c = std::floor(v / tol_);
    return static_cast<int64_t>(std::clamp(c, -4e18, 4e18));
  }
  // Colliding keys only put two cells in one bucket; the distance test stays exact.
  static uint64_t key(int64_t ix, int64_t iy) {
    return static_cast<uint64_t>(ix) * 0x9E3779B97F4A7C15ULL ^ static_cast<uint64_t>(iy);
  }

  double tol_;
  Vec2 origin_;
  std::unordered_map<uint64_t, std::vector<int>> cells_;
};

// Min over threats of (distance from the threat centre to [a, b] minus its lethal radius).
// With stop_below_zero it returns as soon as the value is known to be negative.
double segment_clearance(const std::vector<Threat>& threats, const Vec2& a, const Vec2& b,
                         bool stop_below_zero = false) {
  double c = kInf;
  for (const Threat& t : threats) {
    c = std::min(c, point_segment_distance(t.position, a, b) - t.lethal_radius);
    if (stop_below_zero && c < 0.0) return c;
  }
  return c;
}

// The corners of a path from a to b around the disc of radius rho at c, counter-clockwise
// (side +1) or clockwise (-1): the tangent from a, a polygon whose sides touch the circle
// (its corners at rho / cos(delta / 2), delta at most pi/8 of turn each), the tangent to b.
// Every side is at least rho from c. Empty when a or b is not outside the circle.
std::vector<Vec2> detour_around_disc(const Vec2& a, const Vec2& b, const Vec2& c, double rho, double side) {
  const Vec2 ra = a - c, rb = b - c;
  const double da = ra.norm(), db = rb.norm();
  if (!(da > rho) || !(db > rho)) return {};
  // Tangent angles: where the travel direction side * (-sin, cos) leaves a (arrives at b).
  const double pa = std::atan2(ra.y(), ra.x()), pb = std::atan2(rb.y(), rb.x());
  const double theta_a = pa + side * std::acos(rho / da), theta_b = pb - side * std::acos(rho / db);
  double sweep = side * (theta_b - theta_a);
  sweep = std::fmod(sweep, 2.0 * M_PI);
  if (sweep < 0.0) sweep += 2.0 * M_PI;
  const int n = std::max(1, static_cast<int>(std::ceil(sweep / (M_PI / 8.0))));
  const double delta = sweep / n;
  // The tangent lines at theta_a + side j delta (j = 0 .. n; the last at theta_b) meet, one
  // and the next, at the corners W_j; a, W_0 and the first tangent point lie on one line,
  // as do W_{n-1}, the last tangent point and b.
  std::vector<Vec2> out;
  for (int j = 0; j < n; ++j) {
    const double ang = theta_a + side * (j + 0.5) * delta;
    out.push_back(c + rho / std::cos(0.5 * delta) * Vec2(std::cos(ang), std::sin(ang)));
  }
  return out;
}

// One side of the field rectangle: 0 x_min, 1 x_max, 2 y_min, 3 y_max; -1 none.
struct ClippedLine {
  double t_in = 0.0, t_out = 0.0;
  int side_in = -1, side_out = -1;
};

// Liang-Barsky: the part of a + t d, t in [t0, t1] (possibly infinite), inside the field.
// False if less than a positive-length piece remains.
bool clip_to_field(const Rect& f, const Vec2& a, const Vec2& d, double t0, double t1,
                   ClippedLine* out) {
  const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double q[4] = {a.x() - f.x_min, f.x_max - a.x(), a.y() - f.y_min, f.y_max - a.y()};
  ClippedLine c;
  c.t_in = t0;
  c.t_out = t1;
  for (int k = 0; k < 4; ++k) {
    if (p[k] == 0.0) {
      if (q[k] < 0.0) return false;
      continue;
    }
    const double r = q[k] / p[k];
    if (p[k] < 0.0) {
      if (r > c.t_in) {
        c.t_in = r;
        c.side_in = k;
      }
    } else if (r < c.t_out) {
      c.t_out = r;
      c.side_out = k;
    }
  }
  if (!(c.t_in < c.t_out)) return false;
  *out = c;
  return true;
}

// The crossing a + t d with the given side, put exactly on that side.
Vec2 border_point(const Rect& f, const Vec2& a, const Vec2& d, double t, int side) {
  Vec2 p = a + t * d;
  p.x() = std::clamp(p.x(), f.x_min, f.x_max);
  p.y() = std::clamp(p.y(), f.y_min, f.y_max);
  switch (side) {
    case 0: p.x() = f.x_min; break;
    case 1: p.x() = f.x_max; break;
    case 2: p.y() = f.y_min; break;
    case 3: p.y() = f.y_max; break;
    default: break;
  }
  return p;
}

bool strictly_inside(const Rect& f, const Vec2& p) {
  return p.x() > f.x_min && p.x() < f.x_max && p.y() > f.y_min && p.y() < f.y_max;
}

// Arc length along the border, counter-clockwise from (x_min, y_min), of a point on it.
double perimeter_coordinate(const Rect& f, const Vec2& p) {
  const double bottom = p.y() - f.y_min, right = f.x_max - p.x();
  const double top = f.y_max - p.y(), left = p.x() - f.x_min;
  const double m = std::min({bottom, right, top, left});
  const double W = f.width(), H = f.height();
  if (bottom <= m) return p.x() - f.x_min;
  if (right <= m) return W + (p.y() - f.y_min);
  if (top <= m) return W + H + (f.x_max - p.x());
  return 2.0 * W + H + (f.y_max - p.y());
}

// A piece of the diagram between two pool vertices; sites are -1 for border edges (and for
// the helper sites of a single threat point).
struct CandidateEdge {
  int u = -1, v = -1;
  int site_p = -1, site_q = -1;
};

RoadEdge costed_edge(const ThreatField& field, const EdgeCostModel& cost, const Vec2& a,
                     const Vec2& b, double clearance, bool direct) {
  RoadEdge e;
  e.length = (b - a).norm();
  e.exposure = segment_exposure(field, a, b, cost.exposure);
  e.weight = cost.weight(e.length, e.exposure);
  e.clearance = clearance;
  e.direct = direct;
  return e;
}

void validate_inputs(const Rect& field, const std::vector<Threat>& threats) {
  const bool finite = std::isfinite(field.x_min) && std::isfinite(field.x_max) &&
                      std::isfinite(field.y_min) && std::isfinite(field.y_max);
  if (!finite || !(field.width() > 0.0) || !(field.height() > 0.0)) {
    throw std::invalid_argument(
        "RoadGraph::build: the field must be a finite rectangle of positive size, got [" +
        std::to_string(field.x_min) + ", " + std::to_string(field.x_max) + "] x [" +
        std::to_string(field.y_min) + ", " + std::to_string(field.y_max) + "]");
  }
  for (const Threat& t : threats) {
    if (!t.position.allFinite()) {
      throw std::invalid_argument("RoadGraph::build: threat '" + t.id +
                                  "' has a non-finite position");
    }
    if (!(t.lethal_radius >= 0.0) || !std::isfinite(t.lethal_radius)) {
      throw std::invalid_argument("RoadGraph::build: threat '" + t.id +
                                  "' has lethal radius " + std::to_string(t.lethal_radius) +
                                  ", expected a finite value >= 0");
    }
  }
}


// The field's corners, counter-clockwise from (x_min, y_min).
std::array<Vec2, 4> field_corners(const Rect& f) {
  return {Vec2(f.x_min, f.y_min), Vec2(f.x_max, f.y_min), Vec2(f.x_max, f.y_max), Vec2(f.x_min, f.y_max)};
}

// The Delaunay triangulation of the threats' centres, each vertex with the index of its
// (first) threat.
void triangulate_threats(const std::vector<Threat>& threats, Delaunay& dt) {
  // The range insert would spatial_sort with CGAL's global random generator, making face
  // orientation (and so circumcentre rounding and vertex order) depend on earlier CGAL use.
  // A Hilbert sort and hinted single inserts are reproducible (and no slower in practice).
  using Site = std::pair<Point, int>;
  std::vector<Site> sites;
  sites.reserve(threats.size());
  for (size_t j = 0; j < threats.size(); ++j) {
    sites.emplace_back(Point(threats[j].position.x(), threats[j].position.y()), static_cast<int>(j));
  }
  CGAL::hilbert_sort(
      sites.begin(), sites.end(),
      CGAL::Spatial_sort_traits_adapter_2<Kernel, CGAL::First_of_pair_property_map<Site>>());
  Delaunay::Face_handle hint;
  for (const Site& site : sites) {
    const size_t before = dt.number_of_vertices();
    const Delaunay::Vertex_handle v = dt.insert(site.first, hint);
    // A duplicate returns the existing vertex, which keeps the first threat's index.
    if (dt.number_of_vertices() > before) v->info() = site.second;
    hint = v->face();
  }
}

// Threats at one point (one, or several coincident) have no Voronoi edges, which would leave
// only the direct segment, through them. The field's corners as helper sites (info -1: no
// threat) give a ring of roads around that point, halfway to the corners.
void add_corner_sites(const Rect& field, Delaunay& dt) {
  for (const Vec2& corner : field_corners(field)) {
    const size_t before = dt.number_of_vertices();
    const Delaunay::Vertex_handle v = dt.insert(Point(corner.x(), corner.y()));
    if (dt.number_of_vertices() > before) v->info() = -1;
  }
}

// The bisector of sites p and q. Every Voronoi edge lies on one; built from the sites, the
// line is as accurate as they are however far away a thin face's circumcentre lies, and the
// circumcentres only say where along it (at()) the edge ends.
struct Bisector {
  Vec2 mid, dir;
  Bisector(const Vec2& p, const Vec2& q) : mid(0.5 * (p + q)), dir(perp(q - p).normalized()) {}
  double at(const Vec2& x) const { return (x - mid).dot(dir); }
};

// The candidate edges of the graph, between the vertices of a pool: pieces of the Voronoi
// diagram clipped to the field, then border edges.
struct Candidates {
  explicit Candidates(const Rect& f) : field(f), pool(1e-9 * f.diagonal(), Vec2(f.x_min, f.y_min)) {}

  // Adds the clipped piece of base + t d, t in [t0, t1] (either may be infinite). An unclipped
  // end is the Voronoi vertex v0 (at t0) or v1 (at t1) when that vertex is strictly inside the
  // field (>= 0); clipped ends are border points.
  void add_piece(const Vec2& base, const Vec2& d, double t0, double t1, int v0, int v1, int site_p, int site_q) {
    if (!base.allFinite() || !d.allFinite() || std::isnan(t0) || std::isnan(t1)) return;
    ClippedLine c;
    if (!clip_to_field(field, base, d, t0, t1, &c)) return;
    auto end = [&](int vertex, int side, double t) {
      if (vertex >= 0 && side < 0) return vertex;
      const Vec2 p = side >= 0 ? border_point(field, base, d, t, side) : Vec2(base + t * d);
      return pool.add(p, side >= 0 || !strictly_inside(field, p));
    };
    const int u = end(v0, c.side_in, c.t_in), v = end(v1, c.side_out, c.t_out);
    if (u != v) edges.push_back({u, v, site_p, site_q});
  }

  const Rect field;
  VertexPool pool;
  std::vector<CandidateEdge> edges;
};

// Collinear sites: lexicographic order is the order along the line; consecutive sites are
// Delaunay neighbours and each bisector is a full line.
void add_collinear_voronoi_edges(const Delaunay& dt, Candidates& out) {
  std::vector<std::pair<Vec2, int>> line;
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v)
    line.emplace_back(to_vec(v->point()), v->info());
  std::sort(line.begin(), line.end(), [](const auto& l, const auto& r) {
    return l.first.x() < r.first.x() || (l.first.x() == r.first.x() && l.first.y() < r.first.y());
  });
  for (size_t i = 1; i < line.size(); ++i) {
    const Bisector b(line[i - 1].first, line[i].first);
    out.add_piece(b.mid, b.dir, -kInf, kInf, -1, -1, line[i - 1].second, line[i].second);
  }
}

// The Voronoi edges of a two-dimensional triangulation (its faces' info is set to their index
// in iteration order), each clipped to the field; the circumcentres strictly inside the field
// are the pool's first vertices.
void add_voronoi_edges(Delaunay& dt, Candidates& out) {
  std::vector<Vec2> centre;
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) {
    f->info() = static_cast<int>(centre.size());
    centre.push_back(face_circumcentre(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point()));
  }
  std::vector<int> face_vertex(centre.size(), -1);
  for (size_t i = 0; i < centre.size(); ++i)
    if (strictly_inside(out.field, centre[i])) face_vertex[i] = out.pool.add(centre[i], false);

  // Each Voronoi edge once, from the finite face with the smaller index (CGAL's edge
  // iterator picks the side by face address, which is not reproducible).
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) {
    for (int i = 0; i < 3; ++i) {
      const auto g = f->neighbor(i);
      const bool g_finite = !dt.is_infinite(g);
      if (g_finite && g->info() < f->info()) continue;
      const auto vp = f->vertex(Delaunay::cw(i));
      const auto vq = f->vertex(Delaunay::ccw(i));
      const int sp = vp->info(), sq = vq->info();
      const Bisector b(to_vec(vp->point()), to_vec(vq->point()));
      const double ta = b.at(centre[f->info()]);
      const int va = face_vertex[f->info()];
      if (g_finite) {
        const double tb = b.at(centre[g->info()]);
        const int vb = face_vertex[g->info()];
        if (ta <= tb) out.add_piece(b.mid, b.dir, ta, tb, va, vb, sp, sq);
        else out.add_piece(b.mid, b.dir, tb, ta, vb, va, sp, sq);
      } else {
        // Hull edge: a ray from the circumcentre away from the face's third site. Faces are
        // counter-clockwise, so that site lies right of p -> q and the ray runs along
        // perp(q - p), the bisector's own direction: no rounding can turn it round.
        out.add_piece(b.mid, b.dir, ta, kInf, va, -1, sp, sq);
      }
    }
  }
}

// Border edges between consecutive boundary vertices, corners included (none when no piece
// of the diagram reaches the border).
void add_border_edges(Candidates& out) {
  std::vector<int> boundary;
  for (size_t id = 0; id < out.pool.positions.size(); ++id)
    if (out.pool.on_boundary[id]) boundary.push_back(static_cast<int>(id));
  if (boundary.empty()) return;
  for (const Vec2& corner : field_corners(out.field)) {
    const int id = out.pool.add(corner, true);
    if (std::find(boundary.begin(), boundary.end(), id) == boundary.end()) boundary.push_back(id);
  }
  std::vector<std::pair<double, int>> around;
  for (int id : boundary) around.emplace_back(perimeter_coordinate(out.field, out.pool.positions[id]), id);
  std::sort(around.begin(), around.end());
  for (size_t k = 0; k < around.size(); ++k) {
    const int u = around[k].second, v = around[(k + 1) % around.size()].second;
    if (u != v) out.edges.push_back({u, v, -1, -1});
  }
}

// The threats as the clearance checks see them: a grid for the nearby ones, and the largest
// lethal radius (how far a threat can reach).
struct ThreatLookup {
  explicit ThreatLookup(const std::vector<Threat>& t) : threats(t), grid(t) {
    for (const Threat& x : t) max_lethal = std::max(max_lethal, x.lethal_radius);
  }
  const std::vector<Threat>& threats;
  const ThreatGrid grid;
  double max_lethal = 0.0;
};

struct KeptEdge {
  int u, v;
  RoadEdge e;  // its clearance, until costed
};

// The candidates clear of every lethal disc (each once), and those through one.
struct ClearCandidates {
  std::vector<KeptEdge> kept;
  std::vector<size_t> blocked;  // candidate edges through a lethal disc, when repairing
  size_t voronoi = 0, boundary = 0;  // kept Voronoi and border edges
};

ClearCandidates clear_candidates(const Candidates& c, size_t voronoi_candidates, const ThreatLookup& threats,
                                 bool keep_blocked) {
  ClearCandidates out;
  std::unordered_set<uint64_t> seen;
  for (size_t k = 0; k < c.edges.size(); ++k) {
    const CandidateEdge& ce = c.edges[k];
    const uint64_t key = (static_cast<uint64_t>(std::min(ce.u, ce.v)) << 32) |
                         static_cast<uint64_t>(std::max(ce.u, ce.v));
    if (!seen.insert(key).second) continue;
    const Vec2& a = c.pool.positions[ce.u];
    const Vec2& b = c.pool.positions[ce.v];
    double clearance;
    if (ce.site_p >= 0 && ce.site_q >= 0) {
      // Every point of a Voronoi edge is nearest to its two sites, so another threat can
      // only lower the clearance through a larger lethal radius: it must lie within
      // (clearance by the sites + largest lethal radius) of the edge.
      const Threat& tp = threats.threats[ce.site_p];
      const Threat& tq = threats.threats[ce.site_q];
      clearance = std::min(point_segment_distance(tp.position, a, b) - tp.lethal_radius,
                           point_segment_distance(tq.position, a, b) - tq.lethal_radius);
      if (clearance < 0.0) {
        if (keep_blocked) out.blocked.push_back(k);
        continue;
      }
      const double reach = clearance + threats.max_lethal;
      threats.grid.for_each_in(a.cwiseMin(b) - Vec2::Constant(reach), a.cwiseMax(b) + Vec2::Constant(reach),
                               [&](int j) {
                                 const Threat& t = threats.threats[j];
                                 clearance = std::min(
                                     clearance, point_segment_distance(t.position, a, b) - t.lethal_radius);
                               });
    } else {
      clearance = segment_clearance(threats.threats, a, b);
    }
    if (clearance < 0.0) {
      if (keep_blocked) out.blocked.push_back(k);
      continue;
    }
    RoadEdge e;
    e.clearance = clearance;
    out.kept.push_back({ce.u, ce.v, e});
    ++(k < voronoi_candidates ? out.voronoi : out.boundary);
  }
  return out;
}

// Repairs: a Voronoi edge through a larger lethal disc (the plain bisector of two threats of
// unequal lethal radii runs into the larger) is replaced, where one is clear, by a detour
// around the disc on either side: the tangents from its ends and a polygon whose sides touch a
// circle outside the lethal radius. Every new edge is checked against every threat and the
// field like the others. Only discs larger than the smaller of the edge's two sites' are gone
// around: with equal lethal radii a Voronoi edge is blocked only where its sites' discs reach
// it, and a detour hugging one of them is no route a turning vehicle can fly; there the
// paper's graph stands. Returns how many detours were added to `kept`.
size_t repair_blocked_edges(const std::vector<size_t>& blocked, const ThreatLookup& threats, Candidates& c,
                            std::vector<KeptEdge>& kept) {
  const std::vector<Threat>& known_threats = threats.threats;
  const double max_lethal = threats.max_lethal;
  const Rect& field = c.field;
  size_t repaired = 0;
  for (const size_t k : blocked) {
    const CandidateEdge& ce = c.edges[k];
    if (ce.site_p < 0 || ce.site_q < 0) continue;
    const double own = std::min(known_threats[ce.site_p].lethal_radius, known_threats[ce.site_q].lethal_radius);
    if (!(max_lethal > own)) continue;
    const Vec2 a = c.pool.positions[ce.u], b = c.pool.positions[ce.v];
    std::vector<int> blocking;
    threats.grid.for_each_in(a.cwiseMin(b) - Vec2::Constant(max_lethal), a.cwiseMax(b) + Vec2::Constant(max_lethal), [&](int j) {
      if (known_threats[j].lethal_radius > own &&
          point_segment_distance(known_threats[j].position, a, b) < known_threats[j].lethal_radius)
        blocking.push_back(j);
    });
    std::sort(blocking.begin(), blocking.end());
    for (const int j : blocking) {
      const Threat& t = known_threats[j];
      // A quarter of the lethal radius outside it: room for the corners' transitions, which
      // cut inside the polygon's corners.
      const double rho = t.lethal_radius * 1.25 + 1e-9 * field.diagonal();
      for (const double side : {1.0, -1.0}) {
        const std::vector<Vec2> around = detour_around_disc(a, b, t.position, rho, side);
        if (around.empty()) continue;
        std::vector<Vec2> path{a};
        path.insert(path.end(), around.begin(), around.end());
        path.push_back(b);
        bool ok = true;
        std::vector<double> clear;
        for (size_t i = 1; i < path.size() && ok; ++i) {
          ok = field.contains(path[i], 1e-9 * field.diagonal());
          double cl = kInf;
          const Vec2 lo = path[i - 1].cwiseMin(path[i]) - Vec2::Constant(max_lethal);
          const Vec2 hi = path[i - 1].cwiseMax(path[i]) + Vec2::Constant(max_lethal);
          threats.grid.for_each_in(lo, hi, [&](int q) {
            cl = std::min(cl, point_segment_distance(known_threats[q].position, path[i - 1], path[i]) -
                                  known_threats[q].lethal_radius);
          });
          ok = ok && cl >= 0.0;
          clear.push_back(cl);
        }
        if (!ok) continue;
        int prev = ce.u;
        for (size_t i = 1; i < path.size(); ++i) {
          const int id = i + 1 == path.size() ? ce.v : c.pool.add(path[i], false);
          RoadEdge e;
          e.clearance = clear[i - 1];
          kept.push_back({prev, id, e});
          prev = id;
        }
        ++repaired;
      }
    }
  }
  return repaired;
}

// Length, exposure and weight of each kept edge. Costing an edge sums over every threat: the
// edges in parallel, each into its own slot (the same graph at any thread count). Small graphs
// stay on this thread, where starting the pool would cost more than the work.
void cost_edges(const ThreatField& threat_field, const EdgeCostModel& cost, size_t threat_count, const VertexPool& pool,
                const Deadline& deadline, std::vector<KeptEdge>& kept) {
  auto cost_range = [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i != r.end(); ++i) {
      if ((i & 63) == 0) deadline.check("road graph");
      KeptEdge& k = kept[i];
      k.e = costed_edge(threat_field, cost, pool.positions[k.u], pool.positions[k.v], k.e.clearance, false);
    }
  };
  if (kept.size() * threat_count >= 200000)
    tbb::parallel_for(tbb::blocked_range<size_t>(0, kept.size(), 64), cost_range);
  else
    cost_range(tbb::blocked_range<size_t>(0, kept.size()));
}

// The kept edges into the graph, with only the vertices that some edge reaches: an isolated
// vertex would waste an attach slot.
void add_kept_edges(const VertexPool& pool, const std::vector<KeptEdge>& kept, RoadGraphBase& g) {
  std::vector<int> degree(pool.positions.size(), 0);
  for (const KeptEdge& k : kept) {
    ++degree[k.u];
    ++degree[k.v];
  }
  std::vector<RoadVertexId> vertex_of(pool.positions.size());
  for (size_t id = 0; id < pool.positions.size(); ++id) {
    if (degree[id] == 0) continue;
    RoadVertex rv;
    rv.position = pool.positions[id];
    vertex_of[id] = boost::add_vertex(rv, g);
  }
  for (const KeptEdge& k : kept) boost::add_edge(vertex_of[k.u], vertex_of[k.v], k.e, g);
}
}  // namespace

EdgeCostModel EdgeCostModel::from(const Scenario& s) {
  EdgeCostModel c;
  c.w_L = s.weights.w_L;
  c.w_T = s.weights.w_T;
  c.w_F = s.weights.w_F;
  c.exposure = s.planner.exposure;
  c.distance_floor = s.distance_floor();
  return c;
}

RoadGraph RoadGraph::build(const Rect& field, const std::vector<Threat>& known_threats,
                           const EdgeCostModel& cost) {
  return build(field, known_threats, cost, RoadGraphOptions{});
}

RoadGraph RoadGraph::build(const Rect& field, const std::vector<Threat>& known_threats,
                           const EdgeCostModel& cost, const RoadGraphOptions& options) {
  const auto t_begin = std::chrono::steady_clock::now();
  validate_inputs(field, known_threats);

  RoadGraph rg;
  rg.field_ = field;
  rg.threats_ = known_threats;
  rg.threat_field_ = ThreatField(known_threats, cost.distance_floor, cost.exposure.tail_tol);
  rg.cost_ = cost;

  Delaunay dt;
  triangulate_threats(known_threats, dt);
  rg.stats_.threats = dt.number_of_vertices();
  const Deadline unlimited;
  const Deadline& deadline = options.deadline ? *options.deadline : unlimited;
  deadline.check("road graph");
  if (dt.dimension() == 0) add_corner_sites(field, dt);

  Candidates candidates(field);
  if (dt.dimension() == 1) add_collinear_voronoi_edges(dt, candidates);
  else if (dt.dimension() == 2) add_voronoi_edges(dt, candidates);
  const size_t voronoi_candidates = candidates.edges.size();
  if (options.join_boundary) add_border_edges(candidates);

  deadline.check("road graph");
  // Cost the candidates; drop duplicates and blocked corridors.
  const ThreatLookup threats(known_threats);
  ClearCandidates clear = clear_candidates(candidates, voronoi_candidates, threats, options.repair_edges);
  const size_t repaired = repair_blocked_edges(clear.blocked, threats, candidates, clear.kept);
  cost_edges(rg.threat_field_, cost, known_threats.size(), candidates.pool, deadline, clear.kept);
  add_kept_edges(candidates.pool, clear.kept, rg.g_->g);

  rg.shared_vertices_ = boost::num_vertices(rg.g_->g);
  rg.stats_.voronoi_vertices = rg.shared_vertices_;
  rg.stats_.voronoi_edges = clear.voronoi;
  rg.stats_.boundary_edges = clear.boundary;
  rg.stats_.repaired_edges = repaired;
  rg.stats_.build_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_begin)
          .count();
  return rg;
}

RoadGraph::RoadGraph() : g_(std::make_unique<RoadGraphStorage>()) {}
RoadGraph::~RoadGraph() = default;
RoadGraph::RoadGraph(RoadGraph&& other) noexcept = default;
RoadGraph& RoadGraph::operator=(RoadGraph&& other) noexcept = default;
RoadGraph::RoadGraph(const RoadGraph& other)
    : g_(std::make_unique<RoadGraphStorage>(*other.g_)),
      field_(other.field_),
      threats_(other.threats_),
      threat_field_(other.threat_field_),
      cost_(other.cost_),
      stats_(other.stats_),
      attachments_(other.attachments_),
      shared_vertices_(other.shared_vertices_) {}
RoadGraph& RoadGraph::operator=(const RoadGraph& other) {
  if (this != &other) *this = RoadGraph(other);
  return *this;
}

const RoadGraphStorage& storage_of(const RoadGraph& g) { return *g.g_; }

size_t RoadGraph::vertex_count() const { return boost::num_vertices(g_->g); }
size_t RoadGraph::edge_count() const { return boost::num_edges(g_->g); }
const RoadVertex& RoadGraph::vertex(RoadVertexId v) const { return g_->g[v]; }

std::vector<RoadGraphEdge> RoadGraph::edges() const {
  std::vector<RoadGraphEdge> out;
  out.reserve(edge_count());
  for (auto e : boost::make_iterator_range(boost::edges(g_->g)))
    out.push_back({boost::source(e, g_->g), boost::target(e, g_->g), g_->g[e]});
  return out;
}

void RoadGraph::add_costed_edge(RoadVertexId u, RoadVertexId v, bool direct) {
  const size_t n = boost::num_vertices(g_->g);
  if (u >= n || v >= n) {
    throw std::invalid_argument("RoadGraph::add_costed_edge: vertex " +
                                std::to_string(u >= n ? u : v) + " does not exist (graph has " +
                                std::to_string(n) + " vertices)");
  }
  const Vec2& a = g_->g[u].position;
  const Vec2& b = g_->g[v].position;
  const RoadEdge e = costed_edge(threat_field_, cost_, a, b, segment_clearance(threats_, a, b),
                                 direct);
  boost::add_edge(u, v, e, g_->g);
}

VehicleAttachment RoadGraph::attach(int vehicle, const Vec2& start, const Vec2& target, int m) {
  if (vehicle < 0)
    throw std::invalid_argument("RoadGraph::attach: vehicle index " + std::to_string(vehicle) +
                                " is negative");
  if (m < 0)
    throw std::invalid_argument("RoadGraph::attach: m = " + std::to_string(m) +
                                " nearest vertices requested, expected m >= 0");
  if (!start.allFinite() || !target.allFinite())
    throw std::invalid_argument("RoadGraph::attach: vehicle " + std::to_string(vehicle) +
                                " has a non-finite start or target");

  // Chosen before the new vertices exist, so only shared vertices are candidates.
  auto nearest_shared = [&](const Vec2& p) {
    std::vector<std::pair<double, RoadVertexId>> order;
    order.reserve(shared_vertices_);
    for (RoadVertexId v = 0; v < shared_vertices_; ++v)
      order.emplace_back((g_->g[v].position - p).squaredNorm(), v);
    std::sort(order.begin(), order.end());
    const size_t want = std::min(static_cast<size_t>(m), order.size());
    std::vector<RoadVertexId> chosen;
    // Inside a lethal radius every edge from p is blocked: then just take the nearest.
    const double own = segment_clearance(threats_, p, p, true);
    if (own >= 0.0) {
      for (size_t k = 0; k < order.size() && chosen.size() < want; ++k) {
        const Vec2& q = g_->g[order[k].second].position;
        if (segment_clearance(threats_, p, q, true) >= 0.0) chosen.push_back(order[k].second);
      }
    }
    if (chosen.empty())
      for (size_t k = 0; k < want; ++k) chosen.push_back(order[k].second);
    return chosen;
  };
  const std::vector<RoadVertexId> near_start = nearest_shared(start);
  const std::vector<RoadVertexId> near_target = nearest_shared(target);

  VehicleAttachment att;
  RoadVertex rv;
  rv.vehicle = vehicle;
  rv.position = start;
  rv.kind = VertexKind::Start;
  att.start = boost::add_vertex(rv, g_->g);
  rv.position = target;
  rv.kind = VertexKind::Target;
  att.target = boost::add_vertex(rv, g_->g);
  for (RoadVertexId v : near_start) add_costed_edge(att.start, v);
  for (RoadVertexId v : near_target) add_costed_edge(att.target, v);
  add_costed_edge(att.start, att.target, true);
  attachments_.push_back(att);
  return att;
}

}  // namespace cti
