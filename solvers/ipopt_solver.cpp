#include "solvers/ipopt_solver.hpp"

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpTNLP.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>

namespace cti {

// --- NlpProblem utilities (declared in nlp_problem.hpp; they need no solver headers, but
// solvers/ has no nlp_problem.cpp in its source list) ---------------------------------------

namespace {

double bound_violation(double value, double lo, double hi) {
  if (std::isnan(value)) return std::numeric_limits<double>::infinity();
  return std::max({0.0, lo - value, value - hi});
}

void check_size(const Eigen::VectorXd& v, int expected, const char* what) {
  if (v.size() != expected) {
    throw std::invalid_argument(std::string(what) + " has size " + std::to_string(v.size()) +
                                ", expected " + std::to_string(expected));
  }
}

// Dense Jacobian from the sparse values (repeated entries summed, as Ipopt does).
Eigen::MatrixXd dense_jacobian(const NlpProblem& problem, const Eigen::VectorXd& x,
                               const std::vector<std::pair<int, int>>& structure) {
  const int n = problem.num_variables(), m = problem.num_constraints();
  Eigen::VectorXd values(static_cast<Eigen::Index>(structure.size()));
  problem.jacobian_values(x, values);
  check_size(values, static_cast<int>(structure.size()), "jacobian_values");
  Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(m, n);
  for (std::size_t k = 0; k < structure.size(); ++k) {
    const auto [row, col] = structure[k];
    if (row < 0 || row >= m || col < 0 || col >= n) {
      throw std::invalid_argument("jacobian_structure entry " + std::to_string(k) + " = (" +
                                  std::to_string(row) + ", " + std::to_string(col) +
                                  ") is outside the " + std::to_string(m) + " x " +
                                  std::to_string(n) + " Jacobian");
    }
    jac(row, col) += values(static_cast<Eigen::Index>(k));
  }
  return jac;
}

// Gradient of L = f + sum_j lambda_j g_j.
Eigen::VectorXd lagrangian_gradient(const NlpProblem& problem, const Eigen::VectorXd& x,
                                    const Eigen::VectorXd& lambda,
                                    const std::vector<std::pair<int, int>>& jac_structure) {
  Eigen::VectorXd grad(problem.num_variables());
  problem.gradient(x, grad);
  check_size(grad, problem.num_variables(), "gradient");
  return grad + dense_jacobian(problem, x, jac_structure).transpose() * lambda;
}

double relative_error(double analytic, double numeric) {
  return std::abs(analytic - numeric) / std::max(1.0, std::abs(numeric));
}

}  // namespace

double max_constraint_violation(const NlpProblem& problem, const Eigen::VectorXd& x) {
  const int n = problem.num_variables(), m = problem.num_constraints();
  check_size(x, n, "max_constraint_violation: x");
  Eigen::VectorXd x_lo(n), x_hi(n), g_lo(m), g_hi(m), g(m);
  problem.bounds(x_lo, x_hi, g_lo, g_hi);
  check_size(x_lo, n, "bounds: x_lo");
  check_size(x_hi, n, "bounds: x_hi");
  check_size(g_lo, m, "bounds: g_lo");
  check_size(g_hi, m, "bounds: g_hi");
  double violation = 0.0;
  for (int i = 0; i < n; ++i) {
    violation = std::max(violation, bound_violation(x(i), x_lo(i), x_hi(i)));
  }
  if (m > 0) {
    problem.constraints(x, g);
    check_size(g, m, "constraints");
    for (int j = 0; j < m; ++j) {
      violation = std::max(violation, bound_violation(g(j), g_lo(j), g_hi(j)));
    }
  }
  return violation;
}

DerivativeCheck check_derivatives(const NlpProblem& problem, const Eigen::VectorXd& x,
                                  double h) {
  if (!(h > 0.0) || !std::isfinite(h)) {
    throw std::invalid_argument("check_derivatives: h = " + std::to_string(h) + " must be > 0");
  }
  const int n = problem.num_variables(), m = problem.num_constraints();
  check_size(x, n, "check_derivatives: x");
  const auto jac_structure = problem.jacobian_structure();

  DerivativeCheck result;
  Eigen::VectorXd grad(n);
  problem.gradient(x, grad);
  check_size(grad, n, "gradient");
  const Eigen::MatrixXd jac = dense_jacobian(problem, x, jac_structure);

  const bool hessian = problem.has_hessian();
  const Eigen::VectorXd lambda = Eigen::VectorXd::Ones(m);
  Eigen::MatrixXd hess_numeric(n, n);

  Eigen::VectorXd g_plus(m), g_minus(m);
  for (int i = 0; i < n; ++i) {
    const double step = h * std::max(1.0, std::abs(x(i)));
    Eigen::VectorXd xp = x, xm = x;
    xp(i) += step;
    xm(i) -= step;
    const double df = (problem.objective(xp) - problem.objective(xm)) / (xp(i) - xm(i));
    result.max_grad_rel_err = std::max(result.max_grad_rel_err, relative_error(grad(i), df));
    if (m > 0) {
      problem.constraints(xp, g_plus);
      problem.constraints(xm, g_minus);
      check_size(g_plus, m, "constraints");
      check_size(g_minus, m, "constraints");
      const Eigen::VectorXd dg = (g_plus - g_minus) / (xp(i) - xm(i));
      for (int j = 0; j < m; ++j) {
        result.max_jac_rel_err = std::max(result.max_jac_rel_err, relative_error(jac(j, i), dg(j)));
      }
    }
    if (hessian) {
      hess_numeric.col(i) = (lagrangian_gradient(problem, xp, lambda, jac_structure) -
                             lagrangian_gradient(problem, xm, lambda, jac_structure)) /
                            (xp(i) - xm(i));
    }
  }

  if (hessian) {
    const auto structure = problem.hessian_structure();
    Eigen::VectorXd values(static_cast<Eigen::Index>(structure.size()));
    problem.hessian_values(x, 1.0, lambda, values);
    check_size(values, static_cast<int>(structure.size()), "hessian_values");
    Eigen::MatrixXd hess = Eigen::MatrixXd::Zero(n, n);
    for (std::size_t k = 0; k < structure.size(); ++k) {
      const auto [row, col] = structure[k];
      if (row < 0 || row >= n || col < 0 || col > row) {
        throw std::invalid_argument("hessian_structure entry " + std::to_string(k) + " = (" +
                                    std::to_string(row) + ", " + std::to_string(col) +
                                    ") is not in the lower triangle of the " +
                                    std::to_string(n) + " x " + std::to_string(n) + " Hessian");
      }
      const double v = values(static_cast<Eigen::Index>(k));
      hess(row, col) += v;
      if (row != col) hess(col, row) += v;
    }
    for (int c = 0; c < n; ++c) {
      for (int r = 0; r < n; ++r) {
        result.max_hess_rel_err =
            std::max(result.max_hess_rel_err, relative_error(hess(r, c), hess_numeric(r, c)));
      }
    }
  }
  return result;
}

// --- Ipopt adapter --------------------------------------------------------------------------

bool IpoptOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& message) {
    if (why) *why = message;
    return false;
  };
  if (!(tol > 0.0) || !std::isfinite(tol)) {
    return fail("IpoptOptions.tol = " + std::to_string(tol) + " must be finite and > 0");
  }
  if (!(constr_viol_tol > 0.0) || !std::isfinite(constr_viol_tol)) {
    return fail("IpoptOptions.constr_viol_tol = " + std::to_string(constr_viol_tol) +
                " must be finite and > 0");
  }
  if (max_iter < 0) {
    return fail("IpoptOptions.max_iter = " + std::to_string(max_iter) + " must be >= 0");
  }
  if (print_level < 0 || print_level > 12) {
    return fail("IpoptOptions.print_level = " + std::to_string(print_level) +
                " must be in [0, 12]");
  }
  if (linear_solver.empty()) return fail("IpoptOptions.linear_solver is empty");
  return true;
}

