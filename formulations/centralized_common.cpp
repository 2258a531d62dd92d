#include "formulations/centralized_common.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace cti {

namespace {
constexpr size_t kInt = sizeof(std::int32_t);
constexpr size_t kDouble = sizeof(double);
}  // namespace

size_t centralized_uplink_bytes(const PlanningState& state) {
  const size_t per_vehicle = kInt + 8 * kDouble + kInt + 4 * kDouble * state.known_threats.size();
  return per_vehicle * state.vehicles.size();
}

size_t centralized_downlink_bytes(const std::vector<VehiclePlan>& plans) {
  size_t bytes = 0;
  for (const VehiclePlan& p : plans)
    bytes += 2 * kInt + 2 * kDouble * p.waypoints.size() + 2 * kDouble;
  return bytes;
}

double tot_spread(const std::vector<VehiclePlan>& plans) {
  if (plans.empty()) return 0.0;
  double lo = plans[0].tot, hi = plans[0].tot;
  for (const VehiclePlan& p : plans) lo = std::min(lo, p.tot), hi = std::max(hi, p.tot);
  return hi - lo;
}

}  // namespace cti
