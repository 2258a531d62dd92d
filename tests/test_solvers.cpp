// Continuous solver adapters: the NLopt scalar minimizer and the Ipopt NLP adapter, checked
// against known optima, closed forms, dense-grid oracles and KKT conditions.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "solvers/ipopt_solver.hpp"
#include "solvers/nlp_problem.hpp"
#include "solvers/scalar_minimizer.hpp"

namespace cti {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// --- scalar minimizer --------------------------------------------------------------------

ScalarMinimizerOptions with_algorithm(const std::string& name) {
  ScalarMinimizerOptions o;
  o.algorithm = name;
  return o;
}

double quadratic(double x, double* dfdx) {
  if (dfdx) *dfdx = 2.0 * (x - 2.0);
  return (x - 2.0) * (x - 2.0);
}

class LocalAlgorithm : public ::testing::TestWithParam<const char*> {};

TEST_P(LocalAlgorithm, FindsInteriorMinimumOfQuadratic) {
  const ScalarMinimum m = minimize_scalar(quadratic, 0.0, 5.0, 0.5, with_algorithm(GetParam()));
  SCOPED_TRACE(m.report.BriefReport());
  EXPECT_EQ(m.report.status, SolverStatus::Converged);
  EXPECT_NEAR(m.x, 2.0, 1e-8);
  EXPECT_NEAR(m.f, 0.0, 1e-15);
  EXPECT_EQ(m.report.solver, std::string("nlopt:") + GetParam());
  EXPECT_EQ(m.report.message.rfind("NLOPT_", 0), 0u);
  EXPECT_GT(m.report.iterations, 0);
  EXPECT_DOUBLE_EQ(m.report.objective, m.f);
}

INSTANTIATE_TEST_SUITE_P(Nlopt, LocalAlgorithm,
                         ::testing::Values("LN_BOBYQA", "LN_COBYLA", "LD_MMA"));

TEST(ScalarMinimizer, GlobalDirectFindsQuadraticMinimum) {
  // DIRECT_L has no local convergence test finer than its box size, so it may stop on the
  // evaluation limit; the point must still be close.
  const ScalarMinimum m = minimize_scalar(quadratic, 0.0, 5.0, 0.5, with_algorithm("GN_DIRECT_L"));
  SCOPED_TRACE(m.report.BriefReport());
  EXPECT_TRUE(m.report.status == SolverStatus::Converged ||
              m.report.status == SolverStatus::MaxIterations);
  EXPECT_NEAR(m.x, 2.0, 1e-5);
}

TEST(ScalarMinimizer, MinimumAtLowerBound) {
  auto f = [](double x, double* dfdx) {
    if (dfdx) *dfdx = std::exp(x);
    return std::exp(x);
  };
  for (const char* algorithm : {"LN_BOBYQA", "LN_COBYLA", "LD_MMA"}) {
    SCOPED_TRACE(algorithm);
    const ScalarMinimum m = minimize_scalar(f, 1.0, 3.0, 2.5, with_algorithm(algorithm));
    SCOPED_TRACE(m.report.BriefReport());
    EXPECT_EQ(m.report.status, SolverStatus::Converged);
    EXPECT_NEAR(m.x, 1.0, 1e-8);
    EXPECT_NEAR(m.f, std::exp(1.0), 1e-7);
  }
}

TEST(ScalarMinimizer, MinimumAtUpperBoundStartingThere) {
  auto f = [](double x, double* dfdx) {
    if (dfdx) *dfdx = -1.0;
    return -x;
  };
  const ScalarMinimum m = minimize_scalar(f, 0.0, 5.0, 5.0);
  SCOPED_TRACE(m.report.BriefReport());
  EXPECT_EQ(m.report.status, SolverStatus::Converged);
  EXPECT_NEAR(m.x, 5.0, 1e-8);
}

TEST(ScalarMinimizer, DerivativeBasedAlgorithmUsesTheGradient) {
  // cosh(x - 1.3) + 0.1 x is stationary where sinh(x - 1.3) = -0.1.
  const double expected = 1.3 + std::asinh(-0.1);
  int gradient_requests = 0;
  auto f = [&](double x, double* dfdx) {
    if (dfdx) {
      ++gradient_requests;
      *dfdx = std::sinh(x - 1.3) + 0.1;
    }
    return std::cosh(x - 1.3) + 0.1 * x;
  };
  const ScalarMinimum m = minimize_scalar(f, -2.0, 4.0, 3.5, with_algorithm("LD_MMA"));
  SCOPED_TRACE(m.report.BriefReport());
  EXPECT_EQ(m.report.status, SolverStatus::Converged);
  EXPECT_NEAR(m.x, expected, 1e-7);
  EXPECT_GT(gradient_requests, 0);
  EXPECT_EQ(m.report.solver, "nlopt:LD_MMA");
}

TEST(ScalarMinimizer, DerivativeFreeAlgorithmPassesNullDerivative) {
  bool saw_derivative = false;
  auto f = [&](double x, double* dfdx) {
    saw_derivative = saw_derivative || dfdx != nullptr;
    return (x - 1.0) * (x - 1.0);
  };
  const ScalarMinimum m = minimize_scalar(f, -3.0, 3.0, 0.0);
  EXPECT_EQ(m.report.status, SolverStatus::Converged);
  EXPECT_FALSE(saw_derivative);
}

TEST(ScalarMinimizer, InvalidInputIsReportedNotThrown) {
  ScalarMinimum m;
  EXPECT_NO_THROW(m = minimize_scalar(quadratic, 5.0, 0.0, 1.0));
  EXPECT_EQ(m.report.status, SolverStatus::InvalidInput);
  EXPECT_NE(m.report.message.find("exceeds"), std::string::npos) << m.report.message;

  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(minimize_scalar(quadratic, 0.0, 5.0, nan).report.status, SolverStatus::InvalidInput);
  EXPECT_EQ(minimize_scalar(quadratic, -kInf, 5.0, 1.0).report.status, SolverStatus::InvalidInput);
  EXPECT_EQ(minimize_scalar(quadratic, 0.0, kInf, 1.0).report.status, SolverStatus::InvalidInput);

  const ScalarMinimum bad_name =
      minimize_scalar(quadratic, 0.0, 5.0, 1.0, with_algorithm("LN_NOPE"));
  EXPECT_EQ(bad_name.report.status, SolverStatus::InvalidInput);
  EXPECT_NE(bad_name.report.message.find("LN_NOPE"), std::string::npos);

  ScalarMinimizerOptions zero_evals;
  zero_evals.max_evaluations = 0;
  std::string why;
  EXPECT_FALSE(zero_evals.IsValid(&why));
  EXPECT_NE(why.find("max_evaluations"), std::string::npos);
  EXPECT_EQ(minimize_scalar(quadratic, 0.0, 5.0, 1.0, zero_evals).report.status,
            SolverStatus::InvalidInput);
  EXPECT_TRUE(ScalarMinimizerOptions{}.IsValid(&why));
}

TEST(ScalarMinimizer, DegenerateIntervalEvaluatesOnce) {
  const ScalarMinimum m = minimize_scalar(quadratic, 3.0, 3.0, 3.0);
  EXPECT_EQ(m.report.status, SolverStatus::Converged);
  EXPECT_EQ(m.x, 3.0);
  EXPECT_EQ(m.f, 1.0);
  EXPECT_EQ(m.report.iterations, 1);
}

TEST(ScalarMinimizer, StartOutsideBoundsIsClamped) {
  const ScalarMinimum m = minimize_scalar(quadratic, 0.0, 5.0, 7.0);
  EXPECT_EQ(m.report.status, SolverStatus::Converged);
  EXPECT_NEAR(m.x, 2.0, 1e-8);
}

TEST(ScalarMinimizer, ThrowingObjectiveGivesFailedWithMessage) {
  int calls = 0;
  auto f = [&](double x, double*) -> double {
    if (++calls == 4) throw std::runtime_error("exposure table exhausted");
    return (x - 2.0) * (x - 2.0);
  };
  for (const char* algorithm : {"LN_BOBYQA", "LN_COBYLA", "GN_DIRECT_L"}) {
    SCOPED_TRACE(algorithm);
    calls = 0;
    ScalarMinimum m;
    EXPECT_NO_THROW(m = minimize_scalar(f, 0.0, 5.0, 0.5, with_algorithm(algorithm)));
    SCOPED_TRACE(m.report.BriefReport());
    EXPECT_EQ(m.report.status, SolverStatus::Failed);
    EXPECT_NE(m.report.message.find("exposure table exhausted"), std::string::npos);
    EXPECT_EQ(m.report.iterations, 4);  // NLopt stopped right after the throw
    EXPECT_TRUE(std::isfinite(m.f));    // best of the three good evaluations
  }
}

TEST(ScalarMinimizer, EvaluationLimitMapsToMaxIterations) {
  ScalarMinimizerOptions o;
  o.max_evaluations = 5;
  auto f = [](double x, double*) { return std::cos(3.0 * x) + 0.01 * x * x; };
  const ScalarMinimum m = minimize_scalar(f, -10.0, 10.0, 9.0, o);
  SCOPED_TRACE(m.report.BriefReport());
  EXPECT_EQ(m.report.status, SolverStatus::MaxIterations);
  EXPECT_EQ(m.report.message, "NLOPT_MAXEVAL_REACHED");
  EXPECT_LE(m.report.iterations, 5);
}

// Dense-grid oracle: the grid minimum, then a golden-section polish in the neighbouring cells
// (valid because the functions used here are smooth and unimodal near their global minimum).
double grid_minimum(const std::function<double(double)>& f, double lo, double hi, int n,
                    double* x_best) {
  double best_x = lo, best_f = f(lo);
  for (int k = 1; k <= n; ++k) {
    const double x = lo + (hi - lo) * k / n;
    const double v = f(x);
    if (v < best_f) {
      best_f = v;
      best_x = x;
    }
  }
  const double cell = (hi - lo) / n;
  double a = std::max(lo, best_x - cell), b = std::min(hi, best_x + cell);
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 100; ++it) {
    const double c = b - r * (b - a), d = a + r * (b - a);
    if (f(c) < f(d)) b = d; else a = c;
  }
  const double polished = 0.5 * (a + b);
  if (f(polished) < best_f) {
    best_f = f(polished);
    best_x = polished;
  }
  *x_best = best_x;
  return best_f;
}

