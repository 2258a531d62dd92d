#pragma once
// The immutable description of a mission: field, threats, vehicles, cost weights and
// planner options. Everything is SI (metres, seconds, radians); degree-valued config keys
// are converted when the file is read.
#include <optional>
#include <string>
#include <vector>

#include "core/model/formulation_setting.hpp"
#include "core/model/geometry.hpp"
#include "core/model/input_warning.hpp"

namespace cti {

// How a threat becomes known to the team.
enum class Detection {
  Known,      // known before the mission starts
  Scheduled,  // pop-up: becomes known at `detect_time`
  Sensor,     // pop-up: becomes known when a vehicle is within its sensor range
};

struct Threat {
  std::string id;
  Vec2 position = Vec2::Zero();
  double strength = 1.0;       // s_j in the exposure integrand s_j / d^4
  double lethal_radius = 0.0;  // entering it is a hit
  Detection detection = Detection::Known;
  double detect_time = 0.0;    // for Detection::Scheduled
};

struct VehicleSpec {
  std::string id;
  Vec2 start = Vec2::Zero();
  double start_heading = 0.0;  // rad, from +x counter-clockwise
  double v_min = 0.0;          // m/s
  double v_max = 0.0;          // m/s
  double psi_dot_max = 0.0;    // rad/s, heading-rate limit
  double sensor_range = 0.0;   // m, for Detection::Sensor pop-ups
  Vec2 target = Vec2::Zero();
  double capture_radius = 0.0;  // m; 0 means "pick a default from the field size"

  double v_mid() const { return 0.5 * (v_min + v_max); }
};

struct CostWeights {
  double w_L = 0.0;  // per metre of path
  double w_T = 1.0;  // per unit of time exposure
  double w_F = 0.0;  // speed-dependent fuel term, off by default
  std::optional<double> v_ref;  // reference speed; unset = middle of each vehicle's range