namespace {

using Clock = std::chrono::steady_clock;
using Ipopt::Index;
using Ipopt::Number;

// Ipopt reads bounds beyond +-1e19 (nlp_*_bound_inf) as absent.
constexpr double kIpoptInfinity = 2e19;

double to_ipopt_bound(double b) {
  if (b == std::numeric_limits<double>::infinity()) return kIpoptInfinity;
  if (b == -std::numeric_limits<double>::infinity()) return -kIpoptInfinity;
  return b;
}

// Everything about the problem that is checked once before Ipopt sees it.
struct ProblemData {
  int n = 0, m = 0;
  Eigen::VectorXd x_lo, x_hi, g_lo, g_hi, x0;
  std::vector<std::pair<int, int>> jac_structure, hess_structure;
  bool hessian = false;
};

// Throws std::invalid_argument naming what is inconsistent.
ProblemData read_problem(const NlpProblem& problem) {
  ProblemData d;
  d.n = problem.num_variables();
  d.m = problem.num_constraints();
  if (d.n < 1) {
    throw std::invalid_argument("num_variables() = " + std::to_string(d.n) + " must be >= 1");
  }
  if (d.m < 0) {
    throw std::invalid_argument("num_constraints() = " + std::to_string(d.m) + " must be >= 0");
  }
  d.x_lo.resize(d.n);
  d.x_hi.resize(d.n);
  d.g_lo.resize(d.m);
  d.g_hi.resize(d.m);
  d.x0.resize(d.n);
  problem.bounds(d.x_lo, d.x_hi, d.g_lo, d.g_hi);
  check_size(d.x_lo, d.n, "bounds: x_lo");
  check_size(d.x_hi, d.n, "bounds: x_hi");
  check_size(d.g_lo, d.m, "bounds: g_lo");
  check_size(d.g_hi, d.m, "bounds: g_hi");
  auto check_range = [](const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, const char* name) {
    for (Eigen::Index i = 0; i < lo.size(); ++i) {
      if (std::isnan(lo(i)) || std::isnan(hi(i)) || lo(i) > hi(i) ||
          lo(i) == std::numeric_limits<double>::infinity() ||
          hi(i) == -std::numeric_limits<double>::infinity()) {
        throw std::invalid_argument(std::string("bounds on ") + name + "[" + std::to_string(i) +
                                    "] = [" + std::to_string(lo(i)) + ", " +
                                    std::to_string(hi(i)) + "] are empty or NaN");
      }
    }
  };
  check_range(d.x_lo, d.x_hi, "x");
  check_range(d.g_lo, d.g_hi, "g");
  problem.initial_point(d.x0);
  check_size(d.x0, d.n, "initial_point");
  if (!d.x0.allFinite()) throw std::invalid_argument("initial_point has a non-finite entry");

  d.jac_structure = problem.jacobian_structure();
  for (std::size_t k = 0; k < d.jac_structure.size(); ++k) {
    const auto [row, col] = d.jac_structure[k];
    if (row < 0 || row >= d.m || col < 0 || col >= d.n) {
      throw std::invalid_argument("jacobian_structure entry " + std::to_string(k) + " = (" +
                                  std::to_string(row) + ", " + std::to_string(col) +
                                  ") is outside the " + std::to_string(d.m) + " x " +
                                  std::to_string(d.n) + " Jacobian");
    }
  }
  d.hessian = problem.has_hessian();
  if (d.hessian) {
    d.hess_structure = problem.hessian_structure();
    for (std::size_t k = 0; k < d.hess_structure.size(); ++k) {
      const auto [row, col] = d.hess_structure[k];
      if (row < 0 || row >= d.n || col < 0 || col > row) {
        throw std::invalid_argument("hessian_structure entry " + std::to_string(k) + " = (" +
                                    std::to_string(row) + ", " + std::to_string(col) +
                                    ") is not in the lower triangle of the " +
                                    std::to_string(d.n) + " x " + std::to_string(d.n) +
                                    " Hessian");
      }
    }
  }
  return d;
}

class TnlpAdapter : public Ipopt::TNLP {
 public:
  TnlpAdapter(const NlpProblem& problem, ProblemData data, std::function<bool()> stop)
      : problem_(problem), d_(std::move(data)), x_(d_.n), lambda_(d_.m), out_(d_.n), stop_(std::move(stop)) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = d_.n;
    m = d_.m;
    nnz_jac_g = static_cast<Index>(d_.jac_structure.size());
    nnz_h_lag = static_cast<Index>(d_.hess_structure.size());
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = to_ipopt_bound(d_.x_lo(i));
      x_u[i] = to_ipopt_bound(d_.x_hi(i));
    }
    for (Index j = 0; j < m; ++j) {
      g_l[j] = to_ipopt_bound(d_.g_lo(j));
      g_u[j] = to_ipopt_bound(d_.g_hi(j));
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* /*z_L*/,
                          Number* /*z_U*/, Index /*m*/, bool init_lambda,
                          Number* /*lambda*/) override {
    if (init_z || init_lambda) return false;  // no warm start is offered
    if (init_x) std::copy(d_.x0.data(), d_.x0.data() + n, x);
    return true;
  }

