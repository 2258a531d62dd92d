#pragma once
// Trading lambda between corner transitions that crowd their legs, so that the flown path
// keeps a given length. The corners form a chain (each leg carries two of them), which the fit
// exploits: exact constructions first, a certified bound for lengths no choice can give, and
// a bounded least-squares solve (Ceres, solvers/) only for what lies between.
#include <cstddef>
#include <mutex>
#include <unordered_map>
#include <vector>

#include "core/trajectory/fillet_corner.hpp"
#include "solvers/least_squares.hpp"
#include "solvers/solver_report.hpp"

namespace cti {

// The length of a leg its two corners may use: all but 1e-5 of it, so that the line left on
// a tight leg is long enough for its ends to carry its heading in floating point.
double usable_leg_length(double leg_length);

// The solver's tolerances for the fit: loose, since a final polish (Newton steps on the length
// equation inside the legs) makes the length exact; 1e-14 took about twice the iterations
// for the same fits.
LeastSquaresOptions corner_fit_solver_options();

// The joint fit of a polyline's corner transitions: corners[i] sits between segments i and i+1
// (segment_lengths has corners.size() + 1 entries; the first and last segments end at the
// start and target). Finds lambda_i in [0, lambda_w_i] with
//   sum_i length_excess_i(lambda_i) = target_excess   and   D_i + D_{i+1} <= (1 - 1e-5) L
// (the 1e-5 of each segment left straight keeps a tight segment's line long enough to carry
// its heading in floating point). Every corner needs a transition. In order:
//  1. bound: each corner alone on its legs (neighbours at their smallest D); a target outside
//     that range is refused (report.solver "bound", status Infeasible);
//  2. shares (exact): every leg split between its corners in proportion to their D at
//     lambda*, all corners moved together from lambda* until the length is met;
//  3. chain (exact): on a grid of 48, then 1,024 cells per corner, a dynamic programme over
//     the legs bounds the excess of every fit (refusing as in 1) and finds the fitting grid
//     choice of the most excess, from which the corners below the peak of D lower their
//     lambda together (D only shrinks) until the length is met;
//  4. solve: bounded least squares (length, a pull towards lambda*, leg overruns as hinges),
//     from the grid's best choice, then a Newton polish of the length inside the legs.
// With initial_lambda given, only 4, from there.
struct CornerFit {
  std::vector<double> lambda;
  double length_error = 0.0;  // sum of length excesses - target_excess, m
  double max_overrun = 0.0;   // max over segments of D_prev + D_next - L, m (<= 0: all fit)
  SolverReport report;
};
CornerFit fit_corner_lambdas(const std::vector<FilletCorner>& corners,
                             const std::vector<double>& segment_lengths, double target_excess,
                             const std::vector<double>& initial_lambda = {},
                             const LeastSquaresOptions& options = corner_fit_solver_options());

// Joint fits remembered by their input (each corner's turn angle and radius, the legs and the
// target): the candidates of a vehicle share most corners, and one flown path is laid out
// several times (waypoint removals, the start turn's two sides). A hit returns exactly what
// the fit computes. Safe to share between threads.
class CornerFitCache {
 public:
  // fit_corner_lambdas with its default start and options, or the remembered result.
  CornerFit fit(const std::vector<FilletCorner>& corners, const std::vector<double>& segment_lengths,
                double target_excess);
  std::size_t hits() const;
  std::size_t misses() const;

 private:
  struct KeyHash {
    std::size_t operator()(const std::vector<double>& k) const;
  };
  mutable std::mutex mutex_;
  std::unordered_map<std::vector<double>, CornerFit, KeyHash> fits_;
  std::size_t hits_ = 0, misses_ = 0;
};

}  // namespace cti
