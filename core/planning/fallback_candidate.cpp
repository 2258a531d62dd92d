#include "core/planning/fallback_candidate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>

namespace cti {

namespace {

// The search's options for this vehicle: its smallest turn radius, the road graph's ranking.
CurvatureSearchOptions search_options(const Scenario& s, const VehicleSpec& spec, const FlightEnvironment& env,
                                      const std::function<void()>& interrupt) {
  const CostParameters w = cost_parameters(s, spec);
  CurvatureSearchOptions o;
  o.radius = spec.v_max / spec.psi_dot_max;
  o.clearance_margin = env.clearance_margin;
  o.w_L = w.w_L + w.w_F;  // the road graph's edge weight at v_ref
  o.w_T = w.w_T;
  o.capture_radius = s.capture_radius_of(spec);
  o.keep_in_field = env.keep_in_field;
  o.interrupt = interrupt;
  return o;
}

// Appends a searched path to the vehicle's candidates and its piece to f.
void append_searched(const Scenario& s, const VehicleSpec& spec, double t0, FlownPath path,
                     std::vector<CandidatePath>& candidates, CoordinationFunction& f) {
  const CostParameters w = cost_parameters(s, spec);
  auto flown = std::make_shared<const FlownPath>(std::move(path));
  CandidatePath c;
  c.waypoints = flown->waypoints;
  c.length = flown->length;
  c.exposure = flown->exposure;
  c.cost = (w.w_L + w.w_F) * flown->length + w.w_T * flown->exposure;
  c.from_search = true;
  candidates.push_back(std::move(c));
  std::vector<CoordinationPiece> pieces = f.pieces();
  pieces.push_back(path_piece(static_cast<int>(candidates.size() - 1), spec, w, t0, std::move(flown)));
  f = CoordinationFunction(f.vehicle(), f.t0(), std::move(pieces));
}

// A shared expansion budget for a run of searches (nullptr: none). take() caps a search's
// options to what is left and says whether any is; spend() charges what a search used.
struct SearchBudget {
  std::size_t* left = nullptr;
  static constexpr std::size_t kLeast = 1000;  // below this a search is not worth starting
  bool take(CurvatureSearchOptions& o) const {
    if (left == nullptr) return true;
    if (*left < kLeast) return false;
    const std::size_t own = o.max_expansions > 0 ? o.max_expansions : kAutomaticSearchExpansions;
    o.max_expansions = std::min(own, *left);
    return true;
  }
  void spend(const CurvatureSearchReport& r) const {
    if (left != nullptr) *left -= std::min(*left, r.expansions);
  }
};

// Two searched paths flown one after the other (the second starts where the first ends, in
// its heading), as one path; it is checked again as a whole against the capture rule.
std::optional<FlownPath> joined(const FlownPath& a, const FlownPath& b, const Vec2& target, double capture_radius) {
  FlownPath out;
  out.flyable = a.flyable && b.flyable;
  out.segments = a.segments;
  out.segments.insert(out.segments.end(), b.segments.begin(), b.segments.end());
  out.waypoints = a.waypoints;
  out.waypoints.insert(out.waypoints.end(), b.waypoints.begin() + 1, b.waypoints.end());
  out.length = a.length + b.length;
  out.exposure = a.exposure + b.exposure;
  out.clearance = std::min(a.clearance, b.clearance);
  out.nearest_threat = a.clearance <= b.clearance ? a.nearest_threat : b.nearest_threat;
  out.inside_field = a.inside_field && b.inside_field;
  if (capture_radius > 0.0 && remaining_at_first_capture(out.segments, target, capture_radius) > 1e-9 * out.length)
    return std::nullopt;
  return out;
}

}  // namespace

FallbackSearch add_fallback_candidate(const Scenario& s, int vehicle, const VehicleState& state, double t0,
                                      const FlightEnvironment& env, std::vector<CandidatePath>& candidates,
                                      CoordinationFunction& f, const std::function<void()>& interrupt) {
  FallbackSearch out;
  if (!f.pieces().empty() || !s.planner.fallback_search) return out;
  const VehicleSpec& spec = s.vehicles[static_cast<size_t>(vehicle)];
  const CurvatureSearchOptions o = search_options(s, spec, env, interrupt);
  CurvatureSearchResult r = search_curvature_bounded_path(state.position, state.heading, spec.target,
                                                          flight_field(env.field, state.position, state.heading, o.radius),
                                                          *env.exposure_cache, o);
  out.ran = true;
  out.report = r.report;
  if (!r.report.found) return out;
  append_searched(s, spec, t0, std::move(r.path), candidates, f);
  return out;
}

std::vector<TangentGoal> loiter_circles(const Vec2& start, const Vec2& target, const Rect& field,
                                        const ThreatGrid& grid, double radius, double clearance_margin,
                                        double keep_away, std::size_t most) {
  struct Site {
    double detour;
    Vec2 centre;
  };
  std::vector<Site> sites;
  const Rect inner{field.x_min + radius, field.y_min + radius, field.x_max - radius, field.y_max - radius};
  if (!(inner.x_max >= inner.x_min) || !(inner.y_max >= inner.y_min) || most == 0) return {};
  // Centres every quarter radius, at most 96 x 96 of them over the field.
  const double step = std::max(0.25 * radius, std::max(inner.width(), inner.height()) / 96.0);
  const int nx = static_cast<int>(std::floor(inner.width() / step)) + 1;
  const int ny = static_cast<int>(std::floor(inner.height() / step)) + 1;
  const double ox = inner.x_min + 0.5 * (inner.width() - (nx - 1) * step);
  const double oy = inner.y_min + 0.5 * (inner.height() - (ny - 1) * step);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const Vec2 c(ox + i * step, oy + j * step);
      if ((target - c).norm() - radius < keep_away) continue;
      const double clear = grid.nearest_to_point(c).value;
      // The circle itself clear by the margin, with a hundredth of R to spare for rounding.
      if (!(clear - radius >= clearance_margin + 0.01 * radius)) continue;
      sites.push_back({(c - start).norm() + (target - c).norm(), c});
    }
  std::stable_sort(sites.begin(), sites.end(), [](const Site& a, const Site& b) { return a.detour < b.detour; });
  std::vector<TangentGoal> out;
  for (const Site& st : sites) {
    bool apart = true;
    for (const TangentGoal& g : out) apart = apart && (g.centre - st.centre).norm() >= 2.0 * radius;
    if (!apart) continue;
    for (double side : {1.0, -1.0}) out.push_back({st.centre, radius, side});
    if (out.size() >= 2 * most) break;
  }
  return out;
}