  bool eval_f(Index n, const Number* x, bool /*new_x*/, Number& obj_value) override {
    return guarded("objective", [&] {
      set_x(n, x);
      obj_value = problem_.objective(x_);
    });
  }

  bool eval_grad_f(Index n, const Number* x, bool /*new_x*/, Number* grad_f) override {
    return guarded("gradient", [&] {
      set_x(n, x);
      out_.resize(n);
      problem_.gradient(x_, out_);
      check_size(out_, n, "gradient");
      std::copy(out_.data(), out_.data() + n, grad_f);
    });
  }

  bool eval_g(Index n, const Number* x, bool /*new_x*/, Index m, Number* g) override {
    return guarded("constraints", [&] {
      set_x(n, x);
      out_.resize(m);
      problem_.constraints(x_, out_);
      check_size(out_, m, "constraints");
      std::copy(out_.data(), out_.data() + m, g);
    });
  }

  bool eval_jac_g(Index n, const Number* x, bool /*new_x*/, Index /*m*/, Index nele_jac,
                  Index* iRow, Index* jCol, Number* values) override {
    if (values == nullptr) {
      for (Index k = 0; k < nele_jac; ++k) {
        iRow[k] = d_.jac_structure[static_cast<std::size_t>(k)].first;
        jCol[k] = d_.jac_structure[static_cast<std::size_t>(k)].second;
      }
      return true;
    }
    return guarded("jacobian_values", [&] {
      set_x(n, x);
      out_.resize(nele_jac);
      problem_.jacobian_values(x_, out_);
      check_size(out_, nele_jac, "jacobian_values");
      std::copy(out_.data(), out_.data() + nele_jac, values);
    });
  }