TEST(ScalarMinimizer, MultistartFindsGlobalMinimumOfMultimodalFunction) {
  auto value = [](double x) { return std::sin(3.0 * x) + 0.1 * (x - 1.0) * (x - 1.0); };
  auto f = [&](double x, double*) { return value(x); };
  double x_oracle = 0.0;
  const double f_oracle = grid_minimum(value, -4.0, 6.0, 200000, &x_oracle);

  const ScalarMinimum multi = minimize_scalar_multistart(f, -4.0, 6.0, 12);
  SCOPED_TRACE(multi.report.BriefReport());
  EXPECT_NEAR(multi.f, f_oracle, 1e-6);
  EXPECT_NEAR(multi.x, x_oracle, 1e-4);

  // The test bites: a single local solve from the wrong basin misses the global minimum.
  const ScalarMinimum single = minimize_scalar(f, -4.0, 6.0, 5.5);
  EXPECT_GT(single.f, f_oracle + 0.1) << single.report.BriefReport();
  EXPECT_GT(multi.report.iterations, single.report.iterations);
}

TEST(ScalarMinimizer, MultistartOnSumsOfMinimaOfSmoothPieces) {
  // The shape of the team TOT objective: sum over vehicles of a minimum over paths of
  // a + b theta + c / theta^2 (speed cost), on one interval between breakpoints.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> a_dist(0.0, 2.0), b_dist(0.01, 0.3), c_dist(50.0, 400.0);
  for (int trial = 0; trial < 10; ++trial) {
    std::vector<std::vector<std::array<double, 3>>> pieces(3);
    for (auto& vehicle : pieces) {
      for (int p = 0; p < 3; ++p) vehicle.push_back({a_dist(rng), b_dist(rng), c_dist(rng)});
    }
    auto value = [&](double theta) {
      double sum = 0.0;
      for (const auto& vehicle : pieces) {
        double best = kInf;
        for (const auto& q : vehicle) {
          best = std::min(best, q[0] + q[1] * theta + q[2] / (theta * theta));
        }
        sum += best;
      }
      return sum;
    };
    auto f = [&](double theta, double*) { return value(theta); };
    double x_oracle = 0.0;
    const double f_oracle = grid_minimum(value, 5.0, 60.0, 200000, &x_oracle);
    const ScalarMinimum m = minimize_scalar_multistart(f, 5.0, 60.0, 8);
    SCOPED_TRACE("trial " + std::to_string(trial) + ": " + m.report.BriefReport() +
                 ", oracle x = " + std::to_string(x_oracle));
    EXPECT_NEAR(m.f, f_oracle, 1e-6);
    EXPECT_GE(m.f, f_oracle - 1e-6);
  }
}

