#include "core/trajectory/flown_path.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "core/threats/arc_exposure.hpp"
#include "core/threats/line_exposure.hpp"
#include "core/trajectory/fillet_corner.hpp"
#include "core/trajectory/segment_exposure_cache.hpp"
#include "core/trajectory/corner_fit.hpp"
#include "core/trajectory/start_turn.hpp"

namespace cti {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// The joint fit trades length only between corners at most this many corners away from a
// crowded run: a run that its 8 neighbours on each side cannot compensate would need a fit
// over most of a long path (on the scaling missions such windows of 50-60 corners took
// 30-180 ms each and most still could not meet the length).
constexpr size_t kMaxFitReach = 8;
// Lines shorter than this share of the largest coordinate are not laid: their ends could not
// carry their heading.
constexpr double kMinLine = 1e-12;

struct Clearance {
  double value = kInf;
  std::string threat;
};

void update_clearance(Clearance& c, SegmentExposureCache& cache, const PathSegment& seg) {
  const ThreatGrid::Nearest n = cache.segment_clearance(seg);
  const ThreatGrid& grid = cache.grid();
  if (n.index >= 0 && n.value < c.value) c.value = n.value, c.threat = grid.threats()[n.index].id;
}

// The layout of one attempt: the polyline after the start turn and its corners.
struct Attempt {
  bool ok = false;
  std::vector<int> removable;  // waypoint indices whose removal may make it fit
  std::string why;
  std::vector<PathSegment> segments;
  std::vector<double> lambda;
  int reduced = 0;
  int crowded = 0;
  bool joint_fit = false;
  double start_extra = 0.0;
};

// The lambda a corner's transition asks for.
double wanted_lambda(const FilletCorner& k, CornerTransition t) {
  switch (t) {
    case CornerTransition::Inscribed: return 0.0;
    case CornerTransition::ThroughWaypoint: return k.lambda_w();
    case CornerTransition::LengthMatched: break;
  }
  return k.lambda_star();
}

// field: when given, a corner whose transition would leave it takes the inscribed arc where
// that fits; the inscribed arc lies in the triangle of the corner and its tangent points, so
// inside the field whenever the polyline is (the field is convex).
Attempt lay_out(const std::vector<Vec2>& wps, double heading, double R, int side, const Rect* field,
                CornerTransition transition, bool joint_fit, CornerFitCache* fits) {
  Attempt at;
  const size_t n = wps.size();
  const auto interior = [n](int i) { return i >= 1 && static_cast<size_t>(i) + 1 < n; };
  StartTurn st;
  try {
    st = plan_start_turn(wps[0], heading, wps[1], R, side);
  } catch (const std::exception& e) {
    if (interior(1)) at.removable.push_back(1);
    at.why = fmt::format("no start turn of radius {:.6g} m reaches the next waypoint", R);
    return at;
  }
  at.start_extra = st.extra_length;
  std::vector<Vec2> pts;
  pts.reserve(n);
  pts.push_back(st.turns ? st.tangent_point : wps[0]);
  for (size_t i = 1; i < n; ++i) pts.push_back(wps[i]);
  std::vector<double> len;
  std::vector<Vec2> dir;
  len.reserve(n);
  dir.reserve(n);
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    const Vec2 d = pts[i + 1] - pts[i];
    len.push_back(d.norm());
    if (i == 0) {
      const double h = st.turns ? segment_heading(st.arc, st.arc.radius * std::abs(st.arc.sweep)) : heading;
      dir.emplace_back(std::cos(h), std::sin(h));
    } else {
      if (!(len.back() > 0.0)) {
        at.removable = {static_cast<int>(i)};
        at.why = "two waypoints coincide";
        return at;
      }
      dir.push_back(d / len.back());
    }
  }
  // Corners at pts[1 .. m], m = pts.size() - 2; corner c sits between segments c - 1 and c.
  const size_t m = pts.size() - 2;
  std::vector<FilletCorner> corners;
  corners.reserve(m);
  for (size_t c = 1; c <= m; ++c) {
    corners.emplace_back(pts[c], dir[c - 1], dir[c], R);
    if (corners.back().is_reversal()) {
      at.removable = {static_cast<int>(c)};
      at.why = fmt::format("the path reverses at waypoint {}", c);
      return at;
    }
  }
  auto d_star = [&](size_t c) {  // c: 1-based corner index; D of the transition asked for
    const FilletCorner& k = corners[c - 1];
    return k.has_transition() ? k.tangent_distance(wanted_lambda(k, transition)) : 0.0;
  };
  // Each segment scales its two corners' D* down together when they do not both fit.
  std::vector<double> scale(len.size(), 1.0);
  for (size_t j = 0; j < len.size(); ++j) {
    const double need = (j >= 1 ? d_star(j) : 0.0) + (j + 1 <= m ? d_star(j + 1) : 0.0);
    const double room = len[j];
    if (need > room) scale[j] = need > 0.0 ? room / need : 1.0;
  }
  at.lambda.assign(m, 0.0);
  int worst = -1;
  double worst_ratio = kInf;
  for (size_t c = 1; c <= m; ++c) {
    const FilletCorner& k = corners[c - 1];
    if (!k.has_transition()) continue;
    const double target = d_star(c) * std::min(scale[c - 1], scale[c]);
    const double ls = wanted_lambda(k, transition);
    if (k.tangent_distance(ls) <= target) {
      at.lambda[c - 1] = ls;
      continue;
    }
    ++at.reduced;
    const double d0 = k.tangent_distance(0.0);
    if (d0 > target) {
      const double ratio = target / d0;
      if (ratio < worst_ratio) worst_ratio = ratio, worst = static_cast<int>(c);
      continue;
    }
    // D rises on [0, min(lambda*, pi/2 - beta/2)]: the largest lambda there with D <= target.
    const double hi = std::min(ls, 0.5 * M_PI - 0.5 * k.beta());
    at.lambda[c - 1] = k.tangent_distance(hi) <= target ? hi : std::min(hi, k.rising_lambda_at_tangent_distance(target));
  }
  at.crowded = at.reduced;
  // Length-matched corners that crowd a leg: a fit over the corners around each crowded run
  // (fit_corner_lambdas), trading lambda so that their excess lengths still sum to zero; the
  // window grows (one corner each side, then 2, 4, 8) until a fit meets the length with room
  // on every leg, or it spans the whole path. Corners outside keep lambda*, so a window's
  // end legs are shortened by their D. Kept only where every crowded run is fitted.
  if (joint_fit && transition == CornerTransition::LengthMatched && at.reduced > 0 && worst < 0 &&
      std::all_of(corners.begin(), corners.end(), [](const FilletCorner& k) { return k.has_transition(); })) {
    std::vector<double> lambda = at.lambda;
    std::vector<bool> crowded(m, false);
    for (size_t c = 1; c <= m; ++c) crowded[c - 1] = lambda[c - 1] != corners[c - 1].lambda_star();
    bool all_fitted = true;
    // The last window fitted: a window that reaches into it takes it in whole, so that every
    // window's corners still sum to no excess once a later fit has changed some of them.
    size_t last_lo = m, last_hi = 0;
    bool have_last = false;
    for (size_t a = 0; a < m && all_fitted;) {
      if (!crowded[a]) {
        ++a;
        continue;
      }
      size_t b = a;  // the run of crowded corners [a, b] (0-based)
      while (b + 1 < m && crowded[b + 1]) ++b;
      bool fitted = false;
      for (size_t w = 1;; w *= 2) {
        size_t lo = a >= w ? a - w : 0;
        const size_t hi = std::min(m - 1, b + w);
        if (have_last && lo <= last_hi) lo = std::min(lo, last_lo);
        std::vector<FilletCorner> window(corners.begin() + lo, corners.begin() + hi + 1);
        // Legs lo .. hi + 1; the outer ones lose what the fixed neighbour's transition takes.
        std::vector<double> legs(len.begin() + lo, len.begin() + hi + 2);
        if (lo > 0) legs.front() -= corners[lo - 1].tangent_distance(lambda[lo - 1]);
        if (hi + 1 < m) legs.back() -= corners[hi + 1].tangent_distance(lambda[hi + 1]);
        if (legs.front() >= 0.0 && legs.back() >= 0.0) {
          double total = 0.0;
          for (double l : legs) total += l;
          const CornerFit fit = fits != nullptr ? fits->fit(window, legs, 0.0) : fit_corner_lambdas(window, legs, 0.0);
          if (fit.report.status != SolverStatus::Failed && std::abs(fit.length_error) <= 1e-9 * total &&
              fit.max_overrun <= 0.0) {
            std::copy(fit.lambda.begin(), fit.lambda.end(), lambda.begin() + lo);
            for (size_t c = lo; c <= hi; ++c) crowded[c] = false;
            fitted = true;
            last_lo = lo, last_hi = hi, have_last = true;
          }
        }
        if (fitted || (lo == 0 && hi == m - 1) || w >= kMaxFitReach) break;
      }
      all_fitted = fitted;
      a = b + 1;
    }
    // Windows of neighbouring runs share legs: every leg must still hold its two corners, and
    // the corners together must still make no excess.
    if (all_fitted) {
      double excess = 0.0, total = 0.0;
      for (size_t c = 0; c < m; ++c) excess += corners[c].length_excess(lambda[c]);
      for (double l : len) total += l;
      all_fitted = std::abs(excess) <= 1e-9 * total;
    }
    // A tight leg keeps a line of 1e-5 of its length; far from the origin (a field a thousand
    // times smaller than its distance from it) that can be too short to lay (min_line below),
    // and the arcs would not meet: no joint fit there.
    double size = 1.0;
    for (const Vec2& p : pts) size = std::max(size, p.cwiseAbs().maxCoeff());
    for (size_t j = 0; j < len.size() && all_fitted; ++j) {
      const double d_in = j == 0 ? 0.0 : corners[j - 1].tangent_distance(lambda[j - 1]);
      const double d_out = j == m ? 0.0 : corners[j].tangent_distance(lambda[j]);
      all_fitted = d_in + d_out <= usable_leg_length(len[j]) && len[j] - d_in - d_out > 2.0 * kMinLine * size;
    }
    if (all_fitted) {
      at.lambda = std::move(lambda);
      at.reduced = 0;
      at.joint_fit = true;
    }
  }
  if (field != nullptr && worst < 0) {
    double size = 1.0;
    for (const Vec2& p : pts) size = std::max(size, p.cwiseAbs().maxCoeff());
    for (size_t c = 1; c <= m; ++c) {
      const FilletCorner& k = corners[c - 1];
      if (!k.has_transition() || at.lambda[c - 1] == 0.0) continue;
      // Every point of the transition lies within D + R pi/2 of the waypoint (the turn-away
      // arcs are at most R pi/2 long) or within s + R (the main circle): a corner that far
      // inside the field needs no arcs built.
      const double l = at.lambda[c - 1];
      const double reach = std::max(k.tangent_distance(l) + 0.5 * M_PI * R, std::abs(k.centre_distance(l)) + R);
      const Vec2& w = k.waypoint();
      if (w.x() - reach >= field->x_min && w.x() + reach <= field->x_max && w.y() - reach >= field->y_min &&
          w.y() + reach <= field->y_max)
        continue;
      bool inside = true;
      for (const ArcSegment& a : k.arcs(l)) inside = inside && segment_inside(*field, a, 1e-9 * size);
      // The inscribed arc fits where the transition did when its D is no longer (true below
      // a turn of 134 deg, fillet_corner.hpp); sharper corners keep theirs.
      if (inside || k.tangent_distance(0.0) > k.tangent_distance(at.lambda[c - 1])) continue;
      if (at.joint_fit || at.lambda[c - 1] == wanted_lambda(k, transition)) ++at.reduced;
      at.lambda[c - 1] = 0.0;
    }
  }
  if (worst >= 0) {
    for (int i : {worst, worst - 1, worst + 1})
      if (interior(i)) at.removable.push_back(i);
    at.why = fmt::format("no transition of radius {:.6g} m fits at waypoint {}", R, worst);
    return at;
  }
  // Assemble: each line runs along its segment for the room the corners leave.
  double size = 1.0;
  for (const Vec2& p : pts) size = std::max(size, p.cwiseAbs().maxCoeff());
  const double min_line = kMinLine * size;
  auto add_arc = [&at](const ArcSegment& a) {
    if (a.radius * std::abs(a.sweep) > 0.0) at.segments.emplace_back(a);
  };
  Vec2 cursor = pts.front();
  if (st.turns) {
    add_arc(st.arc);
    cursor = segment_end(st.arc);
  }
  for (size_t j = 0; j <= m; ++j) {
    const double d_in = j == 0 ? 0.0 : corners[j - 1].tangent_distance(at.lambda[j - 1]);
    const double d_out = j == m ? 0.0 : corners[j].tangent_distance(at.lambda[j]);
    const double room = len[j] - d_in - d_out;
    if (room > min_line) {
      const Vec2 to = cursor + room * dir[j];
      at.segments.emplace_back(LineSegment{cursor, to});
      cursor = to;
    }
    if (j == m) break;
    if (corners[j].has_transition()) {
      for (const ArcSegment& a : corners[j].arcs(at.lambda[j])) add_arc(a);
      cursor = segment_end(at.segments.back());
    }
  }
  if (at.segments.empty()) at.segments.emplace_back(LineSegment{wps.front(), wps.back()});
  at.ok = true;
  return at;
}

