#pragma once
// What a team planner hands each vehicle: its waypoints, speed and time-over-target, and the
// trajectory that flies them: the very geometry its coordination function was costed on
// (flown_path.hpp), flown at the one speed that covers its length in theta - t0.
#include <string>
#include <vector>

#include "core/coordination/coordination_function.hpp"
#include "core/graph/candidate_paths.hpp"
#include "core/model/scenario.hpp"
#include "core/planning/plan_properties.hpp"
#include "core/trajectory/flown_path.hpp"
#include "core/trajectory/trajectory.hpp"

namespace cti {

// What the flown geometry of a plan had to give, from its flown path (flown_path.hpp).
struct FlownPathReport {
  bool length_matched = false;    // flown length = waypoint path + start turn, no waypoint removed
  double polyline_length = 0.0;   // of the flown path's waypoints
  double target_length = 0.0;     // polyline_length + start_turn_extra
  double trajectory_length = 0.0; // of the trajectory flown (loops included)
  double start_turn_extra = 0.0;  // m the start turn adds to the straight line it replaces
  int crowded_corners = 0;        // corners whose transition did not fit on its legs on its own
  bool used_joint_fit = false;    // those were fitted jointly to keep the length
  int removed_waypoints = 0;
  std::vector<double> corner_lambda;
  std::string message;            // empty when nothing had to give
};

struct VehiclePlan {
  int vehicle = -1;          // index into Scenario::vehicles
  std::string id;
  int candidate = -1;        // index into the vehicle's candidate paths (-1: not from the list)
  bool extended = false;     // loiter loops or a detour lengthen the path
  int loops = 0;             // how many loops
  double detour = 0.0;       // m a detour adds (path_detour.hpp)
  double speed = 0.0;        // m/s, constant along the plan
  double tot = 0.0;          // absolute arrival time: t0 + length / speed
  double cost = 0.0;         // J(P, v) of the flown trajectory
  double length = 0.0;       // flown length (trajectory)
  double exposure = 0.0;     // exposure of the flown trajectory
  double clearance = 0.0;    // min over known threats of distance - lethal radius, m
  std::string nearest_threat;
  bool lethal_crossing = false;  // clearance < 0, kept only with planner.allow_lethal_crossing
  std::vector<Vec2> waypoints;   // the flown path's waypoints (after any removals)
  Trajectory trajectory;
  FlownPathReport trajectory_report;  // what the geometry had to give
  // False: the vehicle did not take up this plan (it did not agree on the team's TOT within
  // an agreement protocol's round limit); on a replan it keeps flying its previous one.
  bool adopted = true;
  // What the formulation reports about this vehicle's plan, by name (see TeamPlan::properties).
  PlanProperties properties;
};

// J(P, v) = w_L L + w_T E v_ref / v + w_F L (v / v_ref)^2.
double path_cost(const CostParameters& w, double length, double exposure, double speed);

// Flies a coordination piece so that the vehicle arrives at exactly theta: speed
// length / (theta - t0). Throws PlanningError when that speed is outside the vehicle's range
// by more than rounding (the piece's interval does not contain theta).
VehiclePlan realise_piece(const Scenario& s, int vehicle, double t0,
                          const CoordinationPiece& piece, double theta);

// The same for a flown path that no coordination function holds (the continuous joint
// optimisation's waypoints): built as flown_path_for builds candidates. Throws PlanningError
// when the path cannot be flown, leaves the field, enters a known lethal radius (unless
// planner.allow_lethal_crossing) or needs a speed out of range.
VehiclePlan realise_waypoints(const Scenario& s, int vehicle, const VehicleState& state,
                              double t0, const std::vector<Vec2>& waypoints, double theta,
                              const FlightEnvironment& env);

// A flown path at a given speed (no coordination): the independent baseline.
VehiclePlan realise_piece_at_speed(const Scenario& s, int vehicle, double t0,
                                   const CoordinationPiece& piece, double speed);


}  // namespace cti
