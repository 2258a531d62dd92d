#pragma once
// Lengthening a path with a detour ("jog") waypoint, as robots 2 and 3 do in the paper when
// the team's common arrival time is later than their shortest routes allow.
#include <vector>

#include "core/threats/exposure.hpp"
#include "core/model/geometry.hpp"

namespace cti {

struct JogChoice {
  int segment = -1;        // the jog replaces waypoints[segment] -> waypoints[segment + 1]
  double side = 1.0;       // +1: left of the segment's direction, -1: right
  double exposure = 0.0;   // exposure of the whole jogged path
};

// The path with segment `segment` replaced by two legs through a waypoint on its perpendicular
// bisector, so that the path grows by `extra` metres.
std::vector<Vec2> insert_jog(const std::vector<Vec2>& waypoints, int segment, double side,
                             double extra);

// The segment and side whose jog of `extra` metres adds the least exposure while keeping the
// jog waypoint in the field. The first leg is left alone when there is another (it carries the
// start turn). segment = -1 when no jog fits.
JogChoice best_jog(const std::vector<Vec2>& waypoints, double extra, const Rect& field,
                   const ThreatField& threats, const ExposureOptions& opts);

}  // namespace cti
