#pragma once
// The closed-loop mission: every vehicle flies its plan with a tracking controller at the
// control rate; pop-up threats are detected on schedule or by a vehicle's sensor, which
// triggers a team replan from the vehicles' current states; a latency model holds the
// vehicles on their last commands while the planner works (as in the MAGICC Lab runs, where
// "the robots continue to move according to the last motor commands they received").
//
// Timeline of one control tick at t_k = k / rate:
//   1. measure: the controller's (and planner's) position = true position + optional noise;
//   2. a pending replan whose apply time has come replaces the plan in force; a detection
//      that arrived while it was being computed starts the next replan at once (from the
//      states at this tick, with every threat detected so far);
//   3. detect pop-ups at the true positions; a detection with the planner idle starts a
//      replan now (all detections of one tick share it); with the planner busy it is queued;
//      With an agreement protocol the plan takes over after the latency and the network time
//      the vehicles took to agree; a vehicle that had not agreed by the round limit keeps
//      flying its previous plan;
//   4. command: while a replan is pending every vehicle holds its last command, otherwise the
//      tracking controller follows the plan in force;
//   5. record the samples, stop at the time limit, then integrate each vehicle over the
//      period (exact arc) and score the flown chord: time exposure, threat distances, hits,
//      arrival.
// A replan is computed from the states at the tick it is requested, so a plan applied after
// a latency is stale by that latency: the vehicles have flown on blind meanwhile, which is
// what degrades the mission at speed. Detections during a latency share one further replan.
// Arrival ("time over target") is the closest approach to the target once the vehicle is
// within its capture radius, interpolated within the tick; an arrived vehicle stops (no
// more samples, exposure or detections). Hits and exposure count every threat that exists,
// known, detected or not.
// No file I/O and no printing: the result carries everything the reports and figures need.
#include <optional>
#include <string>
#include <vector>

#include "core/model/scenario.hpp"
#include "core/simulation/tracking_controller.hpp"
#include "core/simulation/vehicle_model.hpp"
#include "core/planning/formulation.hpp"

namespace cti {

struct SimulationSample {
  double time = 0.0;
  int vehicle = -1;  // index into Scenario::vehicles
  Vec2 position = Vec2::Zero();
  double heading = 0.0;
  double speed = 0.0;
  Vec2 desired = Vec2::Zero();  // desired position of the plan in force
  double range_to_target = 0.0;
  bool in_latency = false;      // a replan is being computed: the last command is held
};

struct DetectionEvent {
  double time = 0.0;
  int threat = -1;   // index into Scenario::threats
  int vehicle = -1;  // the detecting vehicle; -1 for a scheduled detection
  double range = 0.0;  // detecting vehicle's distance to the threat centre (0 if scheduled)
};

enum class ReplanStatus {
  Ok,
  NoPlan,  // the formulation threw PlanningError: the previous plan stays in force
  Error,   // any other failure of the planning code: the previous plan stays in force
};
const char* to_string(ReplanStatus s);

struct ReplanEvent {
  double requested_time = 0.0;
  std::vector<int> threats;  // the detections that triggered it (threat indices)
  int known_threats = 0;     // threats the planner knew
  double planner_ms = 0.0;   // wall time of Formulation::plan
  double latency_s = 0.0;    // delay of the latency model
  // Network time the vehicles took to agree on the new plan's TOTs (agreement protocols; 0
  // otherwise), after the latency: the plan takes over once both have passed.
  double agreement_s = 0.0;
  // Vehicles that had not agreed on the new plan by the protocol's round limit and kept
  // flying their previous plan.
  std::vector<std::string> kept_previous;
  double applied_time = 0.0; // first tick at or after requested + latency; NaN if the run ended first
  ReplanStatus status = ReplanStatus::Ok;
  std::string message;       // the solver's or planner's message on failure, notes on success
  double planned_tot = 0.0;  // TOT of the new plan (NaN on failure)
  int plan = -1;             // index into SimulationResult::plans (-1 on failure)
};

struct ArrivalEvent {
  double time = 0.0;
  int vehicle = -1;
  double miss_distance = 0.0;  // closest approach to the target
};

// A team plan with the time it took over (plans[0] is the initial plan at t = 0). Its
// VehiclePlan::vehicle entries are Scenario::vehicles indices; vehicles that had already
// arrived are not in a replan.
struct PlanInForce {
  double requested_time = 0.0;
  double applied_time = 0.0;
  TeamPlan plan;
};

struct VehicleMetrics {
  std::string id;
  std::optional<double> arrival_time;  // time over target; empty if it never arrived
  double miss_distance = 0.0;          // closest approach to the target (m)
  double exposure = 0.0;               // integral of sum_j s_j / d_j^4 dt over the flown path
  double min_threat_distance = 0.0;    // to the nearest threat centre, any threat, known or not
  std::string closest_threat;
  int hits = 0;                        // entries into a lethal radius
  std::vector<std::string> hit_threats;  // one entry per hit
  double planned_tot = 0.0;            // TOT of the last plan this vehicle received
  double tot_error = 0.0;              // |arrival - planned_tot|; NaN if it never arrived
  double flown_length = 0.0;
};

enum class Termination { AllArrived, TimeLimit };
const char* to_string(Termination t);

struct SimulationResult {
  Scenario scenario;  // as simulated: speed ranges multiplied by the speed scale
  SimulationOptions options;
  std::string formulation;
  double control_period = 0.0;
  double time_limit = 0.0;  // in force at the end (the automatic one grows with replans)
  double end_time = 0.0;
  Termination termination = Termination::TimeLimit;

