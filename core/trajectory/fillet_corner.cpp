#include "core/trajectory/fillet_corner.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace cti {

namespace {

// x - sin x without cancellation: its Taylor series below 0.5 (terms to x^17, truncation
// below 1e-17 relative), the plain difference above (at most ~5 bits lost there).
double x_minus_sin(double x) {
  if (std::abs(x) >= 0.5) return x - std::sin(x);
  const double x2 = x * x;
  double term = x * x2 / 6.0;  // x^3 / 3!
  double sum = term;
  for (int k = 5; k <= 17; k += 2) {
    term *= -x2 / static_cast<double>((k - 1) * k);
    sum += term;
  }
  return sum;
}

// tan h - h = (2 h sin^2(h/2) - (h - sin h)) / cos h: the two terms are h^3/2 and h^3/6, so
// the difference loses under a bit.
double tan_minus_x(double h) {
  const double sh = std::sin(0.5 * h);
  return (2.0 * h * sh * sh - x_minus_sin(h)) / std::cos(h);
}

std::string deg(double rad) { return std::to_string(rad * 180.0 / M_PI); }

}  // namespace

double fillet_length_gap(double lambda, double beta) {
  // 2 (2 cos l - 1) tan h = 2 tan h - 8 sin^2(l/2) tan h, and 4 sin l - 4 l = -4 (l - sin l):
  // g = 2 (tan h - h) - 8 sin^2(l/2) tan h - 4 (l - sin l), every term O(beta^3).
  const double h = 0.5 * beta;
  const double sl = std::sin(0.5 * lambda);
  return 2.0 * tan_minus_x(h) - 8.0 * sl * sl * std::tan(h) - 4.0 * x_minus_sin(lambda);
}

double fillet_length_gap_derivative(double lambda, double beta) {
  const double sl = std::sin(0.5 * lambda);
  return -4.0 * std::sin(lambda) * std::tan(0.5 * beta) - 8.0 * sl * sl;
}

double through_waypoint_lambda(double beta) {
  // cos l = (1 + cos h) / 2  <=>  sin^2(l/2) = sin^2(h/2) / 2, with h = beta / 2.
  return 2.0 * std::asin(std::sin(0.25 * beta) / std::sqrt(2.0));
}

// Newton's root of g for one beta, below.
static double length_matching_root(double beta);

double length_matching_lambda(double beta) {
  if (!(beta > 0.0 && beta < M_PI))
    throw std::invalid_argument("length_matching_lambda: beta = " + std::to_string(beta) +
                                " rad is outside (0, pi)");
  // The same corners come back in every candidate that shares them and in every layout
  // attempt, and the root costs ~20 sin/cos/tan: a direct-mapped table per thread, keyed by
  // beta's bits, gives back the very value computed before.
  struct Entry {
    std::uint64_t bits = 0;
    double lambda = 0.0;
  };
  thread_local std::array<Entry, 1024> memo{};
  std::uint64_t bits;
  std::memcpy(&bits, &beta, sizeof bits);
  Entry& e = memo[(bits ^ (bits >> 29) ^ (bits >> 47)) & (memo.size() - 1)];
  if (e.bits == bits) return e.lambda;  // beta > 0, so its bits are never the empty 0
  e.bits = bits;
  e.lambda = length_matching_root(beta);
  return e.lambda;
}

static double length_matching_root(double beta) {
  // g(0) = 2 (tan h - h) > 0, g decreasing and concave (g'' = -4 cos l tan h - 4 sin l < 0),
  // g(lambda_w) < 0. Newton from lambda_w therefore stays right of the root and converges
  // monotonically (each tangent lies above g, so it crosses zero at or right of the root).
  // A start inside the bracket can overshoot the root from the left and fall back to slow
  // bisection once the bracket's right end sits on the root.
  double x = through_waypoint_lambda(beta);
  for (int iter = 0; iter < 100; ++iter) {
    const double f = fillet_length_gap(x, beta);
    if (f >= 0.0) return x;  // reached the root to rounding
    const double df = fillet_length_gap_derivative(x, beta);
    double next = x - f / df;
    if (!(next < x)) return x;          // the step is below rounding
    if (!(next > 0.0)) next = 0.5 * x;  // cannot happen in exact arithmetic; stay in (0, x)
    if (x - next <= 2.0 * std::numeric_limits<double>::epsilon() * next) return next;
    x = next;
  }
  return x;
}

double fillet_tangent_distance(double lambda, double beta, double R) {
  return R * ((2.0 * std::cos(lambda) - 1.0) * std::tan(0.5 * beta) + 2.0 * std::sin(lambda));
}

double fillet_tangent_distance_derivative(double lambda, double beta, double R) {
  return 2.0 * R * (std::cos(lambda) - std::sin(lambda) * std::tan(0.5 * beta));
}

