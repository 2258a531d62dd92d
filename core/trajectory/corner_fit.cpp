#include "core/trajectory/corner_fit.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cti {

// Declared before the helpers that use it.
double usable_leg_length(double leg_length);

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double deg(double rad) { return rad * 180.0 / M_PI; }

// ---------------------------------------------------------------------------------------
// Joint fit weights. The length residual is in units of R. The pull towards lambda* only
// chooses among length-matching solutions, and costs a length error ~ w^2 R: a first solve
// with a firm pull finds the region fast, a second from its result with a far weaker pull
// settles the length (started cold, so weak a pull leaves a valley so narrow that the solver
// crawls along it; on random crowded paths 1e-1 then 1e-6 took a median of 21 iterations,
// 1e-3 then 1e-6 took 73). The overrun penalty is strong against the pull but moderate
// against the length: a weight of 1e3 made the problem so stiff that Levenberg-Marquardt took
// 10-30 times more iterations. It aims slightly inside the usable length so the solver's
// residual violation stays inside; a final projection and polish make the fit exact.
constexpr double kPullWeights[] = {1e-1, 1e-6};
constexpr double kOverrunWeight = 10.0;
constexpr double kSegmentMargin = 1e-9;  // relative, inside the usable length

constexpr double kRoomMargin = 1e-5;  // see usable_leg_length

struct FitGeometry {
  const std::vector<FilletCorner>& corners;
  const std::vector<double>& L;  // segment lengths, corners.size() + 1

  size_t n() const { return corners.size(); }
  // D of the corner at the start / end of segment j (0 at the path's start / target).
  double d_start(size_t j, const double* x) const {
    return j == 0 ? 0.0 : corners[j - 1].tangent_distance(x[j - 1]);
  }
  double d_end(size_t j, const double* x) const {
    return j == n() ? 0.0 : corners[j].tangent_distance(x[j]);
  }
  double overrun(size_t j, const double* x) const { return d_start(j, x) + d_end(j, x) - L[j]; }
  double max_overrun(const double* x) const {
    double worst = -kInf;
    for (size_t j = 0; j <= n(); ++j) worst = std::max(worst, overrun(j, x));
    return worst;
  }
  bool fits(const double* x) const { return max_overrun(x) <= 0.0; }
  double excess(const double* x) const {
    double e = 0.0;
    for (size_t i = 0; i < n(); ++i) e += corners[i].length_excess(x[i]);
    return e;
  }
};

// lambda*, with the corners of every segment that does not fit there moved to their
// smallest-D end: feasible whenever any choice is (the constraints only grow with each D).
std::vector<double> feasible_start(const FitGeometry& geo) {
  std::vector<double> x(geo.n());
  for (size_t i = 0; i < geo.n(); ++i) x[i] = geo.corners[i].lambda_star();
  const std::vector<double> star = x;
  for (size_t j = 0; j <= geo.n(); ++j) {
    if (geo.overrun(j, star.data()) <= 0.0) continue;
    if (j > 0) x[j - 1] = geo.corners[j - 1].min_tangent_distance_lambda();
    if (j < geo.n()) x[j] = geo.corners[j].min_tangent_distance_lambda();
  }
  return x;
}