  std::vector<SimulationSample> samples;  // time-ordered; per tick, vehicle order
  std::vector<DetectionEvent> detections;
  std::vector<ReplanEvent> replans;
  std::vector<ArrivalEvent> arrivals;
  std::vector<PlanInForce> plans;
  std::vector<VehicleMetrics> vehicles;

  double planned_tot = 0.0;        // theta* of the initial plan
  double final_planned_tot = 0.0;  // theta* of the last plan applied
  double tot_spread = 0.0;         // max - min arrival; NaN unless every vehicle arrived
  double initial_planner_ms = 0.0;
  int replan_failures = 0;
  double planner_ms_mean = 0.0;    // over replans (0 without replans)
  double planner_ms_max = 0.0;
  size_t communication_bytes = 0;  // over every plan computed, the initial one included
  // Over the replans: vehicles that kept their previous plan because they had not agreed on
  // the new one (agreement protocols), counted once per replan.
  int kept_previous_plans = 0;
  int total_hits = 0;

  bool all_arrived() const { return termination == Termination::AllArrived; }
};

// The scenario with every vehicle's speed range (and an explicit reference speed) multiplied
// by `speed_scale`; heading-rate limits are unchanged, so turn radii grow with the scale.
Scenario scale_speeds(const Scenario& s, double speed_scale);

// The capture radius in force: the vehicle's own, or 1% of the field diagonal when it is 0.
double capture_radius(const Scenario& s, const VehicleSpec& v);

// Throws std::invalid_argument naming the value when the options make no sense.
void check_simulation_options(const SimulationOptions& o);

// Flies the mission until every vehicle has arrived or the time limit: options.time_limit,
// or when that is 0 twice the latest planned TOT (twice the initial one, raised whenever a
// replan moves the TOT later, so that a lengthened mission is not cut short).
// The scenario is speed-scaled first (options.speed_scale) and planned by
// `formulation` at t = 0; a failure of that initial plan propagates (PlanningError), while a
// failed replan is recorded and the vehicles keep their previous plan. With
// LatencyModel::Measured the run depends on the planner's wall time and is not reproducible;
// otherwise the same inputs and seed give the same result bit for bit.
SimulationResult simulate(const Scenario& s, const Formulation& formulation,
                          const SimulationOptions& options,
                          const TrackingControllerOptions& controller = {});
// With the scenario's own simulation options.
SimulationResult simulate(const Scenario& s, const Formulation& formulation);

}  // namespace cti
