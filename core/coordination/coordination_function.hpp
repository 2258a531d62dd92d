#pragma once
// Coordination functions (the decoupled method): for one vehicle, the cost of reaching its
// target as a function of the team's time-over-target theta, the minimum over its candidate
// paths, +infinity where no candidate can make that time.
//
// Every piece has the closed form  phi(theta) = a + b tau + c / tau^2,  tau = theta - t0:
//   a path flown at v = L / tau:      a = w_L L,  b = w_T E v_ref / L,  c = w_F L^3 / v_ref^2
//   a path lengthened by a jog and flown at v_min (extension, tau >= L / v_min):
//     a = w_T (v_ref / v_min)(E - rho L),  b = w_L v_min + w_T v_ref rho + w_F v_min^3 / v_ref^2,
//     c = 0, where rho is the exposure per metre of the segment that carries the jog.
// The two agree at tau = L / v_min, so extension continues its path's piece. These five
// numbers per piece (interval and a, b, c) are all that the vehicles need to exchange.
#include <cstdint>
#include <limits>
#include <vector>

#include "core/graph/candidate_paths.hpp"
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
  bool extension = false;
  double length = 0.0;        // flown length L (path plus start turn)
  double exposure = 0.0;      // E
  int jog_segment = -1;       // for extension: waypoint index where the jog segment starts
  double jog_side = 1.0;      // +1 left, -1 right of that segment
  double jog_density = 0.0;   // rho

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
  bool with_extension = false;  // add the jog pieces
  bool count_start_turn = true; // flown length includes the initial turn to the first leg
  // The jog's exposure per metre is measured on a real jog sized for this TOT (the team's
  // earliest common time, known from a min/max exchange of feasibility bounds), so the piece
  // is exact there and linear in the extra length beyond. NaN: size it at 10% of the path.
  double extension_reference_tot = std::numeric_limits<double>::quiet_NaN();
};

// The coordination function of vehicle `vehicle` from its candidate paths. `threats` is the
// field the candidates were costed in (for the jog segment's exposure density).
CoordinationFunction build_coordination_function(int vehicle, const VehicleSpec& spec,
                                                 const VehicleState& state, double t0,
                                                 const std::vector<CandidatePath>& candidates,
                                                 const CostParameters& cost,
                                                 const ThreatField& threats,
                                                 const ExposureOptions& exposure,
                                                 const Rect& field,
                                                 const CoordinationOptions& options);

CostParameters cost_parameters(const Scenario& s, const VehicleSpec& v);

// The message a vehicle sends: its index, t0 and the pieces' five numbers. decode() gives the
// pieces back with their local fields empty.
std::vector<std::uint8_t> encode_coordination_function(const CoordinationFunction& f);
CoordinationFunction decode_coordination_function(const std::vector<std::uint8_t>& bytes);

}  // namespace cti
