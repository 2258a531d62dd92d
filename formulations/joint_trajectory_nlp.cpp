#include "formulations/joint_trajectory_nlp.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/threats/gauss_legendre.hpp"

namespace cti {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kSpeedMargin = 1e-8;       // relative, see bounds()
constexpr double kTimeMoveLimit = 0.1;      // relative change of tau per solve with a move limit
constexpr double kLengthSmoothing = 1e-3;   // eps / field size in sqrt(|d|^2 + eps^2)
constexpr double kPanelLengthFactor = 2.0;  // panel length / distance to the nearest threat
constexpr int kMaxPanels = 16;              // per segment

}  // namespace

JointTrajectoryNlp::JointTrajectoryNlp(std::vector<TrajectoryNlpVehicle> vehicles,
                                       const std::vector<Threat>& threats, double distance_floor,
                                       const Rect& field, double t0, double theta0,
                                       int quadrature_points, std::vector<KeepOutRow> keep_out,
                                       double move_limit)
    : vehicles_(std::move(vehicles)),
      field_(field),
      t0_(t0),
      theta0_(theta0),
      move_limit_(move_limit),
      rows_(std::move(keep_out)) {
  if (!(move_limit > 0.0))
    throw std::invalid_argument("JointTrajectoryNlp: move_limit must be > 0");
  if (vehicles_.empty()) throw std::invalid_argument("JointTrajectoryNlp: no vehicles");
  if (quadrature_points < 1 || quadrature_points > 64)
    throw std::invalid_argument(fmt::format(
        "JointTrajectoryNlp: quadrature_points = {} must be in [1, 64]", quadrature_points));
  if (!(theta0 > t0)) throw std::invalid_argument("JointTrajectoryNlp: theta0 must be after t0");
  if (!(distance_floor > 0.0))
    throw std::invalid_argument("JointTrajectoryNlp: distance floor must be > 0");
  for (size_t i = 0; i < vehicles_.size(); ++i) {
    const TrajectoryNlpVehicle& v = vehicles_[i];
    if (v.waypoints.size() < 2 || !(v.v_min > 0.0) || !(v.v_max >= v.v_min) ||
        !std::isfinite(v.extra_length) || !(v.cost.v_ref > 0.0))
      throw std::invalid_argument(fmt::format(
          "JointTrajectoryNlp: vehicle {} has {} waypoints, speeds [{}, {}], extra length {}", i,
          v.waypoints.size(), v.v_min, v.v_max, v.extra_length));
  }
  for (const Threat& t : threats) {
    threat_pos_.push_back(t.position);
    threat_strength_.push_back(t.strength);
    threat_radius_.push_back(t.lethal_radius);
  }
  floor2_ = distance_floor * distance_floor;
  gauss_legendre_unit(quadrature_points, nodes_, weights_);
  time_scale_ = theta0 - t0;
  pos_scale_ = std::max({field.width(), field.height(), 1e-300});
  eps2_ = std::pow(kLengthSmoothing * pos_scale_, 2);

  n_var_ = 1 + n_veh();
  for (int i = 0; i < n_veh(); ++i) {
    first_col_.push_back(n_var_);
    n_var_ += 2 * (static_cast<int>(vehicles_[i].waypoints.size()) - 2);
  }
  // A fixed composite rule per segment: the 1/d^4 peak of a threat at distance h from the
  // segment is about h wide, so the segment is cut into panels of at most
  // panel_length_factor * h (h from the starting path, at least the lethal radius), each
  // with the n-point rule. Fixed for the solve, so the objective stays smooth.
  for (int i = 0; i < n_veh(); ++i) {
    rules_.emplace_back();
    const std::vector<Vec2>& w = vehicles_[i].waypoints;
    for (size_t k = 0; k + 1 < w.size(); ++k) {
      double h = kInf;
      for (size_t j = 0; j < threat_pos_.size(); ++j)
        h = std::min(h, std::max({point_segment_distance(threat_pos_[j], w[k], w[k + 1]),
                                  threat_radius_[j], distance_floor}));
      const double l = (w[k + 1] - w[k]).norm();
      int panels = 1;
      if (std::isfinite(h) && l > 0.0)
        panels = static_cast<int>(std::clamp(std::ceil(l / (kPanelLengthFactor * h)), 1.0,
                                             static_cast<double>(kMaxPanels)));
      SegmentRule rule;
      for (int p = 0; p < panels; ++p)
        for (size_t q = 0; q < nodes_.size(); ++q) {
          rule.s.push_back((p + nodes_[q]) / panels);
          rule.w.push_back(weights_[q] / panels);
        }
      rules_.back().push_back(std::move(rule));
    }
  }
  for (const KeepOutRow& r : rows_) {
    const bool ok = r.vehicle >= 0 && r.vehicle < n_veh() && r.segment >= 0 &&
                    r.segment + 1 < static_cast<int>(vehicles_[r.vehicle].waypoints.size()) &&
                    (column(r.vehicle, r.segment) >= 0 || column(r.vehicle, r.segment + 1) >= 0) &&
                    r.s >= 0.0 && r.s <= 1.0 && r.threat >= 0 &&
                    r.threat < static_cast<int>(threat_pos_.size()) &&
                    threat_radius_[r.threat] > 0.0;
    if (!ok)
      throw std::invalid_argument(fmt::format(
          "JointTrajectoryNlp: keep-out row (vehicle {}, segment {}, s {}, threat {}) is invalid",
          r.vehicle, r.segment, r.s, r.threat));
  }

  // Hessian pattern: each vehicle's speed with the TOT, itself and its waypoints; waypoints
  // of a segment with each other (keep-out rows couple nothing else).
  {
    std::vector<std::vector<bool>> pattern(n_var_, std::vector<bool>(n_var_, false));
    auto mark = [&](int r, int c) { pattern[std::max(r, c)][std::min(r, c)] = true; };
    for (int i = 0; i < n_veh(); ++i) {
      mark(1 + i, 0);
      mark(1 + i, 1 + i);
      const int m = static_cast<int>(vehicles_[i].waypoints.size());
      for (int k = 1; k + 1 < m; ++k)
        for (int a = 0; a < 2; ++a) mark(column(i, k) + a, 1 + i);
      for (int k = 0; k + 1 < m; ++k)
        for (int e : {k, k + 1})
          for (int f : {k, k + 1})
            if (column(i, e) >= 0 && column(i, f) >= 0)
              for (int a = 0; a < 2; ++a)
                for (int b = 0; b < 2; ++b) mark(column(i, e) + a, column(i, f) + b);
    }
    for (int r = 0; r < n_var_; ++r)
      for (int c = 0; c <= r; ++c)
        if (pattern[r][c]) hess_structure_.push_back({r, c});
  }

  Eigen::VectorXd x0(n_var_);
  initial_point(x0);
  cost_scale_ = 1.0;
  for (int i = 0; i < n_veh(); ++i) {
    double length = 0.0, exposure = 0.0;
    vehicle_terms(x0, i, length, exposure, nullptr, nullptr);
    length_scale_.push_back(std::max(length + vehicles_[i].extra_length, 1e-300));
  }
  const double f0 = team_cost(x0);
  cost_scale_ = (f0 > 0.0 && std::isfinite(f0)) ? f0 : 1.0;
}

