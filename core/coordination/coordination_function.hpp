#pragma once
// Coordination functions (the decoupled method): for one vehicle, the cost of reaching its
// target as a function of the team's time-over-target theta, the minimum over its candidate
// paths, +infinity where no candidate can make that time.
//
// Each candidate is costed on the trajectory the vehicle will fly (flown_path.hpp): built once
// at the vehicle's largest turn radius, so its length L and exposure E hold at every speed in
// range, and every piece has the exact closed form
//   phi(theta) = a + b tau + c / tau^2,  tau = theta - t0,  v = L / tau,
//   a = w_L L,  b = w_T E v_ref / L,  c = w_F L^3 / v_ref^2,  tau in [L / v_max, L / v_min].
// Extension (when no common TOT exists): the same path with a loiter loop flown n times,
// L_n = L + 2 pi R n and E_n = E + n E_loop, one more exact piece per loop count. These five
// numbers per piece (interval and a, b, c) are all that the vehicles need to exchange.
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "core/graph/candidate_paths.hpp"
#include "core/trajectory/corner_fit.hpp"
#include "core/trajectory/flown_path.hpp"
#include "core/trajectory/path_detour.hpp"
#include "core/trajectory/segment_exposure_cache.hpp"
#include "core/model/scenario.hpp"

namespace cti {

struct Interval {
  double lo = 0.0, hi = 0.0;
  bool contains(double x) const { return x >= lo && x <= hi; }
  bool operator==(const Interval& o) const { return lo == o.lo && hi == o.hi; }
};

// Sorts and merges overlapping or touching intervals.
std::vector<Interval> merge_intervals(std::vector<Interval> v);
// Intersection of two sorted, disjoint interval sets.
std::vector<Interval> intersect(const std::vector<Interval>& a, const std::vector<Interval>& b);

struct CoordinationPiece {
  // Sent to the team.
  double tot_min = 0.0, tot_max = 0.0;  // absolute times
  double a = 0.0, b = 0.0, c = 0.0;
  // Local to the vehicle (not transmitted).
  int candidate = -1;         // index into the vehicle's candidate paths
  bool extension = false;     // loops > 0 or a detour
  int loops = 0;              // loiter loops flown (extension)
  double detour = 0.0;        // m a detour (path_detour.hpp) lengthens `flown` by (extension)
  double length = 0.0;        // flown length L, loops included
  double exposure = 0.0;      // flown exposure E, loops included
  std::shared_ptr<const FlownPath> flown;  // the geometry (without loops, with any detour)
  std::optional<LoiterLoop> loop;          // where the loops are flown

  double cost(double theta, double t0) const {
    const double tau = theta - t0;
    return a + b * tau + c / (tau * tau);
  }
  double cost_derivative(double theta, double t0) const {
    const double tau = theta - t0;
    return b - 2.0 * c / (tau * tau * tau);
  }
};

struct CostParameters {
  double w_L = 0.0, w_T = 1.0, w_F = 0.0, v_ref = 1.0;
};

class CoordinationFunction {
 public:
  CoordinationFunction() = default;
  CoordinationFunction(int vehicle, double t0, std::vector<CoordinationPiece> pieces);

  // phi_i(theta); +infinity where no piece is feasible.
  double operator()(double theta) const;
  // Index of the cheapest feasible piece at theta (lowest index on ties), or -1.
  int active_piece(double theta) const;
  // The union of the pieces' TOT intervals, merged.
  std::vector<Interval> feasible_set() const;

  int vehicle() const { return vehicle_; }
  double t0() const { return t0_; }
  const std::vector<CoordinationPiece>& pieces() const { return pieces_; }

