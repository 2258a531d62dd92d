#pragma once
// "The plan is the flight", checked independently of the planner: every vehicle's trajectory
// is walked with the tests' own geometry (exact distances to lines and arcs, the quadrature
// oracle of test_support.hpp), not with core/planning/plan_check or core/threats. Shared by
// test_plan_is_the_flight and the fuzz driver (tests/fuzz): one walk, two users.
//
// Each violation is a sentence naming the vehicle by its id; an empty list is a plan that is
// what the vehicles will fly.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "core/planning/formulation.hpp"
#include "test_support.hpp"

namespace cti::testing_support {

struct WalkOptions {
  // Compare each vehicle's reported exposure against the adaptive quadrature oracle (the
  // dearest check: every threat at every quadrature point).
  bool check_exposure = true;
  double exposure_rel_tol = 1e-6;  // plus the planner's tail tolerance below the oracle
  // Threat evaluations (points x threats) the oracle may spend on one vehicle; past them its
  // exposure is not checked and a note says so. 0: no limit.
  double max_oracle_threat_evaluations = 0.0;
  double time_rel_tol = 1e-9;      // arrival, length = speed x time
  double position_rel_tol = 1e-9;  // joins, start and end, relative to max(1, field diagonal)
  double heading_tol = 1e-6;       // rad, at joins of segments longer than a micro-metre share
  // Plans of formulations that do not coordinate (independent) need not share one TOT.
  bool simultaneous = true;
};

struct WalkResult {
  std::vector<std::string> violations;
  std::vector<std::string> notes;  // checks that could not be made (the oracle over its budget)
  int loops = 0;  // loiter loops flown, over the team
  bool ok() const { return violations.empty(); }
  std::string summary() const {
    std::string out;
    for (const std::string& v : violations) out += (out.empty() ? "" : "; ") + v;
    return out;
  }
};

// Exact distance from p to a line or arc segment.
inline double distance_to_segment(const PathSegment& seg, const Vec2& p) {
  if (const auto* l = std::get_if<LineSegment>(&seg)) {
    const Vec2 d = l->p1 - l->p0;
    const double len2 = d.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - l->p0).dot(d) / len2, 0.0, 1.0) : 0.0;
    return (p - (l->p0 + t * d)).norm();
  }
  const auto& a = std::get<ArcSegment>(seg);
  const Vec2 rel = p - a.centre;
  const double r = rel.norm();
  bool inside_sweep = std::abs(a.sweep) >= 2.0 * M_PI || r == 0.0;
  if (!inside_sweep) {
    const double phi = std::atan2(rel.y(), rel.x());
    double delta = a.sweep > 0.0 ? phi - a.start_angle : a.start_angle - phi;
    delta = std::fmod(delta, 2.0 * M_PI);
    if (delta < 0.0) delta += 2.0 * M_PI;
    inside_sweep = delta <= std::abs(a.sweep);
  }
  const double ends = std::min((p - segment_start(seg)).norm(), (p - segment_end(seg)).norm());
  return inside_sweep ? std::min(std::abs(r - a.radius), ends) : ends;
}

inline bool segment_finite(const PathSegment& seg) {
  if (const auto* l = std::get_if<LineSegment>(&seg)) return l->p0.allFinite() && l->p1.allFinite();
  const auto& a = std::get<ArcSegment>(seg);
  return a.centre.allFinite() && std::isfinite(a.radius) && std::isfinite(a.start_angle) && std::isfinite(a.sweep);
}

