#pragma once
// What a mission replay shows, as one JSON document: the field, the threats (pop-ups with the
// time and vehicle that detected them), each vehicle's flown track (track_codec.hpp), every
// plan that was in force with its trajectories sampled as polylines, the stretches flown blind
// during planning latency, and the event table of events.csv. Nothing in it is recomputed by
// the page but what is drawn: positions come from the simulation's samples, not from a model.
// Samples on the control ticks go in the track stream as runs [vehicle, first tick, count];
// the few off the ticks (each arrival, interpolated within its tick) are listed apart as
// [vehicle, time, X, Y] in the same quanta.
#include <nlohmann/json.hpp>

#include "core/simulation/simulator.hpp"

namespace cti {

// The format's name and version, checked by the page before it draws anything.
inline constexpr const char* kReplayFormat = "cti-replay-1";

// `extra` (scenario file, experiment, case) is copied under "source".
nlohmann::json replay_data(const SimulationResult& r, const nlohmann::json& extra = nlohmann::json::object());

// The quantum positions are stored in: a power of two near 1e-6 of the field's diagonal (a
// micrometre on a metre-sized lab field), far below a pixel at any zoom the page allows.
double replay_quantum(const Rect& field);

}  // namespace cti
