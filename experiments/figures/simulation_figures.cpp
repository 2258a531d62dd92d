#include "experiments/figures/simulation_figures.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/model/scenario_io.hpp"
#include "experiments/figures/figures.hpp"
#include "experiments/records/simulation_hits.hpp"

namespace cti {

namespace {

// Each vehicle's flown samples cut into runs of constant in_latency; consecutive runs share
// their boundary sample so that the drawn path has no holes.
struct FlownRun {
  bool latency = false;
  std::vector<Vec2> points;
};

std::vector<std::vector<FlownRun>> flown_runs(const SimulationResult& r) {
  std::vector<std::vector<FlownRun>> runs(r.scenario.vehicles.size());
  for (const SimulationSample& s : r.samples) {
    auto& v = runs[s.vehicle];
    if (v.empty() || v.back().latency != s.in_latency) {
      FlownRun next;
      next.latency = s.in_latency;
      if (!v.empty()) next.points.push_back(v.back().points.back());
      v.push_back(std::move(next));
    }
    v.back().points.push_back(s.position);
  }
  return runs;
}

}  // namespace

std::string simulation_map_figure(const SimulationResult& r) {
  const Scenario& s = r.scenario;
  SvgCanvas c = map_canvas(s);
  std::vector<bool> known(s.threats.size(), false);
  for (const DetectionEvent& d : r.detections) known[d.threat] = true;
  draw_threats(c, s, known);

  // Plans in force: thin, older ones fainter and dashed, the last one solid on top.
  const size_t np = r.plans.size();
  for (size_t p = 0; p < np; ++p) {
    const bool last = p + 1 == np;
    const double opacity = np == 1 ? 0.9 : 0.3 + 0.6 * static_cast<double>(p) / static_cast<double>(np - 1);
    for (const VehiclePlan& v : r.plans[p].plan.vehicles)
      c.polyline(v.waypoints, {vehicle_color(v.vehicle), 1.0, "none", opacity, last ? "" : "4 3"});
  }

  // Flown paths bold; the stretches flown blind during planning latency hollow (a white core
  // in a thin outline of the vehicle's colour), as the white gaps of the paper's Figure 10.
  const auto runs = flown_runs(r);
  for (size_t i = 0; i < runs.size(); ++i) {
    const std::string col = vehicle_color(i);
    for (const FlownRun& run : runs[i]) {
      if (!run.latency) {
        c.polyline(run.points, {col, 3.0, "none", 0.95});
      } else {
        c.polyline(run.points, {col, 4.6, "none", 0.95});
        c.polyline(run.points, {"#ffffff", 2.6});
      }
    }
  }

  // Detections: a ring at the detecting vehicle's position, a thin line to the pop-up.
  for (const DetectionEvent& d : r.detections) {
    const Threat& th = s.threats[d.threat];
    if (d.vehicle < 0) {
      c.text(th.position, fmt::format("  {} (t = {:.0f} s)", th.id, d.time), 9, "start", figure_palette().popup_edge);
      continue;
    }
    Vec2 at = th.position;
    for (const SimulationSample& smp : r.samples)
      if (smp.vehicle == d.vehicle && smp.time >= d.time) {
        at = smp.position;
        break;
      }
    c.line(at, th.position, {figure_palette().popup, 0.8, "none", 0.9, "2 2"});
    c.dot(at, 5.0, {figure_palette().popup, 1.5, "none"});
    c.text(at, fmt::format("  {} by {} at {:.0f} s", th.id, s.vehicles[d.vehicle].id, d.time), 9, "start",
           figure_palette().popup_edge);
  }
  draw_endpoints(c, s);
  for (const ArrivalEvent& a : r.arrivals) {
    for (auto it = r.samples.rbegin(); it != r.samples.rend(); ++it)
      if (it->vehicle == a.vehicle) {
        c.dot(it->position, 3.0, {"#222", 1.0, "#fff"});
        break;
      }
  }
  // Where vehicles entered lethal radii (the title counts them): an x on a white halo.
  for (const SimulationHit& h : simulation_hits(r)) {
    c.cross(h.position, 6.0, {"#ffffff", 4.0});
    c.cross(h.position, 6.0, {figure_palette().hit, 2.0});
  }
  const std::string spread =
      std::isfinite(r.tot_spread) ? fmt::format("TOT spread {:.2f} s", r.tot_spread) : std::string("not all arrived");
  c.text_px({36, 22},
            fmt::format("{}: {} closed loop, x{:g} speed, {} replans{}, {}, {} hits", s.name, r.formulation,
                        r.options.speed_scale, r.replans.size(),
                        r.replan_failures > 0 ? fmt::format(" ({} failed)", r.replan_failures) : std::string(),
                        spread, r.total_hits),
            13);
  return c.str();
}

std::string simulation_range_figure(const SimulationResult& r) {
  const Scenario& s = r.scenario;
  double rmax = 0.0;
  for (const SimulationSample& smp : r.samples) rmax = std::max(rmax, smp.range_to_target);
  if (!(rmax > 0.0)) rmax = 1.0;
  const double tmax = std::max(r.end_time, 1e-9);
  const double ytop = 1.08 * rmax;
  SvgCanvas c(820, 480, {0.0, 0.0, tmax, ytop}, 60.0);

  // Latency windows shaded (drawn first, under the axes' grid and the curves).
  for (const ReplanEvent& e : r.replans) {
    const double until = std::isfinite(e.applied_time) ? e.applied_time : tmax;
    if (until > e.requested_time)
      c.rect({e.requested_time, 0.0, std::min(until, tmax), ytop}, {"none", 0, "#888", 0.18});
  }
  c.axes("time (s)", "range to target (m)", 8);
  for (const ReplanEvent& e : r.replans) {
    const std::string& col = e.status == ReplanStatus::Ok ? figure_palette().reference : figure_palette().failure;
    c.line({e.requested_time, 0.0}, {e.requested_time, ytop}, {col, 1.0, "none", 0.9, "5 3"});
    std::string ids;
    for (int j : e.threats) ids += (ids.empty() ? "" : ",") + s.threats[j].id;
    c.text({e.requested_time, ytop}, fmt::format(" replan {}{}", ids, e.status == ReplanStatus::Ok ? "" : " (failed)"),
           10, "start", col);
  }
  if (std::isfinite(r.final_planned_tot) && r.final_planned_tot <= tmax)
    c.line({r.final_planned_tot, 0.0}, {r.final_planned_tot, ytop}, {figure_palette().reference, 1.2, "none", 1.0, "2 3"});

  std::vector<std::vector<Vec2>> curves(s.vehicles.size());
  for (const SimulationSample& smp : r.samples) curves[smp.vehicle].push_back({smp.time, smp.range_to_target});
  std::vector<std::pair<std::string, SvgStyle>> legend;
  for (size_t i = 0; i < curves.size(); ++i) {
    const SvgStyle st{vehicle_color(i), 1.8};
    c.polyline(curves[i], st);
    legend.push_back({"vehicle " + s.vehicles[i].id, st});
  }
  for (const ArrivalEvent& a : r.arrivals) c.dot({a.time, a.miss_distance}, 3.5, {"#222", 1.0, vehicle_color(a.vehicle)});
  legend.push_back({"replan requested", {figure_palette().reference, 1.0, "none", 0.9, "5 3"}});
  legend.push_back({"planning latency", {"#888", 8.0, "none", 0.35}});
  legend.push_back({"final planned TOT", {figure_palette().reference, 1.2, "none", 1.0, "2 3"}});
  c.legend(legend);
  std::string latency = to_string(r.options.latency);
  if (r.options.latency == LatencyModel::Fixed) latency += fmt::format(" {:g} s", r.options.latency_s);
  if (r.options.latency == LatencyModel::Measured) latency += fmt::format(" x{:g}", r.options.latency_factor);
  c.text_px({60, 20}, fmt::format("{}: range to target, x{:g} speed, latency {}", s.name, r.options.speed_scale, latency),
            14);
  return c.str();
}

}  // namespace cti