  bool eval_h(Index n, const Number* x, bool /*new_x*/, Number obj_factor, Index m,
              const Number* lambda, bool /*new_lambda*/, Index nele_hess, Index* iRow,
              Index* jCol, Number* values) override {
    if (!d_.hessian) return false;
    if (values == nullptr) {
      for (Index k = 0; k < nele_hess; ++k) {
        iRow[k] = d_.hess_structure[static_cast<std::size_t>(k)].first;
        jCol[k] = d_.hess_structure[static_cast<std::size_t>(k)].second;
      }
      return true;
    }
    return guarded("hessian_values", [&] {
      set_x(n, x);
      lambda_ = Eigen::Map<const Eigen::VectorXd>(lambda, m);
      out_.resize(nele_hess);
      problem_.hessian_values(x_, obj_factor, lambda_, out_);
      check_size(out_, nele_hess, "hessian_values");
      std::copy(out_.data(), out_.data() + nele_hess, values);
    });
  }

  void finalize_solution(Ipopt::SolverReturn /*status*/, Index n, const Number* x,
                         const Number* z_L, const Number* z_U, Index m, const Number* /*g*/,
                         const Number* lambda, Number /*obj_value*/, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    finalized_ = true;
    final_x_ = Eigen::Map<const Eigen::VectorXd>(x, n);
    final_z_lower_ = Eigen::Map<const Eigen::VectorXd>(z_L, n);
    final_z_upper_ = Eigen::Map<const Eigen::VectorXd>(z_U, n);
    final_lambda_ = Eigen::Map<const Eigen::VectorXd>(lambda, m);
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number, Number, Number, Number,
                             Number, Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    iterations_ = iter;
    if (stop_ && stop_()) return false;  // the caller's stop (User_Requested_Stop)
    return !threw_;  // a failed evaluation is not a line-search retry: stop
  }