TEST(ScalarMinimizer, MultistartRejectsBadStartCountAndPropagatesFailure) {
  EXPECT_EQ(minimize_scalar_multistart(quadratic, 0.0, 5.0, 0).report.status,
            SolverStatus::InvalidInput);
  auto throws = [](double, double*) -> double { throw std::runtime_error("no exposure"); };
  const ScalarMinimum m = minimize_scalar_multistart(throws, 0.0, 5.0, 4);
  EXPECT_EQ(m.report.status, SolverStatus::Failed);
  EXPECT_NE(m.report.message.find("no exposure"), std::string::npos);
  const ScalarMinimum one = minimize_scalar_multistart(quadratic, 0.0, 5.0, 1);
  EXPECT_NEAR(one.x, 2.0, 1e-8);
}

// --- NLP problems ------------------------------------------------------------------------

// Hock-Schittkowski problem 71, the Ipopt tutorial problem, with switchable defects.
class Hs071 : public NlpProblem {
 public:
  bool exact_hessian = true;
  bool wrong_gradient = false;
  bool wrong_jacobian = false;
  bool missing_jacobian_entry = false;
  bool wrong_hessian = false;

  int num_variables() const override { return 4; }
  int num_constraints() const override { return 2; }
  void bounds(Eigen::VectorXd& x_lo, Eigen::VectorXd& x_hi, Eigen::VectorXd& g_lo,
              Eigen::VectorXd& g_hi) const override {
    x_lo.setConstant(4, 1.0);
    x_hi.setConstant(4, 5.0);
    g_lo = Eigen::Vector2d(25.0, 40.0);
    g_hi = Eigen::Vector2d(kInf, 40.0);
  }
  void initial_point(Eigen::VectorXd& x0) const override { x0 = Eigen::Vector4d(1, 5, 5, 1); }
  double objective(const Eigen::VectorXd& x) const override {
    return x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
  }
  void gradient(const Eigen::VectorXd& x, Eigen::VectorXd& g) const override {
    g.resize(4);
    g[0] = x[3] * (2 * x[0] + x[1] + x[2]);
    g[1] = x[0] * x[3];
    g[2] = x[0] * x[3] + 1;
    g[3] = x[0] * (x[0] + x[1] + x[2]);
    if (wrong_gradient) g[2] += 0.5;
  }
  void constraints(const Eigen::VectorXd& x, Eigen::VectorXd& g) const override {
    g.resize(2);
    g[0] = x[0] * x[1] * x[2] * x[3];
    g[1] = x.squaredNorm();
  }
  std::vector<std::pair<int, int>> jacobian_structure() const override {
    std::vector<std::pair<int, int>> s;
    for (int row = 0; row < 2; ++row) {
      for (int col = 0; col < 4; ++col) {
        if (missing_jacobian_entry && row == 1 && col == 3) continue;
        s.emplace_back(row, col);
      }
    }
    return s;
  }
  void jacobian_values(const Eigen::VectorXd& x, Eigen::VectorXd& v) const override {
    std::vector<double> all = {x[1] * x[2] * x[3], x[0] * x[2] * x[3], x[0] * x[1] * x[3],
                               x[0] * x[1] * x[2], 2 * x[0], 2 * x[1], 2 * x[2], 2 * x[3]};
    if (wrong_jacobian) all[5] *= 1.1;
    if (missing_jacobian_entry) all.pop_back();
    v = Eigen::Map<Eigen::VectorXd>(all.data(), static_cast<Eigen::Index>(all.size()));
  }
  bool has_hessian() const override { return exact_hessian; }
  std::vector<std::pair<int, int>> hessian_structure() const override {
    std::vector<std::pair<int, int>> s;
    for (int row = 0; row < 4; ++row) {
      for (int col = 0; col <= row; ++col) s.emplace_back(row, col);
    }
    return s;
  }
  void hessian_values(const Eigen::VectorXd& x, double sigma, const Eigen::VectorXd& l,
                      Eigen::VectorXd& v) const override {
    v.resize(10);
    // Order: (0,0) (1,0) (1,1) (2,0) (2,1) (2,2) (3,0) (3,1) (3,2) (3,3).
    v[0] = sigma * 2 * x[3] + l[1] * 2;
    v[1] = sigma * x[3] + l[0] * x[2] * x[3];
    v[2] = l[1] * 2;
    v[3] = sigma * x[3] + l[0] * x[1] * x[3];
    v[4] = l[0] * x[0] * x[3];
    v[5] = l[1] * 2;
    v[6] = sigma * (2 * x[0] + x[1] + x[2]) + l[0] * x[1] * x[2];
    v[7] = sigma * x[0] + l[0] * x[0] * x[2];
    v[8] = sigma * x[0] + l[0] * x[0] * x[1];
    v[9] = l[1] * 2;
    if (wrong_hessian) v[7] += 0.3;
  }
};

