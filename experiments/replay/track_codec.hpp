#pragma once
// The compact encoding of flown tracks in a replay file. An hour of a 100-vehicle mission at
// 10 Hz is 3.6 million samples: as JSON text that is over 40 MB, so positions are stored as
// integers of a fixed quantum and coded as second differences (a vehicle flying straight at
// constant speed gives zeros), each a zigzag varint, then base64. Smooth flight costs about
// one byte per coordinate per sample.
//
// Stream layout, per run of consecutive samples of one vehicle, x and y interleaved:
//   X0 Y0                 absolute, in quanta from the origin
//   dX1 dY1               first differences (runs of two samples or more)
//   ddX_k ddY_k, k >= 2   second differences
// Every integer is zigzag-mapped (0, -1, 1, -2, ... -> 0, 1, 2, 3, ...) and written as a
// little-endian base-128 varint (7 bits per byte, high bit set on all but the last byte).
#include <cstdint>
#include <string>
#include <vector>

namespace cti {

// Appends one run's quantised points (x0, y0, x1, y1, ...).
void append_track_run(const std::vector<int64_t>& xy, std::string& bytes);

// Decodes `count` points of one run starting at byte `pos`, advancing it; throws
// std::invalid_argument on a truncated or malformed stream.
std::vector<int64_t> decode_track_run(const std::string& bytes, size_t& pos, size_t count);

std::string base64_encode(const std::string& bytes);
std::string base64_decode(const std::string& text);  // throws std::invalid_argument

}  // namespace cti
