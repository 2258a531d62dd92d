#include "core/threats/arc_exposure.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cti {

namespace {

// Gauss-Kronrod 7/15 on [-1, 1]: Kronrod nodes (non-negative half) and weights, and the
// weights of the embedded Gauss rule on the odd nodes.
constexpr std::array<double, 8> kXgk = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.0};
constexpr std::array<double, 8> kWgk = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
constexpr std::array<double, 4> kWg = {
    0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
    0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

struct Source {
  Vec2 position;
  double strength;
};

struct Circle {
  Vec2 centre;
  double radius;
};

double intensity(const std::vector<Source>& sources, const Vec2& p, double floor2) {
  double sum = 0.0;
  for (const Source& t : sources) {
    const double d2 = std::max((t.position - p).squaredNorm(), floor2);
    sum += t.strength / (d2 * d2);
  }
  return sum;
}

Vec2 point(const Circle& c, double angle) {
  return c.centre + c.radius * Vec2(std::cos(angle), std::sin(angle));
}

// integral over angles [u0, u1] of intensity * r, with its error estimate.
std::pair<double, double> gk15(const std::vector<Source>& s, const Circle& c, double u0, double u1,
                               double floor2) {
  const double half = 0.5 * (u1 - u0), mid = 0.5 * (u0 + u1);
  double k = 0.0, g = 0.0;
  for (size_t i = 0; i < 7; ++i) {
    const double f = intensity(s, point(c, mid - half * kXgk[i]), floor2) +
                     intensity(s, point(c, mid + half * kXgk[i]), floor2);
    k += kWgk[i] * f;
    if (i % 2 == 1) g += kWg[i / 2] * f;
  }
  const double f = intensity(s, point(c, mid), floor2);
  k += kWgk[7] * f;
  g += kWg[3] * f;
  const double scale = std::abs(half) * c.radius;
  return {k * scale, std::abs(k - g) * scale};
}

// Bisects until the Gauss-Kronrod error estimate meets `tol`, or is down to the rounding of
// the value itself (far from the origin the estimate cannot get below that), or `budget`
// evaluations are spent: without the last two, an unreachable tolerance costs 2^depth.
double adaptive(const std::vector<Source>& s, const Circle& c, double u0, double u1, double floor2,
                double tol, int depth, int& budget) {
  const auto [value, error] = gk15(s, c, u0, u1, floor2);
  --budget;
  if (error <= tol || depth >= 30 || budget <= 0 || error <= 1e-14 * std::abs(value)) return value;
  const double m = 0.5 * (u0 + u1);
  const double left = adaptive(s, c, u0, m, floor2, 0.5 * tol, depth + 1, budget);
  return left + adaptive(s, c, m, u1, floor2, 0.5 * tol, depth + 1, budget);
}

// Quadrature of the sources over [lo, lo + span], span > 0, to an absolute tolerance `tol`
// (or rel_tol of the first estimate if that is larger). The interval is cut where the floor
// starts or stops clamping a source's integrand (its derivative jumps there, which would
// spoil the Gauss-Kronrod error estimate) and into pieces of at most pi/4.
double quadrature(const std::vector<Source>& s, const Circle& c, double lo, double span,
                  double floor2, double tol, double rel_tol) {
  if (s.empty() || !(span > 0.0)) return 0.0;
  std::vector<double> cuts{lo, lo + span};
  for (const Source& src : s) {
    const Vec2 w = c.centre - src.position;
    const double rho = w.norm(), A = rho * rho + c.radius * c.radius, B = 2.0 * c.radius * rho;
    if (!(B > 0.0)) continue;
    const double cos_delta = (A - floor2) / B;  // |p - q|^2 = floor^2 at x = pi +- delta
    if (!(cos_delta > -1.0 && cos_delta < 1.0)) continue;
    const double delta = std::acos(cos_delta), phi = std::atan2(w.y(), w.x());
    for (double base : {phi + M_PI - delta, phi + M_PI + delta}) {
      double u = base + 2.0 * M_PI * std::ceil((lo - base) / (2.0 * M_PI));
      for (; u < lo + span; u += 2.0 * M_PI)
        if (u > lo) cuts.push_back(u);
    }
  }
  std::sort(cuts.begin(), cuts.end());
  std::vector<std::pair<double, double>> pieces;
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double a = cuts[i], b = cuts[i + 1];
    if (!(b > a)) continue;
    const int n = std::max(1, static_cast<int>(std::ceil((b - a) / (0.25 * M_PI))));
    for (int k = 0; k < n; ++k) pieces.emplace_back(a + (b - a) * k / n, a + (b - a) * (k + 1) / n);
  }
  double rough = 0.0;
  for (const auto& [a, b] : pieces) rough += gk15(s, c, a, b, floor2).first;
  const double t = std::max(tol, rel_tol * rough) / static_cast<double>(pieces.size());
  double total = 0.0;
  // Evaluations for the whole arc; a well-posed piece needs a few.
  int budget = 1024 + 64 * static_cast<int>(pieces.size());
  for (const auto& [a, b] : pieces) total += adaptive(s, c, a, b, floor2, t, 0, budget);
  return total;
}

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// The exposure of one arc, threat by threat: share() is a threat's exact share (closed form,
// or Gauss-Legendre where the certified bound allows), or 0 with the threat kept for
// adaptive quadrature, which finish() adds.
class ArcIntegral {
 public:
  ArcIntegral(const Vec2& centre, double radius, double start_angle, double sweep, double floor,
              double rel_tol)
      : centre_(centre), r_(radius), floor_(floor), rel_tol_(rel_tol) {
    if (!(floor > 0.0)) throw std::invalid_argument("circular_arc_exposure: the distance floor must be positive");
    if (!(radius > 0.0) || !std::isfinite(radius) || !std::isfinite(sweep) || !std::isfinite(start_angle))
      throw std::invalid_argument("circular_arc_exposure: the arc needs a positive radius and finite angles");
    // Oriented counter-clockwise from lo over span = n full turns + rest.
    lo_ = sweep > 0.0 ? start_angle : start_angle + sweep;
    span_ = std::abs(sweep);
    turns_ = std::floor(span_ / (2.0 * M_PI));
    rest_ = span_ - 2.0 * M_PI * turns_;
    ea_ = Vec2(std::cos(lo_), std::sin(lo_));
    eb_ = Vec2(std::cos(lo_ + rest_), std::sin(lo_ + rest_));
    gauss_ = rest_ > 0.0 && rest_ <= 0.5 * M_PI;
    const double h = 0.5 * rest_, mid = lo_ + h;
    cosh_b_ = std::cosh(0.5 * h * (kRho - 1.0 / kRho));
    bound_ = h * (64.0 / 15.0) * std::pow(kRho, -16.0) / (kRho * kRho - 1.0);
    for (int i = 0; i < 4; ++i) {
      for (int side = 0; side < 2; ++side) {
        const double u = mid + (side == 0 ? -1.0 : 1.0) * h * kGlx[i];
        nodes_[2 * i + side] = centre + r_ * Vec2(std::cos(u), std::sin(u));
        weights_[2 * i + side] = h * kGlw[i];
      }
    }
    // The box of the arc: its ends and the axis extremes it sweeps over.
    box_lo_ = box_hi_ = centre + r_ * ea_;
    const Vec2 b = centre + r_ * eb_;
    box_lo_ = box_lo_.cwiseMin(b), box_hi_ = box_hi_.cwiseMax(b);
    for (int q = 0; q < 4; ++q) {
      const double axis = 0.5 * M_PI * q;
      const double u = axis + 2.0 * M_PI * std::ceil((lo_ - axis) / (2.0 * M_PI));
      if (u <= lo_ + span_) {
        const Vec2 p = centre + r_ * Vec2(std::cos(axis), std::sin(axis));
        box_lo_ = box_lo_.cwiseMin(p), box_hi_ = box_hi_.cwiseMax(p);
      }
    }
  }

