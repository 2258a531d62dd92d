#pragma once
// The exposure of a straight segment in closed form: integral over the segment of
// sum_j s_j / max(d_j, floor)^4 ds, exact up to rounding (no sampling, so no threat between
// samples is missed). This is what a plan reports for the straight parts of a flown
// trajectory; the road graph keeps the paper's cheaper three-point rule for edge weights.
#include <vector>

#include "core/model/geometry.hpp"
#include "core/model/scenario.hpp"
#include "core/threats/threat_grid.hpp"

namespace cti {

// integral_{x0}^{x1} dx / max(x^2 + h^2, floor^2)^2 for one threat at perpendicular distance
// h >= 0 from the line, x measured along the line from the foot point; x0 <= x1.
double line_exposure_kernel(double x0, double x1, double h, double floor);

// The segment a -> b against every threat (strengths included).
double line_exposure(const std::vector<Threat>& threats, const Vec2& a, const Vec2& b,
                     double floor);

// The same, nearest threats first, leaving out the far ones once they are certified to add at
// most tail_tol of the value (ThreatGrid::sum_nearest_first); tail_tol = 0 sums every threat.
double line_exposure(const ThreatGrid& grid, const Vec2& a, const Vec2& b, double floor,
                     double tail_tol);

}  // namespace cti