double removal_cost(const std::vector<Vec2>& wps, int i, SegmentExposureCache& cache,
                    const FlownPathOptions& o) {
  const Vec2 &a = wps[i - 1], &b = wps[i], &c = wps[i + 1];
  const double dl = (c - a).norm() - (b - a).norm() - (c - b).norm();
  const double de = cache.segment(LineSegment{a, c}) - cache.segment(LineSegment{a, b}) -
                    cache.segment(LineSegment{b, c});
  return o.w_L * dl + o.w_T * de;
}

bool line_clear(const ThreatGrid& grid, const Vec2& a, const Vec2& b) {
  const ThreatGrid::Nearest n = grid.nearest(a.cwiseMin(b), a.cwiseMax(b), [&](const Vec2& p) { return point_segment_distance(p, a, b); });
  return !(n.value < 0.0);
}

}  // namespace

Rect flight_field(const Rect& field, const Vec2& position, double heading, double radius) {
  // Per side: how far out the vehicle already is, plus R (1 - cos a) when its heading points
  // out of that side at an angle a from the border (sin a = the outward component): turning
  // at radius R until it runs along the border takes it that much further.
  const Vec2 u(std::cos(heading), std::sin(heading));
  const auto beyond = [&](double outward) {
    const double w = std::clamp(outward, 0.0, 1.0);
    return radius * w * w / (1.0 + std::sqrt(1.0 - w * w));  // R (1 - cos a), without cancellation
  };
  Rect f = field;
  f.x_min = std::min(f.x_min, position.x() - beyond(-u.x()));
  f.x_max = std::max(f.x_max, position.x() + beyond(u.x()));
  f.y_min = std::min(f.y_min, position.y() - beyond(-u.y()));
  f.y_max = std::max(f.y_max, position.y() + beyond(u.y()));
  return f;
}