  bool empty() const { return span_ == 0.0; }
  double length() const { return r_ * span_; }
  const Vec2& box_lo() const { return box_lo_; }
  const Vec2& box_hi() const { return box_hi_; }

  double share(const Vec2& position, double strength) {
    const double r = r_;
    const Vec2 w = centre_ - position;
    const double rho = w.norm();
    const double gap = std::abs(rho - r);
    if (gap < floor_) {
      hard_.push_back({position, strength});
      return 0.0;
    }
    if (rho == 0.0) return strength * r * span_ / (r * r * r * r);  // constant distance r
    const double A = rho * rho + r * r, B = 2.0 * r * rho;
    const double k = gap * (rho + r), t = gap / (rho + r);
    const double k2 = k * k, c2 = 2.0 * A / (k2 * k);
    double value = turns_ * M_PI * c2;
    if (gauss_ && A > cosh_b_ * B * (1.0 + 1e-6)) {
      // No clamping here: every point of the circle is at least gap >= floor away.
      double g = 0.0;
      for (int i = 0; i < 8; ++i) {
        const double d2 = (nodes_[i] - position).squaredNorm();
        g += weights_[i] / (d2 * d2);
      }
      const double m = A - cosh_b_ * B;
      if (bound_ / (m * m) <= 1e-2 * rel_tol_ * g) return strength * r * (value + g);
    }
    if (rest_ > 0.0) {
      const Vec2 wh = w / rho;
      // sin x = cross(w^, e); 1 + cos x = |w^ + e|^2 / 2 (no cancellation near x = pi, the
      // point of the circle nearest the threat); A + B cos x = |w + r e|^2.
      auto term = [&](const Vec2& e, double at_pi) {
        const double s = cross(wh, e), one_plus_c = 0.5 * (wh + e).squaredNorm();
        const double d2 = (w + r * e).squaredNorm();
        // At x = pi exactly (s = 0, 1 + cos x = 0 or rounded just above it) the principal
        // value is +-pi/2 by the side the crossing test counts.
        const double h = (s == 0.0 && one_plus_c < 1.0) ? at_pi : std::atan2(t * s, one_plus_c);
        return std::array<double, 2>{-B * s / (k2 * d2), h};
      };
      // The continuous antiderivative jumps by pi c2 against the principal one where the arc
      // passes x = pi, i.e. the direction -w^ lies in [lo, lo + rest].
      const Vec2 nw = -wh;
      const bool crosses = rest_ <= M_PI ? (cross(ea_, nw) >= 0.0 && cross(nw, eb_) >= 0.0)
                                         : !(cross(eb_, nw) > 0.0 && cross(nw, ea_) > 0.0);
      const auto a = term(ea_, crosses ? 0.5 * M_PI : -0.5 * M_PI);
      const auto b = term(eb_, crosses ? -0.5 * M_PI : 0.5 * M_PI);
      const double part = (b[0] - a[0]) + c2 * (b[1] - a[1]) + (crosses ? M_PI * c2 : 0.0);
      // Rounding in the terms is at most a few eps of their size; where that would be a
      // visible share of the tolerance (the arc grazes the threat) integrate it instead.
      const double eps = std::numeric_limits<double>::epsilon();
      const double err = 8.0 * eps * (std::abs(a[0]) + std::abs(b[0]) +
                                      c2 * (std::abs(a[1]) + std::abs(b[1]) + (crosses ? M_PI : 0.0)));
      if (err > 0.1 * rel_tol_ * std::abs(part)) {
        hard_.push_back({position, strength});
        return 0.0;
      }
      value += part;
    }
    return strength * r * value;
  }

