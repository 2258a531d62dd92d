#include "core/threats/exposure.hpp"

#include <algorithm>
#include <vector>
#include <cmath>
#include <stdexcept>

#include "core/threats/gauss_legendre.hpp"

namespace cti {

ThreatField::ThreatField(const std::vector<Threat>& threats, double distance_floor, double tail_tol)
    : floor_(distance_floor), tail_tol_(tail_tol) {
  if (!(distance_floor > 0.0) || !std::isfinite(distance_floor))
    throw std::invalid_argument("ThreatField: distance floor must be positive and finite");
  if (!(tail_tol >= 0.0 && tail_tol < 1.0))
    throw std::invalid_argument("ThreatField: the tail tolerance must be in [0, 1)");
  if (tail_tol > 0.0 && !threats.empty()) {
    threats_ = std::make_shared<const std::vector<Threat>>(threats);
    grid_ = std::make_shared<const ThreatGrid>(*threats_);
    if (static_cast<int>(threats.size()) >= far_field_min_threats()) {
      far_ = FarField::shared(threats, distance_floor, tail_tol);
    }
  }
  x_.reserve(threats.size());
  y_.reserve(threats.size());
  s_.reserve(threats.size());
  for (const Threat& t : threats) {
    x_.push_back(t.position.x());
    y_.push_back(t.position.y());
    s_.push_back(t.strength);
  }
}

int ThreatField::far_field_min_threats() { return 5000; }

double ThreatField::intensity(const Vec2& p) const {
  const double floor2 = floor_ * floor_;
  if (far_) {
    FarField::Value v;
    if (far_->intensity(p, v) && v.gap <= tail_tol_ * v.value) return v.value;
  }
  if (grid_) {
    const auto share = [&](const Vec2& q, double s) {
      const double d2 = std::max((q - p).squaredNorm(), floor2);
      return s / (d2 * d2);
    };
    const auto per_strength = [&](double r) {
      const double m = std::max(r, floor_);
      return 1.0 / (m * m * m * m);
    };
    return grid_->sum_nearest_first(p, p, tail_tol_, share, per_strength, [&] { return every_threat(p); }).value;
  }
  return every_threat(p);
}

double ThreatField::every_threat(const Vec2& p) const {
  const double floor2 = floor_ * floor_;
  const double px = p.x(), py = p.y();
  double sum = 0.0;
  // Plain arrays so the compiler can vectorise this loop: it dominates graph building.
  const size_t n = x_.size();
  const double* xs = x_.data();
  const double* ys = y_.data();
  const double* ss = s_.data();
  for (size_t j = 0; j < n; ++j) {
    const double dx = px - xs[j], dy = py - ys[j];
    const double d2 = std::max(dx * dx + dy * dy, floor2);
    sum += ss[j] / (d2 * d2);
  }
  return sum;
}

double segment_exposure_three_point(const ThreatField& field, const Vec2& a, const Vec2& b) {
  const double L = (b - a).norm();
  if (L == 0.0) return 0.0;
  const Vec2 d = b - a;
  return (L / 3.0) * (field.intensity(a + d / 6.0) + field.intensity(a + 0.5 * d) +
                      field.intensity(a + d * (5.0 / 6.0)));
}

namespace {

// The 8-point Gauss-Legendre rule on [0, 1], computed once.
struct Rule8 {
  std::vector<double> t, w;
  Rule8() { gauss_legendre_unit(8, t, w); }
};
const Rule8& rule8() {
  static const Rule8 r;
  return r;
}

// Integral of the intensity along a + t (b - a), t in [t0, t1], times |b - a|.
double gauss_legendre_8(const ThreatField& field, const Vec2& a, const Vec2& d, double L,
                        double t0, double t1) {
  const Rule8& r = rule8();
  const double h = t1 - t0;
  double sum = 0.0;
  for (size_t i = 0; i < r.t.size(); ++i) sum += r.w[i] * field.intensity(a + (t0 + h * r.t[i]) * d);
  return sum * h * L;
}

// Bisects until the two halves agree with the whole to the local tolerance. `budget` caps the
// number of subintervals: where the distance floor puts a kink in the integrand (a segment
// through a threat) agreement can be slow, and the cap keeps the cost bounded.
double adaptive(const ThreatField& field, const Vec2& a, const Vec2& d, double L, double t0,
                double t1, double whole, double abs_tol, int depth, int& budget) {
  const double mid = 0.5 * (t0 + t1);
  const double left = gauss_legendre_8(field, a, d, L, t0, mid);
  const double right = gauss_legendre_8(field, a, d, L, mid, t1);
  const double halves = left + right;
  if (depth <= 0 || budget <= 0 || std::abs(halves - whole) <= abs_tol) return halves;
  budget -= 2;
  return adaptive(field, a, d, L, t0, mid, left, 0.5 * abs_tol, depth - 1, budget) +
         adaptive(field, a, d, L, mid, t1, right, 0.5 * abs_tol, depth - 1, budget);
}

}  // namespace

double segment_exposure_gauss_legendre(const ThreatField& field, const Vec2& a, const Vec2& b,
                                       double rel_tol, int max_depth) {
  const double L = (b - a).norm();
  if (L == 0.0) return 0.0;
  const Vec2 d = b - a;
  const double whole = gauss_legendre_8(field, a, d, L, 0.0, 1.0);
  // The integrand is positive, so a relative tolerance on a lower estimate is safe; the
  // tiny absolute part stops endless refinement where the exposure underflows.
  const double scale = std::max(whole, 1e-300);
  int budget = 4096;
  return adaptive(field, a, d, L, 0.0, 1.0, whole, rel_tol * scale, max_depth, budget);
}

double segment_exposure(const ThreatField& field, const Vec2& a, const Vec2& b,
                        const ExposureOptions& opts) {
  switch (opts.rule) {
    case ExposureRule::ThreePoint: return segment_exposure_three_point(field, a, b);
    case ExposureRule::GaussLegendre:
      return segment_exposure_gauss_legendre(field, a, b, opts.gl_rel_tol);
  }
  return segment_exposure_three_point(field, a, b);
}

double polyline_exposure(const ThreatField& field, const std::vector<Vec2>& pts,
                         const ExposureOptions& opts) {
  double E = 0.0;
  for (size_t i = 1; i < pts.size(); ++i) E += segment_exposure(field, pts[i - 1], pts[i], opts);
  return E;
}

double single_threat_exposure_closed_form(double strength, double h, double t0, double L) {
  // d/du [u / (2 h^2 (u^2 + h^2)) + atan(u / h) / (2 h^3)] = 1 / (u^2 + h^2)^2.
  auto F = [h](double u) {
    return u / (2.0 * h * h * (u * u + h * h)) + std::atan(u / h) / (2.0 * h * h * h);
  };
  return strength * (F(L - t0) - F(-t0));
}

}  // namespace cti
