#pragma once
// Centralized continuous optimisation: Ipopt over all vehicles' waypoint positions jointly,
// their speeds and the common TOT, initialised from the decoupled plan.
//
// The NLP, for vehicles i with fixed start and target and free interior waypoints w_i:
//   min over (theta, v_i, w_i) of
//     sum_i J_i = w_L l_i + w_T E_i v_ref / v_i + w_F l_i (v_i / v_ref)^2
//   s.t. l_i(w_i) = v_i (theta - t0),  v_min <= v_i <= v_max,  waypoints in the field,
//        |p - c_j| >= r_j for the quadrature samples p near threat j (generated rows),
// where l_i = polyline length (smoothed, see model_length) + d_i, d_i the start turn's and
// fillets' extra length (held fixed during a solve and refreshed between solves), and E_i the
// exposure by a FIXED composite Gauss-Legendre rule per segment (smooth, so the derivatives
// are exact: gradient, Jacobian and Hessian are analytic). The plan returned is evaluated like
// every other (the scenario's exposure rule, the true trajectory length, speeds fixed by
// realise_vehicle_plan so that each true length is flown in theta - t0); when no solve gives a
// plan cheaper than the decoupled plan it started from, that plan is returned instead, and the
// notes say so.
#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "core/planning/formulation.hpp"
#include "core/planning/option_values.hpp"
#include "core/threats/gauss_legendre.hpp"  // gauss_legendre_unit, the rule of the fixed-point exposure
#include "solvers/ipopt_solver.hpp"
#include "solvers/nlp_problem.hpp"

namespace cti {

struct CentralizedTrajectoryOptions {
  // Fixed Gauss-Legendre points per panel; each segment of the starting paths is cut into
  // panels no longer than twice its distance to the nearest threat (at most 16).
  int quadrature_points = 8;
  int max_iterations = 300;  // per Ipopt solve
  int subdivisions = 0;      // waypoints added evenly on each segment of the starting paths
  // Keep-out rows |p - c_j| >= r_j for quadrature samples and waypoints p. Rows are generated:
  // the first solve has those whose sample starts within keep_out_range r_j of threat j, each
  // further solve adds those the previous solution violated (the exposure, growing as 1/d^4,
  // keeps paths from crossing a threat, so only nearby threats can be reached). One row per
  // sample and threat from the start would leave Ipopt's barrier dominated by thousands of
  // inactive rows, and it does not converge.
  bool lethal_radius_constraints = true;
  double keep_out_range = 3.0;
  // A trust region: each solve may move a waypoint at most this fraction of the field's larger
  // side per coordinate (and tau by 10%); solves repeat from the result while something ends
  // on that limit. 0: no limit (the default; the composite quadrature made it unnecessary).
  double move_limit = 0.0;
  int max_passes = 12;  // solves, refreshing the start-turn / fillet extra length, the
                        // keep-out rows and the move-limit boxes between them
  double tol = 1e-8;    // Ipopt tol (exact Hessian)
  bool IsValid(std::string* why) const;

  // Every field above as a declared option of the same name (defaults from this struct).
  static std::vector<OptionDeclaration> declarations();
  static CentralizedTrajectoryOptions from(const OptionValues& values);
};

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

class CentralizedTrajectoryFormulation : public Formulation {
 public:
  explicit CentralizedTrajectoryFormulation(CentralizedTrajectoryOptions o = {}) : options_(o) {}
  std::string name() const override { return "centralized-trajectory"; }
  TeamPlan plan(const Scenario& s, const PlanningState& state) const override;

 private:
  CentralizedTrajectoryOptions options_;
};

}  // namespace cti