  double v_ref_for(const VehicleSpec& v) const { return v_ref ? *v_ref : v.v_mid(); }
};

enum class ExposureRule {
  ThreePoint,     // the paper's rule: samples at 1/6, 1/2, 5/6 of each edge
  GaussLegendre,  // adaptive Gauss-Legendre quadrature to a relative tolerance
};

struct ExposureOptions {
  ExposureRule rule = ExposureRule::ThreePoint;
  double distance_floor = 0.0;   // m; 0 means 1e-3 of the field diagonal
  double gl_rel_tol = 1e-10;     // for GaussLegendre
  // Far threats are left out of an exposure or intensity sum once what they can add is
  // certified below this share of it (nearest first through a bucket grid); 0 sums every one.
  double tail_tol = 1e-4;
};

// The corner transitions of a flown path: three arcs of the turn radius R that turn away by
// lambda, through the corner, and back (core/trajectory/fillet_corner.hpp), after the paper.
enum class CornerTransition {
  LengthMatched,    // lambda*: as long as the two leg pieces it cuts off (the flown path as long as the waypoint path)
  Inscribed,        // lambda = 0: the inscribed arc, the shortest and quickest
  ThroughWaypoint,  // lambda_w: the main arc passes through the waypoint, the longest
};
const char* to_string(CornerTransition t);  // "length_matched", "inscribed", "through_waypoint"

struct PlannerOptions {
  int k = 10;                    // candidate paths per vehicle
  int m = 3;                     // nearest graph vertices joined to each start and target
  ExposureOptions exposure;
  bool allow_extension = true;   // loiter loops when no common TOT exists
  // Plan even when a vehicle's only flown paths enter a known lethal radius (the plan and its
  // table flag them); otherwise that is a planning error.
  bool allow_lethal_crossing = false;
  // m: a flown path must stay this far outside every known lethal radius (room for tracking
  // error and measurement noise); 0 only forbids entering.
  double clearance_margin = 0.0;
  bool boundary_edges = true;    // join the clipped diagram's pieces along the field border
  // Road-graph edges through a lethal disc larger than their sites' (unequal lethal radii) are
  // replaced by detours around it where one is clear; false (the default): dropped, the
  // paper's graph.
  bool repair_edges = false;
  // Flown paths may leave the field (candidates, corner transitions, start turns); the plan
  // then notes it. By default the field is a constraint that every flown path honours.
  bool allow_leaving_field = false;
  // Each corner's transition. Where two corners crowd the leg between them, the corners that
  // do not fit shrink, down to the inscribed arc.
  CornerTransition transitions = CornerTransition::LengthMatched;
  // With length-matched transitions: crowded corners are fitted jointly with the corners
  // around them (fit_corner_lambdas) so that the flown path stays exactly as long as the
  // waypoint path where the legs allow it; off, each crowded corner shrinks on its own.
  bool joint_fit = true;
  // A vehicle none of whose candidates can be flown safely gets one from a curvature-bounded
  // search of the plane (core/trajectory/curvature_search.hpp); a refusal then says that
  // search found no path at its stated resolution.
  bool fallback_search = true;
  // Candidates are alternatives, not near-copies: a path is a candidate only if it shares at
  // most this share of its length with each better candidate (the k best such paths among the
  // 4k best). 1: the k best paths, as in the paper.
  double candidate_overlap = 1.0;
  // s of wall time planning may take; past it planning stops with TimeBudgetExceeded (exit 3).
  // 0: no budget.
  double time_budget_s = 0.0;
};

enum class LatencyModel {
  None,      // a new plan is applied at once
  Fixed,     // a new plan is applied `latency_s` seconds after the detection
  Measured,  // measured planner wall time times `latency_factor`
};

struct SimulationOptions {
  double control_rate_hz = 10.0;
  double time_limit = 0.0;          // s; 0 means 2x the first planned TOT
  double position_noise_std = 0.0;  // m, seeded Gaussian noise on the measured position
  unsigned seed = 1;
  LatencyModel latency = LatencyModel::None;
  double latency_s = 0.0;
  double latency_factor = 1.0;
  double speed_scale = 1.0;         // multiplies every vehicle's speed range (the paper's x3)
};

// The links the vehicles coordinate over (the decoupled formulation's agreement protocols use
// them; its default `ideal` exchange and the other formulations do not). The default is a
// perfect network: every vehicle hears every other at once.
enum class NetworkTopology {
  AllToAll,  // every pair of vehicles is linked
  Range,     // vehicles within `range` metres of each other when planning are linked
  Edges,     // the listed pairs only
};

struct NetworkOptions {
  NetworkTopology topology = NetworkTopology::AllToAll;
  double range = 0.0;  // m, for Range (read with any topology, used by Range only)
  std::vector<std::pair<std::string, std::string>> edges;  // vehicle ids, for Edges (undirected)
  double loss = 0.0;         // probability that a receiver loses a message, each independently
  double delay_s = 0.0;      // s from the end of a transmission to its arrival
  double delay_max_s = 0.0;  // > delay_s: each transmission's delay uniform in [delay_s, delay_max_s]
  double bandwidth = 0.0;    // bytes/s a vehicle transmits; 0: unlimited
  // With simulation.seed (set per Monte Carlo seed by an experiment) and the planning time.
  unsigned seed = 1;

  bool random_delay() const { return delay_max_s > delay_s; }
};

struct Scenario {
  std::string name;
  std::string description;
  std::string source_file;       // where it was read from, for messages
  // Valid values that are probably mistakes, as the file reader found them (none for a
  // scenario built in code); the commands print them, and --strict refuses them.
  std::vector<InputWarning> warnings;
  Rect field;
  std::vector<Threat> threats;
  std::vector<VehicleSpec> vehicles;
  CostWeights weights;
  PlannerOptions planner;
  SimulationOptions simulation;
  NetworkOptions network;
  // `formulation_options: {NAME: {OPTION: value}}`, as given (FormulationRegistry checks them).
  std::vector<FormulationSetting> formulation_options;

  // A vehicle's capture radius when its own is 0: 1% of the field's diagonal.
  double default_capture_radius() const { return 0.01 * field.diagonal(); }
  double capture_radius_of(const VehicleSpec& v) const {
    return v.capture_radius > 0.0 ? v.capture_radius : default_capture_radius();
  }
  // The distance floor in force (resolves the 0 = automatic default).
  double distance_floor() const {
    return planner.exposure.distance_floor > 0.0 ? planner.exposure.distance_floor
                                                 : 1e-3 * field.diagonal();
  }
  // Threats known before the mission starts.
  std::vector<Threat> known_threats() const;
  const VehicleSpec* find_vehicle(const std::string& id) const;
};

}  // namespace cti
