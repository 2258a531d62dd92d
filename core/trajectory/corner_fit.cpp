#include "core/trajectory/corner_fit.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

namespace cti {

// Declared before the helpers that use it.
double usable_leg_length(double leg_length);

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double deg(double rad) { return rad * 180.0 / M_PI; }

// ---------------------------------------------------------------------------------------
// Joint fit weights. The length residual is in units of R. The pull towards lambda* only
// chooses among length-matching solutions and costs a length error ~ w^2 R, which the final
// polish (Newton steps on the length equation, inside the legs) removes; so one solve with a
// firm pull and loose tolerances is enough. (A second solve with a weak pull of 1e-6 to settle
// the length in Ceres itself fitted the same paths on the planning experiments at 1.5-4
// times the iterations: with the pull that weak the solver crawls along a narrow valley.)
// The overrun penalty is strong against the pull but moderate against the length: a weight
// of 1e3 made the problem so stiff that Levenberg-Marquardt took 10-30 times more
// iterations. It aims slightly inside the usable length so the solver's residual violation
// stays inside; a final projection and polish make the fit exact.
constexpr double kPullWeight = 1e-1;
constexpr double kOverrunWeight = 10.0;
constexpr double kSegmentMargin = 1e-9;  // relative, inside the usable length

constexpr double kRoomMargin = 1e-5;  // see usable_leg_length
constexpr size_t kCoarseChainGrid = 48, kFineChainGrid = 1024;  // cells per corner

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

// The range of total length excess the corners can reach at all: each corner alone, on the
// room its two legs leave when the neighbours take their smallest D. Every fit lies inside
// it (a relaxation), so a target outside it needs no solve. D is concave in lambda, so the
// lambdas whose D fits form [0, a] and [b, lambda_w] (either may be empty); the excess grows
// with lambda, so the range runs from the smallest such lambda to the largest.
struct ExcessRange {
  double lo = 0.0, hi = 0.0;
  bool empty = false;  // some corner fits nowhere on its legs
};
ExcessRange reachable_excess(const FitGeometry& geo) {
  ExcessRange r;
  const size_t n = geo.n();
  const auto d_min = [&](size_t i) { return geo.corners[i].min_tangent_distance(); };
  for (size_t i = 0; i < n && !r.empty; ++i) {
    const FilletCorner& k = geo.corners[i];
    const double room = std::min(geo.L[i] - (i > 0 ? d_min(i - 1) : 0.0),
                                 geo.L[i + 1] - (i + 1 < n ? d_min(i + 1) : 0.0));
    const double lw = k.lambda_w();
    const double peak = std::clamp(0.5 * M_PI - 0.5 * k.beta(), 0.0, lw);
    const bool low_fits = k.tangent_distance(0.0) <= room, high_fits = k.tangent_distance(lw) <= room;
    if (!low_fits && !high_fits) {
      r.empty = true;
      break;
    }
    // The edges of {D <= room} between an end that fits and the peak.
    const bool peak_fits = k.tangent_distance(peak) <= room;
    const double smallest = low_fits ? 0.0 : peak_fits ? peak : std::min(lw, k.falling_lambda_at_tangent_distance(room));
    const double largest = high_fits ? lw : peak_fits ? peak : k.rising_lambda_at_tangent_distance(room);
    r.lo += k.length_excess(smallest);
    r.hi += k.length_excess(largest);
  }
  return r;
}

// Dynamic programmes along the chain of legs, over a grid of each corner's lambdas (0 to
// lambda_w): leg j is shared by corners j - 1 and j only, so the best choice for corners
// 0 .. i depends on the earlier ones only through corner i's value.
struct ChainDp {
  double best = -kInf;           // the objective's maximum; -inf when nothing is feasible
  std::vector<double> lambda;    // a maximiser (point programmes only)
};

// max sum_i value_i(c_i) over one choice c_i in 0 .. m - 1 per corner with
// d_i(c_i) + d_{i+1}(c_{i+1}) <= L on every leg (the first and last legs carry one corner).
// value/d are n x m tables; with `lambda_of` the argmax is traced back to lambdas. Each leg
// costs m log m: the previous corner's choices sorted by d, with running maxima of the value.
ChainDp chain_maximum(const FitGeometry& geo, const std::vector<std::vector<double>>& value,
                      const std::vector<std::vector<double>>& d,
                      const std::vector<std::vector<double>>* lambda_of) {
  const size_t n = geo.n(), m = value.front().size();
  std::vector<std::vector<int>> from(n, std::vector<int>(m, -1));
  std::vector<double> V(m), next(m), sorted_d(m), prefix(m);
  std::vector<int> order(m), prefix_arg(m);
  for (size_t c = 0; c < m; ++c) V[c] = d[0][c] <= geo.L[0] ? value[0][c] : -kInf;
  for (size_t i = 1; i < n; ++i) {
    for (size_t p = 0; p < m; ++p) order[p] = static_cast<int>(p);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return d[i - 1][a] < d[i - 1][b]; });
    for (size_t j = 0; j < m; ++j) {
      const int p = order[j];
      sorted_d[j] = d[i - 1][p];
      const bool better = j == 0 || V[p] > prefix[j - 1];
      prefix[j] = better ? V[p] : prefix[j - 1];
      prefix_arg[j] = better ? p : prefix_arg[j - 1];
    }
    for (size_t c = 0; c < m; ++c) {
      const size_t fit = static_cast<size_t>(
          std::upper_bound(sorted_d.begin(), sorted_d.end(), geo.L[i] - d[i][c]) - sorted_d.begin());
      // upper_bound on L - d_c admits d_p + d_c a rounding above L: check the last one.
      size_t k = fit;
      while (k > 0 && sorted_d[k - 1] + d[i][c] > geo.L[i]) --k;
      if (k == 0 || prefix[k - 1] == -kInf) {
        next[c] = -kInf;
        continue;
      }
      next[c] = prefix[k - 1] + value[i][c];
      from[i][c] = prefix_arg[k - 1];
    }
    std::swap(V, next);
  }
  ChainDp r;
  int arg = -1;
  for (size_t c = 0; c < m; ++c)
    if (d[n - 1][c] <= geo.L[n] && V[c] > r.best) r.best = V[c], arg = static_cast<int>(c);
  if (arg < 0 || lambda_of == nullptr) return r;
  r.lambda.assign(n, 0.0);
  for (size_t i = n; i-- > 0;) {
    r.lambda[i] = (*lambda_of)[i][arg];
    arg = from[i][arg];
  }
  return r;
}

