#pragma once
// Where a closed-loop mission's vehicles entered lethal radii, for the figures and the replay
// to mark: the simulator counts hits, this finds them again on the recorded samples.
#include <vector>

#include "core/model/geometry.hpp"
#include "core/simulation/simulator.hpp"

namespace cti {

struct SimulationHit {
  int vehicle = 0;
  double time = 0.0;                 // s, interpolated along the chord
  Vec2 position = Vec2::Zero();      // the first point of the chord on the lethal circle
  int threat = 0;
};

// Each entry into a lethal radius as the simulator scores it: a chord between consecutive
// samples of a vehicle that passes within the radius, from a sample outside it. Only the
// threats a vehicle was scored as hitting are walked. Sorted by time.
std::vector<SimulationHit> simulation_hits(const SimulationResult& r);

}  // namespace cti
