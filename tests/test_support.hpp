#pragma once
// Shared helpers for the test suites: random scenarios built in code, repository paths, and
// the quadrature oracles that check the exposure code independently of core/threats.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/model/random_scenario.hpp"
#include "core/model/scenario.hpp"
#include "core/model/scenario_io.hpp"
#include "core/trajectory/trajectory.hpp"

namespace cti::testing_support {

inline std::string source_path(const std::string& rel) { return std::string(CTI_SOURCE_DIR) + "/" + rel; }

// Composite Simpson on [a, b] with n (even) panels.
template <class F>
double integrate_simpson(F f, double a, double b, int n) {
  const double h = (b - a) / n;
  double s = f(a) + f(b);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4.0 : 2.0) * f(a + i * h);
  return s * h / 3.0;
}

// Adaptive Simpson over [a, b], started from 64 panels so that no narrow peak hides between
// the first samples. A panel is done when its error estimate is within its share of abs_tol
// or within rel_tol of its own value (for a positive integrand the estimated errors then sum
// to at most abs_tol + rel_tol x the integral, whatever scale abs_tol was guessed from). It
// also stops once its two estimates agree to rounding, or at depth 30 (2^-36 of the
// interval), so that a tolerance below what doubles resolve cannot make it recurse without
// end. The tests' quadrature oracle.
template <class F>
double adaptive_simpson_panel(F& f, double a, double b, double fa, double fm, double fb, double whole,
                              double tol, double rel_tol, int depth) {
  const double m = 0.5 * (a + b), flm = f(0.5 * (a + m)), frm = f(0.5 * (m + b));
  const double left = (m - a) / 6.0 * (fa + 4.0 * flm + fm), right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
  const double diff = std::abs(left + right - whole), value = std::abs(left + right);
  if (depth >= 30 || diff <= 15.0 * std::max(tol, rel_tol * value) ||
      diff <= 64.0 * std::numeric_limits<double>::epsilon() * value)
    return left + right + (left + right - whole) / 15.0;
  return adaptive_simpson_panel(f, a, m, fa, flm, fm, left, 0.5 * tol, rel_tol, depth + 1) +
         adaptive_simpson_panel(f, m, b, fm, frm, fb, right, 0.5 * tol, rel_tol, depth + 1);
}
template <class F>
double integrate_adaptive(F f, double a, double b, double abs_tol, double rel_tol = 0.0) {
  double total = 0.0;
  for (int k = 0; k < 64; ++k) {
    const double x0 = a + (b - a) * k / 64.0, x1 = a + (b - a) * (k + 1) / 64.0;
    const double f0 = f(x0), fm = f(0.5 * (x0 + x1)), f1 = f(x1);
    total += adaptive_simpson_panel(f, x0, x1, f0, fm, f1, (x1 - x0) / 6.0 * (f0 + 4.0 * fm + f1), abs_tol / 64.0,
                                    rel_tol, 0);
  }
  return total;
}

// The exposure intensity sum_j s_j / max(d_j, floor)^4 at p, written out here apart from
// core/threats so that it checks that code rather than repeats it.
inline double exposure_intensity(const std::vector<Threat>& threats, const Vec2& p, double floor) {
  double v = 0.0;
  for (const Threat& t : threats) {
    const double d2 = std::max((t.position - p).squaredNorm(), floor * floor);
    v += t.strength / (d2 * d2);
  }
  return v;
}

// The exposure along one flown segment (line or arc), to about 1e-10 of its value: the
// tolerance is relative to a first pass made to about 1e-4 of each panel's own value (the
// integrand is positive, so that pass needs no scale). A rough total from a few fixed samples
// instead can miss the peak next to a threat by orders of magnitude and then ask for a
// tolerance that the peak's panels reach only at enormous depth.
// With `max_evaluations` > 0 it gives up after that many evaluations of the integrand and
// returns NaN: far from the origin (coordinates 1e9 m, a field 1e4 m across) rounding makes the
// integrand noisy at the scale the tolerance asks for, and the recursion runs to its depth
// limit in every panel.
inline double segment_exposure_oracle(const PathSegment& seg, const std::vector<Threat>& threats, double floor,
                                      long max_evaluations = 0) {
  struct OverBudget {};
  long evaluations = 0;
  const auto f = [&](double s) {
    if (max_evaluations > 0 && ++evaluations > max_evaluations) throw OverBudget();
    return exposure_intensity(threats, segment_point(seg, s), floor);
  };
  const double L = segment_length(seg);
  try {
    const double rough = integrate_adaptive(f, 0.0, L, 0.0, 1e-4);
    return integrate_adaptive(f, 0.0, L, 1e-10 * rough);
  } catch (const OverBudget&) {
    return std::numeric_limits<double>::quiet_NaN();
  }
}

// A random mission in a 100 m x 100 m field from the one generator (core/model/random_scenario):
// threats spread uniformly, vehicles crossing from the west edge to the east edge, valid by
// construction. Vehicles are named V0, V1, ... (the tests index them so).
inline Scenario random_scenario(unsigned seed, int n_threats, int n_vehicles, int k = 6) {
  RandomScenarioParams p;
  p.threats = n_threats;
  p.vehicles = n_vehicles;
  p.k = k;
  p.v_min = 1.1;
  p.v_max = 1.4;
  p.speed_spread = 0.1;
  p.psi_dot_max = 1.0;
  p.lethal_radius = 2.0;
  p.w_L = 1.0;
  p.w_T = 200.0;
  Scenario s = cti::random_scenario(p, seed, "random-" + std::to_string(seed));
  for (size_t i = 0; i < s.vehicles.size(); ++i) s.vehicles[i].id = "V" + std::to_string(i);
  validate_scenario(s);
  return s;
}

}  // namespace cti::testing_support
