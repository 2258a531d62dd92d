#include "core/threats/cost_balance.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/threats/line_exposure.hpp"

namespace cti {

namespace {
constexpr double kNegligibleShare = 1e-6;
constexpr double kDominantShare = 1e6;

std::string file_of(const Scenario& s) {
  return s.source_file.empty() ? std::string("<scenario>") : s.source_file;
}

// The largest share w_T E / ((w_L + w_F) L) over the vehicles, E the exposure of the straight
// line start -> target; 0 once a vehicle reaches kNegligibleShare (no warning then).
double largest_straight_line_share(const Scenario& s, double length_weight) {
  double largest = 0.0;
  for (const VehicleSpec& v : s.vehicles) {
    const double length = (v.target - v.start).norm();
    if (!(length > 0.0)) return 0.0;
    const double exposure = line_exposure(s.threats, v.start, v.target, s.distance_floor());
    largest = std::max(largest, s.weights.w_T * exposure / (length_weight * length));
    if (largest >= kNegligibleShare) return 0.0;
  }
  return largest;
}

// The smallest share over the vehicles of a lower bound on w_T E / ((w_L + w_F) L) that holds
// for every path inside the field: at any point of the field threat j is no farther than its
// farthest field corner D_j, so the integrand is at least sum_j s_j / max(D_j, floor)^4; and
// the path is no shorter than the straight line, so the ratio E / L is at least that sum.
// 0 when some vehicle's bound stays below kDominantShare (no warning then).
double smallest_share_lower_bound(const Scenario& s, double length_weight) {
  const Rect& f = s.field;
  const double floor = s.distance_floor();
  double density = 0.0;
  for (const Threat& t : s.threats) {
    const double dx = std::max(t.position.x() - f.x_min, f.x_max - t.position.x());
    const double dy = std::max(t.position.y() - f.y_min, f.y_max - t.position.y());
    const double d = std::max(std::hypot(dx, dy), floor);
    density += t.strength / (d * d * d * d);
  }
  const double share = s.weights.w_T * density / length_weight;
  for (const VehicleSpec& v : s.vehicles)
    if (!((v.target - v.start).norm() > 0.0)) return 0.0;
  return share >= kDominantShare ? share : 0.0;
}
}  // namespace

std::vector<InputWarning> cost_balance_warnings(const Scenario& s) {
  const double length_weight = s.weights.w_L + s.weights.w_F;
  if (!(s.weights.w_T > 0.0) || !(length_weight > 0.0) || s.threats.empty() || s.vehicles.empty()) return {};
  if (const double share = largest_straight_line_share(s, length_weight); share > 0.0)
    return {{file_of(s), 0, "weights.w_T",
             fmt::format("the threat term is at most {:.2g} of the length term on every vehicle's straight line "
                         "to its target, so threats can hardly change a plan; if the weights were chosen at "
                         "another scale, give weights.length_scale (exposure grows as length^-3)",
                         share)}};
  // Paths that may leave the field can escape any field-sized bound.
  if (s.planner.allow_leaving_field) return {};
  if (const double share = smallest_share_lower_bound(s, length_weight); share > 0.0)
    return {{file_of(s), 0, "weights.w_T",
             fmt::format("the threat term is at least {:.2g} times the length term on every path inside the "
                         "field, so weights.w_L and weights.w_F can hardly change a plan; if the weights were "
                         "chosen at another scale, give weights.length_scale (exposure grows as length^-3)",
                         share)}};
  return {};
}

void add_cost_balance_warnings(Scenario& s) {
  for (InputWarning& w : cost_balance_warnings(s)) s.warnings.push_back(std::move(w));
}

}  // namespace cti
