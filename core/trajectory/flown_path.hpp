#pragma once
// What a vehicle really flies along a candidate path. The geometry is built once, at the
// vehicle's largest turn radius R = v_max / psi_dot_max, and flown unchanged at any speed in
// [v_min, v_max]: every arc then has a radius of at least v / psi_dot_max, so the turn rate
// stays within its limit, and the flown length L and exposure E do not depend on the speed.
// That makes each candidate's cost exactly a + b tau + c / tau^2 in the time-over-target,
// and the trajectory the team coordinates on is the one the vehicle flies.
//
// Geometry: an initial turn of radius R that honours the start heading, then a straight line
// and a three-arc transition at every corner. A corner takes the lambda of the transition
// asked for (length-matched lambda* by default, the inscribed arc 0 or through the waypoint
// lambda_w) where its segments have room for it. Where length-matched corners crowd a leg
// and joint_fit is on (the default), a fit over the corners around each crowded run (up to 8
// corners on each side; fit_corner_lambdas) trades lambda between them so that the flown path
// is still exactly as long as the waypoint path (start turn included), where the legs allow
// it and the fitted path stays clear and in the field. Otherwise a crowded corner takes the
// largest lambda below its own that fits (down to the inscribed arc, lambda = 0). Where even that does not fit, a
// waypoint is removed: among the waypoints next to the crowded segment, the one whose removal
// costs least (w_L length + w_T exposure of the new straight segment, at the reference
// speed), preferring removals whose new segment stays out of every lethal radius.
//
// The exposure is in closed form per threat on lines and arcs (core/threats/line_exposure.hpp,
// arc_exposure.hpp; an arc that grazes a threat falls back to adaptive quadrature to
// arc_rel_tol); the clearance is the exact distance of every arc and line to the nearest
// threat, minus its lethal radius.
#include <optional>
#include <string>
#include <vector>

#include "core/model/geometry.hpp"
#include "core/model/scenario.hpp"
#include "core/threats/threat_grid.hpp"
#include "core/trajectory/trajectory.hpp"

namespace cti {

class CornerFitCache;

struct FlownPathOptions {
  double radius = 0.0;           // m: the geometry's turn radius, v_max / psi_dot_max
  double distance_floor = 1e-3;  // m: exposure integrand floor
  double arc_rel_tol = 1e-9;     // relative tolerance where an arc grazing a threat is integrated numerically
  double tail_tol = 0.0;         // share of a segment's exposure far threats may be left out for (0: none)
  double w_L = 0.0, w_T = 1.0;   // cost of a waypoint removal: w_L length + w_T exposure
  double clearance_margin = 0.0; // m a loiter loop keeps outside every lethal radius
  // Corner transitions and the start turn stay inside the field where a choice of theirs
  // can: a corner that would bulge out takes the inscribed arc, the start turn the other way.
  bool keep_in_field = true;
  CornerTransition transition = CornerTransition::LengthMatched;
  bool joint_fit = true;  // length-matched corners that crowd a leg are fitted jointly

  bool IsValid(std::string* why) const;
};

struct FlownPath {
  bool flyable = false;             // false: no geometry (message says why)
  std::vector<Vec2> waypoints;      // after removals: the start first, the target last
  std::vector<PathSegment> segments;
  std::vector<double> corner_lambda;  // per corner of waypoints[1 .. n-2]
  double length = 0.0;              // m
  double exposure = 0.0;            // integral of sum_j s_j / max(d_j, floor)^4 along it
  double clearance = 0.0;           // min over threats of distance - lethal radius, m
  std::string nearest_threat;       // id of the threat that sets the clearance
  bool inside_field = true;         // every segment inside the field
  int removed_waypoints = 0;
  int reduced_corners = 0;          // corners flown with a lambda below their transition's
  int crowded_corners = 0;          // corners whose transition did not fit on its legs on its own
  bool joint_fit = false;           // the corners were fitted jointly to keep the length
  double start_turn_extra = 0.0;    // m: the start turn's length beyond the straight line it replaces
  // The flown length equals the waypoint path's (after removals) plus start_turn_extra, to 1e-9.
  bool length_matched = false;
  std::string message;              // what had to give; empty when nothing did

