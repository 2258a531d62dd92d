#include "core/trajectory/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cti {

namespace {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

double sweep_sign(const ArcSegment& a) { return a.sweep >= 0.0 ? 1.0 : -1.0; }

Vec2 polar(const Vec2& centre, double radius, double angle) {
  return centre + radius * Vec2(std::cos(angle), std::sin(angle));
}

std::string describe(const Vec2& p) {
  return "(" + std::to_string(p.x()) + ", " + std::to_string(p.y()) + ")";
}

}  // namespace

double segment_length(const PathSegment& segment) {
  return std::visit(Overloaded{[](const LineSegment& l) { return (l.p1 - l.p0).norm(); },
                               [](const ArcSegment& a) { return a.radius * std::abs(a.sweep); }},
                    segment);
}

Vec2 segment_start(const PathSegment& segment) {
  return std::visit(Overloaded{[](const LineSegment& l) -> Vec2 { return l.p0; },
                               [](const ArcSegment& a) -> Vec2 {
                                 return polar(a.centre, a.radius, a.start_angle);
                               }},
                    segment);
}

Vec2 segment_end(const PathSegment& segment) {
  return std::visit(Overloaded{[](const LineSegment& l) -> Vec2 { return l.p1; },
                               [](const ArcSegment& a) -> Vec2 {
                                 return polar(a.centre, a.radius, a.start_angle + a.sweep);
                               }},
                    segment);
}

Vec2 segment_point(const PathSegment& segment, double s) {
  return std::visit(Overloaded{[s](const LineSegment& l) -> Vec2 {
                                 const double len = (l.p1 - l.p0).norm();
                                 if (len <= 0.0) return l.p0;
                                 return l.p0 + (l.p1 - l.p0) * (s / len);
                               },
                               [s](const ArcSegment& a) -> Vec2 {
                                 return polar(a.centre, a.radius,
                                              a.start_angle + sweep_sign(a) * s / a.radius);
                               }},
                    segment);
}

double segment_heading(const PathSegment& segment, double s) {
  return std::visit(
      Overloaded{[](const LineSegment& l) {
                   const Vec2 d = l.p1 - l.p0;
                   if (d.squaredNorm() <= 0.0) return 0.0;
                   return std::atan2(d.y(), d.x());
                 },
                 [s](const ArcSegment& a) {
                   const double sg = sweep_sign(a);
                   return wrap_angle(a.start_angle + sg * s / a.radius + sg * M_PI / 2);
                 }},
      segment);
}

double segment_curvature(const PathSegment& segment) {
  return std::visit(Overloaded{[](const LineSegment&) { return 0.0; },
                               [](const ArcSegment& a) {
                                 return a.sweep == 0.0 ? 0.0 : sweep_sign(a) / a.radius;
                               }},
                    segment);
}

Trajectory::Trajectory(std::vector<PathSegment> segments, double speed, double t0)
    : segments_(std::move(segments)), speed_(speed), t0_(t0) {
  if (!(speed > 0.0) || !std::isfinite(speed))
    throw std::invalid_argument("Trajectory: speed = " + std::to_string(speed) +
                                " must be positive and finite");
  if (!std::isfinite(t0)) throw std::invalid_argument("Trajectory: t0 is not finite");

  double scale = 1.0;
  double total = 0.0;
  for (size_t i = 0; i < segments_.size(); ++i) {
    const PathSegment& seg = segments_[i];
    if (const auto* a = std::get_if<ArcSegment>(&seg)) {
      if (!(a->radius > 0.0) || !std::isfinite(a->radius) || !std::isfinite(a->sweep) ||
          !std::isfinite(a->start_angle) || !a->centre.allFinite())
        throw std::invalid_argument("Trajectory: arc segment " + std::to_string(i) +
                                    " has radius " + std::to_string(a->radius) + ", sweep " +
                                    std::to_string(a->sweep) +
                                    " (radius must be positive, all values finite)");
    } else {
      const auto& l = std::get<LineSegment>(seg);
      if (!l.p0.allFinite() || !l.p1.allFinite())
        throw std::invalid_argument("Trajectory: line segment " + std::to_string(i) +
                                    " has a non-finite end point");
    }
    total += segment_length(seg);
    cumulative_.push_back(total);
    scale = std::max(
        {scale, segment_start(seg).cwiseAbs().maxCoeff(), segment_end(seg).cwiseAbs().maxCoeff()});
  }
  scale = std::max(scale, total);
  const double tol = 1e-9 * (1.0 + scale);
  for (size_t i = 1; i < segments_.size(); ++i) {
    const Vec2 end = segment_end(segments_[i - 1]);
    const Vec2 start = segment_start(segments_[i]);
    if ((end - start).norm() > tol)
      throw std::invalid_argument("Trajectory: segment " + std::to_string(i - 1) + " ends at " +
                                  describe(end) + " but segment " + std::to_string(i) +
                                  " starts at " + describe(start));
  }
}

TrajectoryState Trajectory::at_arc_length(double s) const {
  if (segments_.empty()) throw std::logic_error("Trajectory::at_arc_length on an empty trajectory");
  TrajectoryState state;
  state.t = t0_ + s / speed_;
  state.s = s;
  if (s <= 0.0) {
    state.s = 0.0;
    state.position = segment_start(segments_.front());
    state.heading = segment_heading(segments_.front(), 0.0);
    state.turn_rate = speed_ * segment_curvature(segments_.front());
    return state;
  }
  const double total = length();
  if (s >= total) {
    // Heading of the last segment with length: a zero-length line has no direction.
    size_t last = segments_.size() - 1;
    while (last > 0 && segment_length(segments_[last]) <= 0.0) --last;
    const PathSegment& seg = segments_[last];
    state.heading = segment_heading(seg, segment_length(seg));
    state.position = segment_end(segments_.back()) +
                     (s - total) * Vec2(std::cos(state.heading), std::sin(state.heading));
    state.turn_rate = 0.0;
    return state;
  }
  const size_t i = static_cast<size_t>(std::upper_bound(cumulative_.begin(), cumulative_.end(), s) -
                                       cumulative_.begin());
  const size_t k = std::min(i, segments_.size() - 1);
  const double local = s - (k == 0 ? 0.0 : cumulative_[k - 1]);
  state.position = segment_point(segments_[k], local);
  state.heading = segment_heading(segments_[k], local);
  state.turn_rate = speed_ * segment_curvature(segments_[k]);
  return state;
}

TrajectoryState Trajectory::at(double t) const {
  TrajectoryState state = at_arc_length((t - t0_) * speed_);
  state.t = t;
  return state;
}

std::vector<TrajectoryState> Trajectory::sample(double rate_hz) const {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz))
    throw std::invalid_argument("Trajectory::sample: rate_hz = " + std::to_string(rate_hz) +
                                " must be positive and finite");
  std::vector<TrajectoryState> states;
  if (segments_.empty()) return states;
  const double T = duration();
  const auto n = static_cast<long long>(std::floor(T * rate_hz));
  states.reserve(static_cast<size_t>(n) + 2);
  double last_offset = 0.0;
  for (long long k = 0; k <= n; ++k) {
    last_offset = static_cast<double>(k) / rate_hz;
    if (last_offset > T) break;
    states.push_back(at(t0_ + last_offset));
  }
  if (T - last_offset > 1e-12 * (1.0 + T)) states.push_back(at(t0_ + T));
  return states;
}

}  // namespace cti
