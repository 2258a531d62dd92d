#include "core/trajectory/start_turn.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace cti {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace

StartTurn plan_start_turn(const Vec2& start, double heading, const Vec2& next, double R,
                          int side) {
  if (!start.allFinite() || !next.allFinite() || !std::isfinite(heading))
    throw std::invalid_argument("plan_start_turn: start, heading and next must be finite");
  if (!(R > 0.0) || !std::isfinite(R))
    throw std::invalid_argument(fmt::format("plan_start_turn: R = {} must be positive", R));
  const Vec2 d = next - start;
  const double dist = d.norm();
  if (!(dist > 0.0))
    throw std::invalid_argument("plan_start_turn: next waypoint coincides with the start");

  StartTurn best;
  best.tangent_point = start;
  best.length = dist;
  const Vec2 h(std::cos(heading), std::sin(heading));
  if (std::abs(std::atan2(cross2(h, d), h.dot(d))) <= 1e-12) return best;  // already aimed

  const Vec2 n(-h.y(), h.x());
  double best_length = kInf;
  for (const double sigma : {1.0, -1.0}) {  // left first: it wins ties
    if (side != 0 && sigma != side) continue;
    const Vec2 c = start + sigma * R * n;
    const Vec2 q = next - c;
    const double dq = q.norm();
    if (dq < R) continue;  // next lies inside this turning circle: no tangent line
    const double alpha = std::acos(std::min(1.0, R / dq));
    const double start_angle = std::atan2(-sigma * n.y(), -sigma * n.x());
    const double tangent_angle = std::atan2(q.y(), q.x()) - sigma * alpha;
    double turn = std::fmod(sigma * (tangent_angle - start_angle), 2.0 * M_PI);
    if (turn < 0.0) turn += 2.0 * M_PI;
    const double line = std::sqrt(std::max(0.0, dq * dq - R * R));
    const double length = R * turn + line;
    if (length < best_length) {
      best_length = length;
      best.turns = true;
      best.arc = ArcSegment{c, R, start_angle, sigma * turn};
      best.tangent_point = c + R * Vec2(std::cos(tangent_angle), std::sin(tangent_angle));
      best.length = length;
    }
  }
  if (!best.turns)  // unreachable: the two circles share only the start point
    throw std::runtime_error("plan_start_turn: no tangent line from either turning circle");
  best.extra_length = std::max(0.0, best.length - dist);
  return best;
}

double start_turn_extra_length(const Vec2& start, double heading, const Vec2& next, double R) {
  return plan_start_turn(start, heading, next, R).extra_length;
}

}  // namespace cti