// min x^2 + y^2 s.t. x + y = 1: solution (1/2, 1/2), Ipopt multiplier -1.
class ClosestPointOnLine : public NlpProblem {
 public:
  bool exact_hessian = false;
  int num_variables() const override { return 2; }
  int num_constraints() const override { return 1; }
  void bounds(Eigen::VectorXd& x_lo, Eigen::VectorXd& x_hi, Eigen::VectorXd& g_lo,
              Eigen::VectorXd& g_hi) const override {
    x_lo.setConstant(2, -kInf);
    x_hi.setConstant(2, kInf);
    g_lo.setConstant(1, 1.0);
    g_hi.setConstant(1, 1.0);
  }
  void initial_point(Eigen::VectorXd& x0) const override { x0 = Eigen::Vector2d(3.0, -1.0); }
  double objective(const Eigen::VectorXd& x) const override { return x.squaredNorm(); }
  void gradient(const Eigen::VectorXd& x, Eigen::VectorXd& g) const override { g = 2.0 * x; }
  void constraints(const Eigen::VectorXd& x, Eigen::VectorXd& g) const override {
    g.setConstant(1, x[0] + x[1]);
  }
  std::vector<std::pair<int, int>> jacobian_structure() const override { return {{0, 0}, {0, 1}}; }
  void jacobian_values(const Eigen::VectorXd&, Eigen::VectorXd& v) const override {
    v.setConstant(2, 1.0);
  }
  bool has_hessian() const override { return exact_hessian; }
  std::vector<std::pair<int, int>> hessian_structure() const override { return {{0, 0}, {1, 1}}; }
  void hessian_values(const Eigen::VectorXd&, double sigma, const Eigen::VectorXd&,
                      Eigen::VectorXd& v) const override {
    v.setConstant(2, 2.0 * sigma);
  }
};