bool FlownPathOptions::IsValid(std::string* why) const {
  auto fail = [why](std::string m) {
    if (why != nullptr) *why = std::move(m);
    return false;
  };
  if (!(radius > 0.0) || !std::isfinite(radius)) return fail(fmt::format("radius = {} m must be positive and finite", radius));
  if (!(distance_floor > 0.0) || !std::isfinite(distance_floor)) return fail(fmt::format("distance_floor = {} m must be positive", distance_floor));
  if (!(arc_rel_tol > 0.0 && arc_rel_tol < 1e-2)) return fail(fmt::format("arc_rel_tol = {} must be in (0, 0.01)", arc_rel_tol));
  if (!(w_L >= 0.0) || !(w_T >= 0.0) || !std::isfinite(w_L) || !std::isfinite(w_T)) return fail("w_L and w_T must be finite and non-negative");
  return true;
}

SegmentDistance::SegmentDistance(const PathSegment& segment) {
  p0_ = segment_start(segment);
  p1_ = segment_end(segment);
  const auto* a = std::get_if<ArcSegment>(&segment);
  if (a == nullptr) return;
  line_ = false;
  centre_ = a->centre;
  radius_ = a->radius;
  span_ = std::abs(a->sweep);
  const double lo = a->sweep > 0.0 ? a->start_angle : a->start_angle + a->sweep;
  e_lo_ = Vec2(std::cos(lo), std::sin(lo));
  e_hi_ = Vec2(std::cos(lo + span_), std::sin(lo + span_));
}

