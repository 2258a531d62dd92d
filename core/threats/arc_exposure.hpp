#pragma once
// The exposure of a circular arc: integral over centre + r (cos u, sin u), u from start_angle
// to start_angle + sweep (|sweep| may exceed 2 pi: full turns), of
// sum_j s_j / max(d_j, floor)^4 ds.
//
// Per threat it is in closed form. With w = centre - q, rho = |w|, the squared distance is
// A + B cos x (A = rho^2 + r^2, B = 2 r rho, x = u - angle(w)), and
//   integral dx / (A + B cos x)^2 = -B sin x / (k^2 (A + B cos x)) + (2 A / k^3) atan(t tan(x / 2))
// with k = |rho^2 - r^2|, t = |rho - r| / (rho + r); a full turn is 2 pi A / k^3. A threat whose
// circle comes within the floor (the integrand is clamped there) or whose closed form would
// lose more than a small share of rel_tol to cancellation (the arc nearly grazes it) is
// integrated by adaptive Gauss-Kronrod instead, to rel_tol of the arc's total.
#include <vector>

#include "core/model/geometry.hpp"
#include "core/model/scenario.hpp"
#include "core/threats/threat_grid.hpp"

namespace cti {

double circular_arc_exposure(const std::vector<Threat>& threats, const Vec2& centre,
                             double radius, double start_angle, double sweep, double floor,
                             double rel_tol);

// One full turn of the circle (2 pi r of path), the same integral; exact unless the circle
// passes within the floor of a threat, then as circular_arc_exposure.
double circle_exposure(const std::vector<Threat>& threats, const Vec2& centre, double radius,
                       double floor, double rel_tol);

// The same two integrals, nearest threats first, leaving out the far ones once they are
// certified to add at most tail_tol of the value (ThreatGrid::sum_nearest_first); tail_tol = 0
// sums every threat.
double circular_arc_exposure(const ThreatGrid& grid, const Vec2& centre, double radius,
                             double start_angle, double sweep, double floor, double rel_tol,
                             double tail_tol);
double circle_exposure(const ThreatGrid& grid, const Vec2& centre, double radius, double floor,
                       double rel_tol, double tail_tol);

}  // namespace cti
