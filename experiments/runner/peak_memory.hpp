#pragma once
// Resident memory of this process, for the runner's per-case peak-memory metric. Linux only
// (/proc/self); elsewhere every call reports that it cannot measure.
#include <optional>

namespace cti {

// VmRSS and VmHWM of /proc/self/status, in MB (10^6 bytes).
std::optional<double> resident_mb();
std::optional<double> peak_resident_mb();

// Hands freed heap back to the system and resets the peak to the current resident size, so
// that the peak read after a piece of work is that work's. False when the peak cannot be reset.
bool reset_peak_resident();

}  // namespace cti