LoiterRoute add_loiter_route_candidate(const Scenario& s, int vehicle, const VehicleState& state, double t0,
                                       const FlightEnvironment& env, std::vector<CandidatePath>& candidates,
                                       CoordinationFunction& f, const std::function<void()>& interrupt,
                                       std::size_t* expansions_left) {
  constexpr std::size_t kCircles = 6;
  const SearchBudget budget{expansions_left};
  LoiterRoute out;
  if (!s.planner.fallback_search || !s.planner.allow_extension) return out;
  const VehicleSpec& spec = s.vehicles[static_cast<size_t>(vehicle)];
  CurvatureSearchOptions o = search_options(s, spec, env, interrupt);
  const Rect field = flight_field(env.field, state.position, state.heading, o.radius);
  const Rect circles_in = env.keep_in_field ? field : Rect{field.x_min - 2.0 * o.radius, field.y_min - 2.0 * o.radius,
                                                           field.x_max + 2.0 * o.radius, field.y_max + 2.0 * o.radius};
  const ThreatGrid& grid = env.exposure_cache->grid();
  const std::vector<TangentGoal> goals =
      loiter_circles(state.position, spec.target, circles_in, grid, o.radius, o.clearance_margin,
                     2.0 * s.capture_radius_of(spec), kCircles);
  out.ran = true;
  for (const TangentGoal& g : goals) {
    if (!budget.take(o)) break;
    ++out.circles_tried;
    CurvatureSearchResult a =
        search_curvature_bounded_path_to_circle(state.position, state.heading, g, spec.target, field, *env.exposure_cache, o);
    budget.spend(a.report);
    if (!a.report.found) continue;
    const Vec2 p = a.path.waypoints.back();
    const PathSegment& last = a.path.segments.back();
    const double heading = segment_heading(last, segment_length(last));
    if (!budget.take(o)) break;
    CurvatureSearchResult b = search_curvature_bounded_path(p, heading, spec.target, field, *env.exposure_cache, o);
    budget.spend(b.report);
    if (!b.report.found) continue;
    std::optional<FlownPath> path = joined(a.path, b.path, spec.target, o.capture_radius);
    if (!path) continue;
    path->message = fmt::format("from the curvature-bounded search through a loiter circle of radius {:.4g} m at ({:.4g}, {:.4g})",
                                g.radius, g.centre.x(), g.centre.y());
    out.found = true;
    out.circle = g;
    append_searched(s, spec, t0, std::move(*path), candidates, f);
    return out;
  }
  return out;
}