// Walks every vehicle's trajectory of `plan` (made from `st`) with checks of its own:
// finite numbers, one plan per vehicle, speed in range, arcs at radius >= v / psi_dot_max,
// continuity in position and heading, start at the vehicle's state and end at its target,
// length = speed x (theta* - t0), arrival at theta*, the cost J of the reported length and
// exposure, no pass through the capture radius before the end, distance to every known
// threat >= its lethal radius (unless the vehicle's plan is flagged lethal_crossing under
// planner.allow_lethal_crossing), and the reported exposure against the quadrature oracle.
inline WalkResult walk_plan(const Scenario& s, const PlanningState& st, const TeamPlan& plan,
                            const WalkOptions& o = {}) {
  WalkResult r;
  auto fail = [&r](const std::string& who, const std::string& what) { r.violations.push_back(who + ": " + what); };
  auto num = [](double x) {
    std::ostringstream out;
    out.precision(12);
    out << x;
    return out.str();
  };
  const double scale = std::max(1.0, s.field.diagonal());
  const double pos_tol = o.position_rel_tol * scale;
  if (!std::isfinite(plan.tot)) fail("team", "theta* is " + num(plan.tot));
  if (!std::isfinite(plan.team_cost)) fail("team", "the team cost is " + num(plan.team_cost));
  if (!(plan.tot >= st.time)) fail("team", "theta* " + num(plan.tot) + " s is before the planning time");
  if (plan.vehicles.size() != s.vehicles.size())
    fail("team", std::to_string(plan.vehicles.size()) + " vehicle plans for " + std::to_string(s.vehicles.size()) +
                     " vehicles");
  std::vector<int> seen(s.vehicles.size(), 0);
  double cost_sum = 0.0;
  for (const VehiclePlan& v : plan.vehicles) {
    if (v.vehicle < 0 || static_cast<size_t>(v.vehicle) >= s.vehicles.size()) {
      fail("team", "a plan for vehicle index " + std::to_string(v.vehicle));
      continue;
    }
    const VehicleSpec& spec = s.vehicles[v.vehicle];
    const std::string who = "vehicle " + spec.id;
    if (seen[v.vehicle]++) fail(who, "planned twice");
    if (v.id != spec.id) fail(who, "its plan carries the id '" + v.id + "'");
    cost_sum += v.cost;
    r.loops += v.loops;
    for (const auto& [name, x] : {std::pair<const char*, double>{"speed", v.speed}, {"tot", v.tot}, {"cost", v.cost},
                                  {"length", v.length}, {"exposure", v.exposure}})
      if (!std::isfinite(x)) fail(who, std::string(name) + " is " + num(x));
    // The clearance is +inf only where no threat is known.
    if (!(std::isfinite(v.clearance) || (v.clearance == INFINITY && st.known_threats.empty())))
      fail(who, "clearance is " + num(v.clearance));
    const std::vector<PathSegment>& segs = v.trajectory.segments();
    if (segs.empty()) {
      fail(who, "has no trajectory");
      continue;
    }
    const double speed = v.trajectory.speed();
    if (speed != v.speed) fail(who, "its trajectory flies at " + num(speed) + " m/s, its plan says " + num(v.speed));
    if (!(speed >= spec.v_min && speed <= spec.v_max))
      fail(who, "flies at " + num(speed) + " m/s, outside [" + num(spec.v_min) + ", " + num(spec.v_max) + "]");
    const VehicleState& vs = st.vehicles.at(v.vehicle);
    const double t0 = st.time;
    const double r_min = speed / spec.psi_dot_max;
    double length = 0.0, exposure = 0.0, clearance = INFINITY;
    const long oracle_budget =
        o.max_oracle_threat_evaluations > 0.0
            ? std::max(1000L, static_cast<long>(o.max_oracle_threat_evaluations /
                                               std::max<size_t>(1, st.known_threats.size()) / segs.size()))
            : 0L;
    std::string nearest;
    bool finite = true;
    for (size_t k = 0; k < segs.size(); ++k) {
      if (!segment_finite(segs[k])) {
        fail(who, "segment " + std::to_string(k) + " is not finite");
        finite = false;
        break;
      }
      const double Lk = segment_length(segs[k]);
      length += Lk;
      if (const auto* a = std::get_if<ArcSegment>(&segs[k]))
        if (!(a->radius >= r_min * (1 - 1e-12)))
          fail(who, "arc " + std::to_string(k) + " has radius " + num(a->radius) + " below v / psi_dot_max = " +
                        num(r_min));
      if (k > 0) {
        const double gap = (segment_end(segs[k - 1]) - segment_start(segs[k])).norm();
        if (!(gap <= pos_tol)) fail(who, "a gap of " + num(gap) + " m at join " + std::to_string(k));
        const double l0 = segment_length(segs[k - 1]);
        if (l0 > 1e-6 * scale && Lk > 1e-6 * scale) {
          const double dh = wrap_angle(segment_heading(segs[k], 0.0) - segment_heading(segs[k - 1], l0));
          if (!(std::abs(dh) <= o.heading_tol))
            fail(who, "the heading jumps by " + num(dh) + " rad at join " + std::to_string(k));
        }
      }
      if (!s.planner.allow_leaving_field) {
        // The field, grown where the vehicle's state forces it out (the planner's rule,
        // core/trajectory/flown_path.hpp): as far as it is beyond a side, plus R (1 - cos a)
        // when it heads out of that side at an angle a from the border.
        const double R = spec.v_max / spec.psi_dot_max;
        const auto out = [R](double w) { return w > 0.0 ? R * (1.0 - std::sqrt(1.0 - std::min(1.0, w * w))) : 0.0; };
        const double cx = std::cos(vs.heading), cy = std::sin(vs.heading);
        Rect field = s.field;
        field.x_min = std::min(field.x_min, vs.position.x() - out(-cx));
        field.x_max = std::max(field.x_max, vs.position.x() + out(cx));
        field.y_min = std::min(field.y_min, vs.position.y() - out(-cy));
        field.y_max = std::max(field.y_max, vs.position.y() + out(cy));
        // Sampled every 1/64 of a turn on arcs (the ends of lines suffice): an excursion of
        // less than R (1 - cos(pi/128)) ~ 3e-4 R between two samples goes unseen, far below
        // the bulge of any transition or turn that a planner could leave out by mistake.
        const auto* a = std::get_if<ArcSegment>(&segs[k]);
        const int n = a ? std::max(2, static_cast<int>(std::ceil(std::abs(a->sweep) / (M_PI / 64.0)))) : 1;
        for (int j = 0; j <= n; ++j) {
          const Vec2 p = segment_point(segs[k], Lk * j / n);
          if (!field.contains(p, pos_tol)) {
            fail(who, "leaves the field at (" + num(p.x()) + ", " + num(p.y()) + ") on segment " + std::to_string(k));
            break;
          }
        }
      }
      for (const Threat& t : st.known_threats) {
        const double c = distance_to_segment(segs[k], t.position) - t.lethal_radius;
        if (c < clearance) clearance = c, nearest = t.id;
      }
      if (o.check_exposure) exposure += segment_exposure_oracle(segs[k], st.known_threats, s.distance_floor(), oracle_budget);
    }
    if (!finite) continue;
    if (!((segment_start(segs.front()) - vs.position).norm() <= pos_tol)) fail(who, "does not start at its position");
    if (!(std::abs(wrap_angle(segment_heading(segs.front(), 0.0) - vs.heading)) <= 1e-9))
      fail(who, "starts at heading " + num(segment_heading(segs.front(), 0.0)) + " rad, not " + num(vs.heading));
    if (!((segment_end(segs.back()) - spec.target).norm() <= pos_tol))
      fail(who, "ends " + num((segment_end(segs.back()) - spec.target).norm()) + " m from its target");
    if (!(std::abs(length - v.length) <= o.time_rel_tol * length))
      fail(who, "its trajectory is " + num(length) + " m long, its plan says " + num(v.length));
    // length = speed x (theta* - t0): it arrives at theta*.
    if (!(std::abs(length - speed * (v.tot - t0)) <= o.time_rel_tol * length))
      fail(who, num(length) + " m at " + num(speed) + " m/s does not arrive at its TOT " + num(v.tot) + " s");
    if (!(std::abs(v.trajectory.end_time() - v.tot) <= o.time_rel_tol * std::max(1e-300, v.tot - t0)))
      fail(who, "its trajectory ends at " + num(v.trajectory.end_time()) + " s, its TOT is " + num(v.tot) + " s");
    if (o.simultaneous && !(std::abs(v.tot - plan.tot) <= o.time_rel_tol * std::max(1e-300, plan.tot - t0)))
      fail(who, "arrives at " + num(v.tot) + " s, not at theta* = " + num(plan.tot) + " s");
    const double v_ref = s.weights.v_ref_for(spec), q = speed / v_ref;
    const double cost = s.weights.w_L * v.length + s.weights.w_T * v.exposure / q + s.weights.w_F * v.length * q * q;
    if (!(std::abs(cost - v.cost) <= 1e-9 * std::abs(cost)))
      fail(who, "costs " + num(v.cost) + ", J(L, E, v) is " + num(cost));
    const bool crossing_allowed = v.lethal_crossing && s.planner.allow_lethal_crossing;
    const double clearance_tol = 1e-9 * scale;
    if (clearance < -clearance_tol && !crossing_allowed)
      fail(who, "its trajectory enters the lethal radius of threat " + nearest + " by " + num(-clearance) + " m");
    if (v.lethal_crossing && !s.planner.allow_lethal_crossing)
      fail(who, "its plan is flagged lethal_crossing without planner.allow_lethal_crossing");
    // Arrival is the closest approach inside the target's capture radius: no sampled local
    // minimum of the distance to the target within it may come before the end.
    const double capture = s.capture_radius_of(spec), step = capture / 50.0;
    double walked = 0.0, prev2 = INFINITY, prev = INFINITY, early = 0.0;
    for (size_t k = 0; k < segs.size(); ++k) {
      const double Lk = segment_length(segs[k]);
      const int n = static_cast<int>(std::clamp(std::ceil(Lk / step), 1.0, 1e5));
      for (int i = k == 0 ? 0 : 1; i <= n; ++i) {
        const double d = (segment_point(segs[k], Lk * i / n) - spec.target).norm();
        if (prev <= capture && prev <= prev2 && prev < d && early == 0.0) early = length - (walked + Lk * (i - 1) / n);
        prev2 = prev, prev = d;
      }
      walked += Lk;
    }
    if (early > 2.0 * std::max(step, length * 1e-5))
      fail(who, "passes within its capture radius " + num(early) + " m before its end");
    if (o.check_exposure && std::isnan(exposure)) {
      r.notes.push_back(who + ": exposure not checked (the quadrature oracle ran over its budget)");
    } else if (o.check_exposure) {
      const double tail = s.planner.exposure.tail_tol;
      const double hi = exposure * (1 + o.exposure_rel_tol), lo = exposure * (1 - o.exposure_rel_tol - tail);
      if (!(v.exposure <= hi && v.exposure >= lo))
        fail(who, "reports exposure " + num(v.exposure) + ", the flown trajectory's is " + num(exposure));
    }
  }
  if (!(std::abs(cost_sum - plan.team_cost) <= 1e-9 * std::max(1e-300, std::abs(cost_sum))))
    fail("team", "team cost " + num(plan.team_cost) + " is not the sum of the vehicles' " + num(cost_sum));
  return r;
}

}  // namespace cti::testing_support
