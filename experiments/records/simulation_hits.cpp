#include "experiments/records/simulation_hits.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>

namespace cti {

std::vector<SimulationHit> simulation_hits(const SimulationResult& r) {
  std::vector<SimulationHit> hits;
  if (r.total_hits == 0) return hits;  // (the walk below reads every sample)
  const Scenario& s = r.scenario;
  std::map<std::string, int> threat_index;
  for (size_t j = 0; j < s.threats.size(); ++j) threat_index[s.threats[j].id] = static_cast<int>(j);
  std::vector<std::vector<const SimulationSample*>> flown(s.vehicles.size());
  for (const SimulationSample& smp : r.samples) flown[smp.vehicle].push_back(&smp);
  for (size_t i = 0; i < r.vehicles.size() && i < flown.size(); ++i) {
    std::set<int> threats;
    for (const std::string& id : r.vehicles[i].hit_threats)
      if (const auto it = threat_index.find(id); it != threat_index.end()) threats.insert(it->second);
    const auto& f = flown[i];
    for (int j : threats) {
      const Vec2 c = s.threats[j].position;
      const double radius = s.threats[j].lethal_radius;
      bool inside = (s.vehicles[i].start - c).norm() < radius;
      for (size_t k = 1; k < f.size(); ++k) {
        const Vec2 a = f[k - 1]->position, b = f[k]->position, d = b - a;
        if (point_segment_distance(c, a, b) < radius && !inside) {
          // The first point of the chord on the circle: |a + u d - c| = radius.
          const double A = d.squaredNorm(), B = d.dot(a - c), C = (a - c).squaredNorm() - radius * radius;
          const double disc = B * B - A * C;
          double u = 0.0;
          if (A > 0.0 && C > 0.0) u = disc > 0.0 ? (-B - std::sqrt(disc)) / A : -B / A;
          u = std::clamp(u, 0.0, 1.0);
          hits.push_back({static_cast<int>(i), f[k - 1]->time + u * (f[k]->time - f[k - 1]->time), a + u * d, j});
        }
        inside = (b - c).norm() < radius;
      }
    }
  }
  std::stable_sort(hits.begin(), hits.end(), [](const SimulationHit& x, const SimulationHit& y) { return x.time < y.time; });
  return hits;
}

}  // namespace cti