 private:
  int vehicle_ = -1;
  double t0_ = 0.0;
  std::vector<CoordinationPiece> pieces_;
};

// Where a vehicle is when (re)planning.
struct VehicleState {
  Vec2 position = Vec2::Zero();
  double heading = 0.0;
};

struct CoordinationOptions {
  bool with_extension = false;  // add the loiter-loop pieces
  // Loops are added until the path can reach this TOT at v_min (the team's earliest common
  // time, known from a max-consensus of one number per vehicle), plus one. NaN: one loop.
  double extension_reference_tot = std::numeric_limits<double>::quiet_NaN();
  int max_loops = 64;
  // Keep candidates whose flown path enters a known lethal radius (flagged in the plan);
  // otherwise they are rejected.
  bool allow_lethal_crossing = false;
  // Called before each candidate is flown; an exception it throws (a planning time budget)
  // ends the build.
  std::function<void()> interrupt;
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

// A candidate that has no piece, and why.
struct RejectedCandidate {
  int candidate = -1;
  std::string why;
};

// The flown path of `waypoints` (waypoints[0] is replaced by the state's position) for a
// vehicle: at R = v_max / psi_dot_max, waypoint removals weighed at the reference speed.
FlownPath flown_path_for(const VehicleSpec& spec, const VehicleState& state,
                         std::vector<Vec2> waypoints, const CostParameters& cost,
                         const FlightEnvironment& env);

// The coordination function of vehicle `vehicle` from its candidate paths, each flown as
// flown_path_for builds it. Candidates that cannot be flown safely are listed in `rejected`.
CoordinationFunction build_coordination_function(int vehicle, const VehicleSpec& spec,
                                                 const VehicleState& state, double t0,
                                                 const std::vector<CandidatePath>& candidates,
                                                 const CostParameters& cost,
                                                 const FlightEnvironment& env,
                                                 const CoordinationOptions& options,
                                                 std::vector<RejectedCandidate>* rejected = nullptr);

// f's own pieces (extension pieces dropped) plus, for each, the same flown path with its least
// exposed loiter loop flown n = 1 .. N times, N enough to reach reference_tot at v_min (plus
// one; 1 when reference_tot is NaN), at most max_loops. No flown path is rebuilt.
CoordinationFunction with_loiter_loops(const CoordinationFunction& f, const VehicleSpec& spec,
                                       const CostParameters& cost, const FlightEnvironment& env,
                                       double reference_tot, int max_loops);

// Extension pieces per path of f, sized so that their intervals reach theta: the path with
// n loiter loops whose radius (at least R = v_max / psi_dot_max) makes its length
// v_min (theta - t0), for n = 1 (the widest loop) and for the most loops that still have a
// radius >= R (the narrowest); when even one loop needs a radius below R, one loop of radius
// R flown at (L + 2 pi R) / (theta - t0). Exact pieces like the others; a path whose loops
// cannot reach theta within the speed range, or have no clear site, gets none.
CoordinationFunction with_anchored_loops(const CoordinationFunction& f, const VehicleSpec& spec,
                                         const CostParameters& cost, const FlightEnvironment& env,
                                         double theta);

// One more extension piece for each of the (at most three) paths of f that cannot reach
// theta and need the least lengthening: the path with the least exposed detour
// (path_detour.hpp) that makes its length v_min (theta - t0), up to 1e-9 of the speed range,
// so that theta is the slow end of the piece's interval; where no bulge fits on a straight
// part, the path with one waypoint added off a leg (or a corner pushed out) far enough that
// its flown length lets it make theta within the speed range. Paths that reach theta
// already, or would need to fly faster than v_max, get none; nor do paths where no site is clear.
CoordinationFunction with_anchored_detours(const CoordinationFunction& f, const VehicleSpec& spec,
                                           const CostParameters& cost, const FlightEnvironment& env,
                                           double theta);

// The piece of candidate `candidate` flown along `flown` (flyable, positive length).
CoordinationPiece path_piece(int candidate, const VehicleSpec& spec, const CostParameters& cost, double t0,
                             std::shared_ptr<const FlownPath> flown);

// The base piece p (a path without loops) with `loop` flown `loops` times: the same exact
// closed form at length L + loops l and exposure E + loops e.
CoordinationPiece looped_piece(const CoordinationPiece& p, const VehicleSpec& spec, const CostParameters& cost,
                               double t0, const LoiterLoop& loop, int loops);

// The earliest time a vehicle can make with some loop: t0 + (L + 2 pi R) / v_max for its
// shortest flown path; every later time is then reachable by a loop of a larger radius.
double earliest_looped_tot(const CoordinationFunction& f, const VehicleSpec& spec);

CostParameters cost_parameters(const Scenario& s, const VehicleSpec& v);

// The message a vehicle sends: its index, t0 and the pieces' five numbers. decode() gives the
// pieces back with their local fields empty.
std::vector<std::uint8_t> encode_coordination_function(const CoordinationFunction& f);
CoordinationFunction decode_coordination_function(const std::vector<std::uint8_t>& bytes);

}  // namespace cti
