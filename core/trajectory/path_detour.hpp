#pragma once
// Timing extension by a detour: a symmetric bulge on a straight part of a flown path that
// lengthens it by an exact, freely chosen amount. Where a loiter loop does not fit (a loop
// needs a clear disc of diameter 2R and adds at least 2 pi R) a detour often does: a small
// lengthening needs only a shallow bulge.
//
// Shape, on a line with direction u, bulging to `side`: an arc of radius r turning side * a,
// a straight leg h, an arc turning -side * 2a, a leg h, an arc turning side * a. It leaves and
// rejoins the line tangentially, so headings stay continuous, and with a <= pi/2 it never
// crosses itself. It spans a chord D = 4 r sin a + 2 h cos a of the line, reaches
// 2 r (1 - cos a) + h sin a off it, and adds
//   extra = 4 r a + 2 h - D
// of length: from 0 (a -> 0) upwards without bound (h grows), so every lengthening is one
// detour, exactly costed like any flown path.
#include <optional>
#include <vector>

#include "core/trajectory/flown_path.hpp"

namespace cti {

struct PathDetour {
  int segment = -1;     // the line of FlownPath::segments it replaces part of
  double from = 0.0;    // m along that line where it leaves it
  double side = 1.0;    // +1: bulges to the left of the line, -1: to the right
  double radius = 0.0;  // m, of its three arcs
  double angle = 0.0;   // rad in (0, pi/2]: the first arc's turn
  double leg = 0.0;     // m, each of the two straight legs

  double chord() const;         // m of the line it spans
  double extra_length() const;  // m it adds
  double offset() const;        // m it reaches off the line
};

// The leg that makes a detour of radius r and first turn a add `extra` (negative when even
// h = 0 adds more), and the turn a in (0, pi/2] with no leg that adds `extra` (NaN when
// extra > 4 r (pi/2 - 1), the most a detour without legs adds).
double detour_leg_for(double extra, double radius, double angle);
double detour_angle_without_legs(double extra, double radius);

// The detour's five segments (arc, leg, arc, leg, arc) on line `line`, legs of zero length
// left out.
std::vector<PathSegment> detour_segments(const LineSegment& line, const PathDetour& detour);

struct DetouredPath {
  FlownPath path;  // the flown path with the detour: length, exposure, clearance recomputed
  PathDetour detour;
};

// The least exposed detour adding exactly `extra` m (> 0) to `path`, on any of its straight
// parts, either side, with arcs of radius options.radius: clear of every lethal radius by
// options.clearance_margin, inside `field` and out of `keep_away` (twice the target's capture
// radius: a pass that close would count as an early arrival). Tried are several shapes
// (first turns from pi/12 to pi/2, and the one without legs) at nine positions along each
// line that has room for their chord; none when no tried site is clear.
std::optional<DetouredPath> best_detour(const FlownPath& path, double extra, const std::vector<Threat>& threats,
                                        const Rect& field, const FlownPathOptions& options,
                                        const KeepAway& keep_away = {}, SegmentExposureCache* cache = nullptr);

}  // namespace cti
