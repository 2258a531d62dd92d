#pragma once
// Centralized joint optimisation over every combination of the vehicles' candidate paths:
// for each combination Ipopt solves for the common TOT and the speeds; the best wins.
//
// The pieces are the decoupled method's own, built by the same code with the same options
// (build_team_coordination): same flown lengths L (the trajectory's, start turn and
// fillets included), same exposures, same TOT intervals. Over the same candidates the two
// methods therefore solve the same problem and must agree. A combination's NLP, in the
// vehicles' speeds u_i:
//   min over (theta, u_1..u_N) of sum_i J_i(u_i)
//   s.t. u_i (theta - t0) = L_i,  J_i = a + b L / u + c u^2 / L^2
//        (= w_L L + w_T E v_ref / v + w_F L (v / v_ref)^2 with u = v),
//        u_i in [L_i / (tot_max - t0), L_i / (tot_min - t0)].
// Every piece, loiter-loop pieces included, is a flown path of fixed length L (its loops are
// part of it), so every vehicle's term has this one form.
// The speed bounds are the piece's TOT interval in speed form, not [v_min, v_max]: the
// decoupled interval ends use the flown length at v_max and at v_min (the turn radius grows
// with speed) while the cost uses L at the middle speed, so [v_min, v_max] with L would give a
// slightly different interval and a different problem. With these bounds the feasible TOTs,
// and the cost at each, are exactly the decoupled method's.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/model/deadline.hpp"
#include "core/planning/formulation.hpp"
#include "core/planning/option_table.hpp"
#include "solvers/ipopt_solver.hpp"
#include "solvers/nlp_problem.hpp"

namespace cti {

struct CentralizedEnumOptions {
  long long max_combinations = 2'000'000;  // beyond this, a CombinationLimitError (no search)
  bool branch_and_bound = true;            // exact pruning by per-vehicle lower bounds
  IpoptOptions ipopt;                      // print_level 0: Ipopt prints nothing

  // What a user may set, by name: max_combinations, branch_and_bound, ipopt_tol,
  // ipopt_max_iter (defaults from this struct).
  static const OptionTable<CentralizedEnumOptions>& table();
  bool IsValid(std::string* why) const;
};

// One vehicle's part of a combination (see the header comment).
struct CombinationTerm {
  double a = 0.0, b = 0.0, c = 0.0;
  double length = 0.0;                // flown length L
  double u_lo = 0.0, u_hi = 0.0;      // bounds of the speed u
  double tau_lo = 0.0, tau_hi = 0.0;  // the piece's TOT interval minus t0

  double cost(double u) const;  // J(u)
  double cost_derivative(double u) const;
  double cost_second_derivative(double u) const;
};
CombinationTerm combination_term(const CoordinationPiece& piece, double t0);

// The joint NLP of one combination. Internally scaled so every variable is of order one:
//   x[0] = (theta - t0) / T,  x[1 + i] = u_i / U_i,  objective / F,
//   constraint (u_i tau - L_i) / L_i = 0,
// with T the latest of the pieces' earliest times, U_i the upper speed bound and F the team
// cost at tau = T. Exact gradient, Jacobian and Hessian.
class CombinationNlp : public NlpProblem {
 public:
  // Throws std::invalid_argument for an empty combination or a malformed term.
  CombinationNlp(std::vector<CombinationTerm> terms, double t0);

  int num_variables() const override { return 1 + static_cast<int>(terms_.size()); }
  int num_constraints() const override { return static_cast<int>(terms_.size()); }
  void bounds(Eigen::VectorXd& x_lo, Eigen::VectorXd& x_hi, Eigen::VectorXd& g_lo,
              Eigen::VectorXd& g_hi) const override;
  // Feasible when the pieces' intervals intersect (tau in the intersection, u to match).
  void initial_point(Eigen::VectorXd& x0) const override;
  double objective(const Eigen::VectorXd& x) const override;
  void gradient(const Eigen::VectorXd& x, Eigen::VectorXd& grad) const override;
  void constraints(const Eigen::VectorXd& x, Eigen::VectorXd& g) const override;
  std::vector<std::pair<int, int>> jacobian_structure() const override;
  void jacobian_values(const Eigen::VectorXd& x, Eigen::VectorXd& values) const override;
  bool has_hessian() const override { return true; }
  std::vector<std::pair<int, int>> hessian_structure() const override;
  void hessian_values(const Eigen::VectorXd& x, double obj_factor, const Eigen::VectorXd& lambda,
                      Eigen::VectorXd& values) const override;

  double theta(const Eigen::VectorXd& x) const { return t0_ + time_scale_ * x(0); }
  double u(const Eigen::VectorXd& x, int i) const { return u_scale_[i] * x(1 + i); }
  // sum_i J_i(u_i), unscaled: the team cost of the combination at x.
  double team_cost(const Eigen::VectorXd& x) const;
  // Whether the pieces' TOT intervals have a common point.
  bool intervals_intersect() const;
  const std::vector<CombinationTerm>& terms() const { return terms_; }

 private:
  std::vector<CombinationTerm> terms_;
  double t0_ = 0.0;
  double time_scale_ = 1.0;
  double cost_scale_ = 1.0;
  std::vector<double> u_scale_;
};

// The search over every combination of the functions' pieces. Combinations whose TOT
// intervals do not intersect are skipped without a solve; with branch and bound a subtree is
// cut when a lower bound of its cost (each chosen piece's minimum over the subtree's common
// interval plus, for each vehicle still to choose, its cheapest piece there) is no better
// than the best solved combination. Bounds are closed-form minima of the convex pieces, so the
// pruning is exact. combinations == interval_infeasible + bound_pruned + solved.
struct CombinationSearch {
  bool found = false;  // a solved combination exists
  double theta = 0.0;
  double team_cost = 0.0;              // sum of the pieces' costs at theta (the NLP objective)
  std::vector<int> pieces;             // per vehicle, index into its function's pieces
  std::vector<double> u;               // per vehicle, speed
  SolverReport report;                 // the winning combination's Ipopt report
  double relative_tot_residual = 0.0;  // max_i of the winner's |u_i tau - L_i| / L_i
  long long combinations = 0;          // product of the piece counts
  long long interval_infeasible = 0;
  long long bound_pruned = 0;
  long long solved = 0;  // Ipopt calls
  long long failed = 0;  // of which did not converge
  long long nodes = 0;   // tree nodes entered (a vehicle's piece chosen), leaves included
  // A failed solve whose combination could have beaten the winner (its lower bound is below
  // the winner's cost): its report. The planner must then not return a plan.
  bool failure_could_win = false;
  SolverReport worst_failure;
  std::vector<int> worst_failure_pieces;
};
// Throws CombinationLimitError, before any work, when the product of the piece counts exceeds
// options.max_combinations.
CombinationSearch search_combinations(const std::vector<CoordinationFunction>& functions,
                                      const std::vector<VehicleSpec>& specs,
                                      const CentralizedEnumOptions& options,
                                      const Deadline& deadline = {});

class CentralizedEnumFormulation : public Formulation {
 public:
  explicit CentralizedEnumFormulation(CentralizedEnumOptions o = {}) : options_(o) {}
  using Options = CentralizedEnumOptions;
  static constexpr const char* kName = "centralized-enum";
  std::string name() const override { return kName; }
  static std::vector<PlanPropertyDeclaration> plan_properties();
  TeamPlan plan(const Scenario& s, const PlanningState& state) const override;

 private:
  CentralizedEnumOptions options_;
};

}  // namespace cti
