#pragma once
// Trading lambda between corner transitions that crowd their legs, so that the flown path
// keeps a given length: a bounded least-squares problem solved with Ceres (solvers/).
#include <vector>

#include "core/trajectory/fillet_corner.hpp"
#include "solvers/least_squares.hpp"
#include "solvers/solver_report.hpp"

namespace cti {

// The length of a leg its two corners may use: all but 1e-5 of it, so that the line left on
// a tight leg is long enough for its ends to carry its heading in floating point.
double usable_leg_length(double leg_length);

// The joint fit of a polyline's corner transitions: corners[i] sits between segments i and i+1
// (segment_lengths has corners.size() + 1 entries; the first and last segments end at the
// start and target). Finds lambda_i in [0, lambda_w_i] with
//   sum_i length_excess_i(lambda_i) = target_excess   and   D_i + D_{i+1} <= (1 - 1e-5) L,
// staying close to lambda* otherwise (the 1e-5 of each segment left straight keeps a tight
// segment's line long enough to carry its heading in floating point). initial_lambda empty:
// lambda*, moved to the smallest-D end for corners of segments that do not fit at lambda*.
// Every corner needs a transition.
struct CornerFit {
  std::vector<double> lambda;
  double length_error = 0.0;  // sum of length excesses - target_excess, m
  double max_overrun = 0.0;   // max over segments of D_prev + D_next - L, m (<= 0: all fit)
  SolverReport report;
};
CornerFit fit_corner_lambdas(const std::vector<FilletCorner>& corners,
                             const std::vector<double>& segment_lengths, double target_excess,
                             const std::vector<double>& initial_lambda = {},
                             const LeastSquaresOptions& options = {});

}  // namespace cti
