#pragma once
// What a mission replay shows, as one JSON document: the field, the threats (pop-ups with the
// time and vehicle that detected them), each vehicle's flown track (track_codec.hpp), every
// plan that was in force with its trajectories sampled as polylines, the stretches flown blind
// during planning latency, and the event table of events.csv. Nothing in it is recomputed by
// the page but what is drawn: positions come from the simulation's samples, not from a model.
// Samples on the control ticks go in the track stream as runs [vehicle, first tick, count];
// the few off the ticks (each arrival, interpolated within its tick) are listed apart as
// [vehicle, time, X, Y] in the same quanta. A plan's trajectory is a polyline coded the same
// way, as [point count, base64 of one run]. "hits_at" lists each entry into a lethal radius
// as [vehicle, time, x, y, threat], found on the samples' chords as the simulator scores them.
#include <nlohmann/json.hpp>
#include <vector>

#include "core/simulation/simulator.hpp"

namespace cti {

// The format's name and version, checked by the page before it draws anything.
inline constexpr const char* kReplayFormat = "cti-replay-1";

// `extra` (scenario file, experiment, case) is copied under "source".
nlohmann::json replay_data(const SimulationResult& r, const nlohmann::json& extra = nlohmann::json::object());

// A flown sample as a replay holds it (rounded to the quantum).
struct ReplayTrackPoint {
  int vehicle = -1;
  double time = 0.0;
  Vec2 position = Vec2::Zero();
};
// Every sample of a replay document, decoded: the runs in their order, then the off-tick
// samples. For checks and tools; the page has its own decoder. Throws std::invalid_argument
// on a malformed document.
std::vector<ReplayTrackPoint> replay_track_points(const nlohmann::json& data);

// The quantum positions are stored in: a power of two near 1e-6 of the field's diagonal (a
// micrometre on a metre-sized lab field), far below a pixel at any zoom the page allows.
double replay_quantum(const Rect& field);

}  // namespace cti
