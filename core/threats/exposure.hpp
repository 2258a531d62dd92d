#pragma once
// Spatial threat exposure E(P) = integral over P of sum_j s_j / d_j(s)^4 ds, with d clamped
// below at a floor so the integrand stays finite on a threat.
#include <memory>
#include <vector>

#include "core/model/geometry.hpp"
#include "core/model/scenario.hpp"
#include "core/threats/far_field.hpp"
#include "core/threats/threat_grid.hpp"

namespace cti {

// A compact, cache-friendly copy of the threats that exposure is evaluated against.
class ThreatField {
 public:
  ThreatField() = default;
  // tail_tol > 0: intensity sums the nearest threats first and leaves out the far ones once
  // they are certified to add at most tail_tol of it (ThreatGrid::sum_nearest_first); on
  // fields of far_field_min_threats() or more it first tries the far-field expansion
  // (FarField), whose certified gap must be within tail_tol of its value.
  ThreatField(const std::vector<Threat>& threats, double distance_floor, double tail_tol = 0.0);

  // sum_j s_j / max(d_j, floor)^4 at p.
  double intensity(const Vec2& p) const;
  size_t size() const { return x_.size(); }
  double distance_floor() const { return floor_; }
  double tail_tol() const { return tail_tol_; }
  // Below this many threats the nearest-first walk is cheaper than building the expansion.
  static int far_field_min_threats();

 private:
  double every_threat(const Vec2& p) const;  // the plain sum, vectorisable

  std::vector<double> x_, y_, s_;
  double floor_ = 0.0;
  double tail_tol_ = 0.0;
  // Shared so copies stay cheap; the grid refers to `threats_`.
  std::shared_ptr<const std::vector<Threat>> threats_;
  std::shared_ptr<const ThreatGrid> grid_;
  std::shared_ptr<const FarField> far_;  // null when not built or not usable
};

// Exposure of the straight segment [a, b] under the chosen rule.
double segment_exposure(const ThreatField& field, const Vec2& a, const Vec2& b,
                        const ExposureOptions& opts);

// The paper's rule: (L/3) * (f(1/6) + f(1/2) + f(5/6)).
double segment_exposure_three_point(const ThreatField& field, const Vec2& a, const Vec2& b);

// Adaptive 8-point Gauss-Legendre (bisection until the halves agree with the whole) to a
// relative tolerance.
double segment_exposure_gauss_legendre(const ThreatField& field, const Vec2& a, const Vec2& b,
                                       double rel_tol = 1e-10, int max_depth = 40);

// Exposure of a polyline, edge by edge.
double polyline_exposure(const ThreatField& field, const std::vector<Vec2>& pts,
                         const ExposureOptions& opts);

// Closed form of integral_0^L s / ((t - t0)^2 + h^2)^2 dt: one threat at perpendicular
// distance h from a segment whose foot point is at t0 along it (no floor). Test oracle.
double single_threat_exposure_closed_form(double strength, double h, double t0, double L);

}  // namespace cti