double JointTrajectoryNlp::model_length(const std::vector<Vec2>& pts) const {
  double l = 0.0;
  for (size_t k = 0; k + 1 < pts.size(); ++k)
    l += std::sqrt((pts[k + 1] - pts[k]).squaredNorm() + eps2_);
  return l;
}

std::vector<KeepOutRow> JointTrajectoryNlp::samples_within(const Eigen::VectorXd& x,
                                                           double factor) const {
  std::vector<KeepOutRow> out;
  for (int i = 0; i < n_veh(); ++i) {
    const int m = static_cast<int>(vehicles_[i].waypoints.size());
    for (int k = 0; k + 1 < m; ++k) {
      if (column(i, k) < 0 && column(i, k + 1) < 0) continue;  // nothing on it moves
      std::vector<double> samples = rules_[i][k].s;
      if (column(i, k + 1) >= 0) samples.push_back(1.0);  // the free waypoint itself
      const Vec2 a = point(x, i, k), b = point(x, i, k + 1);
      for (double sv : samples)
        for (size_t j = 0; j < threat_pos_.size(); ++j)
          if (threat_radius_[j] > 0.0 &&
              ((1.0 - sv) * a + sv * b - threat_pos_[j]).norm() < factor * threat_radius_[j])
            out.push_back({i, k, sv, static_cast<int>(j)});
    }
  }
  return out;
}