// x in [0, 1] with the constraint x >= 2: no feasible point.
class InfeasibleProblem : public NlpProblem {
 public:
  int num_variables() const override { return 1; }
  int num_constraints() const override { return 1; }
  void bounds(Eigen::VectorXd& x_lo, Eigen::VectorXd& x_hi, Eigen::VectorXd& g_lo,
              Eigen::VectorXd& g_hi) const override {
    x_lo.setConstant(1, 0.0);
    x_hi.setConstant(1, 1.0);
    g_lo.setConstant(1, 2.0);
    g_hi.setConstant(1, kInf);
  }
  void initial_point(Eigen::VectorXd& x0) const override { x0.setConstant(1, 0.5); }
  double objective(const Eigen::VectorXd& x) const override { return x[0] * x[0]; }
  void gradient(const Eigen::VectorXd& x, Eigen::VectorXd& g) const override {
    g.setConstant(1, 2.0 * x[0]);
  }
  void constraints(const Eigen::VectorXd& x, Eigen::VectorXd& g) const override {
    g.setConstant(1, x[0]);
  }
  std::vector<std::pair<int, int>> jacobian_structure() const override { return {{0, 0}}; }
  void jacobian_values(const Eigen::VectorXd&, Eigen::VectorXd& v) const override {
    v.setConstant(1, 1.0);
  }
};

