#pragma once
// Plane geometry shared by every module. SI units: metres, radians.
#include <Eigen/Core>
#include <cmath>
#include <vector>

namespace cti {

using Vec2 = Eigen::Vector2d;

struct Rect {
  double x_min = 0.0, y_min = 0.0, x_max = 0.0, y_max = 0.0;

  bool contains(const Vec2& p, double tol = 0.0) const {
    return p.x() >= x_min - tol && p.x() <= x_max + tol && p.y() >= y_min - tol &&
           p.y() <= y_max + tol;
  }
  double width() const { return x_max - x_min; }
  double height() const { return y_max - y_min; }
  double diagonal() const { return std::hypot(width(), height()); }
};

// Wraps an angle to (-pi, pi].
double wrap_angle(double a);

// Distance from p to the segment [a, b].
double point_segment_distance(const Vec2& p, const Vec2& a, const Vec2& b);

// Length of a polyline.
double polyline_length(const std::vector<Vec2>& pts);

}  // namespace cti