bool JointTrajectoryNlp::at_move_limit(const Eigen::VectorXd& x) const {
  if (!std::isfinite(move_limit_)) return false;
  const double tol = 1e-6 * move_limit_;
  if (std::abs(x(0) - 1.0) >= kTimeMoveLimit * (1.0 - 1e-6)) return true;
  for (int i = 0; i < n_veh(); ++i)
    for (size_t k = 1; k + 1 < vehicles_[i].waypoints.size(); ++k) {
      const Vec2 p = point(x, i, static_cast<int>(k));
      const Vec2& w = vehicles_[i].waypoints[k];
      for (int a = 0; a < 2; ++a) {
        const double lo = a == 0 ? field_.x_min : field_.y_min,
                     hi = a == 0 ? field_.x_max : field_.y_max;
        if ((p(a) <= w(a) - move_limit_ + tol && w(a) - move_limit_ > lo) ||
            (p(a) >= w(a) + move_limit_ - tol && w(a) + move_limit_ < hi))
          return true;
      }
    }
  return false;
}

int JointTrajectoryNlp::column(int i, int k) const {
  const int m = static_cast<int>(vehicles_[i].waypoints.size());
  if (k <= 0 || k >= m - 1) return -1;
  return first_col_[i] + 2 * (k - 1);
}

Vec2 JointTrajectoryNlp::point(const Eigen::VectorXd& x, int i, int k) const {
  const int c = column(i, k);
  if (c < 0) return vehicles_[i].waypoints[k];
  return Vec2(field_.x_min + pos_scale_ * x(c), field_.y_min + pos_scale_ * x(c + 1));
}

std::vector<Vec2> JointTrajectoryNlp::waypoints(const Eigen::VectorXd& x, int i) const {
  std::vector<Vec2> w;
  for (size_t k = 0; k < vehicles_[i].waypoints.size(); ++k)
    w.push_back(point(x, i, static_cast<int>(k)));
  return w;
}

// sum_j s_j / max(d_j^2, floor^2)^2 and its gradient (zero inside the floor, as the
// intensity there is constant).
double JointTrajectoryNlp::intensity(const Vec2& p, Vec2* grad) const {
  double f = 0.0;
  if (grad) grad->setZero();
  for (size_t j = 0; j < threat_pos_.size(); ++j) {
    const Vec2 d = p - threat_pos_[j];
    const double d2 = d.squaredNorm();
    if (d2 <= floor2_) {
      f += threat_strength_[j] / (floor2_ * floor2_);
      continue;
    }
    const double inv = 1.0 / (d2 * d2);
    f += threat_strength_[j] * inv;
    if (grad) *grad += (-4.0 * threat_strength_[j] * inv / d2) * d;
  }
  return f;
}

