#pragma once
// What a team planner hands each vehicle: its waypoints, speed and time-over-target, and the
// length-matched trajectory that flies them.
#include <string>
#include <vector>

#include "core/graph/candidate_paths.hpp"
#include "core/coordination/coordination_function.hpp"
#include "core/model/scenario.hpp"
#include "core/trajectory/trajectory.hpp"
#include "core/trajectory/trajectory_builder.hpp"

namespace cti {

struct VehiclePlan {
  int vehicle = -1;          // index into Scenario::vehicles
  std::string id;
  int candidate = -1;        // index into the vehicle's candidate paths (-1: not from the list)
  bool extended = false;     // a jog waypoint lengthens the path
  double speed = 0.0;        // m/s, constant along the plan
  double tot = 0.0;          // absolute arrival time
  double cost = 0.0;         // J(P, v) of the flown path
  double length = 0.0;       // flown length (trajectory)
  double exposure = 0.0;     // spatial exposure of the waypoint path
  std::vector<Vec2> waypoints;
  Trajectory trajectory;
  TrajectoryBuildReport trajectory_report;
};

// J(P, v) = w_L L + w_T E v_ref / v + w_F L (v / v_ref)^2.
double path_cost(const CostParameters& w, double length, double exposure, double speed);

// Turns a chosen path and time-over-target into a flyable plan: the speed is fixed so that
// the trajectory's true length (start turn included) is flown in exactly theta - t0. With
// `jog_segment` >= 0 the vehicle flies at v_min and a detour waypoint on that segment (on side
// `jog_side`, see path_jog.hpp) takes up the extra length instead. Speeds outside the vehicle's range are clamped, and the TOT then
// reported is the one actually achieved.
VehiclePlan realise_vehicle_plan(const Scenario& s, int vehicle, const VehicleState& state,
                                 double t0, const CandidatePath& path, int candidate,
                                 double theta, int jog_segment, double jog_side,
                                 const ThreatField& threats);

// The plan for flying `path` at a given speed (no coordination): the independent baseline.
VehiclePlan realise_vehicle_plan_at_speed(const Scenario& s, int vehicle,
                                          const VehicleState& state, double t0,
                                          const CandidatePath& path, int candidate, double speed,
                                          const ThreatField& threats);

}  // namespace cti