// Newton steps on the length equation over the corners that can move, keeping every
// segment's fit exact: a step that would overrun a segment stops at the segment's limit and
// the corners that pushed into it are frozen.
void polish_length(const FitGeometry& geo, double target_excess, std::vector<double>& x,
                   double abs_tol) {
  const size_t n = geo.n();
  std::vector<bool> frozen(n, false);
  std::vector<double> step(n), trial(n);
  auto move = [&](double t, std::vector<double>& out) {
    for (size_t i = 0; i < n; ++i)
      out[i] = std::clamp(x[i] + t * step[i], 0.0, geo.corners[i].lambda_w());
  };
  for (int iter = 0; iter < 100; ++iter) {
    const double e = geo.excess(x.data()) - target_excess;
    if (std::abs(e) <= abs_tol) return;
    const double direction = e > 0.0 ? -1.0 : 1.0;  // length excess grows with every lambda
    double g2 = 0.0;
    for (size_t i = 0; i < n; ++i) {
      const double lw = geo.corners[i].lambda_w();
      const bool at_bound = direction > 0.0 ? x[i] >= lw : x[i] <= 0.0;
      step[i] = (frozen[i] || at_bound) ? 0.0 : geo.corners[i].length_excess_derivative(x[i]);
      g2 += step[i] * step[i];
    }
    if (g2 <= 0.0) return;
    for (double& s : step) s *= -e / g2;

    move(1.0, trial);
    if (geo.fits(trial.data())) {
      x = trial;
      continue;
    }
    // Largest feasible fraction of the step, by bisection from the feasible t = 0.
    double lo = 0.0, hi = 1.0;
    for (int k = 0; k < 60; ++k) {
      const double mid = 0.5 * (lo + hi);
      move(mid, trial);
      (geo.fits(trial.data()) ? lo : hi) = mid;
    }
    move(lo, trial);
    if (geo.fits(trial.data())) x = trial;
    // Freeze the corners that push the blocking segments over.
    move(hi, trial);
    bool froze = false;
    for (size_t j = 0; j <= n; ++j) {
      if (geo.overrun(j, trial.data()) <= 0.0) continue;
      for (size_t i : {j - 1, j}) {
        if (i >= n || frozen[i] || step[i] == 0.0) continue;  // j - 1 wraps for j == 0
        if (geo.corners[i].tangent_distance_derivative(x[i]) * step[i] > 0.0) {
          frozen[i] = true;
          froze = true;
        }
      }
    }
    if (!froze) return;
  }
}

}  // namespace

double usable_leg_length(double leg_length) { return leg_length * (1.0 - kRoomMargin); }

