#include "core/model/scenario_io.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <set>

#include "core/model/input_limits.hpp"
#include "core/model/scenario_warnings.hpp"
#include "core/model/yaml_fields.hpp"

namespace cti {

const char* to_string(ExposureRule r) {
  return r == ExposureRule::ThreePoint ? "three_point" : "gauss_legendre";
}
const char* to_string(Detection d) {
  switch (d) {
    case Detection::Known: return "known";
    case Detection::Scheduled: return "scheduled";
    case Detection::Sensor: return "sensor";
  }
  return "known";
}
const char* to_string(LatencyModel m) {
  switch (m) {
    case LatencyModel::None: return "none";
    case LatencyModel::Fixed: return "fixed";
    case LatencyModel::Measured: return "measured";
  }
  return "none";
}

const char* to_string(NetworkTopology t) {
  switch (t) {
    case NetworkTopology::AllToAll: return "all-to-all";
    case NetworkTopology::Range: return "range";
    case NetworkTopology::Edges: return "edges";
  }
  return "all-to-all";
}

namespace {

// Reads an angle given either in radians under `key` or in degrees under `key_deg`.
std::optional<double> angle(const YamlMap& m, const std::string& key) {
  const std::string deg = key + "_deg";
  const bool has_rad = m.has(key), has_deg = m.has(deg);
  if (has_rad && has_deg) m.fail(deg, fmt::format("give either '{}' (rad) or '{}', not both", key, deg));
  if (has_deg) return m.number(deg) * M_PI / 180.0;
  if (has_rad) return m.number(key);
  m.number_or(key, 0.0);  // mark both as known keys
  m.number_or(deg, 0.0);
  return std::nullopt;
}

void positive(const YamlMap& m, const std::string& key, double v) {
  if (!(v > 0.0)) m.fail(key, fmt::format("must be > 0, got {}", v));
}
void non_negative(const YamlMap& m, const std::string& key, double v) {
  if (v < 0.0) m.fail(key, fmt::format("must be >= 0, got {}", v));
}

Threat read_threat(const YamlMap& t, size_t index) {
  Threat th;
  th.id = t.string_or("id", fmt::format("T{}", index + 1));
  th.position = t.point("position");
  th.strength = t.number_or("strength", 1.0);
  positive(t, "strength", th.strength);
  th.lethal_radius = t.number_or("lethal_radius", 0.0);
  non_negative(t, "lethal_radius", th.lethal_radius);
  if (auto p = t.optional_map("popup")) {
    const std::string rule = p->string("detect");
    if (rule == "sensor") {
      th.detection = Detection::Sensor;
    } else if (rule == "scheduled") {
      th.detection = Detection::Scheduled;
      th.detect_time = p->number("time");
      non_negative(*p, "time", th.detect_time);
    } else {
      p->fail("detect", fmt::format("must be 'sensor' or 'scheduled', got '{}'", rule));
    }
    if (th.detection == Detection::Sensor && p->has("time"))
      p->fail("time", "only a 'scheduled' pop-up takes a time");
    p->reject_unknown_keys();
  }
  t.reject_unknown_keys();
  return th;
}

VehicleSpec read_vehicle(const YamlMap& v, size_t index) {
  VehicleSpec s;
  s.id = v.string_or("id", fmt::format("{}", index + 1));
  s.start = v.point("start");
  s.start_heading = angle(v, "heading").value_or(0.0);
  // Any finite heading means its angle in (-pi, pi]; one far out of that range (450 deg, or 1e300
  // deg) is wrapped here, once, so that every stage compares the same angle.
  if (std::abs(s.start_heading) > M_PI) s.start_heading = wrap_angle(s.start_heading);
  s.v_min = v.number("v_min");
  s.v_max = v.number("v_max");
  if (!(s.v_min > 0.0)) v.fail("v_min", fmt::format("must be > 0, got {}", s.v_min));
  if (s.v_min > s.v_max)
    v.fail("v_min", fmt::format("must not exceed v_max ({} > {})", s.v_min, s.v_max));
  const auto psi = angle(v, "psi_dot_max");
  if (!psi) v.fail("psi_dot_max", "missing required key (give psi_dot_max in rad/s or psi_dot_max_deg)");
  s.psi_dot_max = *psi;
  if (!(s.psi_dot_max > 0.0))
    v.fail(v.has("psi_dot_max_deg") ? "psi_dot_max_deg" : "psi_dot_max",
           fmt::format("heading-rate limit must be > 0, got {}", s.psi_dot_max));
  s.sensor_range = v.number_or("sensor_range", 0.0);
  non_negative(v, "sensor_range", s.sensor_range);
  s.target = v.point("target");
  s.capture_radius = v.number_or("capture_radius", 0.0);
  non_negative(v, "capture_radius", s.capture_radius);
  v.reject_unknown_keys();
  return s;
}

// `formulation_options: {NAME: {OPTION: scalar}}` as text with its line; which names and
// values are allowed is the planning layer's business.
std::vector<FormulationSetting> read_formulation_options(const YamlMap& root) {
  const YamlNode section = root.raw("formulation_options");
  const int section_line = root.line_of("formulation_options");
  std::vector<FormulationSetting> out;
  if (section.IsNull()) return out;
  if (!section.IsMap())
    throw InputError(root.file(), section_line, "formulation_options",
                     "expected a mapping of formulation names to {option: value} mappings");
  for (const auto& f : section) {
    const std::string name = f.first.Scalar();
    const std::string key = "formulation_options." + name;
    if (!f.second.IsMap())
      throw InputError(root.file(), f.first.line(), key,
                       "expected a mapping of option names to values");
    for (const auto& o : f.second) {
      const std::string option = o.first.Scalar();
      if (!o.second.IsScalar())
        throw InputError(root.file(), o.first.line(), key + "." + option,
                         "expected a single value (a number, true/false or a name)");
      out.push_back({name, option, o.second.Scalar(), root.file(), o.first.line()});
    }
  }
  return out;
}

}  // namespace

Scenario scenario_from_yaml(const YamlNode& root_node, const std::string& file) {
  const YamlMap root(root_node, file, "");
  Scenario s;
  s.source_file = file;
  s.name = root.string_or("name", "");
  s.description = root.string_or("description", "");

  const YamlMap f = root.map("field");
  s.field = {f.number("x_min"), f.number("y_min"), f.number("x_max"), f.number("y_max")};
  if (!(s.field.x_max > s.field.x_min)) f.fail("x_max", "must be greater than x_min");
  if (!(s.field.y_max > s.field.y_min)) f.fail("y_max", "must be greater than y_min");
  f.reject_unknown_keys();

  if (auto w = root.optional_map("weights")) {
    s.weights.w_L = w->number_or("w_L", s.weights.w_L);
    s.weights.w_T = w->number_or("w_T", s.weights.w_T);
    s.weights.w_F = w->number_or("w_F", s.weights.w_F);
    non_negative(*w, "w_L", s.weights.w_L);
    non_negative(*w, "w_T", s.weights.w_T);
    non_negative(*w, "w_F", s.weights.w_F);
    if (s.weights.w_L + s.weights.w_T + s.weights.w_F <= 0.0)
      w->fail("w_T", "at least one of w_L, w_T, w_F must be positive");
    // Weights for lengths measured in length_scale: a path of length L costs w_L L / l, and
    // exposure, an integral of 1/d^4 along the path (a length^-3), w_T E l^3. So the same
    // weights make the same trade-off in any field whose geometry is this one scaled by l
    // (a 5 m lab at l = 1 m, its 63 km twin at l = 12,600 m). Stored as the SI weights.
    if (const auto l = w->optional_number("length_scale")) {
      positive(*w, "length_scale", *l);
      s.weights.w_L /= *l;
      s.weights.w_F /= *l;
      s.weights.w_T *= *l * *l * *l;
      for (const auto& [name, v] : {std::pair<const char*, double>{"w_L", s.weights.w_L}, {"w_T", s.weights.w_T},
                                    {"w_F", s.weights.w_F}})
        if (!(v <= limits::kMaxWeight))
          w->fail("length_scale", fmt::format("{:g} m makes {} {:g}, more than {:g}", *l, name, v, limits::kMaxWeight));
      if (!(s.weights.w_L + s.weights.w_T + s.weights.w_F > 0.0))
        w->fail("length_scale", fmt::format("{:g} m makes every weight 0", *l));
    }
    s.weights.v_ref = w->optional_number("v_ref");
    if (s.weights.v_ref) positive(*w, "v_ref", *s.weights.v_ref);
    w->reject_unknown_keys();
  }

  if (auto p = root.optional_map("planner")) {
    s.planner.k = p->integer_or("k", s.planner.k);
    if (s.planner.k < 1) p->fail("k", fmt::format("must be >= 1, got {}", s.planner.k));
    s.planner.m = p->integer_or("m", s.planner.m);
    if (s.planner.m < 1) p->fail("m", fmt::format("must be >= 1, got {}", s.planner.m));
    const std::string rule = p->string_or("exposure", "three_point");
    if (rule == "three_point") s.planner.exposure.rule = ExposureRule::ThreePoint;
    else if (rule == "gauss_legendre") s.planner.exposure.rule = ExposureRule::GaussLegendre;
    else p->fail("exposure", fmt::format("must be 'three_point' or 'gauss_legendre', got '{}'", rule));
    s.planner.exposure.distance_floor = p->number_or("distance_floor", 0.0);
    non_negative(*p, "distance_floor", s.planner.exposure.distance_floor);
    s.planner.exposure.gl_rel_tol = p->number_or("gl_rel_tol", s.planner.exposure.gl_rel_tol);
    positive(*p, "gl_rel_tol", s.planner.exposure.gl_rel_tol);
    s.planner.exposure.tail_tol = p->number_or("tail_tolerance", s.planner.exposure.tail_tol);
    if (!(s.planner.exposure.tail_tol >= 0.0 && s.planner.exposure.tail_tol < 1.0))
      p->fail("tail_tolerance", fmt::format("must be in [0, 1), got {}", s.planner.exposure.tail_tol));
    s.planner.allow_extension = p->boolean_or("allow_extension", s.planner.allow_extension);
    s.planner.allow_lethal_crossing = p->boolean_or("allow_lethal_crossing", s.planner.allow_lethal_crossing);
    s.planner.clearance_margin = p->number_or("clearance_margin", s.planner.clearance_margin);
    non_negative(*p, "clearance_margin", s.planner.clearance_margin);
    s.planner.boundary_edges = p->boolean_or("boundary_edges", s.planner.boundary_edges);
    s.planner.repair_edges = p->boolean_or("repair_edges", s.planner.repair_edges);
    s.planner.allow_leaving_field = p->boolean_or("allow_leaving_field", s.planner.allow_leaving_field);
    s.planner.fallback_search = p->boolean_or("fallback_search", s.planner.fallback_search);
    s.planner.joint_fit = p->boolean_or("joint_fit", s.planner.joint_fit);
    const std::string transitions = p->string_or("transitions", to_string(s.planner.transitions));
    if (transitions == "length_matched") s.planner.transitions = CornerTransition::LengthMatched;
    else if (transitions == "inscribed") s.planner.transitions = CornerTransition::Inscribed;
    else if (transitions == "through_waypoint") s.planner.transitions = CornerTransition::ThroughWaypoint;
    else p->fail("transitions", fmt::format("must be 'length_matched', 'inscribed' or 'through_waypoint', got '{}'", transitions));
    s.planner.candidate_overlap = p->number_or("candidate_overlap", s.planner.candidate_overlap);
    if (!(s.planner.candidate_overlap > 0.0 && s.planner.candidate_overlap <= 1.0))
      p->fail("candidate_overlap", fmt::format("must be in (0, 1] (a share of a path's length), got {}",
                                               s.planner.candidate_overlap));
    s.planner.time_budget_s = p->number_or("time_budget_s", s.planner.time_budget_s);
    non_negative(*p, "time_budget_s", s.planner.time_budget_s);
    p->reject_unknown_keys();
  }

  if (auto m = root.optional_map("simulation")) {
    SimulationOptions& o = s.simulation;
    o.control_rate_hz = m->number_or("control_rate_hz", o.control_rate_hz);
    positive(*m, "control_rate_hz", o.control_rate_hz);
    o.time_limit = m->number_or("time_limit", o.time_limit);
    non_negative(*m, "time_limit", o.time_limit);
    o.position_noise_std = m->number_or("position_noise_std", o.position_noise_std);
    non_negative(*m, "position_noise_std", o.position_noise_std);
    const int seed = m->integer_or("seed", static_cast<int>(o.seed));
    if (seed < 0) m->fail("seed", "must be >= 0");
    o.seed = static_cast<unsigned>(seed);
    const std::string lat = m->string_or("latency", "none");
    if (lat == "none") o.latency = LatencyModel::None;
    else if (lat == "fixed") o.latency = LatencyModel::Fixed;
    else if (lat == "measured") o.latency = LatencyModel::Measured;
    else m->fail("latency", fmt::format("must be 'none', 'fixed' or 'measured', got '{}'", lat));
    o.latency_s = m->number_or("latency_s", o.latency_s);
    non_negative(*m, "latency_s", o.latency_s);
    o.latency_factor = m->number_or("latency_factor", o.latency_factor);
    non_negative(*m, "latency_factor", o.latency_factor);
    o.speed_scale = m->number_or("speed_scale", o.speed_scale);
    positive(*m, "speed_scale", o.speed_scale);
    m->reject_unknown_keys();
  }

  if (auto m = root.optional_map("network")) {
    NetworkOptions& o = s.network;
    const std::string topo = m->string_or("topology", to_string(o.topology));
    if (topo == "all-to-all") o.topology = NetworkTopology::AllToAll;
    else if (topo == "range") o.topology = NetworkTopology::Range;
    else if (topo == "edges") o.topology = NetworkTopology::Edges;
    else m->fail("topology", fmt::format("must be 'all-to-all', 'range' or 'edges', got '{}'", topo));
    o.range = m->number_or("range", o.range);
    if (o.topology == NetworkTopology::Range) {
      if (!m->has("range")) m->fail("topology", "a range topology needs 'range' (m): how far apart two linked vehicles may be");
    }
    // Read with any topology, so that an experiment can sweep the topology with one range.
    if (m->has("range")) positive(*m, "range", o.range);
    if (m->has("edges")) {
      if (o.topology != NetworkTopology::Edges)
        m->fail("edges", fmt::format("is only read with topology: edges (the topology is '{}')", topo));
      const YamlNode e = m->raw("edges");
      if (!e.IsSequence()) m->fail("edges", "expected a list of vehicle id pairs, [[A, B], [B, C]]");
      for (size_t i = 0; i < e.size(); ++i) {
        if (!e[i].IsSequence() || e[i].size() != 2 || !e[i][0].IsScalar() || !e[i][1].IsScalar())
          m->fail("edges", fmt::format("entry {} is not a pair of vehicle ids [A, B]", i));
        o.edges.emplace_back(e[i][0].Scalar(), e[i][1].Scalar());
      }
    } else if (o.topology == NetworkTopology::Edges) {
      m->fail("topology", "an edges topology needs 'edges': the linked pairs of vehicle ids, [[A, B], [B, C]]");
    }
    o.loss = m->number_or("loss", o.loss);
    if (!(o.loss >= 0.0 && o.loss < 1.0))
      m->fail("loss", fmt::format("is a probability per message and receiver, in [0, 1), got {}", o.loss));
    o.delay_s = m->number_or("delay_s", o.delay_s);
    non_negative(*m, "delay_s", o.delay_s);
    o.delay_max_s = m->number_or("delay_max_s", o.delay_s);
    if (o.delay_max_s < o.delay_s)
      m->fail("delay_max_s", fmt::format("must be >= delay_s ({} < {})", o.delay_max_s, o.delay_s));
    o.bandwidth = m->number_or("bandwidth_bytes_per_s", o.bandwidth);
    non_negative(*m, "bandwidth_bytes_per_s", o.bandwidth);
    const int seed = m->integer_or("seed", static_cast<int>(o.seed));
    if (seed < 0) m->fail("seed", "must be >= 0");
    o.seed = static_cast<unsigned>(seed);
    m->reject_unknown_keys();
  }

  if (root.has("formulation_options")) s.formulation_options = read_formulation_options(root);

  root.for_each_map("threats", /*allow_missing=*/true,
                     [&](const YamlMap& t, size_t i) { s.threats.push_back(read_threat(t, i)); });
  const auto vehicles = root.sequence_of_maps("vehicles");
  if (vehicles.empty()) root.fail("vehicles", "at least one vehicle is required");
  for (size_t i = 0; i < vehicles.size(); ++i) s.vehicles.push_back(read_vehicle(vehicles[i], i));
  root.reject_unknown_keys();

  // Semantic checks, reported at the line of the offending entry.
  try {
    validate_scenario(s);
  } catch (const InputError& e) {
    throw InputError(file, line_of_key_path(root_node, e.key(), e.line()), e.key(), e.problem());
  }
  s.warnings = probable_mistakes(s, root_node);
  return s;
}

std::string scenario_file_label(const Scenario& s) {
  return s.source_file.empty() ? std::string("<scenario>") : s.source_file;
}

void validate_scenario(const Scenario& s) {
  namespace L = limits;
  const std::string file = scenario_file_label(s);
  auto fail = [&](const std::string& key, const std::string& problem) {
    throw InputError(file, 0, key, problem);
  };
  const Rect& fr = s.field;
  for (const auto& [name, v] : {std::pair<const char*, double>{"x_min", fr.x_min}, {"y_min", fr.y_min},
                                {"x_max", fr.x_max}, {"y_max", fr.y_max}})
    if (!std::isfinite(v)) fail(std::string("field.") + name, "must be finite");
  if (!(fr.x_max > fr.x_min) || !(fr.y_max > fr.y_min)) fail("field", "the field rectangle is empty");
  for (const auto& [name, side] : {std::pair<const char*, double>{"x_max", fr.width()}, {"y_max", fr.height()}}) {
    if (!(side >= L::kMinFieldSide && side <= L::kMaxFieldSide))
      fail(std::string("field.") + name,
           fmt::format("the field is {:g} m {}; cti plans fields from {:g} m to {:g} m across", side,
                       name[0] == 'x' ? "wide" : "high", L::kMinFieldSide, L::kMaxFieldSide));
  }
  const double D = fr.diagonal();
  // Far from the origin, coordinates keep too few digits for the field's own scale.
  const double offset = std::max({std::abs(fr.x_min), std::abs(fr.x_max), std::abs(fr.y_min), std::abs(fr.y_max)});
  if (offset > 1e6 * D)
    fail("field", fmt::format("the field lies {:g} m from the origin, more than 10^6 times its diagonal ({:g} m): "
                              "shift the coordinates so that the field is near (0, 0)",
                              offset, D));
  const double reach = L::kMaxReachDiagonals * D;
  auto within_reach = [&](const std::string& key, double v, const char* what) {
    if (v > reach)
      fail(key, fmt::format("{} {:g} m is more than {:g} field diagonals ({:g} m)", what, v, L::kMaxReachDiagonals, reach));
  };
  if (s.vehicles.empty()) fail("vehicles", "at least one vehicle is required");
  if (static_cast<double>(s.vehicles.size()) > L::kMaxVehicles)
    fail("vehicles", fmt::format("{} vehicles; cti plans at most {:g}", s.vehicles.size(), L::kMaxVehicles));
  for (const auto& [name, w] : {std::pair<const char*, double>{"w_L", s.weights.w_L}, {"w_T", s.weights.w_T},
                                {"w_F", s.weights.w_F}})
    if (!(w >= 0.0 && w <= L::kMaxWeight))
      fail(std::string("weights.") + name, fmt::format("must be in [0, {:g}], got {:g}", L::kMaxWeight, w));
  if (s.planner.k > L::kMaxK)
    fail("planner.k", fmt::format("{} candidate paths per vehicle; at most {} (the k-best search and the "
                                  "coordination functions grow with k)", s.planner.k, L::kMaxK));
  if (s.planner.m > L::kMaxM) fail("planner.m", fmt::format("must be at most {}, got {}", L::kMaxM, s.planner.m));
  if (!(s.planner.exposure.gl_rel_tol >= L::kMinGlRelTol))
    fail("planner.gl_rel_tol", fmt::format("must be at least {:g} (double precision cannot resolve less), got {:g}",
                                           L::kMinGlRelTol, s.planner.exposure.gl_rel_tol));
  within_reach("planner.distance_floor", s.planner.exposure.distance_floor, "the distance floor");
  within_reach("planner.clearance_margin", s.planner.clearance_margin, "the clearance margin");
  if (!(s.planner.time_budget_s >= 0.0 && s.planner.time_budget_s <= L::kMaxTimeBudget))
    fail("planner.time_budget_s", fmt::format("must be in [0, {:g}] s (0: no budget), got {:g}", L::kMaxTimeBudget,
                                              s.planner.time_budget_s));
  std::set<std::string> ids;
  for (size_t i = 0; i < s.threats.size(); ++i) {
    const Threat& t = s.threats[i];
    const std::string key = fmt::format("threats[{}]", i);
    if (!t.position.allFinite()) fail(key + ".position", "must be finite");
    const double outside = std::hypot(std::max({fr.x_min - t.position.x(), 0.0, t.position.x() - fr.x_max}),
                                      std::max({fr.y_min - t.position.y(), 0.0, t.position.y() - fr.y_max}));
    if (outside > reach)
      fail(key + ".position", fmt::format("({:g}, {:g}) is {:g} m outside the field, more than {:g} field diagonals",
                                          t.position.x(), t.position.y(), outside, L::kMaxReachDiagonals));
    if (t.strength > L::kMaxStrength)
      fail(key + ".strength", fmt::format("must be at most {:g}, got {:g}", L::kMaxStrength, t.strength));
    within_reach(key + ".lethal_radius", t.lethal_radius, "the lethal radius");
    if (!ids.insert(t.id).second) fail(key + ".id", fmt::format("duplicate threat id '{}'", t.id));
    if (!(t.strength > 0.0) || !std::isfinite(t.strength)) fail(key + ".strength", "must be > 0");
    if (!(t.lethal_radius >= 0.0) || !std::isfinite(t.lethal_radius))
      fail(key + ".lethal_radius", "must be >= 0");
  }
  ids.clear();
  for (size_t i = 0; i < s.vehicles.size(); ++i) {
    const VehicleSpec& v = s.vehicles[i];
    const std::string key = fmt::format("vehicles[{}]", i);
    if (!ids.insert(v.id).second) fail(key + ".id", fmt::format("duplicate vehicle id '{}'", v.id));
    if (!(v.v_min > 0.0) || !std::isfinite(v.v_min))
      fail(key + ".v_min", fmt::format("must be > 0, got {}", v.v_min));
    if (!(v.v_max >= v.v_min) || !std::isfinite(v.v_max))
      fail(key + ".v_min", fmt::format("must not exceed v_max ({} > {})", v.v_min, v.v_max));
    if (!(v.psi_dot_max > 0.0) || !std::isfinite(v.psi_dot_max))
      fail(key + ".psi_dot_max", "heading-rate limit must be > 0");
    for (const auto& [name, speed] : {std::pair<const char*, double>{"v_min", v.v_min}, {"v_max", v.v_max}})
      if (!(speed >= L::kMinSpeed && speed <= L::kMaxSpeed))
        fail(key + "." + name, fmt::format("{:g} m/s is outside the speeds cti plans for, [{:g}, {:g}] m/s", speed,
                                           L::kMinSpeed, L::kMaxSpeed));
    const double r_min = v.v_min / v.psi_dot_max, r_max = v.v_max / v.psi_dot_max;
    if (!(r_max <= L::kMaxTurnRadiusDiagonals * D))
      fail(key + ".psi_dot_max",
           fmt::format("the turn radius v_max / psi_dot_max = {:g} m is more than {:g} field diagonals", r_max,
                       L::kMaxTurnRadiusDiagonals));
    if (!(r_min >= L::kMinTurnRadiusDiagonals * D))
      fail(key + ".psi_dot_max",
           fmt::format("the turn radius v_min / psi_dot_max = {:g} m is less than {:g} field diagonals", r_min,
                       L::kMinTurnRadiusDiagonals));
    within_reach(key + ".sensor_range", v.sensor_range, "the sensor range");
    within_reach(key + ".capture_radius", v.capture_radius, "the capture radius");
    if (!std::isfinite(v.start_heading)) fail(key + ".heading", "must be finite");
    for (const auto& [name, p] : {std::pair<std::string, Vec2>{"start", v.start}, {"target", v.target}}) {
      if (!p.allFinite()) fail(key + "." + name, "must be finite");
      if (!s.field.contains(p))
        fail(key + "." + name,
             fmt::format("({:g}, {:g}) is outside the field [{:g}, {:g}] x [{:g}, {:g}]", p.x(),
                         p.y(), s.field.x_min, s.field.x_max, s.field.y_min, s.field.y_max));
      for (const Threat& t : s.threats) {
        const double d = (p - t.position).norm();
        if (t.lethal_radius > 0.0 && d <= t.lethal_radius)
          fail(key + "." + name,
               fmt::format("({:g}, {:g}) is inside the lethal radius of threat '{}' ({:g} m from it, "
                           "radius {:g} m)",
                           p.x(), p.y(), t.id, d, t.lethal_radius));
      }
    }
    if ((v.start - v.target).norm() == 0.0) fail(key + ".target", "target coincides with start");
    if (v.capture_radius > 0.0 && v.capture_radius < 1e-4 * D)
      fail(key + ".capture_radius",
           fmt::format("{:g} m is less than 1e-4 field diagonals ({:g} m): no flight tracks its target that closely",
                       v.capture_radius, 1e-4 * D));
    if ((v.start - v.target).norm() <= s.capture_radius_of(v))
      fail(key + ".target",
           fmt::format("({:g}, {:g}) is {:g} m from the start, within the capture radius ({:g} m{}): the vehicle "
                       "would arrive as it sets off",
                       v.target.x(), v.target.y(), (v.start - v.target).norm(), s.capture_radius_of(v),
                       v.capture_radius > 0.0 ? "" : ", 1% of the field's diagonal by default"));
  }
  if (s.weights.v_ref && !(*s.weights.v_ref >= L::kMinSpeed && *s.weights.v_ref <= L::kMaxSpeed))
    fail("weights.v_ref", fmt::format("{:g} m/s is outside the speeds cti plans for, [{:g}, {:g}] m/s", *s.weights.v_ref,
                                      L::kMinSpeed, L::kMaxSpeed));
  within_reach("simulation.position_noise_std", s.simulation.position_noise_std, "the position noise");
  for (size_t i = 0; i < s.network.edges.size(); ++i) {
    const auto& [a, b] = s.network.edges[i];
    for (const std::string& id : {a, b})
      if (!s.find_vehicle(id))
        fail(fmt::format("network.edges[{}]", i), fmt::format("'{}' is not a vehicle of the scenario", id));
    if (a == b) fail(fmt::format("network.edges[{}]", i), fmt::format("links vehicle '{}' to itself", a));
  }
  if (s.planner.k < 1) fail("planner.k", "must be >= 1");
  if (s.planner.m < 1) fail("planner.m", "must be >= 1");
}

}  // namespace cti

namespace cti {

Scenario load_scenario(const std::string& file) { return scenario_from_yaml(parse_yaml_file(file), file); }

Scenario load_scenario_from_string(const std::string& text, const std::string& name) {
  return scenario_from_yaml(parse_yaml_text(text, name), name);
}

}  // namespace cti
