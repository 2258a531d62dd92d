#pragma once
// The turn that takes a vehicle from its heading onto the straight line to its next waypoint.
#include "core/model/geometry.hpp"
#include "core/trajectory/trajectory.hpp"

namespace cti {

// The initial turn: an arc of radius R from the start at the start heading, then the line
// tangent to it through the next waypoint; of the two turn directions the shorter one (a
// direction whose circle holds the waypoint has no tangent line and is skipped).
struct StartTurn {
  bool turns = false;                 // false: the start heading already points at `next`
  ArcSegment arc;                     // meaningful when turns
  Vec2 tangent_point = Vec2::Zero();  // where the arc meets the tangent line (start if no turn)
  double length = 0.0;                // arc + tangent line
  double extra_length = 0.0;          // length - |next - start| (>= 0)
};

// Throws std::invalid_argument if next == start, R is not positive, or inputs are not finite.
// side: 0 takes the shorter direction, +1 forces a left turn, -1 a right turn.
StartTurn plan_start_turn(const Vec2& start, double heading, const Vec2& next, double R,
                          int side = 0);
// The start turn's extra length, for costing a path before coordination.
double start_turn_extra_length(const Vec2& start, double heading, const Vec2& next, double R);

}  // namespace cti