// Bounds on the total excess any fit can have, and the most excess a grid choice gets, on a
// grid of `cells` cells per corner:
// - relaxed: each grid cell stands for every lambda in it, with its smallest D (at an end:
//   D is concave) and its largest (or smallest) excess (the excess grows with lambda); the
//   relaxed programme's optimum bounds every fit's excess from above (below);
// - on the grid points themselves: a choice that fits, whose excess is the most of them.
struct ChainExtremes {
  double upper = -kInf, lower = kInf;  // every fit's excess lies in [lower, upper]
  ChainDp most;                        // a fitting grid choice of the most excess
};
ChainExtremes chain_extremes(const FitGeometry& geo, size_t cells) {
  const size_t n = geo.n();
  const size_t K = cells;
  std::vector<std::vector<double>> lam(n, std::vector<double>(K + 1)), D = lam, e = lam;
  std::vector<std::vector<double>> d_cell(n, std::vector<double>(K)), e_hi = d_cell, e_lo_neg = d_cell;
  for (size_t i = 0; i < n; ++i) {
    const FilletCorner& k = geo.corners[i];
    for (size_t c = 0; c <= K; ++c) {
      lam[i][c] = c == K ? k.lambda_w() : k.lambda_w() * static_cast<double>(c) / static_cast<double>(K);
      D[i][c] = k.tangent_distance(lam[i][c]);
      e[i][c] = k.length_excess(lam[i][c]);
    }
    for (size_t c = 0; c < K; ++c) {
      // A hair below the cell's smallest D so that rounding never cuts a fit out.
      d_cell[i][c] = std::min(D[i][c], D[i][c + 1]) * (1.0 - 1e-12);
      e_hi[i][c] = e[i][c + 1];
      e_lo_neg[i][c] = -e[i][c];
    }
  }
  ChainExtremes r;
  r.upper = chain_maximum(geo, e_hi, d_cell, nullptr).best;
  r.lower = -chain_maximum(geo, e_lo_neg, d_cell, nullptr).best;
  r.most = chain_maximum(geo, e, D, &lam);
  return r;
}