void JointTrajectoryNlp::vehicle_terms(const Eigen::VectorXd& x, int i, double& length,
                                       double& exposure, std::vector<double>* dlength,
                                       std::vector<double>* dexposure) const {
  const int m = static_cast<int>(vehicles_[i].waypoints.size());
  length = exposure = 0.0;
  if (dlength) dlength->assign(2 * m, 0.0);
  if (dexposure) dexposure->assign(2 * m, 0.0);
  for (int k = 0; k + 1 < m; ++k) {
    const Vec2 a = point(x, i, k), b = point(x, i, k + 1);
    const Vec2 d = b - a;
    const double l = std::sqrt(d.squaredNorm() + eps2_);
    double sum = 0.0;
    Vec2 ga = Vec2::Zero(), gb = Vec2::Zero(), g;
    const SegmentRule& rule = rules_[i][k];
    for (size_t q = 0; q < rule.s.size(); ++q) {
      const double fq = intensity(a + rule.s[q] * d, dexposure ? &g : nullptr);
      sum += rule.w[q] * fq;
      if (dexposure) {
        ga += (rule.w[q] * (1.0 - rule.s[q])) * g;
        gb += (rule.w[q] * rule.s[q]) * g;
      }
    }
    length += l;
    exposure += l * sum;
    const Vec2 u = d / l;
    if (dlength) {
      (*dlength)[2 * k] -= u.x(), (*dlength)[2 * k + 1] -= u.y();
      (*dlength)[2 * k + 2] += u.x(), (*dlength)[2 * k + 3] += u.y();
    }
    if (dexposure) {
      const Vec2 da = -sum * u + l * ga, db = sum * u + l * gb;
      (*dexposure)[2 * k] += da.x(), (*dexposure)[2 * k + 1] += da.y();
      (*dexposure)[2 * k + 2] += db.x(), (*dexposure)[2 * k + 3] += db.y();
    }
  }
}

Eigen::Matrix2d JointTrajectoryNlp::intensity_hessian(const Vec2& p) const {
  Eigen::Matrix2d h = Eigen::Matrix2d::Zero();
  for (size_t j = 0; j < threat_pos_.size(); ++j) {
    const Vec2 d = p - threat_pos_[j];
    const double d2 = d.squaredNorm();
    if (d2 <= floor2_) continue;
    const double inv3 = 1.0 / (d2 * d2 * d2);
    // f = s / (d.d)^2: grad = -4 s d / (d.d)^3, Hessian = -4 s I / (d.d)^3 + 24 s d d^T / (d.d)^4.
    h += threat_strength_[j] * inv3 *
         (-4.0 * Eigen::Matrix2d::Identity() + (24.0 / d2) * d * d.transpose());
  }
  return h;
}

void JointTrajectoryNlp::vehicle_hessians(const Eigen::VectorXd& x, int i, Eigen::MatrixXd& hl,
                                          Eigen::MatrixXd& he) const {
  const int m = static_cast<int>(vehicles_[i].waypoints.size());
  hl = Eigen::MatrixXd::Zero(2 * m, 2 * m);
  he = Eigen::MatrixXd::Zero(2 * m, 2 * m);
  Vec2 g;
  for (int k = 0; k + 1 < m; ++k) {
    const Vec2 a = point(x, i, k), b = point(x, i, k + 1);
    const Vec2 d = b - a;
    const double l = std::sqrt(d.squaredNorm() + eps2_);
    const Vec2 u = d / l;
    const Eigen::Matrix2d P = (Eigen::Matrix2d::Identity() - u * u.transpose()) / l;
    // E_seg = l S with S = sum_q w_q f(p_q), p_q = (1 - s_q) a + s_q b.
    double S = 0.0;
    Eigen::Vector4d gS = Eigen::Vector4d::Zero();
    Eigen::Matrix4d hS = Eigen::Matrix4d::Zero();
    const SegmentRule& rule = rules_[i][k];
    for (size_t q = 0; q < rule.s.size(); ++q) {
      const Vec2 p = a + rule.s[q] * d;
      const double wq = rule.w[q], sq = rule.s[q], rq = 1.0 - sq;
      S += wq * intensity(p, &g);
      gS.head<2>() += wq * rq * g;
      gS.tail<2>() += wq * sq * g;
      const Eigen::Matrix2d hf = intensity_hessian(p);
      hS.topLeftCorner<2, 2>() += wq * rq * rq * hf;
      hS.topRightCorner<2, 2>() += wq * rq * sq * hf;
      hS.bottomLeftCorner<2, 2>() += wq * rq * sq * hf;
      hS.bottomRightCorner<2, 2>() += wq * sq * sq * hf;
    }
    Eigen::Matrix4d hlen;
    hlen << P, -P, -P, P;
    Eigen::Vector4d gl;
    gl << -u, u;
    hl.block<4, 4>(2 * k, 2 * k) += hlen;
    he.block<4, 4>(2 * k, 2 * k) += S * hlen + gl * gS.transpose() + gS * gl.transpose() + l * hS;
  }
}

