#pragma once
// Waypoint path -> flyable trajectory of the same length: an initial turn that honours the
// start heading, then a length-matched three-arc transition at every corner (see
// fillet_corner.hpp). Corners that crowd a segment are fitted jointly (bounded least
// squares) so the total length still equals the polyline's plus the start turn's extra,
// which is the length the coordination assumed. Curvature never exceeds 1/R.
#include <string>
#include <vector>

#include "core/trajectory/corner_fit.hpp"
#include "core/trajectory/fillet_corner.hpp"
#include "core/trajectory/start_turn.hpp"
#include "core/model/geometry.hpp"
#include "core/trajectory/trajectory.hpp"
#include "solvers/least_squares.hpp"
#include "solvers/solver_report.hpp"

namespace cti {

struct FilletOptions {
  double length_rel_tol = 1e-9;  // |trajectory - target| <= tol * target counts as matched
  bool honour_start_heading = true;
  bool force_joint_fit = false;  // fit jointly even when every corner fits at lambda*
  LeastSquaresOptions fit;

  bool IsValid(std::string* why) const;
};

struct TrajectoryBuildReport {
  bool length_matched = false;
  double polyline_length = 0.0;    // of the input waypoints
  double target_length = 0.0;      // polyline_length + start_turn_extra
  double trajectory_length = 0.0;  // true length of the trajectory built
  double start_turn_extra = 0.0;   // towards waypoints[1], as start_turn_extra_length gives it
  int crowded_corners = 0;         // corners that do not fit at lambda* on the input path
  bool used_joint_fit = false;
  int removed_waypoints = 0;          // dropped or merged because no transition fits
  std::vector<Vec2> flown_polyline;   // tangent point of the start turn, corners, target
  std::vector<double> corner_lambda;  // lambda of each corner of flown_polyline
  SolverReport fit;                   // of the joint fit when used
  std::string message;                // empty when nothing had to give; else what and why
};

struct TrajectoryBuild {
  Trajectory trajectory;
  TrajectoryBuildReport report;
};

// R = speed / psi_dot_max. waypoints[0] is the start position, waypoints.back() the target.
// Consecutive duplicate waypoints and collinear ones are dropped. When segments are too short
// for any transition of their corners, waypoints are dropped (next to the start or target)
// or merged (a short interior segment becomes one corner), and the remaining corners are
// fitted to the target length. When the length cannot be met the trajectory is still built
// (closest length found, curvature <= 1/R), length_matched is false and the message says why.
// Throws std::invalid_argument on fewer than 2 distinct waypoints, non-finite values, a speed
// or heading-rate limit that is not positive, or invalid options.
TrajectoryBuild build_length_matched_trajectory(const std::vector<Vec2>& waypoints,
                                                double start_heading, double speed,
                                                double psi_dot_max, double t0,
                                                const FilletOptions& options = {});

}  // namespace cti
