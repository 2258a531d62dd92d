#pragma once
// Length-matched corner transitions (three arcs of radius R): turn away from the corner by
// lambda, turn by beta + 2 lambda on the main circle, turn back by lambda. lambda = 0 is the
// inscribed circle (minimum time, shorter than the corner); lambda = lambda_w puts the main
// circle through the waypoint (longer); lambda* in between matches the corner's length.
//
// Notation: beta is the turn angle (between incoming and outgoing directions), R the radius.
// D(lambda) is the distance from the waypoint at which the transition leaves the incoming
// segment and rejoins the outgoing one, so the transition replaces 2 D of polyline.
//
// How D moves with lambda: dD/dlambda = 2 R (cos lambda - sin lambda tan(beta/2)), so D is
// concave in lambda with its maximum at lambda = pi/2 - beta/2. Below beta = 106.3 deg that
// maximum lies beyond lambda_w, so D grows with lambda on [0, lambda_w]; above it D rises and
// then falls. The smallest D on [0, lambda_w] is at an end: the inscribed circle's
// R tan(beta/2) below beta = 134.0 deg, the through-the-waypoint transition's above (a sharp
// turn fits best by going wide, which lengthens it). The length excess
// R (beta + 4 lambda) - 2 D always grows with lambda (negative below lambda*, positive above).
// So a cramped corner shortens its D by a smaller lambda (giving up length) when
// dD/dlambda(lambda*) > 0, i.e. beta < 114.5 deg, and by a larger one (gaining length) above;
// the roomy corners compensate in the opposite direction.
#include <array>

#include "core/model/geometry.hpp"
#include "core/trajectory/trajectory.hpp"

namespace cti {

// Turn angles below this are a straight pass (no corner).
inline constexpr double kStraightTurnAngle = 1e-9;
// Turn angles within this of pi are a reversal: the transition's D is ill-conditioned there
// (and at pi the turn side is undefined), so such a corner is treated as not fitting.
inline constexpr double kReversalMargin = 1e-6;

// g(lambda) = 2 (2 cos lambda - 1) tan(beta/2) + 4 sin lambda - 4 lambda - beta, evaluated
// without the cancellation that the plain formula suffers for small beta and lambda.
double fillet_length_gap(double lambda, double beta);
double fillet_length_gap_derivative(double lambda, double beta);
// lambda*: the root of g in (0, lambda_w) (Newton from lambda_w, monotone, to ~1 ulp);
// independent of R.
// Throws std::invalid_argument unless beta is in (0, pi).
double length_matching_lambda(double beta);
// lambda_w = acos((1 + cos(beta/2)) / 2), in the cancellation-free form
// 2 asin(sin(beta/4) / sqrt(2)).
double through_waypoint_lambda(double beta);

// D(lambda) = R [(2 cos lambda - 1) tan(beta/2) + 2 sin lambda].
double fillet_tangent_distance(double lambda, double beta, double R);
double fillet_tangent_distance_derivative(double lambda, double beta, double R);
// s(lambda) = R (2 cos lambda - 1) / cos(beta/2): waypoint to main-circle centre.
double fillet_centre_distance(double lambda, double beta, double R);
// R (beta + 4 lambda).
double fillet_transition_length(double lambda, double beta, double R);
// R (beta + 4 lambda) - 2 D(lambda) = -R g(lambda), and its derivative in lambda.
double fillet_length_excess(double lambda, double beta, double R);
double fillet_length_excess_derivative(double lambda, double beta, double R);

// One waypoint corner and its transitions.
class FilletCorner {
 public:
  // dir_in / dir_out: directions of the incoming and outgoing segments (normalised here).
  // Throws std::invalid_argument on a non-finite waypoint, a zero or non-finite direction,
  // or a radius that is not positive and finite.
  FilletCorner(const Vec2& waypoint, const Vec2& dir_in, const Vec2& dir_out, double radius);

  const Vec2& waypoint() const { return waypoint_; }
  const Vec2& dir_in() const { return dir_in_; }
  const Vec2& dir_out() const { return dir_out_; }
  double radius() const { return radius_; }
  double beta() const { return beta_; }         // [0, pi]
  int turn_sign() const { return turn_sign_; }  // +1 left, -1 right, 0 straight
  bool is_straight() const { return beta_ < kStraightTurnAngle; }
  bool is_reversal() const { return M_PI - beta_ < kReversalMargin; }
  bool has_transition() const { return !is_straight() && !is_reversal(); }

  // For a corner with a transition; 0 for a straight pass, NaN for a reversal.
  double lambda_star() const { return lambda_star_; }
  double lambda_w() const { return lambda_w_; }

  // D: 0 for a straight pass, +infinity for a reversal.
  double tangent_distance(double lambda) const;
  double tangent_distance_derivative(double lambda) const;
  // The lambda on the rising side of D (lambda in [0, pi/2 - beta/2]) where D equals d, in
  // closed form, rounded so that D(lambda) <= d; 0 when d <= D(0), the peak when d is above
  // the peak's D. The falling side's (lambda >= pi/2 - beta/2, where D(lambda) <= d) likewise.
  double rising_lambda_at_tangent_distance(double d) const;
  double falling_lambda_at_tangent_distance(double d) const;
  // The smallest D over [0, lambda_w] and the lambda giving it (an end of the interval).
  double min_tangent_distance() const;
  double min_tangent_distance_lambda() const;
  double centre_distance(double lambda) const;
  double transition_length(double lambda) const;
  // Transition length minus the 2 D of polyline it replaces (0 at lambda*).
  double length_excess(double lambda) const;
  double length_excess_derivative(double lambda) const;

  Vec2 entry_point(double lambda) const;  // waypoint - D dir_in
  Vec2 exit_point(double lambda) const;   // waypoint + D dir_out
  Vec2 main_centre(double lambda) const;

  // Turn-away arc, main arc, turn-back arc (the first and last have zero sweep at lambda = 0).
  // Throws std::logic_error if the corner has no transition, std::invalid_argument unless
  // lambda is in [0, pi/2].
  std::array<ArcSegment, 3> arcs(double lambda) const;
  // Minimum-time transition: the single inscribed arc, D = R tan(beta/2).
  ArcSegment inscribed_arc() const;
  // Through-the-waypoint transition (lambda = lambda_w).
  std::array<ArcSegment, 3> through_waypoint_arcs() const { return arcs(lambda_w_); }

 private:
  void require_transition(const char* what) const;

  Vec2 waypoint_, dir_in_, dir_out_;
  double radius_ = 0.0;
  double beta_ = 0.0;
  int turn_sign_ = 0;
  double lambda_star_ = 0.0;
  double lambda_w_ = 0.0;
  double tan_half_beta_ = 0.0;  // tan(beta/2)
  double gap_at_zero_ = 0.0;    // 2 (tan(beta/2) - beta/2), g's constant term
};

}  // namespace cti