  // Flyable and clear of every known lethal radius.
  bool safe() const { return flyable && clearance >= 0.0; }
  // Safe and, where the field is a constraint, inside it.
  bool acceptable(bool keep_in_field) const { return safe() && (inside_field || !keep_in_field); }
};

// The rectangle a vehicle's flown path must stay in when the field is a constraint: the field,
// grown only where the vehicle's state forces it out. On each side, as far as the vehicle
// already is beyond it, plus R (1 - cos a) when its heading points out of that side at an
// angle a from the border: the least any turn of radius >= R from that state goes further
// out (a vehicle tracking a road along the border replans a hair outside it, heading a
// fraction of a degree out). A vehicle inside the field heading along or into it gets the
// field itself.
Rect flight_field(const Rect& field, const Vec2& position, double heading, double radius);

// waypoints[0] is the start position, waypoints.back() the target. Throws
// std::invalid_argument on fewer than two waypoints, non-finite values or invalid options.
// The caches only save work, the result is the same: `cache`, when given, must serve
// (threats, options.distance_floor, options.arc_rel_tol, options.tail_tol)
// (std::invalid_argument otherwise); `corner_fits` remembers joint fits across the flown
// paths that share it.
class SegmentExposureCache;
FlownPath build_flown_path(const std::vector<Vec2>& waypoints, double start_heading,
                           const std::vector<Threat>& threats, const Rect& field,
                           const FlownPathOptions& options, SegmentExposureCache* cache = nullptr,
                           CornerFitCache* corner_fits = nullptr);

// A loiter loop for lengthening a flown path: one full circle of the geometry's radius,
// tangent to a straight part of the path, flown n times. It adds exactly 2 pi R n of length
// and n times its own exposure, so every loop count is one more exact candidate piece.
struct LoiterLoop {
  int segment = -1;      // index into FlownPath::segments (a line)
  double fraction = 0.0; // where along that line the loop leaves and rejoins it
  double side = 1.0;     // +1: loops to the left (counter-clockwise), -1: to the right
  Vec2 point = Vec2::Zero();
  Vec2 centre = Vec2::Zero();
  double radius = 0.0;
  double length = 0.0;    // 2 pi R
  double exposure = 0.0;  // of one loop
  double clearance = 0.0;
};

// The least exposed loop site on the path's straight parts that is clear of every lethal
// radius and inside the field; none if there is no such site. The loop's radius is
// options.radius unless `radius` (>= options.radius) is given.
// The loop also keeps `keep_away` (the target's capture radius: a loop through it would
// arrive early) out of its circle.
struct KeepAway {
  Vec2 centre = Vec2::Zero();
  double radius = 0.0;
};
std::optional<LoiterLoop> best_loiter_loop(const FlownPath& path,
                                           const std::vector<Threat>& threats,
                                           const Rect& field, const FlownPathOptions& options,
                                           double radius = 0.0, const KeepAway& keep_away = {},
                                           SegmentExposureCache* cache = nullptr);

// The path's segments with the loop flown `loops` times (loops = 0: the path itself).
std::vector<PathSegment> segments_with_loops(const FlownPath& path, const LoiterLoop& loop,
                                             int loops);

// Exposure and clearance of single segments, as build_flown_path computes them.
double arc_exposure(const std::vector<Threat>& threats, const ArcSegment& arc, double floor,
                    double rel_tol);
double path_segment_exposure(const std::vector<Threat>& threats, const PathSegment& segment,
                             double floor, double rel_tol);
// The same through the grid, leaving out far threats to tail_tol of the value (0: none).
double path_segment_exposure(const ThreatGrid& grid, const PathSegment& segment, double floor,
                             double rel_tol, double tail_tol);
// The threat with the least (distance to the segment - lethal radius), exactly, through the grid.
ThreatGrid::Nearest nearest_threat(const ThreatGrid& grid, const PathSegment& segment);
// Minimum distance from p to the segment (line or arc).
double distance_to_segment(const Vec2& p, const PathSegment& segment);
// The same for many points against one segment: the arc's end directions are computed once,
// and a point is placed against the arc's span by cross products, not angles.
class SegmentDistance {
 public:
  explicit SegmentDistance(const PathSegment& segment);
  double operator()(const Vec2& p) const;
  // For an arc: whether it passes the direction v from its centre (false for a line).
  bool spans_direction(const Vec2& v) const;

 private:
  bool line_ = true;
  Vec2 p0_ = Vec2::Zero(), p1_ = Vec2::Zero();  // line ends, or the arc's ends
  Vec2 centre_ = Vec2::Zero();
  double radius_ = 0.0, span_ = 0.0;            // span: |sweep|, counter-clockwise from e_lo_
  Vec2 e_lo_ = Vec2::Zero(), e_hi_ = Vec2::Zero();
};
// The path length still to fly at the first closest approach to `target` (a local minimum of
// the distance) within `radius`, the path's end left out (0 if none; exact for lines and
// arcs). A vehicle counts as arrived at its closest approach inside its target's capture
// radius, so a path with such a pass before its end arrives early.
double remaining_at_first_capture(const std::vector<PathSegment>& segments, const Vec2& target,
                                  double radius);
// True when the whole segment lies inside the rectangle (tolerance tol).
bool segment_inside(const Rect& field, const PathSegment& segment, double tol);

}  // namespace cti
