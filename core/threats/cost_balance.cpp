#include "core/threats/cost_balance.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "core/threats/line_exposure.hpp"

namespace cti {

namespace {
constexpr double kNegligibleShare = 1e-6;
}

std::vector<InputWarning> cost_balance_warnings(const Scenario& s) {
  const double length_weight = s.weights.w_L + s.weights.w_F;
  if (!(s.weights.w_T > 0.0) || !(length_weight > 0.0) || s.threats.empty() || s.vehicles.empty()) return {};
  double largest_share = 0.0;
  for (const VehicleSpec& v : s.vehicles) {
    const double length = (v.target - v.start).norm();
    if (!(length > 0.0)) return {};
    const double exposure = line_exposure(s.threats, v.start, v.target, s.distance_floor());
    largest_share = std::max(largest_share, s.weights.w_T * exposure / (length_weight * length));
    if (largest_share >= kNegligibleShare) return {};
  }
  return {{s.source_file.empty() ? std::string("<scenario>") : s.source_file, 0, "weights.w_T",
           fmt::format("the threat term is at most {:.2g} of the length term on every vehicle's straight line to "
                       "its target, so threats can hardly change a plan; if the weights were chosen at another "
                       "scale, give weights.length_scale (exposure grows as length^-3)",
                       largest_share)}};
}

void add_cost_balance_warnings(Scenario& s) {
  for (InputWarning& w : cost_balance_warnings(s)) s.warnings.push_back(std::move(w));
}

}  // namespace cti