// From a fitting choice whose excess is at least the target, down to the target: corners on
// the rising side of D (lambda <= pi/2 - beta/2) lower their lambda together, first to
// lambda* and then to 0, so every D only shrinks and every leg keeps fitting while the excess
// falls continuously; bisection finds where it meets the target. If that ends above the
// target, the corners then go down one at a time, each as far as its legs let it with its
// neighbours fixed (past the peak of D only where the peak fits). Empty when even that ends
// above the target.
std::optional<std::vector<double>> descend_to_target(const FitGeometry& geo, std::vector<double> x,
                                                     double target_excess) {
  const size_t n = geo.n();
  std::vector<double> from(n), to(n), y(n);
  const auto peak = [&](size_t i) { return 0.5 * M_PI - 0.5 * geo.corners[i].beta(); };
  const auto at = [&](double t) {
    for (size_t i = 0; i < n; ++i) y[i] = from[i] + t * (to[i] - from[i]);
    return geo.excess(y.data()) - target_excess;
  };
  // The point of from -> to where the excess meets the target (at(0) > 0 >= at(1)).
  const auto meet = [&]() -> std::optional<std::vector<double>> {
    double lo = 0.0, hi = 1.0;
    for (int it = 0; it < 100; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (mid <= lo || mid >= hi) break;
      (at(mid) > 0.0 ? lo : hi) = mid;
    }
    const double e_lo = std::abs(at(lo)), e_hi = std::abs(at(hi));
    at(e_lo <= e_hi ? lo : hi);
    if (!geo.fits(y.data())) return std::nullopt;
    return y;
  };
  for (int phase = 0; phase < 2; ++phase) {
    from = x;
    for (size_t i = 0; i < n; ++i)
      to[i] = x[i] > peak(i) ? x[i] : phase == 0 ? std::min(x[i], geo.corners[i].lambda_star()) : 0.0;
    if (at(1.0) > 0.0) {
      x = y;
      continue;
    }
    return meet();
  }
  for (size_t i = 0; i < n; ++i) {
    const FilletCorner& k = geo.corners[i];
    const double room = std::min(geo.L[i] - (i > 0 ? geo.corners[i - 1].tangent_distance(x[i - 1]) : 0.0),
                                 geo.L[i + 1] - (i + 1 < n ? geo.corners[i + 1].tangent_distance(x[i + 1]) : 0.0));
    double lowest = x[i];
    if (x[i] <= peak(i) || k.tangent_distance(peak(i)) <= room) lowest = 0.0;
    else lowest = std::min(x[i], k.falling_lambda_at_tangent_distance(room));
    if (!(lowest < x[i])) continue;
    from = x;
    to = x;
    to[i] = lowest;
    if (at(1.0) > 0.0) {
      if (!geo.fits(y.data())) return std::nullopt;
      x = y;
      continue;
    }
    return meet();
  }
  return std::nullopt;
}

