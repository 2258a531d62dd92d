#include "experiments/figures/figures.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace cti {

SvgCanvas map_canvas(const Scenario& s, double size_px) {
  const double aspect = s.field.height() / s.field.width();
  SvgCanvas c(size_px, size_px * aspect, s.field, 30.0);
  c.rect(s.field, {"#444", 1.0, "#fcfcfc"});
  return c;
}

void draw_threats(SvgCanvas& c, const Scenario& s, const std::vector<bool>& popup_known) {
  for (size_t j = 0; j < s.threats.size(); ++j) {
    const Threat& t = s.threats[j];
    const bool popup = t.detection != Detection::Known;
    const bool known = !popup || (j < popup_known.size() && popup_known[j]);
    const std::string& col = popup ? figure_palette().popup : figure_palette().known_threat;
    if (t.lethal_radius > 0)
      c.circle(t.position, t.lethal_radius, {col, 1.0, col, known ? 0.25 : 0.12, popup && !known ? "3 2" : ""});
    c.dot(t.position, 3.0, {"none", 1.0, col});
    if (s.threats.size() <= 60) c.text(t.position + Vec2(0, 0), "  " + t.id, 9, "start", col);
  }
}

void draw_endpoints(SvgCanvas& c, const Scenario& s) {
  for (size_t i = 0; i < s.vehicles.size(); ++i) {
    const VehicleSpec& v = s.vehicles[i];
    const std::string& col = vehicle_color(i);
    c.square(v.start, 4.5, {"#222", 1.0, col});
    c.star(v.target, 8.0, {"#222", 0.8, col});
    if (s.vehicles.size() <= 30) c.text(v.start, "  " + v.id, 12, "start", col);
  }
}

std::vector<Vec2> sample_trajectory(const Trajectory& t, int px_per_sample, double scale) {
  std::vector<Vec2> pts;
  if (t.empty()) return pts;
  const double ds = std::max(px_per_sample / scale, t.length() / 4000.0);
  for (double s = 0.0; s < t.length(); s += ds) pts.push_back(t.at_arc_length(s).position);
  pts.push_back(t.at_arc_length(t.length()).position);
  return pts;
}

std::string plan_map_figure(const Scenario& s, const TeamPlan& plan) {
  SvgCanvas c = map_canvas(s);
  if (plan.graph) {
    const RoadGraph& g = *plan.graph;
    for (const RoadGraphEdge& e : g.edges()) {
      if (e.edge.direct) continue;
      c.line(g.vertex(e.u).position, g.vertex(e.v).position, {"#b0b0b0", 0.6});
    }
  }
  draw_threats(c, s);
  for (size_t i = 0; i < plan.candidates.size(); ++i)
    for (const CandidatePath& p : plan.candidates[i])
      c.polyline(p.waypoints, {vehicle_color(i), 1.0, "none", 0.22});
  for (const VehiclePlan& v : plan.vehicles) {
    c.polyline(v.waypoints, {vehicle_color(v.vehicle), 1.0, "none", 0.9, "5 3"});
    c.polyline(sample_trajectory(v.trajectory, 2, c.scale()), {vehicle_color(v.vehicle), 2.2});
  }
  draw_endpoints(c, s);
  c.text_px({36, 22}, fmt::format("{}: {} plan, TOT {:.1f} s, team cost {:.5g}", s.name, plan.formulation,
                                  plan.tot, plan.team_cost), 13);
  return c.str();
}

std::string coordination_figure(const Scenario& s, const TeamPlan& plan) {
  const auto& fs = plan.coordination;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const CoordinationFunction& f : fs)
    for (const CoordinationPiece& p : f.pieces()) {
      lo = std::min(lo, p.tot_min);
      if (std::isfinite(p.tot_max)) hi = std::max(hi, p.tot_max);
    }
  if (!std::isfinite(lo) || !(hi > lo)) hi = lo + 1.0;
  if (!std::isfinite(lo)) lo = 0.0, hi = 1.0;
  const double pad = 0.04 * (hi - lo);
  lo -= pad, hi += pad;
  const int n = 600;
  std::vector<std::vector<Vec2>> curves(fs.size());
  std::vector<Vec2> sum_curve;
  double ymin = std::numeric_limits<double>::infinity(), ymax = -ymin;
  std::vector<std::vector<Vec2>> sum_runs(1);
  for (int k = 0; k <= n; ++k) {
    const double th = lo + (hi - lo) * k / n;
    double total = 0.0;
    for (size_t i = 0; i < fs.size(); ++i) {
      const double v = fs[i](th);
      total += v;
      if (std::isfinite(v)) {
        curves[i].push_back({th, v});
        ymin = std::min(ymin, v), ymax = std::max(ymax, v);
      } else {
        curves[i].push_back({th, std::numeric_limits<double>::quiet_NaN()});
      }
    }
    if (std::isfinite(total)) {
      sum_runs.back().push_back({th, total});
      ymin = std::min(ymin, total), ymax = std::max(ymax, total);
    } else if (!sum_runs.back().empty()) {
      sum_runs.emplace_back();
    }
  }
  if (!std::isfinite(ymin)) ymin = 0, ymax = 1;
  if (!(ymax > ymin)) ymax = ymin + 1;
  const double ypad = 0.06 * (ymax - ymin);
  SvgCanvas c(820, 520, {lo, ymin - ypad, hi, ymax + ypad}, 60.0);
  // Team-feasible set shaded.
  for (const Interval& iv : plan.feasible_tot)
    c.rect({std::max(iv.lo, lo), ymin - ypad, std::min(iv.hi, hi), ymax + ypad}, {"none", 0, figure_palette().reference, 0.08});
  c.axes("time over target theta (s)", "cost", 8);
  std::vector<std::pair<std::string, SvgStyle>> legend;
  for (size_t i = 0; i < curves.size(); ++i) {
    // Split each curve where it is infinite (outside the vehicle's feasible set).
    std::vector<Vec2> run;
    const SvgStyle st{vehicle_color(i), 1.6};
    for (const Vec2& p : curves[i]) {
      if (std::isfinite(p.y())) run.push_back(p);
      else if (!run.empty()) c.polyline(run, st), run.clear();
    }
    c.polyline(run, st);
    legend.push_back({"phi_" + (i < s.vehicles.size() ? s.vehicles[i].id : std::to_string(i)), st});
  }
  const SvgStyle sum_style{"#111", 2.4};
  for (const auto& r : sum_runs) c.polyline(r, sum_style);
  legend.push_back({"sum of phi_i", sum_style});
  if (std::isfinite(plan.tot)) {
    c.line({plan.tot, ymin - ypad}, {plan.tot, ymax + ypad}, {figure_palette().reference, 1.4, "none", 1.0, "6 4"});
    c.text({plan.tot, ymax + ypad}, fmt::format(" theta* = {:.2f} s", plan.tot), 12, "start", figure_palette().reference);
    legend.push_back({"theta*", {figure_palette().reference, 1.4, "none", 1.0, "6 4"}});
  }
  c.legend(legend);
  c.text_px({60, 20}, fmt::format("{}: coordination functions", s.name), 14);
  return c.str();
}

}  // namespace cti