double fillet_centre_distance(double lambda, double beta, double R) {
  return R * (2.0 * std::cos(lambda) - 1.0) / std::cos(0.5 * beta);
}

double fillet_transition_length(double lambda, double beta, double R) {
  return R * (beta + 4.0 * lambda);
}

double fillet_length_excess(double lambda, double beta, double R) {
  return -R * fillet_length_gap(lambda, beta);
}

double fillet_length_excess_derivative(double lambda, double beta, double R) {
  return -R * fillet_length_gap_derivative(lambda, beta);
}

FilletCorner::FilletCorner(const Vec2& waypoint, const Vec2& dir_in, const Vec2& dir_out,
                           double radius)
    : waypoint_(waypoint), radius_(radius) {
  if (!waypoint.allFinite()) throw std::invalid_argument("FilletCorner: waypoint is not finite");
  if (!(radius > 0.0) || !std::isfinite(radius))
    throw std::invalid_argument("FilletCorner: radius = " + std::to_string(radius) +
                                " must be positive and finite");
  const double n_in = dir_in.norm();
  const double n_out = dir_out.norm();
  if (!(n_in > 0.0) || !std::isfinite(n_in) || !(n_out > 0.0) || !std::isfinite(n_out))
    throw std::invalid_argument("FilletCorner: directions must be non-zero and finite (|in| = " +
                                std::to_string(n_in) + ", |out| = " + std::to_string(n_out) + ")");
  dir_in_ = dir_in / n_in;
  dir_out_ = dir_out / n_out;
  const double cross = dir_in_.x() * dir_out_.y() - dir_in_.y() * dir_out_.x();
  const double dot = dir_in_.dot(dir_out_);
  beta_ = std::atan2(std::abs(cross), dot);
  if (is_straight()) {
    turn_sign_ = 0;
    lambda_star_ = lambda_w_ = 0.0;
    return;
  }
  // An exact reversal has no side; call it left so the corner is still well defined.
  turn_sign_ = cross > 0.0 ? 1 : (cross < 0.0 ? -1 : 1);
  lambda_w_ = through_waypoint_lambda(beta_);
  lambda_star_ =
      is_reversal() ? std::numeric_limits<double>::quiet_NaN() : length_matching_lambda(beta_);
  tan_half_beta_ = std::tan(0.5 * beta_);
  gap_at_zero_ = 2.0 * tan_minus_x(0.5 * beta_);
}

void FilletCorner::require_transition(const char* what) const {
  if (has_transition()) return;
  throw std::logic_error(
      std::string("FilletCorner::") + what + ": the corner at (" + std::to_string(waypoint_.x()) +
      ", " + std::to_string(waypoint_.y()) + ") with beta = " + deg(beta_) + " deg is " +
      (is_straight() ? "a straight pass" : "a reversal") + " and has no transition");
}

// The members evaluate the free functions' formulas with tan(beta/2) and the constant term of
// g computed once per corner (the same values, bit for bit): the fits call them thousands of
// times per plan.
double FilletCorner::tangent_distance(double lambda) const {
  if (is_straight()) return 0.0;
  if (is_reversal()) return std::numeric_limits<double>::infinity();
  return radius_ * ((2.0 * std::cos(lambda) - 1.0) * tan_half_beta_ + 2.0 * std::sin(lambda));
}

double FilletCorner::tangent_distance_derivative(double lambda) const {
  if (is_straight()) return 0.0;
  require_transition("tangent_distance_derivative");
  return 2.0 * radius_ * (std::cos(lambda) - std::sin(lambda) * tan_half_beta_);
}

double FilletCorner::rising_lambda_at_tangent_distance(double d) const {
  require_transition("rising_lambda_at_tangent_distance");
  // D = rho cos(lambda - phi) - R t with t = tan(beta/2), rho = 2 R / cos(beta/2) and
  // phi = pi/2 - beta/2 (the peak), so the rising root is phi - acos((d + R t) / rho).
  const double peak = 0.5 * M_PI - 0.5 * beta_;
  const double rho = 2.0 * radius_ / std::cos(0.5 * beta_);
  double lambda = peak - std::acos(std::clamp((d + radius_ * tan_half_beta_) / rho, -1.0, 1.0));
  lambda = std::clamp(lambda, 0.0, peak);
  // Rounding: step down until D no longer exceeds d (a few ulps at most).
  for (int i = 0; i < 64 && lambda > 0.0 && tangent_distance(lambda) > d; ++i)
    lambda = std::max(0.0, lambda - std::max(std::abs(lambda) * 1e-15, 1e-300) * std::ldexp(1.0, std::min(i, 40)));
  return lambda;
}