  // `total` (the sum of the shares) plus the threats kept for quadrature.
  double finish(double total) const {
    if (hard_.empty()) return total;
    const Circle c{centre_, r_};
    return total + quadrature(hard_, c, lo_, span_, floor_ * floor_, 0.5 * rel_tol_ * total, rel_tol_);
  }

 private:
  // Short arcs against threats a few radii away: 8-point Gauss-Legendre in the angle, with
  // the certified bound of Trefethen (ATAP, Thm 19.3): the integrand 1 / (A + B cos x)^2 is
  // analytic in the Bernstein ellipse of parameter kRho around the arc, where its modulus is
  // at most M = 1 / (A - B cosh b)^2 (b the ellipse's half height), so the error is at most
  // h (64 / 15) M kRho^-16 / (kRho^2 - 1). A threat takes it when that bound is below 1e-2
  // rel_tol of its value; the others take the closed form.
  static constexpr double kRho = 6.0;
  static constexpr std::array<double, 4> kGlx = {0.1834346424956498049394761, 0.5255324099163289858177390,
                                                 0.7966664774136267395915539, 0.9602898564975362316835609};
  static constexpr std::array<double, 4> kGlw = {0.3626837833783619829651504, 0.3137066458778872873379622,
                                                 0.2223810344533744705443560, 0.1012285362903762591525314};