bool SegmentDistance::spans_direction(const Vec2& v) const {
  if (line_) return false;
  if (span_ >= 2.0 * M_PI) return true;
  auto cross = [](const Vec2& x, const Vec2& y) { return x.x() * y.y() - x.y() * y.x(); };
  // Counter-clockwise from e_lo within span_.
  return span_ <= M_PI ? (cross(e_lo_, v) >= 0.0 && cross(v, e_hi_) >= 0.0)
                       : !(cross(e_hi_, v) > 0.0 && cross(v, e_lo_) > 0.0);
}

double SegmentDistance::operator()(const Vec2& p) const {
  if (line_) return point_segment_distance(p, p0_, p1_);
  const Vec2 v = p - centre_;
  if (spans_direction(v)) return std::abs(v.norm() - radius_);
  return std::min((p - p0_).norm(), (p - p1_).norm());
}

ThreatGrid::Nearest nearest_threat(const ThreatGrid& grid, const PathSegment& segment) {
  // The box of the segment (of an arc's whole circle: cheap and safe).
  Vec2 lo, hi;
  if (const auto* l = std::get_if<LineSegment>(&segment)) {
    lo = l->p0.cwiseMin(l->p1), hi = l->p0.cwiseMax(l->p1);
  } else {
    const ArcSegment& a = std::get<ArcSegment>(segment);
    lo = a.centre - Vec2::Constant(a.radius), hi = a.centre + Vec2::Constant(a.radius);
  }
  return grid.nearest(lo, hi, SegmentDistance(segment));
}

double distance_to_segment(const Vec2& p, const PathSegment& segment) {
  return SegmentDistance(segment)(p);
}