// Dense KKT residual in Ipopt's convention: grad f + J^T lambda - z_L + z_U.
Eigen::VectorXd kkt_residual(const NlpProblem& p, const NlpSolution& s) {
  const int n = p.num_variables(), m = p.num_constraints();
  Eigen::VectorXd grad(n), values;
  p.gradient(s.x, grad);
  p.jacobian_values(s.x, values);
  const auto structure = p.jacobian_structure();
  Eigen::VectorXd r = grad - s.lower_bound_multipliers + s.upper_bound_multipliers;
  for (std::size_t k = 0; k < structure.size(); ++k) {
    r[structure[k].second] += values[static_cast<Eigen::Index>(k)] *
                              s.constraint_multipliers[structure[k].first];
  }
  EXPECT_EQ(s.constraint_multipliers.size(), m);
  return r;
}

const Eigen::Vector4d kHs071Solution(1.0, 4.74299963, 3.82114998, 1.37940829);
constexpr double kHs071Objective = 17.0140173;

class Hs071Hessian : public ::testing::TestWithParam<bool> {};

TEST_P(Hs071Hessian, ReachesKnownOptimum) {
  Hs071 problem;
  problem.exact_hessian = GetParam();
  const NlpSolution s = solve_with_ipopt(problem);
  SCOPED_TRACE(s.report.BriefReport());
  ASSERT_EQ(s.report.status, SolverStatus::Converged);
  EXPECT_EQ(s.report.message, "Solve_Succeeded");
  EXPECT_EQ(s.report.solver, "ipopt");
  EXPECT_NEAR(s.report.objective, kHs071Objective, 1e-6);
  EXPECT_NEAR(problem.objective(s.x), s.report.objective, 1e-12);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(s.x[i], kHs071Solution[i], 1e-6) << "x[" << i << "]";
  EXPECT_LT(s.report.constraint_violation, 1e-8);
  EXPECT_LT(max_constraint_violation(problem, s.x), 1e-8);
  EXPECT_GT(s.report.iterations, 0);
  // KKT with both constraints and the lower bound on x1 active.
  EXPECT_LT(kkt_residual(problem, s).lpNorm<Eigen::Infinity>(), 1e-6);
  EXPECT_LT(s.constraint_multipliers[0], 0.0);  // g1 >= 25 active: Ipopt's lambda is <= 0
  EXPECT_GT(s.lower_bound_multipliers[0], 0.0);
}

INSTANTIATE_TEST_SUITE_P(Ipopt, Hs071Hessian, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& info) {
                           return info.param ? std::string("ExactHessian")
                                             : std::string("LimitedMemory");
                         });

class LineHessian : public ::testing::TestWithParam<bool> {};

TEST_P(LineHessian, EqualityProblemMatchesClosedFormAndKkt) {
  ClosestPointOnLine problem;
  problem.exact_hessian = GetParam();
  const NlpSolution s = solve_with_ipopt(problem);
  SCOPED_TRACE(s.report.BriefReport());
  ASSERT_EQ(s.report.status, SolverStatus::Converged);
  EXPECT_NEAR(s.x[0], 0.5, 1e-8);
  EXPECT_NEAR(s.x[1], 0.5, 1e-8);
  EXPECT_NEAR(s.report.objective, 0.5, 1e-8);
  EXPECT_LT(s.report.constraint_violation, 1e-8);
  // grad f + lambda grad g = (1, 1) + lambda (1, 1) = 0.
  ASSERT_EQ(s.constraint_multipliers.size(), 1);
  EXPECT_NEAR(s.constraint_multipliers[0], -1.0, 1e-7);
  EXPECT_LT(kkt_residual(problem, s).lpNorm<Eigen::Infinity>(), 1e-7);
}

INSTANTIATE_TEST_SUITE_P(Ipopt, LineHessian, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& info) {
                           return info.param ? std::string("ExactHessian")
                                             : std::string("LimitedMemory");
                         });