void JointTrajectoryNlp::hessian_values(const Eigen::VectorXd& x, double obj_factor,
                                        const Eigen::VectorXd& lambda,
                                        Eigen::VectorXd& values) const {
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n_var_, n_var_);  // full and symmetric, then read
  std::vector<double> dl, de;
  Eigen::MatrixXd hl, he;
  const double of = obj_factor / cost_scale_;
  for (int i = 0; i < n_veh(); ++i) {
    const TrajectoryNlpVehicle& veh = vehicles_[i];
    double length = 0.0, exposure = 0.0;
    vehicle_terms(x, i, length, exposure, &dl, &de);
    vehicle_hessians(x, i, hl, he);
    const CostParameters& w = veh.cost;
    const double l = length + veh.extra_length;
    const double v = speed(x, i), r = v / w.v_ref;
    const double li = lambda(i) / length_scale_[i];
    const Eigen::MatrixXd hww = of * ((w.w_L + w.w_F * r * r) * hl + (w.w_T / r) * he) + li * hl;
    const double hvv = of * (2.0 * w.w_T * w.v_ref * exposure / (v * v * v) +
                             2.0 * w.w_F * l / (w.v_ref * w.v_ref));
    const int sv = 1 + i;
    H(sv, sv) += veh.v_max * veh.v_max * hvv;
    const double hvt = -li * veh.v_max * time_scale_;
    H(sv, 0) += hvt, H(0, sv) += hvt;
    const int m = static_cast<int>(veh.waypoints.size());
    for (int k = 1; k + 1 < m; ++k) {
      const int ck = column(i, k);
      for (int a = 0; a < 2; ++a) {
        const double hvw = of * (-w.w_T * w.v_ref / (v * v) * de[2 * k + a] +
                                 2.0 * w.w_F * v / (w.v_ref * w.v_ref) * dl[2 * k + a]);
        H(sv, ck + a) += veh.v_max * pos_scale_ * hvw;
        H(ck + a, sv) += veh.v_max * pos_scale_ * hvw;
      }
      for (int k2 = std::max(1, k - 1); k2 <= std::min(m - 2, k + 1); ++k2) {
        const int c2 = column(i, k2);
        for (int a = 0; a < 2; ++a)
          for (int b = 0; b < 2; ++b)
            H(ck + a, c2 + b) += pos_scale_ * pos_scale_ * hww(2 * k + a, 2 * k2 + b);
      }
    }
  }
  for (size_t rr = 0; rr < rows_.size(); ++rr) {
    const KeepOutRow& k = rows_[rr];
    const Vec2 p =
        (1.0 - k.s) * point(x, k.vehicle, k.segment) + k.s * point(x, k.vehicle, k.segment + 1);
    const Vec2 d = p - threat_pos_[k.threat];
    const double dn = d.norm();
    if (!(dn > 0.0)) continue;
    const Vec2 u = d / dn;
    // Hessian of |p - c| / r: (I - u u^T) / (|p - c| r), times the endpoints' shares.
    const Eigen::Matrix2d hp = lambda(n_veh() + static_cast<int>(rr)) * pos_scale_ * pos_scale_ *
                               (Eigen::Matrix2d::Identity() - u * u.transpose()) /
                               (dn * threat_radius_[k.threat]);
    for (int e : {k.segment, k.segment + 1}) {
      const int ce = column(k.vehicle, e);
      if (ce < 0) continue;
      const double se = e == k.segment ? 1.0 - k.s : k.s;
      for (int f : {k.segment, k.segment + 1}) {
        const int cf = column(k.vehicle, f);
        if (cf < 0) continue;
        const double sf = f == k.segment ? 1.0 - k.s : k.s;
        H.block<2, 2>(ce, cf) += se * sf * hp;
      }
    }
  }
  for (size_t n = 0; n < hess_structure_.size(); ++n)
    values(static_cast<Eigen::Index>(n)) = H(hess_structure_[n].first, hess_structure_[n].second);
}