namespace {

// Arc length from the segment's start to its first local minimum of the distance to q that
// lies within r (the foot of the perpendicular on a line, the point nearest q on an arc), or
// -1. The ends are left out: with continuous heading a join is no local minimum, and the
// path's own end is its arrival.
double first_close_pass(const PathSegment& seg, const Vec2& q, double r) {
  if (const auto* l = std::get_if<LineSegment>(&seg)) {
    const Vec2 d = l->p1 - l->p0;
    const double L = d.norm();
    if (!(L > 0.0)) return -1.0;
    const double t = (q - l->p0).dot(d / L);
    if (!(t > 0.0 && t < L)) return -1.0;
    return (l->p0 + t * (d / L) - q).norm() <= r ? t : -1.0;
  }
  const ArcSegment& a = std::get<ArcSegment>(seg);
  const Vec2 w = a.centre - q;
  const double rho = w.norm(), R = a.radius;
  if (!(rho > 0.0) || std::abs(rho - R) > r) return -1.0;
  const double dir = a.sweep >= 0.0 ? 1.0 : -1.0;
  // The nearest point is at angle angle(w) + pi; its offset from the start along the turn.
  double off = std::fmod(dir * (std::atan2(w.y(), w.x()) + M_PI - a.start_angle), 2.0 * M_PI);
  if (off < 0.0) off += 2.0 * M_PI;
  return off > 0.0 && off < std::abs(a.sweep) ? off * R : -1.0;
}

}  // namespace

double remaining_at_first_capture(const std::vector<PathSegment>& segments, const Vec2& target,
                                  double radius) {
  double total = 0.0;
  for (const PathSegment& s : segments) total += segment_length(s);
  double before = 0.0;
  for (const PathSegment& s : segments) {
    const double t = first_close_pass(s, target, radius);
    if (t >= 0.0) return std::max(0.0, total - before - t);
    before += segment_length(s);
  }
  return 0.0;
}

bool segment_inside(const Rect& field, const PathSegment& segment, double tol) {
  if (!field.contains(segment_start(segment), tol) || !field.contains(segment_end(segment), tol)) return false;
  const auto* a = std::get_if<ArcSegment>(&segment);
  if (a == nullptr) return true;
  // Besides its ends, an arc reaches furthest out where it passes an axis direction.
  const Vec2 axes[4] = {Vec2(1, 0), Vec2(0, 1), Vec2(-1, 0), Vec2(0, -1)};
  const SegmentDistance distance(segment);
  for (const Vec2& d : axes)
    if (distance.spans_direction(d) && !field.contains(a->centre + a->radius * d, tol)) return false;
  return true;
}

double arc_exposure(const std::vector<Threat>& threats, const ArcSegment& arc, double floor,
                    double rel_tol) {
  if (arc.sweep == 0.0) return 0.0;
  return circular_arc_exposure(threats, arc.centre, arc.radius, arc.start_angle, arc.sweep, floor, rel_tol);
}
double path_segment_exposure(const std::vector<Threat>& threats, const PathSegment& segment,
                             double floor, double rel_tol) {
  if (const auto* l = std::get_if<LineSegment>(&segment)) return line_exposure(threats, l->p0, l->p1, floor);
  return arc_exposure(threats, std::get<ArcSegment>(segment), floor, rel_tol);
}
double path_segment_exposure(const ThreatGrid& grid, const PathSegment& segment, double floor,
                             double rel_tol, double tail_tol) {
  if (const auto* l = std::get_if<LineSegment>(&segment)) return line_exposure(grid, l->p0, l->p1, floor, tail_tol);
  const ArcSegment& a = std::get<ArcSegment>(segment);
  if (a.sweep == 0.0) return 0.0;
  return circular_arc_exposure(grid, a.centre, a.radius, a.start_angle, a.sweep, floor, rel_tol, tail_tol);
}

