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
// Extension (when no common TOT exists, extension_pieces.hpp): the same path with a loiter
// loop flown n times, L_n = L + 2 pi R n and E_n = E + n E_loop, one more exact piece per loop
// count. These five numbers per piece (interval and a, b, c) are all that the vehicles need to
// exchange (core/network/message_codec.hpp).
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "core/graph/candidate_paths.hpp"
#include "core/model/cost_parameters.hpp"
#include "core/model/scenario.hpp"
#include "core/trajectory/flight_environment.hpp"
#include "core/trajectory/flown_path.hpp"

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


// A candidate that has no piece, and why.
struct RejectedCandidate {
  int candidate = -1;
  std::string why;
};


// The coordination function of vehicle `vehicle` from its candidate paths, each flown as
// flown_path_for builds it. Candidates that cannot be flown safely are listed in `rejected`.
CoordinationFunction build_coordination_function(int vehicle, const VehicleSpec& spec,
                                                 const VehicleState& state, double t0,
                                                 const std::vector<CandidatePath>& candidates,
                                                 const CostParameters& cost,
                                                 const FlightEnvironment& env,
                                                 const CoordinationOptions& options,
                                                 std::vector<RejectedCandidate>* rejected = nullptr);




// The piece of candidate `candidate` flown along `flown` (flyable, positive length).
CoordinationPiece path_piece(int candidate, const VehicleSpec& spec, const CostParameters& cost, double t0,
                             std::shared_ptr<const FlownPath> flown);

// The base piece p (a path without loops) with `loop` flown `loops` times: the same exact
// closed form at length L + loops l and exposure E + loops e.
CoordinationPiece looped_piece(const CoordinationPiece& p, const VehicleSpec& spec, const CostParameters& cost,
                               double t0, const LoiterLoop& loop, int loops);




}  // namespace cti
