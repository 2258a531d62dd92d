#pragma once
// Solves an NlpProblem with Ipopt (interior point, MUMPS). Ipopt's headers stay in the .cpp.
#include <Eigen/Core>

#include <functional>
#include <string>

#include "solvers/nlp_problem.hpp"
#include "solvers/solver_report.hpp"

namespace cti {

struct IpoptOptions {
  double tol = 1e-10;              // Ipopt "tol" (scaled NLP error); acceptable_tol = 1e3 * tol
  double constr_viol_tol = 1e-10;  // Ipopt "constr_viol_tol", absolute
  int max_iter = 500;
  int print_level = 0;  // 0: no console output at all; 1..12 as Ipopt's print_level
  std::string linear_solver = "mumps";
  // Polled once per iteration; true stops the solve (User_Requested_Stop, so Failed): how a
  // Ctrl-C or a deadline reaches into a long solve. Empty: never stops early.
  std::function<bool()> stop;

  bool IsValid(std::string* why) const;
};

struct NlpSolution {
  Eigen::VectorXd x;  // Ipopt's final iterate; the initial point if Ipopt never produced one
  // Ipopt's sign convention: at a KKT point
  //   grad f(x) + J(x)^T constraint_multipliers - lower_bound_multipliers
  //             + upper_bound_multipliers = 0,
  // with bound multipliers >= 0 (empty if Ipopt never produced a final iterate).
  Eigen::VectorXd constraint_multipliers;
  Eigen::VectorXd lower_bound_multipliers;
  Eigen::VectorXd upper_bound_multipliers;
  SolverReport report;
};

// One IpoptApplication per call. report.message is Ipopt's return status name
// ("Solve_Succeeded", "Infeasible_Problem_Detected", ...); report.constraint_violation is
// recomputed with max_constraint_violation at the returned x. Status mapping:
//   Solve_Succeeded -> Converged;
//   Solved_To_Acceptable_Level -> Converged if that violation <= 10 * constr_viol_tol,
//     else NumericalFailure;
//   Infeasible_Problem_Detected -> Infeasible;
//   Maximum_Iterations_Exceeded, Maximum_CpuTime_Exceeded -> MaxIterations;
//   Not_Enough_Degrees_Of_Freedom, Invalid_Problem_Definition, Invalid_Option -> InvalidInput;
//   Search_Direction_Becomes_Too_Small, Diverging_Iterates, Restoration_Failed,
//     Error_In_Step_Computation, Invalid_Number_Detected -> NumericalFailure;
//   anything else (Feasible_Point_Found, User_Requested_Stop, exceptions) -> Failed.
// Never throws: inconsistent problem sizes, bad bounds or structure, and invalid options give
// InvalidInput; an exception thrown by a problem callback stops Ipopt and gives Failed with
// the exception's message appended. Safe to call from several threads: solves are serialised
// by a process-wide lock (MUMPS is not thread-safe); report.time_ms excludes the wait.
NlpSolution solve_with_ipopt(const NlpProblem& problem, const IpoptOptions& options = {});

}  // namespace cti