namespace {

FlownPath build_with_start_side(const std::vector<Vec2>& waypoints, double start_heading,
                                const Rect& field,
                                const FlownPathOptions& options, int side,
                                SegmentExposureCache& cache, CornerFitCache* corner_fits) {
  FlownPath out;
  std::vector<Vec2> wps{waypoints.front()};
  for (size_t i = 1; i < waypoints.size(); ++i) {
    const bool last = i + 1 == waypoints.size();
    if ((waypoints[i] - wps.back()).norm() > 0.0) wps.push_back(waypoints[i]);
    else if (last && wps.size() > 1) wps.back() = waypoints[i];
  }
  if (wps.size() < 2) {
    out.message = "the start is the target";
    return out;
  }
  std::vector<std::string> notes;
  const ThreatGrid& grid = cache.grid();
  Attempt at;
  for (;;) {
    at = lay_out(wps, start_heading, options.radius, side, options.keep_in_field ? &field : nullptr,
                 options.transition, options.joint_fit, corner_fits);
    if (at.ok) break;
    // Remove the cheapest of the candidate waypoints, preferring a new segment clear of
    // every lethal radius.
    int best = -1;
    bool best_clear = false;
    double best_cost = kInf;
    for (int i : at.removable) {
      const bool clear = line_clear(grid, wps[i - 1], wps[i + 1]);
      const double cost = removal_cost(wps, i, cache, options);
      if ((clear && !best_clear) || (clear == best_clear && cost < best_cost))
        best = i, best_clear = clear, best_cost = cost;
    }
    if (best < 0) {
      out.message = at.why;
      out.waypoints = wps;
      return out;
    }
    notes.push_back(fmt::format("waypoint ({:.6g}, {:.6g}) removed: {}", wps[best].x(), wps[best].y(), at.why));
    wps.erase(wps.begin() + best);
    ++out.removed_waypoints;
  }
  out.flyable = true;
  out.waypoints = std::move(wps);
  out.segments = std::move(at.segments);
  out.corner_lambda = std::move(at.lambda);
  out.reduced_corners = at.reduced;
  out.crowded_corners = at.crowded;
  out.joint_fit = at.joint_fit;
  out.start_turn_extra = at.start_extra;
  Clearance cl;
  double scale = 1.0;
  for (const Vec2& p : out.waypoints) scale = std::max(scale, p.cwiseAbs().maxCoeff());
  for (const PathSegment& seg : out.segments) {
    out.length += segment_length(seg);
    out.exposure += cache.segment(seg);
    update_clearance(cl, cache, seg);
    out.inside_field = out.inside_field && segment_inside(field, seg, 1e-9 * scale);
  }
  out.clearance = cl.value;
  out.nearest_threat = cl.threat;
  const double polyline = polyline_length(out.waypoints);
  out.length_matched = std::abs(out.length - (polyline + out.start_turn_extra)) <= 1e-9 * std::max(out.length, scale);
  if (out.reduced_corners > 0)
    notes.push_back(fmt::format("{} corner(s) flown with a shorter transition than {}", out.reduced_corners,
                                options.transition == CornerTransition::ThroughWaypoint ? "one through the waypoint"
                                                                                        : "length matching needs"));
  if (out.joint_fit)
    notes.push_back(fmt::format("{} crowded corner(s) fitted jointly with the others to keep the length", out.crowded_corners));
  if (!out.inside_field) notes.push_back("the flown path leaves the field");
  if (out.clearance < 0.0)
    notes.push_back(fmt::format("the flown path enters the lethal radius of threat {} by {:.6g} m", out.nearest_threat, -out.clearance));
  for (const std::string& n : notes) out.message += (out.message.empty() ? "" : "; ") + n;
  return out;
}

}  // namespace

namespace {

// The caller's cache, checked, or a fresh one.
SegmentExposureCache& cache_for(SegmentExposureCache* given, std::optional<SegmentExposureCache>& own,
                                const std::vector<Threat>& threats, const FlownPathOptions& o,
                                const char* who) {
  if (given == nullptr) return own.emplace(threats, o.distance_floor, o.arc_rel_tol, o.tail_tol);
  if (!given->serves(threats, o.distance_floor, o.arc_rel_tol, o.tail_tol))
    throw std::invalid_argument(fmt::format("{}: the exposure cache is for another threat list, floor or tolerance", who));
  return *given;
}

}  // namespace

FlownPath build_flown_path(const std::vector<Vec2>& waypoints, double start_heading,
                           const std::vector<Threat>& threats, const Rect& field,
                           const FlownPathOptions& options, SegmentExposureCache* given_cache,
                           CornerFitCache* corner_fits) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("build_flown_path: " + why);
  std::optional<SegmentExposureCache> own;
  SegmentExposureCache& cache = cache_for(given_cache, own, threats, options, "build_flown_path");
  if (waypoints.size() < 2) throw std::invalid_argument("build_flown_path: a path needs a start and a target");
  if (!std::isfinite(start_heading)) throw std::invalid_argument("build_flown_path: the start heading is not finite");
  for (const Vec2& p : waypoints)
    if (!p.allFinite()) throw std::invalid_argument("build_flown_path: a waypoint is not finite");
  // The start turn goes the shorter way unless that way enters a lethal radius (or leaves the
  // field) and the other does not (a vehicle replanning mid-mission may have to turn away
  // from a threat or from the border).
  const bool keep = options.keep_in_field;
  // A joint fit lengthens some transitions; where that takes the path into a lethal radius or
  // out of the field, the corners are laid out one by one instead.
  const auto build = [&](int side) {
    FlownPath f = build_with_start_side(waypoints, start_heading, field, options, side, cache, corner_fits);
    if (!f.joint_fit || f.acceptable(keep)) return f;
    FlownPathOptions one_by_one = options;
    one_by_one.joint_fit = false;
    FlownPath g = build_with_start_side(waypoints, start_heading, field, one_by_one, side, cache, nullptr);
    return g.acceptable(keep) ? g : f;
  };
  FlownPath shorter = build(0);
  if (shorter.acceptable(keep) || !shorter.flyable || shorter.segments.empty() ||
      !std::holds_alternative<ArcSegment>(shorter.segments.front()))
    return shorter;
  const int other = std::get<ArcSegment>(shorter.segments.front()).sweep > 0.0 ? -1 : 1;
  FlownPath alternative = build(other);
  const auto rank = [keep](const FlownPath& f) {  // acceptable first, then by clearance
    return std::make_pair(f.acceptable(keep), f.clearance);
  };
  if (alternative.flyable && rank(alternative) > rank(shorter)) {
    alternative.message += std::string(alternative.message.empty() ? "" : "; ") +
                           (alternative.clearance > shorter.clearance
                                ? "the start turn goes the longer way, clear of the threats"
                                : "the start turn goes the longer way, inside the field");
    return alternative;
  }
  return shorter;
}