TimedRoute add_timed_route_candidates(const Scenario& s, int vehicle, const VehicleState& state, double t0,
                                      const FlightEnvironment& env, const std::vector<Interval>& lengths,
                                      std::vector<CandidatePath>& candidates, CoordinationFunction& f,
                                      const std::function<void()>& interrupt, std::size_t* expansions_left) {
  const SearchBudget budget{expansions_left};
  constexpr int kWaypointsTried = 48;
  constexpr int kRoutesKept = 3;
  constexpr int kGridSide = 24;
  constexpr std::size_t kExpansionsPerLeg = 20000;
  TimedRoute out;
  if (!s.planner.fallback_search || lengths.empty()) return out;
  const VehicleSpec& spec = s.vehicles[static_cast<size_t>(vehicle)];
  CurvatureSearchOptions o = search_options(s, spec, env, interrupt);
  o.max_expansions = kExpansionsPerLeg;
  CurvatureSearchOptions first = o;
  first.capture_radius = 0.0;  // the first leg ends at the waypoint; the joined path is checked against the target
  const Rect field = flight_field(env.field, state.position, state.heading, o.radius);
  const ThreatGrid& grid = env.exposure_cache->grid();
  const Vec2 a = state.position, b = spec.target;
  const double keep_away = 2.0 * s.capture_radius_of(spec);
  // Waypoints on a grid over the field, clear of the lethal radii; ranked by how far the
  // shortest route through them (start-waypoint-target) falls short of the nearest length
  // wanted, or lies past it: a flown route is longer than its polyline by its turns.
  struct Via {
    double miss;
    double room;  // clearance from the lethal radii and the field's border
    Vec2 p;
  };
  std::vector<Via> vias;
  const double gx = field.width() / kGridSide, gy = field.height() / kGridSide;
  for (int j = 0; j < kGridSide; ++j)
    for (int i = 0; i < kGridSide; ++i) {
      const Vec2 w(field.x_min + (i + 0.5) * gx, field.y_min + (j + 0.5) * gy);
      if ((w - b).norm() < keep_away) continue;
      double room = grid.nearest_to_point(w).value - o.clearance_margin;
      if (!(room >= 0.01 * o.radius)) continue;
      if (env.keep_in_field)
        room = std::min({room, w.x() - field.x_min, field.x_max - w.x(), w.y() - field.y_min, field.y_max - w.y()});
      const double est = (w - a).norm() + (b - w).norm();
      double miss = INFINITY;
      for (const Interval& iv : lengths)
        miss = std::min(miss, est < iv.lo ? iv.lo - est : (est > iv.hi ? 4.0 * (est - iv.hi) : 0.0));
      vias.push_back({miss, room, w});
    }
  // Nearest to a wanted length first (to a tenth of R), then the most room to turn in: a
  // vehicle arrives at the waypoint with whatever heading the first leg gives it.
  std::stable_sort(vias.begin(), vias.end(), [&](const Via& x, const Via& y) {
    const double bx = std::floor(x.miss / (0.1 * o.radius)), by = std::floor(y.miss / (0.1 * o.radius));
    if (bx != by) return bx < by;
    return std::min(x.room, 2.0 * o.radius) > std::min(y.room, 2.0 * o.radius);
  });
  out.ran = true;
  int kept = 0;
  // First the search itself, asked for a path of a wanted length (the shortest intervals
  // first, at most three). Its cost differs by orders between windows (on one vehicle of the
  // completeness experiment 36,000 expansions, 106,000 and 896,000), so the windows share
  // the budget by deepening: each round gives every window still open four times the
  // previous round's expansions (25,000, 100,000, then one automatic budget), and a window is
  // closed once found or exhausted. Once one is found, the longer ones close (a longer path
  // is a later, dearer time), and the shorter ones go on nearest to the found length first:
  // a length next to one the field allows is the likeliest to be allowed too.
  {
    CurvatureSearchOptions timed = search_options(s, spec, env, interrupt);
    timed.headings = 32;
    std::vector<Interval> wanted;
    for (const Interval& iv : lengths)
      if (iv.hi > std::max(0.0, iv.lo)) wanted.push_back({std::max(0.0, iv.lo), iv.hi});
    std::sort(wanted.begin(), wanted.end(), [](const Interval& x, const Interval& y) { return x.lo < y.lo; });
    if (wanted.size() > 3) wanted.resize(3);
    std::vector<bool> open(wanted.size(), true);
    bool stopped = false;  // some window stopped at its cap in the last round
    for (std::size_t cap = 25000; !wanted.empty(); cap = std::min(4 * cap, kAutomaticSearchExpansions)) {
      stopped = false;
      bool ran = false;
      for (size_t n = 0; n < wanted.size() && kept < kRoutesKept; ++n) {
        const size_t w = kept > 0 ? wanted.size() - 1 - n : n;
        if (!open[w]) continue;
        timed.min_length = wanted[w].lo;
        timed.max_length = wanted[w].hi;
        timed.max_expansions = cap;
        if (!budget.take(timed)) {
          stopped = true;
          break;
        }
        ran = true;
        CurvatureSearchResult r = search_curvature_bounded_path(a, state.heading, b, field, *env.exposure_cache, timed);
        budget.spend(r.report);
        ++out.searches;
        if (!r.report.found) {
          open[w] = !r.report.exhausted;
          stopped = stopped || open[w];
          continue;
        }
        for (size_t u = w; u < wanted.size(); ++u) open[u] = false;
        r.path.message = fmt::format("from the curvature-bounded search for a path {:.4g}-{:.4g} m long, to meet the team's time",
                                     timed.min_length, timed.max_length);
        append_searched(s, spec, t0, std::move(r.path), candidates, f);
        ++kept;
      }
      // Done when every window is closed, a round ran none (the budget is spent), or a round
      // had the automatic budget.
      if (!stopped || !ran || cap >= kAutomaticSearchExpansions) break;
    }
    // "None" is no proof when a window stayed open (its cap, or the budget, stopped it).
    out.over_budget = out.over_budget || (kept == 0 && stopped);
  }
  if (kept > 0) {
    out.found = kept;
    return out;
  }
  for (const Via& v : vias) {
    if (out.waypoints_tried >= kWaypointsTried || kept >= kRoutesKept) break;
    first.max_expansions = o.max_expansions = kExpansionsPerLeg;
    if (!budget.take(first) || !budget.take(o)) {
      out.over_budget = true;
      break;
    }
    ++out.waypoints_tried;
    CurvatureSearchResult r1 = search_curvature_bounded_path(a, state.heading, v.p, field, *env.exposure_cache, first);
    budget.spend(r1.report);
    if (!r1.report.found) continue;
    const PathSegment& last = r1.path.segments.back();
    const double heading = segment_heading(last, segment_length(last));
    if (!budget.take(o)) {
      out.over_budget = true;
      break;
    }
    CurvatureSearchResult r2 = search_curvature_bounded_path(v.p, heading, b, field, *env.exposure_cache, o);
    budget.spend(r2.report);
    if (!r2.report.found) continue;
    std::optional<FlownPath> path = joined(r1.path, r2.path, b, o.capture_radius);
    if (!path) continue;
    // In a wanted interval, or short of one: loops and detours may then lengthen it.
    bool wanted = false;
    for (const Interval& iv : lengths) wanted = wanted || path->length <= iv.hi;
    if (!wanted) continue;
    path->message = fmt::format("from the curvature-bounded search through ({:.4g}, {:.4g}), {:.4g} m long to meet the team's time",
                                v.p.x(), v.p.y(), path->length);
    append_searched(s, spec, t0, std::move(*path), candidates, f);
    ++kept;
  }
  out.found = kept;
  return out;
}