CornerFit fit_corner_lambdas(const std::vector<FilletCorner>& corners,
                             const std::vector<double>& segment_lengths, double target_excess,
                             const std::vector<double>& initial_lambda,
                             const LeastSquaresOptions& options) {
  const size_t n = corners.size();
  if (segment_lengths.size() != n + 1)
    throw std::invalid_argument(
        fmt::format("fit_corner_lambdas: {} segment lengths for {} corners (need {})",
                    segment_lengths.size(), n, n + 1));
  if (!initial_lambda.empty() && initial_lambda.size() != n)
    throw std::invalid_argument(fmt::format("fit_corner_lambdas: {} initial lambdas for {} corners",
                                            initial_lambda.size(), n));
  if (!std::isfinite(target_excess))
    throw std::invalid_argument("fit_corner_lambdas: target_excess is not finite");
  double R = 0.0;
  for (size_t i = 0; i < n; ++i) {
    if (!corners[i].has_transition())
      throw std::invalid_argument(
          fmt::format("fit_corner_lambdas: corner {} (beta = {:.6g} deg) has no transition", i,
                      deg(corners[i].beta())));
    R = std::max(R, corners[i].radius());
  }
  double total = 0.0;
  for (double l : segment_lengths) {
    if (!(l >= 0.0) || !std::isfinite(l))
      throw std::invalid_argument(
          fmt::format("fit_corner_lambdas: segment length {} is invalid", l));
    total += l;
  }

  std::vector<double> usable(n + 1);
  for (size_t j = 0; j <= n; ++j) usable[j] = usable_leg_length(segment_lengths[j]);
  const FitGeometry geo{corners, usable};
  CornerFit result;
  if (n == 0) {
    result.length_error = -target_excess;
    result.max_overrun = -segment_lengths[0];
    result.report.solver = "exact";
    result.report.status = SolverStatus::Converged;
    result.report.message = "no corners";
    return result;
  }

  std::vector<double> star(n), lw(n);
  for (size_t i = 0; i < n; ++i) {
    star[i] = corners[i].lambda_star();
    lw[i] = corners[i].lambda_w();
  }
  const std::vector<double> safe = feasible_start(geo);
  std::vector<double> x = initial_lambda.empty() ? safe : initial_lambda;

  // Residuals over all corners: r[0] length (units of R), r[1..n] pull towards lambda*,
  // r[n+1..2n+1] segment overruns, each a hinge or, once found active, an equality.
  std::vector<double> L_fit(n + 1);
  for (size_t j = 0; j <= n; ++j) L_fit[j] = usable[j] * (1.0 - kSegmentMargin);
  const size_t rows = 1 + n + (n + 1);
  std::vector<char> tight(n + 1, 0);
  double pull = 0.0;
  auto evaluate_all = [&](const double* p, double* r, double* J) {
    if (J != nullptr) std::fill(J, J + rows * n, 0.0);
    double e = -target_excess;
    for (size_t i = 0; i < n; ++i) {
      e += corners[i].length_excess(p[i]);
      if (J != nullptr) J[i] = corners[i].length_excess_derivative(p[i]) / R;
    }
    r[0] = e / R;
    for (size_t i = 0; i < n; ++i) {
      r[1 + i] = pull * (p[i] - star[i]);
      if (J != nullptr) J[(1 + i) * n + i] = pull;
    }
    for (size_t j = 0; j <= n; ++j) {
      const size_t row = 1 + n + j;
      const double over = geo.d_start(j, p) + geo.d_end(j, p) - L_fit[j];
      const bool on = tight[j] || over > 0.0;
      r[row] = on ? kOverrunWeight * over / R : 0.0;
      if (J == nullptr || !on) continue;
      if (j > 0)
        J[row * n + (j - 1)] =
            kOverrunWeight * corners[j - 1].tangent_distance_derivative(p[j - 1]) / R;
      if (j < n) J[row * n + j] = kOverrunWeight * corners[j].tangent_distance_derivative(p[j]) / R;
    }
  };

  // Rounds around the solver: a hinge hides a constraint from the Gauss-Newton model until
  // it is crossed, so a solve creeps along it. Each round turns the hinges that touch into
  // equalities and turns back the ones the solution moved away from (whose multiplier would
  // be negative). Bounds are the solver's business.
  BoundedLeastSquaresProblem problem;
  problem.num_parameters = static_cast<int>(n);
  problem.num_residuals = static_cast<int>(rows);
  problem.lower.assign(n, 0.0);
  problem.upper = lw;
  problem.evaluate = evaluate_all;
  // Segments that do not fit at lambda* will most likely be tight at the solution.
  for (size_t j = 0; j <= n; ++j) tight[j] = geo.overrun(j, star.data()) > 0.0;
  int total_iterations = 0;
  double total_ms = 0.0;
  bool solver_ok = true;
  std::vector<std::vector<char>> seen{tight};
  for (const double stage_pull : kPullWeights) {
    pull = stage_pull;
    for (int round = 0; round < 8 && solver_ok; ++round) {
      std::vector<double> trial = x;
      result.report = solve_least_squares(problem, trial, options);
      total_iterations += result.report.iterations;
      total_ms += result.report.time_ms;
      solver_ok = result.report.status == SolverStatus::Converged ||
                  result.report.status == SolverStatus::MaxIterations;
      if (!solver_ok) break;
      x = trial;
      std::vector<char> next = tight;
      for (size_t j = 0; j <= n; ++j) {
        const double over = geo.d_start(j, x.data()) + geo.d_end(j, x.data()) - L_fit[j];
        // A hinge the solve crept up to becomes an equality; an equality the solution pulls
        // away from (negative multiplier: its residual went negative) becomes a hinge again.
        const bool want =
            tight[j] ? over >= -1e-12 * segment_lengths[j] : over >= -1e-6 * segment_lengths[j];
        next[j] = want;
      }
      // Stop at a fixed point or on a cycle.
      if (next == tight || std::find(seen.begin(), seen.end(), next) != seen.end()) break;
      seen.push_back(next);
      tight = next;
    }
  }
  result.report.iterations = total_iterations;
  result.report.time_ms = total_ms;
  if (!std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); })) x = safe;

  // Project onto the exact segment constraints: blend towards the feasible start.
  if (!geo.fits(x.data()) && geo.fits(safe.data())) {
    std::vector<double> blend(n);
    for (double t = 1.0 / 1024.0; t <= 1.0; t *= 2.0) {
      for (size_t i = 0; i < n; ++i) blend[i] = x[i] + t * (safe[i] - x[i]);
      if (geo.fits(blend.data())) break;
    }
    x = geo.fits(blend.data()) ? blend : safe;
  }
  if (geo.fits(x.data()))
    polish_length(geo, target_excess, x, 1e-15 * (total + std::abs(target_excess)));

  result.lambda = x;
  result.length_error = geo.excess(x.data()) - target_excess;
  result.max_overrun = FitGeometry{corners, segment_lengths}.max_overrun(x.data());
  return result;
}

}  // namespace cti