namespace {

struct Span {
  double lo = 0.0, hi = 0.0;
  bool contains(double x) const { return x >= lo && x <= hi; }
};

// A loop of radius R whose centre sits at p0 + t u + off (off: R times the line's normal, to
// the loop's side) must keep its ring outside the band | |c - centre| - R | < reach around
// each point c. |c - centre(t)|^2 is a quadratic in t, so the positions t it bans are exact:
// the centre must stay outside radius R + reach of c, or inside R - reach (c then lies within
// the loop, clear of it). Appends those open intervals of t to `banned`.
void add_band(std::vector<Span>& banned, const Vec2& p0, const Vec2& u, const Vec2& off, const Vec2& c, double R,
              double reach) {
  const Vec2 w = c - (p0 + off);
  const double t_star = w.dot(u);
  const double h2 = std::max(0.0, w.squaredNorm() - t_star * t_star);
  auto half_width = [&](double r) { return r > 0.0 && r * r > h2 ? std::sqrt(r * r - h2) : -1.0; };
  const double outer = half_width(R + reach);
  if (outer < 0.0) return;
  const double inner = half_width(R - reach);
  if (inner < 0.0) {
    banned.push_back({t_star - outer, t_star + outer});
  } else {
    banned.push_back({t_star - outer, t_star - inner});
    banned.push_back({t_star + inner, t_star + outer});
  }
}

// The closed intervals of `in` that no (open) banned interval covers; sorts `banned`.
std::vector<Span> free_positions(const Span& in, std::vector<Span>& banned) {
  std::sort(banned.begin(), banned.end(), [](const Span& x, const Span& y) { return x.lo < y.lo; });
  std::vector<Span> free;
  double from = in.lo;
  for (const Span& b : banned) {
    if (b.hi <= from) continue;
    if (b.lo >= in.hi) break;
    if (b.lo > from) free.push_back({from, b.lo});
    from = b.hi;
    if (from >= in.hi) break;
  }
  if (from <= in.hi) free.push_back({from, in.hi});
  return free;
}

// The least exposed clear loop site along one line (LoiterLoop::segment left at -1): see
// best_loiter_loop.
std::optional<LoiterLoop> least_exposed_site_on_line(const LineSegment& line, const std::vector<Threat>& threats,
                                                     const Rect& field, double R, double margin,
                                                     const KeepAway& keep_away, SegmentExposureCache& cache) {
  const ThreatGrid& grid = cache.grid();
  const LineSegment* l = &line;
  const Vec2 d = l->p1 - l->p0;
  const double len = d.norm();
  const Vec2 u = d / len, n(-u.y(), u.x());
  std::optional<LoiterLoop> best;
  std::vector<Span> banned;
  double max_lethal = -1.0;  // found when first needed
  for (double side : {1.0, -1.0}) {
    const Vec2 off = side * R * n;
    // The loop at position t along the line, if it is clear (the exact queries decide).
    const auto try_site = [&](double t) {
      LoiterLoop c;
      c.fraction = t / len;
      c.side = side;
      c.point = l->p0 + t * u;
      c.centre = c.point + off;
      c.radius = R;
      c.length = 2.0 * M_PI * R;
      if (!field.contains(c.centre - Vec2::Constant(R)) || !field.contains(c.centre + Vec2::Constant(R))) return false;
      if (keep_away.radius > 0.0 && std::abs((keep_away.centre - c.centre).norm() - R) < keep_away.radius) return false;
      c.clearance = cache.circle_clearance(c.centre, R);
      if (c.clearance < margin) return false;
      c.exposure = cache.circle(c.centre, R);
      if (!best || c.exposure < best->exposure) best = c;
      return true;
    };
    bool found = false;
    for (double f : {0.5, 0.25, 0.75, 0.1, 0.9}) found = try_site(f * len) || found;
    if (found) continue;
    // None of those is clear: the free positions, exactly. Inside the field each coordinate
    // of the centre is linear in t; each threat (and the keep-away circle) bans a band.
    Span in{0.0, len};
    const Vec2 c0 = l->p0 + off;
    for (int axis = 0; axis < 2; ++axis) {
      const double lo = (axis == 0 ? field.x_min : field.y_min) + R, hi = (axis == 0 ? field.x_max : field.y_max) - R;
      const double a0 = c0[axis], b0 = u[axis];
      if (b0 == 0.0) {
        if (a0 < lo || a0 > hi) in = {1.0, 0.0};
        continue;
      }
      const double t1 = (lo - a0) / b0, t2 = (hi - a0) / b0;
      in.lo = std::max(in.lo, std::min(t1, t2));
      in.hi = std::min(in.hi, std::max(t1, t2));
    }
    if (!(in.lo <= in.hi)) continue;
    banned.clear();
    if (max_lethal < 0.0)
      for (const Threat& t : threats) max_lethal = std::max(max_lethal, t.lethal_radius);
    const double reach = 2.0 * R + std::max(max_lethal, 0.0) + margin;
    grid.for_each_in(l->p0.cwiseMin(l->p1) - Vec2::Constant(reach), l->p0.cwiseMax(l->p1) + Vec2::Constant(reach),
                     [&](int j) {
                       const Threat& t = threats[j];
                       add_band(banned, l->p0, u, off, t.position, R, t.lethal_radius + margin);
                     });
    if (keep_away.radius > 0.0) add_band(banned, l->p0, u, off, keep_away.centre, R, keep_away.radius);
    for (const Span& iv : free_positions(in, banned)) try_site(0.5 * (iv.lo + iv.hi));
  }
  return best;
}

}  // namespace

