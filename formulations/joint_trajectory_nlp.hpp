#pragma once
// The centralized-trajectory formulation's NLP (centralized_trajectory.hpp has the problem it
// states): all vehicles' interior waypoints, their speeds and the common TOT as one Ipopt
// problem, with the exposure by a fixed composite Gauss-Legendre rule so that its gradient,
// Jacobian and Hessian are exact.
#include <Eigen/Core>
#include <limits>
#include <utility>
#include <vector>

#include "core/model/cost_parameters.hpp"
#include "core/model/geometry.hpp"
#include "core/model/scenario.hpp"
#include "core/threats/gauss_legendre.hpp"  // gauss_legendre_unit, the rule of its exposure
#include "solvers/nlp_problem.hpp"

namespace cti {

// |p - c_j| / r_j >= 1 at p = (1 - s) w[segment] + s w[segment + 1] of a vehicle's path.
struct KeepOutRow {
  int vehicle = 0, segment = 0;
  double s = 0.0;
  int threat = 0;  // index into the NLP's threats
  bool operator==(const KeepOutRow& o) const {
    return vehicle == o.vehicle && segment == o.segment && s == o.s && threat == o.threat;
  }
};

struct TrajectoryNlpVehicle {
  std::vector<Vec2> waypoints;  // start first, target last; the interior ones are variables
  double extra_length = 0.0;    // d_i: flown length minus polyline length, held fixed
  double speed = 0.0;           // initial speed
  double v_min = 0.0, v_max = 0.0;
  CostParameters cost;
};

// Scaled internally: x[0] = (theta - t0) / T, x[1 + i] = v_i / v_max_i, then each vehicle's
// interior waypoints as (p - field corner) / S with S the field's larger side; objective / F
// with F the team cost at the initial point; equal-TOT rows divided by the initial l_i;
// keep-out rows |p - c| / r >= 1. Exact gradient, Jacobian and Hessian of the Lagrangian.
class JointTrajectoryNlp : public NlpProblem {
 public:
  // Throws std::invalid_argument for fewer than one vehicle, fewer than 2 waypoints, a bad
  // speed range, quadrature_points outside [1, 64] or a keep-out row that names no free point
  // or a threat without lethal radius.
  JointTrajectoryNlp(std::vector<TrajectoryNlpVehicle> vehicles, const std::vector<Threat>& threats,
                     double distance_floor, const Rect& field, double t0, double theta0,
                     int quadrature_points, std::vector<KeepOutRow> keep_out = {},
                     double move_limit = std::numeric_limits<double>::infinity());

  int num_variables() const override { return n_var_; }
  int num_constraints() const override { return static_cast<int>(rows_.size()) + n_veh(); }
  void bounds(Eigen::VectorXd& x_lo, Eigen::VectorXd& x_hi, Eigen::VectorXd& g_lo,
              Eigen::VectorXd& g_hi) const override;
  void initial_point(Eigen::VectorXd& x0) const override;
  double objective(const Eigen::VectorXd& x) const override;
  void gradient(const Eigen::VectorXd& x, Eigen::VectorXd& grad) const override;
  void constraints(const Eigen::VectorXd& x, Eigen::VectorXd& g) const override;
  std::vector<std::pair<int, int>> jacobian_structure() const override;
  void jacobian_values(const Eigen::VectorXd& x, Eigen::VectorXd& values) const override;
  bool has_hessian() const override { return true; }
  std::vector<std::pair<int, int>> hessian_structure() const override { return hess_structure_; }
  void hessian_values(const Eigen::VectorXd& x, double obj_factor, const Eigen::VectorXd& lambda,
                      Eigen::VectorXd& values) const override;

  double theta(const Eigen::VectorXd& x) const { return t0_ + time_scale_ * x(0); }
  double speed(const Eigen::VectorXd& x, int i) const { return vehicles_[i].v_max * x(1 + i); }
  std::vector<Vec2> waypoints(const Eigen::VectorXd& x, int i) const;
  // sum_i J_i at x, unscaled, with the fixed quadrature.
  double team_cost(const Eigen::VectorXd& x) const;
  int n_veh() const { return static_cast<int>(vehicles_.size()); }
  // The NLP's polyline length: segments as sqrt(|b - a|^2 + eps^2), eps = 1e-3 of the field
  // size, so that a segment shrinking to nothing stays smooth (the extra length d_i is
  // measured against this length).
  double model_length(const std::vector<Vec2>& pts) const;
  // Every sample (the quadrature points of each segment that moves, and each free waypoint)
  // that lies within factor * r_j of a threat j with a lethal radius, at x.
  std::vector<KeepOutRow> samples_within(const Eigen::VectorXd& x, double factor) const;
  const std::vector<KeepOutRow>& keep_out_rows() const { return rows_; }
  // Whether a free waypoint at x sits on the edge of its move-limit box (inside the field).
  bool at_move_limit(const Eigen::VectorXd& x) const;

 private:
  // Column of waypoint k's x coordinate for vehicle i, or -1 for a fixed one.
  int column(int i, int k) const;
  Vec2 point(const Eigen::VectorXd& x, int i, int k) const;
  double intensity(const Vec2& p, Vec2* grad) const;
  // l_i - d_i, E_i and, when the pointers are set, their gradients with respect to the
  // waypoints (metres), 2 per waypoint.
  void vehicle_terms(const Eigen::VectorXd& x, int i, double& length, double& exposure,
                     std::vector<double>* dlength, std::vector<double>* dexposure) const;
  // Hessians of l_i - d_i and E_i with respect to the waypoints (2m x 2m, metres).
  void vehicle_hessians(const Eigen::VectorXd& x, int i, Eigen::MatrixXd& hl,
                        Eigen::MatrixXd& he) const;
  Eigen::Matrix2d intensity_hessian(const Vec2& p) const;

  std::vector<TrajectoryNlpVehicle> vehicles_;
  std::vector<Vec2> threat_pos_;
  std::vector<double> threat_strength_, threat_radius_;
  double floor2_ = 0.0;
  Rect field_;
  double t0_ = 0.0, theta0_ = 0.0;
  double move_limit_ = std::numeric_limits<double>::infinity();  // metres per coordinate
  double time_scale_ = 1.0, pos_scale_ = 1.0, cost_scale_ = 1.0, eps2_ = 0.0;
  std::vector<double> length_scale_;
  std::vector<double> nodes_, weights_;  // the n-point rule on [0, 1]
  struct SegmentRule {
    std::vector<double> s, w;  // composite nodes and weights on [0, 1]
  };
  std::vector<std::vector<SegmentRule>> rules_;  // per vehicle, per segment
  std::vector<int> first_col_;  // per vehicle, column of its first interior waypoint
  int n_var_ = 0;
  std::vector<KeepOutRow> rows_;
  std::vector<std::pair<int, int>> hess_structure_;  // lower triangle
};

}  // namespace cti
