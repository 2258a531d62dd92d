#pragma once
// What a vehicle's flown paths are built against, and the one place that turns it into the
// geometry's options: the known threats, the field, the exposure floor and tolerances, the
// corner transitions, and the caches that candidates of one plan share.
#include <limits>
#include <memory>
#include <vector>

#include "core/model/cost_parameters.hpp"
#include "core/model/scenario.hpp"
#include "core/trajectory/corner_fit.hpp"
#include "core/trajectory/flown_path.hpp"
#include "core/trajectory/segment_exposure_cache.hpp"

namespace cti {

// Where a vehicle is when (re)planning.
struct VehicleState {
  Vec2 position = Vec2::Zero();
  double heading = 0.0;
};

// What flown paths are built against: the known threats, the field and the exposure floor.
struct FlightEnvironment {
  const std::vector<Threat>* threats = nullptr;
  Rect field;
  double distance_floor = 1e-3;
  double arc_rel_tol = 1e-9;
  double tail_tol = 0.0;  // share of a segment's exposure far threats may be left out for
  double default_capture_radius = 0.0;  // for vehicles whose capture_radius is 0
  double clearance_margin = 0.0;        // m outside every lethal radius (planner.clearance_margin)
  bool keep_in_field = true;            // flown paths stay inside the field (!planner.allow_leaving_field)
  CornerTransition transition = CornerTransition::LengthMatched;  // planner.transitions
  bool joint_fit = true;                                          // planner.joint_fit
  // Exposure of segments already computed for these threats (optional; flight_environment
  // makes one): candidates share most corners and lines.
  std::shared_ptr<SegmentExposureCache> exposure_cache;
  // Joint corner fits already computed (optional; flight_environment makes one).
  std::shared_ptr<CornerFitCache> corner_fits;
};

// The environment plans of this scenario are flown in: the known threats, the field, the
// exposure floor (resolved as the road graph resolves it), with fresh caches.
// The environment keeps a pointer to the threats: they must outlive it (no temporaries).
FlightEnvironment flight_environment(const Scenario& s, const std::vector<Threat>& known_threats);
FlightEnvironment flight_environment(const Scenario& s, std::vector<Threat>&& known_threats) = delete;

// The target's capture radius for this vehicle (the scenario's default where its own is 0).
double capture_radius_of(const VehicleSpec& spec, const FlightEnvironment& env);
// What a loop or detour must keep out of: twice the capture radius around the target.
KeepAway target_keep_away(const VehicleSpec& spec, const FlightEnvironment& env);

// The options of every flown path, loop and detour of this vehicle in `env`: its largest turn
// radius, the exposure settings, the clearance margin, the field rule, the transitions, the
// waypoint-removal weights (the shared caches stay in `env`; flown_path_for passes them).
FlownPathOptions flown_path_options(const VehicleSpec& spec, const CostParameters& cost, const FlightEnvironment& env);

// The flown path of `waypoints` (waypoints[0] is replaced by the state's position) for a
// vehicle: at R = v_max / psi_dot_max, waypoint removals weighed at the reference speed.
FlownPath flown_path_for(const VehicleSpec& spec, const VehicleState& state, std::vector<Vec2> waypoints,
                         const CostParameters& cost, const FlightEnvironment& env);

}  // namespace cti
