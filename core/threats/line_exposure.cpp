#include "core/threats/line_exposure.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cti {

namespace {

// S(phi) = (phi - sin(2 phi) / 2) / phi^3: with phi = atan(q), q = h / x,
// integral_x^inf dx / (x^2 + h^2)^2 = (1/2) (phi / h)^3 S(phi). The series is used for small
// phi, where the plain formula cancels (S(0) = 2/3); otherwise sin(2 phi) = 2 q / (1 + q^2).
double S(double phi, double q) {
  if (phi < 0.25) {
    // sum_{k>=1} (-1)^(k+1) 4^k phi^(2k-2) / (2k+1)!
    const double p2 = phi * phi;
    double term = 4.0 / 6.0, sum = term;
    for (int k = 2; k <= 12; ++k) {
      term *= -4.0 * p2 / ((2.0 * k) * (2.0 * k + 1.0));
      sum += term;
    }
    return sum;
  }
  return (phi - q / (1.0 + q * q)) / (phi * phi * phi);
}

// integral_x^inf dx / (x^2 + h^2)^2 for x >= 0, h > 0, stable for x >> h and for x = 0.
double tail(double x, double h) {
  if (x <= 0.0) return M_PI / (4.0 * h * h * h);
  const double q = h / x;
  const double phi = std::atan(q);
  const double r = (q > 0.0 ? phi / q : 1.0) / x;  // phi / h, also in the limit h -> 0
  return 0.5 * r * r * r * S(phi, q);
}

// integral_{x0}^{x1} dx / (x^2 + h^2)^2 for 0 <= x0 <= x1 (x1 may be +inf), h >= 0 with h > 0
// or x0 > 0.
double positive_part(double x0, double x1, double h) {
  if (!(x1 > x0)) return 0.0;
  if (h <= 0.0) return (1.0 / (x0 * x0 * x0) - (std::isinf(x1) ? 0.0 : 1.0 / (x1 * x1 * x1))) / 3.0;
  const double t1 = std::isinf(x1) ? 0.0 : tail(x1, h);
  return std::max(0.0, tail(x0, h) - t1);
}

// integral_{x0}^{x1} dx / (x^2 + h^2)^2 for h > 0, split at 0 by symmetry.
double unclamped(double x0, double x1, double h) {
  if (x0 >= 0.0) return positive_part(x0, x1, h);
  if (x1 <= 0.0) return positive_part(-x1, -x0, h);
  return positive_part(0.0, -x0, h) + positive_part(0.0, x1, h);
}

}  // namespace

double line_exposure_kernel(double x0, double x1, double h, double floor) {
  if (!(floor > 0.0)) throw std::invalid_argument("line_exposure_kernel: the distance floor must be positive");
  if (!(x1 >= x0)) return 0.0;
  h = std::abs(h);
  if (h >= floor) return unclamped(x0, x1, h);
  // Inside |x| < w the distance is below the floor and the integrand is 1 / floor^4.
  const double w = std::sqrt(floor * floor - h * h);
  double total = 0.0;
  const double c0 = std::max(x0, -w), c1 = std::min(x1, w);
  if (c1 > c0) total += (c1 - c0) / (floor * floor * floor * floor);
  if (x0 < -w) total += positive_part(std::max(w, -x1), -x0, h);
  if (x1 > w) total += positive_part(std::max(w, x0), x1, h);
  return total;
}

double line_exposure(const std::vector<Threat>& threats, const Vec2& a, const Vec2& b,
                     double floor) {
  const Vec2 d = b - a;
  const double L = d.norm();
  if (!(L > 0.0)) return 0.0;
  const Vec2 u = d / L;
  double total = 0.0;
  for (const Threat& t : threats) {
    const Vec2 q = t.position - a;
    const double along = q.dot(u);
    const double h = std::abs(u.x() * q.y() - u.y() * q.x());
    total += t.strength * line_exposure_kernel(-along, L - along, h, floor);
  }
  return total;
}

double line_exposure(const ThreatGrid& grid, const Vec2& a, const Vec2& b, double floor,
                     double tail_tol) {
  const Vec2 d = b - a;
  const double L = d.norm();
  if (!(L > 0.0)) return 0.0;
  const Vec2 u = d / L;
  const auto share = [&](const Vec2& p, double strength) {
    const Vec2 q = p - a;
    const double along = q.dot(u);
    const double h = std::abs(u.x() * q.y() - u.y() * q.x());
    return strength * line_exposure_kernel(-along, L - along, h, floor);
  };
  // A threat at least r from the segment adds at most L / max(r, floor)^4 per unit strength.
  const auto per_strength = [&](double r) {
    const double m = std::max(r, floor);
    return L / (m * m * m * m);
  };
  return grid.sum_nearest_first(a.cwiseMin(b), a.cwiseMax(b), tail_tol, share, per_strength).value;
}

}  // namespace cti