std::optional<LoiterLoop> best_loiter_loop(const FlownPath& path,
                                           const std::vector<Threat>& threats,
                                           const Rect& field, const FlownPathOptions& options,
                                           double radius, const KeepAway& keep_away,
                                           SegmentExposureCache* given_cache) {
  if (!path.flyable) return std::nullopt;
  std::optional<SegmentExposureCache> own;
  SegmentExposureCache& cache = cache_for(given_cache, own, threats, options, "best_loiter_loop");
  const double R = std::max(radius, options.radius);
  const double margin = options.clearance_margin;
  // Every position along every straight part is considered. Tried first are the positions at
  // a half, quarter, three quarters, tenth and nine tenths of each line, on both sides; where
  // none of them is clear, the positions whose loop stays in the field, clear of the lethal
  // radii by the margin and out of the keep-away circle, which form intervals computed exactly
  // (add_band), and the middle of each: a site is found whenever one exists. The least exposed
  // is taken (a full turn's exposure has a closed form per threat); each is confirmed by the
  // exact nearest-threat query first.
  // The least exposed site per line is remembered in the cache (the candidates of a vehicle
  // share their lines); across lines the first of the least exposed is kept, as one search
  // over the whole path would.
  std::optional<LoiterLoop> best;
  for (size_t k = 0; k < path.segments.size(); ++k) {
    const auto* l = std::get_if<LineSegment>(&path.segments[k]);
    if (l == nullptr || !((l->p1 - l->p0).norm() > 0.0)) continue;
    const SegmentExposureCache::LineKey key{l->p0.x(), l->p0.y(), l->p1.x(), l->p1.y(), R, margin,
                                            keep_away.centre.x(), keep_away.centre.y(), keep_away.radius,
                                            field.x_min, field.y_min, field.x_max, field.y_max};
    std::optional<LoiterLoop> site =
        cache.loop_site(key, [&] { return least_exposed_site_on_line(*l, threats, field, R, margin, keep_away, cache); });
    if (site && (!best || site->exposure < best->exposure)) {
      best = site;
      best->segment = static_cast<int>(k);
    }
  }
  return best;
}

std::vector<PathSegment> segments_with_loops(const FlownPath& path, const LoiterLoop& loop,
                                             int loops) {
  if (loops <= 0) return path.segments;
  if (loop.segment < 0 || static_cast<size_t>(loop.segment) >= path.segments.size() ||
      !std::holds_alternative<LineSegment>(path.segments[loop.segment]))
    throw std::invalid_argument("segments_with_loops: the loop does not sit on a line of the path");
  std::vector<PathSegment> out;
  for (size_t k = 0; k < path.segments.size(); ++k) {
    if (static_cast<int>(k) != loop.segment) {
      out.push_back(path.segments[k]);
      continue;
    }
    const LineSegment& l = std::get<LineSegment>(path.segments[k]);
    if ((loop.point - l.p0).norm() > 0.0) out.emplace_back(LineSegment{l.p0, loop.point});
    const Vec2 r0 = loop.point - loop.centre;
    out.emplace_back(ArcSegment{loop.centre, loop.radius, std::atan2(r0.y(), r0.x()),
                                loop.side * 2.0 * M_PI * loops});
    if ((l.p1 - loop.point).norm() > 0.0) out.emplace_back(LineSegment{loop.point, l.p1});
  }
  return out;
}

}  // namespace cti
