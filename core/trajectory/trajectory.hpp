#pragma once
// A planar path of straight lines and circular arcs flown at constant speed: the desired
// trajectory a vehicle's tracking controller follows (desired position, heading, turn rate
// at any time).
#include <variant>
#include <vector>

#include "core/model/geometry.hpp"

namespace cti {

struct LineSegment {
  Vec2 p0 = Vec2::Zero(), p1 = Vec2::Zero();
};

// Points centre + radius * (cos a, sin a) for a from start_angle to start_angle + sweep;
// sweep > 0 turns left (counter-clockwise), sweep < 0 turns right.
struct ArcSegment {
  Vec2 centre = Vec2::Zero();
  double radius = 0.0;
  double start_angle = 0.0;
  double sweep = 0.0;
};

using PathSegment = std::variant<LineSegment, ArcSegment>;

double segment_length(const PathSegment& segment);
Vec2 segment_start(const PathSegment& segment);
Vec2 segment_end(const PathSegment& segment);
// Point and heading (rad, (-pi, pi]) at arc length s in [0, segment_length] from the
// segment's start; a zero-length line has heading 0.
Vec2 segment_point(const PathSegment& segment, double s);
double segment_heading(const PathSegment& segment, double s);
// Signed curvature, 1/m, > 0 turning left; 0 on a line.
double segment_curvature(const PathSegment& segment);

struct TrajectoryState {
  double t = 0.0;
  Vec2 position = Vec2::Zero();
  double heading = 0.0;    // rad, (-pi, pi]
  double turn_rate = 0.0;  // rad/s, > 0 turning left
  double s = 0.0;          // arc length flown since the start, m
};

class Trajectory {
 public:
  Trajectory() = default;
  // Throws std::invalid_argument if speed is not positive and finite, t0 is not finite, a
  // segment is malformed (non-finite, radius <= 0), or consecutive segments do not join
  // (gap above 1e-9 * (1 + size of the path)).
  Trajectory(std::vector<PathSegment> segments, double speed, double t0);

  double length() const { return cumulative_.empty() ? 0.0 : cumulative_.back(); }
  double duration() const { return length() / speed_; }
  double speed() const { return speed_; }
  double start_time() const { return t0_; }
  double end_time() const { return t0_ + duration(); }
  bool empty() const { return segments_.empty(); }
  const std::vector<PathSegment>& segments() const { return segments_; }

  // Desired state at time t. Before the start: the start state, at rest in s. After the end:
  // straight on along the final heading at the same speed (what a controller should aim at),
  // with s still counting. Throws std::logic_error on an empty trajectory.
  TrajectoryState at(double t) const;
  // State at arc length s (same clamping as at()).
  TrajectoryState at_arc_length(double s) const;
  // States at t0 + k / rate_hz for every k with that time inside [t0, end_time()], plus the
  // end state when it falls between samples. Throws std::invalid_argument if rate_hz <= 0.
  std::vector<TrajectoryState> sample(double rate_hz) const;

 private:
  std::vector<PathSegment> segments_;
  std::vector<double> cumulative_;  // arc length at each segment's end
  double speed_ = 1.0;
  double t0_ = 0.0;
};

}  // namespace cti
