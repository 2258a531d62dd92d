#include "core/planning/plan_check.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <variant>

#include "core/model/planning_error.hpp"
#include "core/threats/threat_grid.hpp"
#include "core/trajectory/flown_path.hpp"

namespace cti {

std::string PlanCheck::summary(const Scenario& s) const {
  std::string out;
  for (const PlanViolation& v : violations) {
    const std::string who = v.vehicle >= 0 && static_cast<size_t>(v.vehicle) < s.vehicles.size()
                                ? "vehicle " + s.vehicles[v.vehicle].id
                                : std::string("team");
    out += fmt::format("{}{}: {}", out.empty() ? "" : "; ", who, v.what);
  }
  return out;
}

PlanCheck check_plan(const Scenario& s, const PlanningState& state, const TeamPlan& plan,
                     const PlanCheckOptions& o) {
  PlanCheck check;
  auto fail = [&check](int i, std::string what) { check.violations.push_back({i, std::move(what)}); };
  const double pos_tol = o.position_tol_rel * std::max(1.0, s.field.diagonal());
  if (plan.vehicles.size() != s.vehicles.size())
    fail(-1, fmt::format("{} vehicle plans for {} vehicles", plan.vehicles.size(), s.vehicles.size()));
  double cost = 0.0;
  const ThreatGrid grid(state.known_threats);
  for (const VehiclePlan& vp : plan.vehicles) {
    const int i = vp.vehicle;
    cost += vp.cost;
    if (i < 0 || static_cast<size_t>(i) >= s.vehicles.size()) {
      fail(-1, "a plan names no vehicle of the scenario");
      continue;
    }
    const VehicleSpec& spec = s.vehicles[i];
    const Trajectory& t = vp.trajectory;
    if (t.empty()) {
      fail(i, "has no trajectory");
      continue;
    }
    const double v = t.speed();
    if (!(v >= spec.v_min && v <= spec.v_max))
      fail(i, fmt::format("flies at {:.9g} m/s, outside [{:.9g}, {:.9g}] m/s", v, spec.v_min, spec.v_max));
    const double tau = t.duration();
    const double arrival = t.start_time() + tau;
    if (std::abs(t.start_time() - state.time) > o.time_rel_tol * std::max(1.0, tau))
      fail(i, fmt::format("its trajectory starts at {:.9g} s, not at the planning time {:.9g} s", t.start_time(), state.time));
    if (o.simultaneous && std::abs(arrival - plan.tot) > o.time_rel_tol * (plan.tot - state.time))
      fail(i, fmt::format("arrives at {:.9g} s, not at theta* = {:.9g} s", arrival, plan.tot));
    if (std::abs(arrival - vp.tot) > o.time_rel_tol * std::max(1.0, tau))
      fail(i, fmt::format("arrives at {:.9g} s, not at its planned {:.9g} s", arrival, vp.tot));
    const std::vector<PathSegment>& segs = t.segments();
    if (i < static_cast<int>(state.vehicles.size())) {
      const VehicleState& st = state.vehicles[i];
      if ((segment_start(segs.front()) - st.position).norm() > pos_tol)
        fail(i, "its trajectory does not start at the vehicle's position");
      if (std::abs(wrap_angle(segment_heading(segs.front(), 0.0) - st.heading)) > o.heading_tol)
        fail(i, fmt::format("its trajectory starts at heading {:.6g} rad, the vehicle's is {:.6g} rad",
                            segment_heading(segs.front(), 0.0), st.heading));
    }
    if ((segment_end(segs.back()) - spec.target).norm() > pos_tol)
      fail(i, fmt::format("its trajectory ends {:.6g} m from its target", (segment_end(segs.back()) - spec.target).norm()));
    const double r_min = v / spec.psi_dot_max;
    const Rect field = i < static_cast<int>(state.vehicles.size())
                           ? flight_field(s.field, state.vehicles[i].position, state.vehicles[i].heading,
                                          spec.v_max / spec.psi_dot_max)
                           : s.field;
    double clearance = INFINITY;
    std::string nearest;
    for (size_t k = 0; k < segs.size(); ++k) {
      if (const auto* a = std::get_if<ArcSegment>(&segs[k]))
        if (a->radius < r_min * (1.0 - 1e-12))
          fail(i, fmt::format("turns at radius {:.6g} m, below v / psi_dot_max = {:.6g} m", a->radius, r_min));
      if (k > 0) {
        const PathSegment& prev = segs[k - 1];
        const double dh = wrap_angle(segment_heading(prev, segment_length(prev)) - segment_heading(segs[k], 0.0));
        // A line a billionth of the field long carries no meaningful heading of its own.
        const double tiny_length = 1e-9 * std::max(1.0, s.field.diagonal());
        const bool tiny = segment_length(prev) < tiny_length || segment_length(segs[k]) < tiny_length;
        if (std::abs(dh) > o.heading_tol && !tiny)
          fail(i, fmt::format("its heading jumps by {:.3g} rad between segments {} and {}", dh, k - 1, k));
      }
      if (!s.planner.allow_leaving_field && !segment_inside(field, segs[k], pos_tol))
        fail(i, fmt::format("its trajectory leaves the field at segment {} (planner.allow_leaving_field is off)", k));
      const ThreatGrid::Nearest n = nearest_threat(grid, segs[k]);
      if (n.index >= 0 && n.value < clearance) clearance = n.value, nearest = state.known_threats[n.index].id;
    }
    const double capture = s.capture_radius_of(spec);
    const double early = remaining_at_first_capture(segs, spec.target, capture);
    if (capture > 0.0 && early > 1e-9 * std::max(1.0, s.field.diagonal()))
      fail(i, fmt::format("its trajectory passes within its target's capture radius {:.6g} m before its end "
                          "(it would count as arrived early)", early));
    if (clearance < 0.0 && !(vp.lethal_crossing && s.planner.allow_lethal_crossing))
      fail(i, fmt::format("its trajectory enters the lethal radius of threat {} by {:.6g} m", nearest, -clearance));
  }
  if (std::abs(cost - plan.team_cost) > o.cost_rel_tol * std::max(1.0, std::abs(cost)))
    fail(-1, fmt::format("team cost {:.12g} is not the sum of the vehicles' {:.12g}", plan.team_cost, cost));
  return check;
}

void flag_lethal_crossings(TeamPlan& plan) {
  std::string who;
  for (const VehiclePlan& v : plan.vehicles)
    if (v.lethal_crossing)
      who += fmt::format("{}vehicle {} enters the lethal radius of threat {} by {:.6g} m",
                         who.empty() ? "" : "; ", v.id, v.nearest_threat, -v.clearance);
  plan.lethal_crossing = !who.empty();
  if (plan.lethal_crossing)
    plan.notes += (plan.notes.empty() ? "" : "; ") +
                  ("LETHAL CROSSING (allowed by planner.allow_lethal_crossing): " + who);
}

void enforce_plan_invariants(const Scenario& s, const PlanningState& state, TeamPlan& plan,
                             const PlanCheckOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const PlanCheck c = check_plan(s, state, plan, options);
  plan.timing.check_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  plan.timing.total_ms += plan.timing.check_ms;
  if (!c.ok())
    throw PlanningError(fmt::format("{}: the plan is not what the vehicles would fly: {}", plan.formulation, c.summary(s)));
}

}  // namespace cti