// MUMPS 5.5 keeps global state: before the adapter serialised its solves, concurrent solves
// from a runner's worker threads crashed or returned wrong points. Every thread's every
// result must be the known optimum.
TEST(Ipopt, ConcurrentSolvesFromThreadsAreEachCorrect) {
  constexpr int kThreads = 4, kSolvesPerThread = 10;
  std::vector<std::vector<NlpSolution>> results(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([t, &results] {
      Hs071 problem;
      problem.exact_hessian = t % 2 == 0;  // both Hessian modes at once
      for (int k = 0; k < kSolvesPerThread; ++k) results[t].push_back(solve_with_ipopt(problem));
    });
  for (std::thread& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t) {
    ASSERT_EQ(results[t].size(), static_cast<size_t>(kSolvesPerThread));
    for (int k = 0; k < kSolvesPerThread; ++k) {
      const NlpSolution& s = results[t][k];
      SCOPED_TRACE(testing::Message() << "thread " << t << " solve " << k << ": "
                                      << s.report.BriefReport());
      ASSERT_EQ(s.report.status, SolverStatus::Converged);
      EXPECT_NEAR(s.report.objective, kHs071Objective, 1e-6);
      for (int i = 0; i < 4; ++i) EXPECT_NEAR(s.x[i], kHs071Solution[i], 1e-6);
    }
  }
}

TEST(Ipopt, InfeasibleProblemIsNeverConverged) {
  InfeasibleProblem problem;
  const NlpSolution s = solve_with_ipopt(problem);
  SCOPED_TRACE(s.report.BriefReport());
  EXPECT_NE(s.report.status, SolverStatus::Converged);
  EXPECT_EQ(s.report.status, SolverStatus::Infeasible);
  EXPECT_EQ(s.report.message, "Infeasible_Problem_Detected");
  EXPECT_GE(s.report.constraint_violation, 1.0 - 1e-6);  // x <= 1 is at least 1 short of 2
}

TEST(Ipopt, IterationLimitMapsToMaxIterations) {
  Hs071 problem;
  IpoptOptions options;
  options.max_iter = 2;
  const NlpSolution s = solve_with_ipopt(problem, options);
  SCOPED_TRACE(s.report.BriefReport());
  EXPECT_EQ(s.report.status, SolverStatus::MaxIterations);
  EXPECT_EQ(s.report.message, "Maximum_Iterations_Exceeded");
  EXPECT_EQ(s.report.iterations, 2);
  EXPECT_EQ(s.x.size(), 4);
}

class ThrowingLine : public ClosestPointOnLine {
 public:
  mutable int calls = 0;
  double objective(const Eigen::VectorXd& x) const override {
    if (++calls == 3) throw std::runtime_error("quadrature table missing");
    return ClosestPointOnLine::objective(x);
  }
};

TEST(Ipopt, ExceptionInCallbackGivesFailed) {
  ThrowingLine problem;
  NlpSolution s;
  EXPECT_NO_THROW(s = solve_with_ipopt(problem));
  SCOPED_TRACE(s.report.BriefReport());
  EXPECT_EQ(s.report.status, SolverStatus::Failed);
  EXPECT_NE(s.report.message.find("quadrature table missing"), std::string::npos);
  EXPECT_NE(s.report.message.find("objective"), std::string::npos);
  EXPECT_EQ(problem.calls, 3);  // stopped at once, no retries
}

class BadBounds : public ClosestPointOnLine {
 public:
  void bounds(Eigen::VectorXd& x_lo, Eigen::VectorXd& x_hi, Eigen::VectorXd& g_lo,
              Eigen::VectorXd& g_hi) const override {
    ClosestPointOnLine::bounds(x_lo, x_hi, g_lo, g_hi);
    x_lo[1] = 2.0;
    x_hi[1] = 1.0;
  }
};

class BadStructure : public ClosestPointOnLine {
 public:
  std::vector<std::pair<int, int>> jacobian_structure() const override { return {{0, 0}, {0, 2}}; }
};

class UpperTriangleHessian : public ClosestPointOnLine {
 public:
  UpperTriangleHessian() { exact_hessian = true; }
  std::vector<std::pair<int, int>> hessian_structure() const override { return {{0, 1}}; }
};

TEST(Ipopt, InvalidProblemsAndOptionsGiveInvalidInput) {
  NlpSolution s;
  EXPECT_NO_THROW(s = solve_with_ipopt(BadBounds()));
  EXPECT_EQ(s.report.status, SolverStatus::InvalidInput);
  EXPECT_NE(s.report.message.find("x[1]"), std::string::npos) << s.report.message;

  s = solve_with_ipopt(BadStructure());
  EXPECT_EQ(s.report.status, SolverStatus::InvalidInput);
  EXPECT_NE(s.report.message.find("jacobian_structure entry 1"), std::string::npos)
      << s.report.message;

  s = solve_with_ipopt(UpperTriangleHessian());
  EXPECT_EQ(s.report.status, SolverStatus::InvalidInput);
  EXPECT_NE(s.report.message.find("lower triangle"), std::string::npos) << s.report.message;

  IpoptOptions options;
  options.tol = 0.0;
  std::string why;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("tol"), std::string::npos);
  EXPECT_EQ(solve_with_ipopt(ClosestPointOnLine(), options).report.status,
            SolverStatus::InvalidInput);

  options = IpoptOptions{};
  options.linear_solver = "no_such_solver";
  s = solve_with_ipopt(ClosestPointOnLine(), options);
  EXPECT_EQ(s.report.status, SolverStatus::InvalidInput);
  EXPECT_NE(s.report.message.find("no_such_solver"), std::string::npos) << s.report.message;
}