  bool finalized() const { return finalized_; }
  bool threw() const { return threw_; }
  const std::string& exception_message() const { return exception_message_; }
  int iterations() const { return iterations_; }
  const Eigen::VectorXd& final_x() const { return final_x_; }
  const Eigen::VectorXd& final_lambda() const { return final_lambda_; }
  const Eigen::VectorXd& final_z_lower() const { return final_z_lower_; }
  const Eigen::VectorXd& final_z_upper() const { return final_z_upper_; }

 private:
  void set_x(Index n, const Number* x) { x_ = Eigen::Map<const Eigen::VectorXd>(x, n); }

  // Exceptions must not unwind through Ipopt; the first one is kept and ends the solve.
  template <class Body>
  bool guarded(const char* where, Body&& body) {
    if (threw_) return false;
    try {
      body();
      return true;
    } catch (const std::exception& e) {
      exception_message_ = std::string(where) + " threw: " + e.what();
    } catch (...) {
      exception_message_ = std::string(where) + " threw an unknown exception";
    }
    threw_ = true;
    return false;
  }

  const NlpProblem& problem_;
  ProblemData d_;
  Eigen::VectorXd x_, lambda_, out_;
  std::function<bool()> stop_;

  bool finalized_ = false;
  bool threw_ = false;
  std::string exception_message_;
  int iterations_ = 0;
  Eigen::VectorXd final_x_, final_lambda_, final_z_lower_, final_z_upper_;
};

const char* status_name(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "Unknown_Ipopt_Status";
}

SolverStatus status_of(Ipopt::ApplicationReturnStatus s, double violation,
                       const IpoptOptions& options) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return SolverStatus::Converged;
    case Ipopt::Solved_To_Acceptable_Level:
      return violation <= 10.0 * options.constr_viol_tol ? SolverStatus::Converged
                                                         : SolverStatus::NumericalFailure;
    case Ipopt::Infeasible_Problem_Detected:
      return SolverStatus::Infeasible;
    case Ipopt::Maximum_Iterations_Exceeded:
    case Ipopt::Maximum_CpuTime_Exceeded:
      return SolverStatus::MaxIterations;
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
    case Ipopt::Invalid_Problem_Definition:
    case Ipopt::Invalid_Option:
      return SolverStatus::InvalidInput;
    case Ipopt::Search_Direction_Becomes_Too_Small:
    case Ipopt::Diverging_Iterates:
    case Ipopt::Restoration_Failed:
    case Ipopt::Error_In_Step_Computation:
    case Ipopt::Invalid_Number_Detected:
      return SolverStatus::NumericalFailure;
    default:
      return SolverStatus::Failed;
  }
}

// Ipopt's linear solver (MUMPS 5.5, Debian's sequential build) keeps global state: two solves
// at once crash or corrupt each other, so every solve of the process takes this lock.
std::mutex& ipopt_mutex() {
  static std::mutex m;
  return m;
}
}  // namespace