std::string no_safe_path_message(const Scenario& s, int vehicle, const std::vector<RejectedCandidate>& rejected,
                                 const FallbackSearch& search) {
  const VehicleSpec& spec = s.vehicles[static_cast<size_t>(vehicle)];
  std::string why;
  for (const RejectedCandidate& r : rejected)
    why += fmt::format("{}candidate {}: {}", why.empty() ? "" : "; ", r.candidate, r.why);
  std::string out = fmt::format("vehicle {} has no safe path: no candidate path it can fly safely ({})", spec.id,
                                why.empty() ? "no candidate path at all" : why);
  if (search.ran) {
    out += search.report.exhausted
               ? fmt::format(", and a curvature-bounded search of the plane ({}) found none", search.report.resolution())
               : fmt::format(", and a curvature-bounded search of the plane ({}) stopped after {} expansions without "
                             "one (not a proof that none exists)",
                             search.report.resolution(), search.report.expansions);
    out += "; a larger field, a lower v_max, smaller or fewer lethal radii, a smaller planner.clearance_margin";
    out += s.planner.allow_leaving_field ? "" : ", planner.allow_leaving_field: true";
    out += " or planner.allow_lethal_crossing: true would help";
  } else if (!s.planner.fallback_search) {
    out += " (planner.fallback_search: true searches the plane for one";
    out += s.planner.allow_lethal_crossing ? ")" : "; planner.allow_lethal_crossing: true plans through lethal radii, flagged)";
  }
  return out;
}

}  // namespace cti
