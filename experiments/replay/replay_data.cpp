#include "experiments/replay/replay_data.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/model/geometry.hpp"
#include "core/model/scenario_io.hpp"
#include "core/model/version.hpp"
#include "experiments/figures/palette.hpp"
#include "experiments/records/simulation_events.hpp"
#include "experiments/records/simulation_hits.hpp"
#include "experiments/replay/track_codec.hpp"

namespace cti {

namespace {

constexpr double kPi = 3.14159265358979323846;

// A finite number, or null (JSON has no NaN).
nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

struct Quantiser {
  double ox, oy, q;
  int64_t x(double v) const { return std::llround((v - ox) / q); }
  int64_t y(double v) const { return std::llround((v - oy) / q); }
};

// A trajectory as a polyline: segment ends, and arcs in chords that stray at most `tolerance`
// from the arc (and turn at most 10 degrees each).
std::vector<int64_t> trajectory_polyline(const Trajectory& tr, const Quantiser& qz, double tolerance) {
  std::vector<int64_t> out;
  auto add = [&](const Vec2& p) {
    const int64_t x = qz.x(p.x()), y = qz.y(p.y());
    if (out.size() >= 2 && out[out.size() - 2] == x && out.back() == y) return;
    out.push_back(x);
    out.push_back(y);
  };
  for (const PathSegment& seg : tr.segments()) {
    add(segment_start(seg));
    if (const auto* arc = std::get_if<ArcSegment>(&seg)) {
      const double sagitta = std::min(1.0, tolerance / arc->radius);
      const double step = std::min(10.0 * kPi / 180.0, 2.0 * std::acos(1.0 - sagitta));
      const int n = std::max(1, static_cast<int>(std::ceil(std::abs(arc->sweep) / step)));
      const double len = segment_length(seg);
      for (int k = 1; k < n; ++k) add(segment_point(seg, len * k / n));
    }
    add(segment_end(seg));
  }
  return out;
}

// Per vehicle, the runs of consecutive control ticks it was sampled at, and the ticks at
// which the team was holding its last commands while a replan was computed.
struct SampledTracks {
  nlohmann::json runs = nlohmann::json::array();  // [vehicle, first tick, count]
  std::string bytes;
  nlohmann::json latency = nlohmann::json::array();  // [first tick, last tick]
  nlohmann::json off_tick = nlohmann::json::array();  // [vehicle, time, X, Y]
};

SampledTracks sampled_tracks(const SimulationResult& r, const Quantiser& qz) {
  const double dt = r.control_period;
  if (!(dt > 0.0)) throw std::invalid_argument("replay: the simulation has no control period");
  const size_t nv = r.scenario.vehicles.size();
  std::vector<std::vector<int64_t>> ticks(nv);
  std::vector<std::vector<int64_t>> xy(nv);
  int64_t latency_from = -1, last_latency_tick = -1, previous_tick = -1;
  SampledTracks out;
  for (const SimulationSample& s : r.samples) {
    if (s.vehicle < 0 || static_cast<size_t>(s.vehicle) >= nv) throw std::invalid_argument("replay: sample of no vehicle");
    // On a tick only when the time is the tick's to the bit (the simulator's k * dt, which the
    // page computes the same way); anything else, however close, is listed with its time.
    const int64_t tick = std::llround(s.time / dt);
    if (s.time != static_cast<double>(tick) * dt) {
      // Off the control ticks: the arrival sample, interpolated within its tick.
      out.off_tick.push_back({s.vehicle, s.time, qz.x(s.position.x()), qz.y(s.position.y())});
      continue;
    }
    ticks[s.vehicle].push_back(tick);
    xy[s.vehicle].push_back(qz.x(s.position.x()));
    xy[s.vehicle].push_back(qz.y(s.position.y()));
    if (tick != previous_tick) {  // the latency flag is the team's: read it once per tick
      if (s.in_latency && latency_from < 0) latency_from = tick;
      if (!s.in_latency && latency_from >= 0) {
        out.latency.push_back({latency_from, last_latency_tick});
        latency_from = -1;
      }
      if (s.in_latency) last_latency_tick = tick;
      previous_tick = tick;
    }
  }
  if (latency_from >= 0) out.latency.push_back({latency_from, last_latency_tick});
  for (size_t v = 0; v < nv; ++v) {
    const auto& t = ticks[v];
    for (size_t a = 0; a < t.size();) {
      size_t b = a + 1;
      while (b < t.size() && t[b] == t[b - 1] + 1) ++b;
      out.runs.push_back({v, t[a], b - a});
      append_track_run(std::vector<int64_t>(xy[v].begin() + 2 * a, xy[v].begin() + 2 * b), out.bytes);
      a = b;
    }
  }
  return out;
}

// [vehicle, time, x, y, threat] per hit, by time.
nlohmann::json hit_events(const SimulationResult& r) {
  nlohmann::json out = nlohmann::json::array();
  for (const SimulationHit& h : simulation_hits(r)) out.push_back({h.vehicle, h.time, h.position.x(), h.position.y(), h.threat});
  return out;
}

// A polyline in the track codec: [point count, base64 of its run].
nlohmann::json polyline_json(const std::vector<int64_t>& xy) {
  std::string bytes;
  append_track_run(xy, bytes);
  return {xy.size() / 2, base64_encode(bytes)};
}

}  // namespace

double replay_quantum(const Rect& field) {
  const double d = field.diagonal();
  if (!(d > 0.0) || !std::isfinite(d)) throw std::invalid_argument("replay: the field has no extent");
  return std::exp2(std::floor(std::log2(d * 1e-6)));
}

nlohmann::json replay_data(const SimulationResult& r, const nlohmann::json& extra) {
  const Scenario& s = r.scenario;
  const Quantiser qz{s.field.x_min, s.field.y_min, replay_quantum(s.field)};

  nlohmann::json vehicles = nlohmann::json::array();
  for (size_t i = 0; i < s.vehicles.size(); ++i) {
    const VehicleSpec& v = s.vehicles[i];
    nlohmann::json j = {{"id", v.id},
                        {"color", vehicle_color(i)},
                        {"start", {v.start.x(), v.start.y()}},
                        {"target", {v.target.x(), v.target.y()}},
                        {"capture_radius", s.capture_radius_of(v)},
                        {"sensor_range", v.sensor_range},
                        {"arrival_time", nullptr}};
    if (i < r.vehicles.size() && r.vehicles[i].arrival_time) j["arrival_time"] = *r.vehicles[i].arrival_time;
    vehicles.push_back(std::move(j));
  }

  // Threats as columns: 2,000 threats stay a few tens of kilobytes.
  std::vector<double> detected(s.threats.size(), std::numeric_limits<double>::quiet_NaN());
  std::vector<int> detected_by(s.threats.size(), -2);  // -2 never, -1 by schedule
  for (const DetectionEvent& d : r.detections)
    if (!std::isfinite(detected[d.threat])) {
      detected[d.threat] = d.time;
      detected_by[d.threat] = d.vehicle;
    }
  nlohmann::json th = {{"id", nlohmann::json::array()}, {"x", nlohmann::json::array()}, {"y", nlohmann::json::array()},
                       {"lethal_radius", nlohmann::json::array()},
                       {"popup", nlohmann::json::array()}, {"detected", nlohmann::json::array()},
                       {"detected_by", nlohmann::json::array()}};
  for (size_t j = 0; j < s.threats.size(); ++j) {
    const Threat& t = s.threats[j];
    th["id"].push_back(t.id);
    th["x"].push_back(t.position.x());
    th["y"].push_back(t.position.y());
    th["lethal_radius"].push_back(t.lethal_radius);
    th["popup"].push_back(t.detection != Detection::Known);
    th["detected"].push_back(finite_or_null(detected[j]));
    th["detected_by"].push_back(detected_by[j] == -2 ? nlohmann::json(nullptr) : nlohmann::json(detected_by[j]));
  }

  // Plans drawn as chords within 2e-5 of the field's diagonal of their arcs: a fiftieth of a
  // pixel on a 1000-pixel view of the field.
  const double chord_tolerance = 2e-5 * s.field.diagonal();
  nlohmann::json plans = nlohmann::json::array();
  for (const PlanInForce& p : r.plans) {
    nlohmann::json vs = nlohmann::json::array();
    for (const VehiclePlan& v : p.plan.vehicles) {
      if (v.trajectory.empty()) continue;
      vs.push_back({{"vehicle", v.vehicle},
                    {"speed", v.trajectory.speed()},
                    {"t0", v.trajectory.start_time()},
                    {"points", polyline_json(trajectory_polyline(v.trajectory, qz, chord_tolerance))}});
    }
    plans.push_back({{"applied_time", p.applied_time}, {"tot", p.plan.tot}, {"vehicles", std::move(vs)}});
  }

  nlohmann::json events = nlohmann::json::array();
  for (const SimulationEvent& e : simulation_events(r))
    events.push_back({{"time", e.time},
                      {"type", e.type},
                      {"vehicle", e.vehicle},
                      {"threats", e.threats},
                      {"planner_ms", finite_or_null(e.planner_ms)},
                      {"latency_s", finite_or_null(e.latency_s)},
                      {"detail", e.detail},
                      {"summary", e.summary}});

  SampledTracks tracks = sampled_tracks(r, qz);
  return {{"format", kReplayFormat},
          {"cti_version", cti_version()},
          {"source", extra},
          {"scenario", s.name},
          {"formulation", r.formulation},
          {"field", {s.field.x_min, s.field.y_min, s.field.x_max, s.field.y_max}},
          {"control_period", r.control_period},
          {"end_time", r.end_time},
          {"termination", to_string(r.termination)},
          {"final_planned_tot", r.final_planned_tot},
          {"tot_spread_s", finite_or_null(r.tot_spread)},
          {"hits", r.total_hits},
          {"palette", {{"known_threat", figure_palette().known_threat},
                       {"popup", figure_palette().popup},
                       {"popup_edge", figure_palette().popup_edge},
                       {"hit", figure_palette().hit},
                       {"failure", figure_palette().failure},
                       {"reference", figure_palette().reference}}},
          {"latency", {{"model", to_string(r.options.latency)}, {"latency_s", r.options.latency_s},
                       {"factor", r.options.latency_factor}}},
          {"speed_scale", r.options.speed_scale},
          {"seed", r.options.seed},
          {"quantum", qz.q},
          {"origin", {qz.ox, qz.oy}},
          {"vehicles", std::move(vehicles)},
          {"threats", std::move(th)},
          {"plans", std::move(plans)},
          {"events", std::move(events)},
          {"hits_at", hit_events(r)},
          {"latency_ticks", std::move(tracks.latency)},
          {"tracks", {{"runs", std::move(tracks.runs)},
                      {"data", base64_encode(tracks.bytes)},
                      {"off_tick", std::move(tracks.off_tick)}}}};
}

std::vector<ReplayTrackPoint> replay_track_points(const nlohmann::json& data) {
  try {
    const double q = data.at("quantum").get<double>();
    const double ox = data.at("origin").at(0).get<double>(), oy = data.at("origin").at(1).get<double>();
    const double dt = data.at("control_period").get<double>();
    const nlohmann::json& tracks = data.at("tracks");
    const std::string bytes = base64_decode(tracks.at("data").get<std::string>());
    std::vector<ReplayTrackPoint> out;
    size_t pos = 0;
    for (const nlohmann::json& run : tracks.at("runs")) {
      const int v = run.at(0).get<int>();
      const int64_t first = run.at(1).get<int64_t>();
      const size_t n = run.at(2).get<size_t>();
      const std::vector<int64_t> xy = decode_track_run(bytes, pos, n);
      for (size_t k = 0; k < n; ++k)
        out.push_back({v, static_cast<double>(first + static_cast<int64_t>(k)) * dt,
                       Vec2(ox + static_cast<double>(xy[2 * k]) * q, oy + static_cast<double>(xy[2 * k + 1]) * q)});
    }
    if (pos != bytes.size()) throw std::invalid_argument("replay: the track stream has bytes left over");
    for (const nlohmann::json& e : tracks.at("off_tick"))
      out.push_back({e.at(0).get<int>(), e.at(1).get<double>(),
                     Vec2(ox + e.at(2).get<double>() * q, oy + e.at(3).get<double>() * q)});
    return out;
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("replay: malformed document: ") + e.what());
  }
}

}  // namespace cti