NlpSolution solve_with_ipopt(const NlpProblem& problem, const IpoptOptions& options) {
  auto start = Clock::now();
  auto elapsed_ms = [&start] {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  };
  NlpSolution solution;
  solution.report.solver = "ipopt";
  auto give_up = [&](SolverStatus status, const std::string& message) {
    solution.report.status = status;
    solution.report.message = message;
    solution.report.objective = std::numeric_limits<double>::quiet_NaN();
    solution.report.constraint_violation = std::numeric_limits<double>::quiet_NaN();
    solution.report.time_ms = elapsed_ms();
    return solution;
  };

  std::string why;
  if (!options.IsValid(&why)) return give_up(SolverStatus::InvalidInput, why);

  ProblemData data;
  try {
    data = read_problem(problem);
  } catch (const std::invalid_argument& e) {
    return give_up(SolverStatus::InvalidInput, std::string("NlpProblem rejected: ") + e.what());
  } catch (const std::exception& e) {
    return give_up(SolverStatus::Failed, std::string("NlpProblem threw: ") + e.what());
  }
  solution.x = data.x0;
  const bool hessian = data.hessian;

  // Held until the application is destroyed (it is declared after the lock); the time reported
  // is the solve's, not the wait's.
  const std::lock_guard<std::mutex> one_solve_at_a_time(ipopt_mutex());
  start = Clock::now();
  // Without a console journal Ipopt prints nothing at all (not even errors).
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app =
      new Ipopt::IpoptApplication(/*create_console_out=*/options.print_level > 0);
  bool options_ok = true;
  std::string rejected;
  auto set_int = [&](const char* name, int value) {
    if (!app->Options()->SetIntegerValue(name, value)) {
      options_ok = false;
      rejected += std::string(" ") + name + " = " + std::to_string(value);
    }
  };
  auto set_num = [&](const char* name, double value) {
    if (!app->Options()->SetNumericValue(name, value)) {
      options_ok = false;
      rejected += std::string(" ") + name + " = " + std::to_string(value);
    }
  };
  auto set_str = [&](const char* name, const std::string& value) {
    if (!app->Options()->SetStringValue(name, value)) {
      options_ok = false;
      rejected += std::string(" ") + name + " = " + value;
    }
  };
  set_int("print_level", options.print_level);
  set_str("sb", "yes");
  set_num("tol", options.tol);
  set_num("constr_viol_tol", options.constr_viol_tol);
  set_num("acceptable_tol", 1e3 * options.tol);
  set_num("acceptable_constr_viol_tol", 10.0 * options.constr_viol_tol);
  // Ipopt relaxes every bound by bound_relax_factor * max(1, |bound|) (1e-8 by default), which
  // would leave active inequality constraints violated by far more than constr_viol_tol.
  set_num("bound_relax_factor", std::min(1e-8, 0.1 * options.constr_viol_tol));
  set_int("max_iter", options.max_iter);
  set_str("mu_strategy", "adaptive");
  set_str("linear_solver", options.linear_solver);
  set_str("hessian_approximation", hessian ? "exact" : "limited-memory");
  if (!options_ok) {
    return give_up(SolverStatus::InvalidInput, "Ipopt rejected option(s):" + rejected);
  }

  TnlpAdapter* adapter = new TnlpAdapter(problem, std::move(data), options.stop);
  Ipopt::SmartPtr<Ipopt::TNLP> tnlp = adapter;  // owns adapter

  Ipopt::ApplicationReturnStatus status;
  try {
    // "" skips reading an ipopt.opt file from the working directory.
    status = app->Initialize("");
    if (status == Ipopt::Solve_Succeeded) status = app->OptimizeTNLP(tnlp);
  } catch (const std::exception& e) {
    return give_up(SolverStatus::Failed, std::string("Ipopt threw: ") + e.what());
  } catch (...) {
    return give_up(SolverStatus::Failed, "Ipopt threw an unknown exception");
  }

  solution.report.iterations = adapter->iterations();
  solution.report.message = status_name(status);
  if (adapter->finalized()) {
    solution.x = adapter->final_x();
    solution.constraint_multipliers = adapter->final_lambda();
    solution.lower_bound_multipliers = adapter->final_z_lower();
    solution.upper_bound_multipliers = adapter->final_z_upper();
  }
  // Recomputed rather than Ipopt's value: honor_original_bounds may have moved x into the
  // bounds after Ipopt evaluated f, and the report should describe the x returned.
  solution.report.objective = std::numeric_limits<double>::quiet_NaN();

  if (adapter->threw()) {
    solution.report.status = SolverStatus::Failed;
    solution.report.message += ": " + adapter->exception_message();
    solution.report.constraint_violation = std::numeric_limits<double>::quiet_NaN();
    solution.report.time_ms = elapsed_ms();
    return solution;
  }
  try {
    solution.report.constraint_violation = max_constraint_violation(problem, solution.x);
    solution.report.objective = problem.objective(solution.x);
  } catch (const std::exception& e) {
    solution.report.status = SolverStatus::Failed;
    solution.report.message += std::string(": NlpProblem threw after the solve: ") + e.what();
    solution.report.time_ms = elapsed_ms();
    return solution;
  }
  solution.report.status = status_of(status, solution.report.constraint_violation, options);
  solution.report.time_ms = elapsed_ms();
  return solution;
}

}  // namespace cti