double FilletCorner::falling_lambda_at_tangent_distance(double d) const {
  require_transition("falling_lambda_at_tangent_distance");
  const double peak = 0.5 * M_PI - 0.5 * beta_;
  const double rho = 2.0 * radius_ / std::cos(0.5 * beta_);
  double lambda = peak + std::acos(std::clamp((d + radius_ * tan_half_beta_) / rho, -1.0, 1.0));
  lambda = std::max(lambda, peak);
  for (int i = 0; i < 64 && tangent_distance(lambda) > d; ++i)
    lambda += std::max(std::abs(lambda) * 1e-15, 1e-300) * std::ldexp(1.0, std::min(i, 40));
  return lambda;
}

double FilletCorner::min_tangent_distance() const {
  if (!has_transition()) return tangent_distance(0.0);
  return std::min(tangent_distance(0.0), tangent_distance(lambda_w_));
}

double FilletCorner::min_tangent_distance_lambda() const {
  if (!has_transition()) return 0.0;
  return tangent_distance(0.0) <= tangent_distance(lambda_w_) ? 0.0 : lambda_w_;
}

double FilletCorner::centre_distance(double lambda) const {
  require_transition("centre_distance");
  return fillet_centre_distance(lambda, beta_, radius_);
}

double FilletCorner::transition_length(double lambda) const {
  if (is_straight()) return 0.0;
  require_transition("transition_length");
  return fillet_transition_length(lambda, beta_, radius_);
}

double FilletCorner::length_excess(double lambda) const {
  if (is_straight()) return 0.0;
  require_transition("length_excess");
  const double sl = std::sin(0.5 * lambda);  // as fillet_length_gap
  return -radius_ * (gap_at_zero_ - 8.0 * sl * sl * tan_half_beta_ - 4.0 * x_minus_sin(lambda));
}

double FilletCorner::length_excess_derivative(double lambda) const {
  if (is_straight()) return 0.0;
  require_transition("length_excess_derivative");
  const double sl = std::sin(0.5 * lambda);  // as fillet_length_gap_derivative
  return -radius_ * (-4.0 * std::sin(lambda) * tan_half_beta_ - 8.0 * sl * sl);
}

Vec2 FilletCorner::entry_point(double lambda) const {
  if (is_straight()) return waypoint_;
  require_transition("entry_point");
  return waypoint_ - tangent_distance(lambda) * dir_in_;
}

Vec2 FilletCorner::exit_point(double lambda) const {
  if (is_straight()) return waypoint_;
  require_transition("exit_point");
  return waypoint_ + tangent_distance(lambda) * dir_out_;
}

Vec2 FilletCorner::main_centre(double lambda) const {
  require_transition("main_centre");
  const double sigma = turn_sign_;
  const double R = radius_;
  const double D = tangent_distance(lambda);
  const Vec2 n_in(-dir_in_.y(), dir_in_.x());
  const Vec2 n_out(-dir_out_.y(), dir_out_.x());
  const double sl = std::sin(lambda), cl = std::cos(lambda);
  // The main circle touches both turn-away circles; build it from each side and average so
  // the two tangencies carry the same (rounding-level) error.
  const Vec2 c_in = waypoint_ - D * dir_in_ - sigma * R * n_in;
  const Vec2 c_out = waypoint_ + D * dir_out_ - sigma * R * n_out;
  const Vec2 from_in = c_in + 2.0 * R * (sl * dir_in_ + sigma * cl * n_in);
  const Vec2 from_out = c_out + 2.0 * R * (-sl * dir_out_ + sigma * cl * n_out);
  return 0.5 * (from_in + from_out);
}

std::array<ArcSegment, 3> FilletCorner::arcs(double lambda) const {
  require_transition("arcs");
  if (!(lambda >= 0.0 && lambda <= 0.5 * M_PI))
    throw std::invalid_argument("FilletCorner::arcs: lambda = " + std::to_string(lambda) +
                                " rad is outside [0, pi/2]");
  const double sigma = turn_sign_;
  const double R = radius_;
  const double D = tangent_distance(lambda);
  const Vec2 n_in(-dir_in_.y(), dir_in_.x());
  const Vec2 n_out(-dir_out_.y(), dir_out_.x());
  // Turn-away circles sit on the outer side of each segment, tangent to it at D.
  const Vec2 c_in = waypoint_ - D * dir_in_ - sigma * R * n_in;
  const Vec2 c_out = waypoint_ + D * dir_out_ - sigma * R * n_out;
  const Vec2 c_main = main_centre(lambda);
  auto angle_of = [](const Vec2& v) { return std::atan2(v.y(), v.x()); };

  ArcSegment away{c_in, R, angle_of(sigma * n_in), -sigma * lambda};
  ArcSegment main{c_main, R, angle_of(c_in - c_main), sigma * (beta_ + 2.0 * lambda)};
  ArcSegment back{c_out, R, angle_of(c_main - c_out), -sigma * lambda};
  return {away, main, back};
}

ArcSegment FilletCorner::inscribed_arc() const { return arcs(0.0)[1]; }

}  // namespace cti