void JointTrajectoryNlp::bounds(Eigen::VectorXd& x_lo, Eigen::VectorXd& x_hi, Eigen::VectorXd& g_lo,
                                Eigen::VectorXd& g_hi) const {
  // tau: positive, and with a move limit within kTimeMoveLimit of where the solve starts.
  x_lo(0) = std::isfinite(move_limit_) ? 1.0 - kTimeMoveLimit : 1e-3;
  x_hi(0) = std::isfinite(move_limit_) ? 1.0 + kTimeMoveLimit : kInf;
  // A hair inside the speed range: the start-turn length is refreshed after the last solve,
  // and the realised speed (true length / tau) must not then fall outside the range.
  for (int i = 0; i < n_veh(); ++i) {
    x_lo(1 + i) = (1.0 + kSpeedMargin) * vehicles_[i].v_min / vehicles_[i].v_max;
    x_hi(1 + i) = 1.0 - kSpeedMargin;
  }
  for (int i = 0; i < n_veh(); ++i) {
    for (size_t k = 1; k + 1 < vehicles_[i].waypoints.size(); ++k) {
      const int c = column(i, static_cast<int>(k));
      const Vec2& w = vehicles_[i].waypoints[k];
      x_lo(c) = std::max(field_.x_min, w.x() - move_limit_) - field_.x_min;
      x_hi(c) = std::min(field_.x_max, w.x() + move_limit_) - field_.x_min;
      x_lo(c + 1) = std::max(field_.y_min, w.y() - move_limit_) - field_.y_min;
      x_hi(c + 1) = std::min(field_.y_max, w.y() + move_limit_) - field_.y_min;
      for (int a = 0; a < 2; ++a) {
        x_lo(c + a) = std::max(0.0, x_lo(c + a) / pos_scale_);
        x_hi(c + a) = x_hi(c + a) / pos_scale_;
      }
    }
  }
  for (int i = 0; i < n_veh(); ++i) g_lo(i) = g_hi(i) = 0.0;
  for (size_t r = 0; r < rows_.size(); ++r) g_lo(n_veh() + r) = 1.0, g_hi(n_veh() + r) = kInf;
}

void JointTrajectoryNlp::initial_point(Eigen::VectorXd& x0) const {
  x0(0) = (theta0_ - t0_) / time_scale_;
  for (int i = 0; i < n_veh(); ++i) {
    const TrajectoryNlpVehicle& v = vehicles_[i];
    x0(1 + i) = std::clamp(v.speed, v.v_min, v.v_max) / v.v_max;
    for (size_t k = 1; k + 1 < v.waypoints.size(); ++k) {
      const int c = column(i, static_cast<int>(k));
      x0(c) = std::clamp((v.waypoints[k].x() - field_.x_min) / pos_scale_, 0.0,
                         field_.width() / pos_scale_);
      x0(c + 1) = std::clamp((v.waypoints[k].y() - field_.y_min) / pos_scale_, 0.0,
                             field_.height() / pos_scale_);
    }
  }
}

double JointTrajectoryNlp::team_cost(const Eigen::VectorXd& x) const {
  double f = 0.0;
  for (int i = 0; i < n_veh(); ++i) {
    double length = 0.0, exposure = 0.0;
    vehicle_terms(x, i, length, exposure, nullptr, nullptr);
    const CostParameters& w = vehicles_[i].cost;
    const double l = length + vehicles_[i].extra_length;
    const double r = speed(x, i) / w.v_ref;
    f += w.w_L * l + w.w_T * exposure / r + w.w_F * l * r * r;
  }
  return f;
}

double JointTrajectoryNlp::objective(const Eigen::VectorXd& x) const {
  return team_cost(x) / cost_scale_;
}