  Vec2 centre_;
  double r_, floor_, rel_tol_;
  double lo_ = 0.0, span_ = 0.0, turns_ = 0.0, rest_ = 0.0;
  Vec2 ea_, eb_;
  bool gauss_ = false;
  double cosh_b_ = 1.0, bound_ = 0.0;
  std::array<Vec2, 8> nodes_;
  std::array<double, 8> weights_;
  Vec2 box_lo_, box_hi_;
  std::vector<Source> hard_;
};

// A threat at least d from every point of a path of this length adds at most
// length / max(d, floor)^4 per unit strength.
auto far_bound(double length, double floor) {
  return [=](double d) {
    const double m = std::max(d, floor);
    return length / (m * m * m * m);
  };
}

void check_circle(double floor, double radius) {
  if (!(floor > 0.0)) throw std::invalid_argument("circle_exposure: the distance floor must be positive");
  if (!(radius > 0.0) || !std::isfinite(radius))
    throw std::invalid_argument("circle_exposure: the circle needs a positive radius");
}

// Per threat 2 pi r A / k^3 with A = rho^2 + r^2, k = |rho^2 - r^2|: no root needed. Where
// k < floor (2 r + floor) the circle may come within the floor; those go the general way
// (`hard`).
struct CircleShare {
  Vec2 centre;
  double r2, near, scale;
  std::vector<Source>* hard;
  double operator()(const Vec2& position, double strength) const {
    const double rho2 = (position - centre).squaredNorm();
    const double k = std::abs(rho2 - r2);
    if (k < near) {
      hard->push_back({position, strength});
      return 0.0;
    }
    return scale * strength * (rho2 + r2) / (k * k * k);
  }
};

double circle_hard_part(const std::vector<Source>& hard, const Vec2& centre, double radius,
                        double floor, double rel_tol) {
  if (hard.empty()) return 0.0;
  ArcIntegral arc(centre, radius, 0.0, 2.0 * M_PI, floor, rel_tol);
  double total = 0.0;
  for (const Source& s : hard) total += arc.share(s.position, s.strength);
  return arc.finish(total);
}

}  // namespace

double circular_arc_exposure(const std::vector<Threat>& threats, const Vec2& centre,
                             double radius, double start_angle, double sweep, double floor,
                             double rel_tol) {
  ArcIntegral arc(centre, radius, start_angle, sweep, floor, rel_tol);
  if (threats.empty() || arc.empty()) return 0.0;
  double total = 0.0;
  for (const Threat& t : threats) total += arc.share(t.position, t.strength);
  return arc.finish(total);
}

double circular_arc_exposure(const ThreatGrid& grid, const Vec2& centre, double radius,
                             double start_angle, double sweep, double floor, double rel_tol,
                             double tail_tol) {
  ArcIntegral arc(centre, radius, start_angle, sweep, floor, rel_tol);
  if (grid.size() == 0 || arc.empty()) return 0.0;
  const auto share = [&](const Vec2& p, double s) { return arc.share(p, s); };
  const ThreatGrid::Sum sum = grid.sum_nearest_first(arc.box_lo(), arc.box_hi(), tail_tol, share,
                                                     far_bound(arc.length(), floor));
  return arc.finish(sum.value);
}

double circle_exposure(const std::vector<Threat>& threats, const Vec2& centre, double radius,
                       double floor, double rel_tol) {
  check_circle(floor, radius);
  std::vector<Source> hard;
  const CircleShare share{centre, radius * radius, floor * (2.0 * radius + floor), 2.0 * M_PI * radius, &hard};
  double total = 0.0;
  for (const Threat& t : threats) total += share(t.position, t.strength);
  return total + circle_hard_part(hard, centre, radius, floor, rel_tol);
}

double circle_exposure(const ThreatGrid& grid, const Vec2& centre, double radius, double floor,
                       double rel_tol, double tail_tol) {
  check_circle(floor, radius);
  std::vector<Source> hard;
  const CircleShare share{centre, radius * radius, floor * (2.0 * radius + floor), 2.0 * M_PI * radius, &hard};
  const Vec2 reach = Vec2::Constant(radius);
  const ThreatGrid::Sum sum = grid.sum_nearest_first(centre - reach, centre + reach, tail_tol, share,
                                                     far_bound(2.0 * M_PI * radius, floor));
  return sum.value + circle_hard_part(hard, centre, radius, floor, rel_tol);
}

}  // namespace cti