TEST(NlpProblem, MaxConstraintViolationMeasuresBoundsAndConstraints) {
  Hs071 problem;
  // x = (1, 5, 5, 1): g1 = 25 (met), g2 = 52 (12 over the equality), bounds met.
  EXPECT_NEAR(max_constraint_violation(problem, Eigen::Vector4d(1, 5, 5, 1)), 12.0, 1e-12);
  // x1 = 0.5 violates its bound by 0.5; g1 = 12.5 is 12.5 short.
  EXPECT_NEAR(max_constraint_violation(problem, Eigen::Vector4d(0.5, 5, 5, 1)), 12.5, 1e-12);
  EXPECT_NEAR(max_constraint_violation(problem, kHs071Solution), 0.0, 1e-6);
  EXPECT_THROW(max_constraint_violation(problem, Eigen::Vector2d(1, 1)), std::invalid_argument);
  EXPECT_EQ(max_constraint_violation(problem, Eigen::Vector4d(NAN, 1, 1, 1)), kInf);
}

TEST(NlpProblem, CheckDerivativesPassesCorrectAndFlagsWrongDerivatives) {
  const Eigen::Vector4d x(1.3, 4.1, 3.7, 1.9);
  Hs071 good;
  const DerivativeCheck ok = check_derivatives(good, x);
  EXPECT_LT(ok.max_grad_rel_err, 1e-7);
  EXPECT_LT(ok.max_jac_rel_err, 1e-7);
  EXPECT_LT(ok.max_hess_rel_err, 1e-6);

  Hs071 bad_gradient;
  bad_gradient.wrong_gradient = true;
  const DerivativeCheck g = check_derivatives(bad_gradient, x);
  EXPECT_GT(g.max_grad_rel_err, 1e-2);
  EXPECT_LT(g.max_jac_rel_err, 1e-7);

  Hs071 bad_jacobian;
  bad_jacobian.wrong_jacobian = true;
  EXPECT_GT(check_derivatives(bad_jacobian, x).max_jac_rel_err, 1e-2);

  Hs071 missing;
  missing.missing_jacobian_entry = true;
  EXPECT_GT(check_derivatives(missing, x).max_jac_rel_err, 1e-2);

  Hs071 bad_hessian;
  bad_hessian.wrong_hessian = true;
  const DerivativeCheck h = check_derivatives(bad_hessian, x);
  EXPECT_GT(h.max_hess_rel_err, 1e-2);
  EXPECT_LT(h.max_grad_rel_err, 1e-7);

  Hs071 no_hessian;
  no_hessian.exact_hessian = false;
  EXPECT_EQ(check_derivatives(no_hessian, x).max_hess_rel_err, 0.0);
}

}  // namespace
}  // namespace cti
