#pragma once
// Shared helpers for the test suites: random scenarios built in code, repository paths.
#include <cmath>
#include <string>

#include "core/model/random_scenario.hpp"
#include "core/model/scenario.hpp"
#include "core/model/scenario_io.hpp"

namespace cti::testing_support {

inline std::string source_path(const std::string& rel) { return std::string(CTI_SOURCE_DIR) + "/" + rel; }

// Adaptive Simpson over [a, b], started from 64 panels so that no narrow peak hides between
// the first samples; abs_tol is split over the panels. The tests' quadrature oracle.
template <class F>
double adaptive_simpson_panel(F& f, double a, double b, double fa, double fm, double fb, double whole,
                              double tol, int depth) {
  const double m = 0.5 * (a + b), flm = f(0.5 * (a + m)), frm = f(0.5 * (m + b));
  const double left = (m - a) / 6.0 * (fa + 4.0 * flm + fm), right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
  if (depth > 40 || std::abs(left + right - whole) <= 15.0 * tol) return left + right + (left + right - whole) / 15.0;
  return adaptive_simpson_panel(f, a, m, fa, flm, fm, left, 0.5 * tol, depth + 1) +
         adaptive_simpson_panel(f, m, b, fm, frm, fb, right, 0.5 * tol, depth + 1);
}
template <class F>
double integrate_adaptive(F f, double a, double b, double abs_tol) {
  double total = 0.0;
  for (int k = 0; k < 64; ++k) {
    const double x0 = a + (b - a) * k / 64.0, x1 = a + (b - a) * (k + 1) / 64.0;
    const double f0 = f(x0), fm = f(0.5 * (x0 + x1)), f1 = f(x1);
    total += adaptive_simpson_panel(f, x0, x1, f0, fm, f1, (x1 - x0) / 6.0 * (f0 + 4.0 * fm + f1), abs_tol / 64.0, 0);
  }
  return total;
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