// A fit without a solve, for the common case: every leg is split between its two corners in
// proportion to their D at lambda* (the share the one-by-one layout gives them), so that each
// corner can move alone inside its own share. On its share a corner's lambdas form one or two
// intervals (D is concave); each corner keeps the interval nearest lambda*, starts at the
// point of it nearest lambda*, and all corners move together towards their intervals' upper
// ends (t > 0) or lower ends (t < 0): the excess grows with t, so bisection on t meets the
// target wherever it lies between the two extremes. Otherwise `lambda` is the extreme nearest
// the target (a feasible start for the solve), and empty when a corner fits nowhere.
struct ShareFit {
  bool met = false;
  std::vector<double> lambda;
};
ShareFit fit_by_shares(const FitGeometry& geo, double target_excess) {
  const size_t n = geo.n();
  std::vector<double> d_star(n), lo(n), mid(n), hi(n);
  for (size_t i = 0; i < n; ++i) d_star[i] = geo.corners[i].tangent_distance(geo.corners[i].lambda_star());
  for (size_t i = 0; i < n; ++i) {
    const FilletCorner& k = geo.corners[i];
    const double in = i == 0 ? geo.L[0] : geo.L[i] * d_star[i] / (d_star[i - 1] + d_star[i]);
    const double out = i + 1 == n ? geo.L[n] : geo.L[i + 1] * d_star[i] / (d_star[i] + d_star[i + 1]);
    // A hair inside the share, so that two shares of a leg never sum past it in rounding.
    const double room = std::min(in, out) * (1.0 - 4.0 * std::numeric_limits<double>::epsilon());
    const double lw = k.lambda_w(), star = k.lambda_star();
    const double peak = std::clamp(0.5 * M_PI - 0.5 * k.beta(), 0.0, lw);
    const auto fits = [&](double l) { return k.tangent_distance(l) <= room; };
    // The intervals [0, a] and [b, lw] of lambdas whose D fits (D peaks at `peak`).
    const bool low = fits(0.0), high = fits(lw);
    if (!low && !high) return {};
    if (fits(peak)) {
      lo[i] = 0.0, hi[i] = lw;
    } else {
      const double a = low ? k.rising_lambda_at_tangent_distance(room) : -1.0,
                   b = high ? std::min(lw, k.falling_lambda_at_tangent_distance(room)) : -1.0;
      // The interval nearest lambda*: by the excess at its point nearest lambda*.
      const bool use_low =
          low && (!high || std::abs(k.length_excess(std::min(star, a))) <= std::abs(k.length_excess(std::max(star, b))));
      if (use_low) lo[i] = 0.0, hi[i] = a;
      else lo[i] = b, hi[i] = lw;
    }
    mid[i] = std::clamp(star, lo[i], hi[i]);
  }
  std::vector<double> x(n);
  const auto at = [&](double t) {
    for (size_t i = 0; i < n; ++i) x[i] = t >= 0.0 ? mid[i] + t * (hi[i] - mid[i]) : mid[i] - t * (lo[i] - mid[i]);
    return geo.excess(x.data()) - target_excess;
  };
  double t_lo = -1.0, t_hi = 1.0;
  if (at(t_lo) > 0.0 || at(t_hi) < 0.0) {
    at(at(t_lo) > 0.0 ? t_lo : t_hi);
    if (!geo.fits(x.data())) return {};
    return {false, x};
  }
  if (at(0.0) >= 0.0) t_hi = 0.0;
  else t_lo = 0.0;
  for (int it = 0; it < 100 && t_lo < t_hi; ++it) {
    const double m = 0.5 * (t_lo + t_hi);
    if (m <= t_lo || m >= t_hi) break;
    (at(m) < 0.0 ? t_lo : t_hi) = m;
  }
  const double e_lo = std::abs(at(t_lo)), e_hi = std::abs(at(t_hi));
  at(e_lo <= e_hi ? t_lo : t_hi);
  if (!geo.fits(x.data())) return {};
  return {true, x};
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

LeastSquaresOptions corner_fit_solver_options() {
  LeastSquaresOptions o;
  o.function_tolerance = o.gradient_tolerance = o.parameter_tolerance = 1e-8;
  return o;
}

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

  // A length no choice of lambdas can give: no solve. Two relaxations bound it: each corner
  // alone on its legs (cheap, first), and the grid cells along the chain (after the shares).
  ExcessRange range = reachable_excess(geo);
  const double slack = 1e-9 * (total + std::abs(target_excess));
  const auto refuse = [&] {
    result.lambda = feasible_start(geo);
    result.length_error = geo.excess(result.lambda.data()) - target_excess;
    result.max_overrun = FitGeometry{corners, segment_lengths}.max_overrun(result.lambda.data());
    result.report.solver = "bound";
    result.report.status = SolverStatus::Infeasible;
    result.report.message =
        range.empty || range.hi < range.lo ? "no choice of transitions fits on the legs"
                    : fmt::format("the legs let the corners' length excess range over [{:.6g}, {:.6g}] m, "
                                  "{:.6g} m is asked",
                                  range.lo, range.hi, target_excess);
    return result;
  };
  const auto out_of_range = [&] {
    return range.empty || target_excess < range.lo - slack || target_excess > range.hi + slack;
  };
  if (out_of_range()) return refuse();

  std::vector<double> star(n), lw(n);
  for (size_t i = 0; i < n; ++i) {
    star[i] = corners[i].lambda_star();
    lw[i] = corners[i].lambda_w();
  }
  const std::vector<double> safe = feasible_start(geo);
  // Without a start of the caller's: the shares, then the chain's grid, both exact; the solve
  // only between what the grid reaches and what the relaxation allows, from the grid's best.
  const auto exact = [&](std::vector<double> x, const char* how) {
    polish_length(geo, target_excess, x, 1e-15 * (total + std::abs(target_excess)));
    result.lambda = x;
    result.length_error = geo.excess(x.data()) - target_excess;
    result.max_overrun = FitGeometry{corners, segment_lengths}.max_overrun(x.data());
    result.report.solver = "exact";
    result.report.status = SolverStatus::Converged;
    result.report.message = how;
    return result;
  };
  std::vector<double> x = initial_lambda;
  if (x.empty()) {
    ShareFit shares = fit_by_shares(geo, target_excess);
    if (shares.met) return exact(std::move(shares.lambda), "each leg shared by its corners in proportion to their D at lambda*");
    // A coarse grid, then (only when the target falls between what it reaches and what it
    // allows) a fine one: 48 and 1,024 cells (a fine grid on every fit took 10-20 times longer).
    ChainExtremes chain;
    for (const size_t cells : {kCoarseChainGrid, kFineChainGrid}) {
      chain = chain_extremes(geo, cells);
      range.lo = std::max(range.lo, chain.lower), range.hi = std::min(range.hi, chain.upper);
      if (out_of_range()) return refuse();
      if (!chain.most.lambda.empty() && chain.most.best >= target_excess)
        if (std::optional<std::vector<double>> down = descend_to_target(geo, chain.most.lambda, target_excess))
          return exact(std::move(*down), "the chain's grid choice of the most length, lowered to the target");
    }
    x = !chain.most.lambda.empty() ? chain.most.lambda : !shares.lambda.empty() ? shares.lambda : safe;
  }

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
  pull = kPullWeight;
  {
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

std::size_t CornerFitCache::KeyHash::operator()(const std::vector<double>& k) const {
  std::size_t h = k.size();
  for (double v : k) h = h * 1000003u ^ std::hash<double>{}(v);
  return h;
}

CornerFit CornerFitCache::fit(const std::vector<FilletCorner>& corners,
                              const std::vector<double>& segment_lengths, double target_excess) {
  std::vector<double> key{target_excess};
  key.reserve(1 + 2 * corners.size() + segment_lengths.size());
  for (const FilletCorner& k : corners) key.push_back(k.beta()), key.push_back(k.radius());
  key.insert(key.end(), segment_lengths.begin(), segment_lengths.end());
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = fits_.find(key);
    if (it != fits_.end()) {
      ++hits_;
      return it->second;
    }
  }
  // Computed outside the lock; two threads missing the same key compute the same value.
  CornerFit fit = fit_corner_lambdas(corners, segment_lengths, target_excess);
  std::lock_guard<std::mutex> lock(mutex_);
  ++misses_;
  return fits_.emplace(std::move(key), std::move(fit)).first->second;
}

std::size_t CornerFitCache::hits() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return hits_;
}

std::size_t CornerFitCache::misses() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return misses_;
}

}  // namespace cti