void JointTrajectoryNlp::gradient(const Eigen::VectorXd& x, Eigen::VectorXd& grad) const {
  grad.setZero();
  std::vector<double> dl, de;
  for (int i = 0; i < n_veh(); ++i) {
    double length = 0.0, exposure = 0.0;
    vehicle_terms(x, i, length, exposure, &dl, &de);
    const CostParameters& w = vehicles_[i].cost;
    const double l = length + vehicles_[i].extra_length;
    const double v = speed(x, i), r = v / w.v_ref;
    const double dJ_dv =
        -w.w_T * exposure * w.v_ref / (v * v) + 2.0 * w.w_F * l * v / (w.v_ref * w.v_ref);
    grad(1 + i) = vehicles_[i].v_max * dJ_dv / cost_scale_;
    const double dJ_dl = w.w_L + w.w_F * r * r, dJ_de = w.w_T / r;
    for (size_t k = 1; k + 1 < vehicles_[i].waypoints.size(); ++k) {
      const int c = column(i, static_cast<int>(k));
      for (int a = 0; a < 2; ++a)
        grad(c + a) = pos_scale_ * (dJ_dl * dl[2 * k + a] + dJ_de * de[2 * k + a]) / cost_scale_;
    }
  }
}

void JointTrajectoryNlp::constraints(const Eigen::VectorXd& x, Eigen::VectorXd& g) const {
  const double tau = time_scale_ * x(0);
  for (int i = 0; i < n_veh(); ++i) {
    double length = 0.0, exposure = 0.0;
    vehicle_terms(x, i, length, exposure, nullptr, nullptr);
    g(i) = (length + vehicles_[i].extra_length - speed(x, i) * tau) / length_scale_[i];
  }
  for (size_t r = 0; r < rows_.size(); ++r) {
    const KeepOutRow& k = rows_[r];
    const Vec2 p =
        (1.0 - k.s) * point(x, k.vehicle, k.segment) + k.s * point(x, k.vehicle, k.segment + 1);
    g(n_veh() + r) = (p - threat_pos_[k.threat]).norm() / threat_radius_[k.threat];
  }
}

std::vector<std::pair<int, int>> JointTrajectoryNlp::jacobian_structure() const {
  std::vector<std::pair<int, int>> s;
  for (int i = 0; i < n_veh(); ++i) {
    s.push_back({i, 0});
    s.push_back({i, 1 + i});
    for (size_t k = 1; k + 1 < vehicles_[i].waypoints.size(); ++k) {
      const int c = column(i, static_cast<int>(k));
      s.push_back({i, c});
      s.push_back({i, c + 1});
    }
  }
  for (size_t r = 0; r < rows_.size(); ++r) {
    const KeepOutRow& k = rows_[r];
    for (int e : {k.segment, k.segment + 1}) {
      const int c = column(k.vehicle, e);
      if (c < 0) continue;
      s.push_back({n_veh() + static_cast<int>(r), c});
      s.push_back({n_veh() + static_cast<int>(r), c + 1});
    }
  }
  return s;
}

void JointTrajectoryNlp::jacobian_values(const Eigen::VectorXd& x, Eigen::VectorXd& values) const {
  const double tau = time_scale_ * x(0);
  std::vector<double> dl;
  Eigen::Index n = 0;
  for (int i = 0; i < n_veh(); ++i) {
    double length = 0.0, exposure = 0.0;
    vehicle_terms(x, i, length, exposure, &dl, nullptr);
    const double inv = 1.0 / length_scale_[i];
    values(n++) = -speed(x, i) * time_scale_ * inv;
    values(n++) = -vehicles_[i].v_max * tau * inv;
    for (size_t k = 1; k + 1 < vehicles_[i].waypoints.size(); ++k) {
      values(n++) = pos_scale_ * dl[2 * k] * inv;
      values(n++) = pos_scale_ * dl[2 * k + 1] * inv;
    }
  }
  for (const KeepOutRow& k : rows_) {
    const Vec2 p =
        (1.0 - k.s) * point(x, k.vehicle, k.segment) + k.s * point(x, k.vehicle, k.segment + 1);
    const Vec2 d = p - threat_pos_[k.threat];
    const double dn = d.norm();
    const Vec2 dg = dn > 0.0 ? Vec2(d / (dn * threat_radius_[k.threat])) : Vec2(Vec2::Zero());
    for (int e : {k.segment, k.segment + 1}) {
      if (column(k.vehicle, e) < 0) continue;
      const double share = pos_scale_ * (e == k.segment ? 1.0 - k.s : k.s);
      values(n++) = share * dg.x();
      values(n++) = share * dg.y();
    }
  }
}

}  // namespace cti
