#include "solvers/scalar_minimizer.hpp"

#include <nlopt.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>

namespace cti {
namespace {

using Clock = std::chrono::steady_clock;

double elapsed_ms(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// nlopt_algorithm_from_string returns -1 (not an enumerator) for an unknown name.
bool known_algorithm(const std::string& name, nlopt_algorithm* algorithm) {
  const int code = static_cast<int>(nlopt_algorithm_from_string(name.c_str()));
  if (code < 0 || code >= static_cast<int>(NLOPT_NUM_ALGORITHMS)) return false;
  *algorithm = static_cast<nlopt_algorithm>(code);
  return true;
}

std::string result_name(nlopt_result result) {
  const char* name = nlopt_result_to_string(result);
  return std::string("NLOPT_") + (name ? name : "UNKNOWN_RESULT");
}

SolverStatus status_of(nlopt_result result) {
  switch (result) {
    case NLOPT_SUCCESS:
    case NLOPT_STOPVAL_REACHED:
    case NLOPT_FTOL_REACHED:
    case NLOPT_XTOL_REACHED:
      return SolverStatus::Converged;
    case NLOPT_MAXEVAL_REACHED:
    case NLOPT_MAXTIME_REACHED:
      return SolverStatus::MaxIterations;
    case NLOPT_ROUNDOFF_LIMITED:
      return SolverStatus::NumericalFailure;
    case NLOPT_INVALID_ARGS:
      return SolverStatus::InvalidInput;
    default:  // NLOPT_FAILURE, NLOPT_OUT_OF_MEMORY, NLOPT_FORCED_STOP
      return SolverStatus::Failed;
  }
}

// What the C callback needs; it must never let an exception unwind through NLopt's C frames.
struct CallbackState {
  const ScalarObjective* f = nullptr;
  nlopt_opt opt = nullptr;
  int evaluations = 0;
  double best_x = 0.0;
  double best_f = std::numeric_limits<double>::infinity();
  bool threw = false;
  std::string exception_message;
};

double nlopt_objective(unsigned /*n*/, const double* x, double* gradient, void* data) {
  auto* state = static_cast<CallbackState*>(data);
  try {
    ++state->evaluations;
    const double value = (*state->f)(x[0], gradient);
    if (std::isfinite(value) && value < state->best_f) {
      state->best_f = value;
      state->best_x = x[0];
    }
    return value;
  } catch (const std::exception& e) {
    state->exception_message = e.what();
  } catch (...) {
    state->exception_message = "unknown exception";
  }
  state->threw = true;
  nlopt_force_stop(state->opt);
  if (gradient) gradient[0] = 0.0;
  return std::numeric_limits<double>::quiet_NaN();
}

struct OptDeleter {
  void operator()(nlopt_opt opt) const { nlopt_destroy(opt); }
};

ScalarMinimum invalid_input(const std::string& solver, const std::string& why) {
  ScalarMinimum m;
  m.x = std::numeric_limits<double>::quiet_NaN();
  m.f = std::numeric_limits<double>::quiet_NaN();
  m.report.solver = solver;
  m.report.status = SolverStatus::InvalidInput;
  m.report.message = why;
  return m;
}

// Lower f wins; within a relative 1e-12 (the same minimum reached from two starts) a
// Converged run beats one that stopped on round-off or the evaluation limit. Otherwise ties
// keep the earlier start.
bool better_minimum(const ScalarMinimum& candidate, const ScalarMinimum& incumbent) {
  if (!std::isfinite(candidate.f)) return false;
  if (!std::isfinite(incumbent.f)) return true;
  const double tie = 1e-12 * std::max(1.0, std::abs(incumbent.f));
  if (std::abs(candidate.f - incumbent.f) <= tie) {
    return candidate.report.ok() && !incumbent.report.ok();
  }
  return candidate.f < incumbent.f;
}

}  // namespace

bool ScalarMinimizerOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& message) {
    if (why) *why = message;
    return false;
  };
  nlopt_algorithm unused;
  if (!known_algorithm(algorithm, &unused)) {
    return fail("ScalarMinimizerOptions.algorithm '" + algorithm +
                "' is not an NLopt algorithm name (e.g. LN_BOBYQA)");
  }
  if (!(xtol_rel >= 0.0) || !std::isfinite(xtol_rel)) {
    return fail("ScalarMinimizerOptions.xtol_rel = " + std::to_string(xtol_rel) +
                " must be finite and >= 0");
  }
  if (!(ftol_rel >= 0.0) || !std::isfinite(ftol_rel)) {
    return fail("ScalarMinimizerOptions.ftol_rel = " + std::to_string(ftol_rel) +
                " must be finite and >= 0");
  }
  if (max_evaluations < 1) {
    return fail("ScalarMinimizerOptions.max_evaluations = " + std::to_string(max_evaluations) +
                " must be >= 1");
  }
  return true;
}

ScalarMinimum minimize_scalar(const ScalarObjective& f, double lo, double hi, double x0,
                              const ScalarMinimizerOptions& options) {
  const auto start = Clock::now();
  const std::string solver = "nlopt:" + options.algorithm;
  std::string why;
  if (!options.IsValid(&why)) return invalid_input(solver, why);
  if (!f) return invalid_input(solver, "minimize_scalar: the objective is empty");
  if (!std::isfinite(lo) || !std::isfinite(hi) || !std::isfinite(x0)) {
    return invalid_input(solver, "minimize_scalar: lo = " + std::to_string(lo) + ", hi = " +
                                     std::to_string(hi) + ", x0 = " + std::to_string(x0) +
                                     " must all be finite");
  }
  if (lo > hi) {
    return invalid_input(solver, "minimize_scalar: lo = " + std::to_string(lo) +
                                     " exceeds hi = " + std::to_string(hi));
  }

  ScalarMinimum result;
  result.report.solver = solver;
  CallbackState state;
  state.f = &f;

  if (lo == hi) {
    // A degenerate interval has one feasible point; NLopt would reject a zero-width box.
    double derivative = 0.0;
    const bool wants_derivative = options.algorithm.size() > 1 && options.algorithm[1] == 'D';
    nlopt_objective(1, &lo, wants_derivative ? &derivative : nullptr, &state);
    result.x = lo;
    result.f = state.threw ? std::numeric_limits<double>::quiet_NaN() : state.best_f;
    result.report.iterations = state.evaluations;
    if (state.threw) {
      result.report.status = SolverStatus::Failed;
      result.report.message = "objective threw: " + state.exception_message;
    } else if (!std::isfinite(result.f)) {
      result.report.status = SolverStatus::NumericalFailure;
      result.report.message = "objective is not finite at the single feasible point";
    } else {
      result.report.status = SolverStatus::Converged;
      result.report.message = "lo == hi: single feasible point";
    }
    result.report.objective = result.f;
    result.report.time_ms = elapsed_ms(start);
    return result;
  }

  nlopt_algorithm algorithm = NLOPT_LN_BOBYQA;  // overwritten: IsValid checked the name
  known_algorithm(options.algorithm, &algorithm);
  std::unique_ptr<nlopt_opt_s, OptDeleter> opt(nlopt_create(algorithm, 1));
  if (!opt) {
    result.report.status = SolverStatus::Failed;
    result.report.message = "nlopt_create failed for " + options.algorithm;
    result.report.time_ms = elapsed_ms(start);
    return result;
  }
  state.opt = opt.get();
  // Stochastic algorithms (CRS, ISRES, MLSL) draw from NLopt's thread-local generator; a
  // fixed seed makes every run reproducible.
  nlopt_srand(20240601UL);

  nlopt_result setup = NLOPT_SUCCESS;
  auto check = [&setup](nlopt_result r) {
    if (r < 0 && setup >= 0) setup = r;
  };
  check(nlopt_set_lower_bounds1(opt.get(), lo));
  check(nlopt_set_upper_bounds1(opt.get(), hi));
  check(nlopt_set_min_objective(opt.get(), &nlopt_objective, &state));
  check(nlopt_set_xtol_rel(opt.get(), options.xtol_rel));
  check(nlopt_set_ftol_rel(opt.get(), options.ftol_rel));
  check(nlopt_set_maxeval(opt.get(), options.max_evaluations));
  if (setup < 0) {
    result.report.status = status_of(setup);
    result.report.message = result_name(setup) + " while setting up " + options.algorithm;
    result.report.time_ms = elapsed_ms(start);
    return result;
  }

  double x = std::clamp(x0, lo, hi);
  double minf = std::numeric_limits<double>::infinity();
  const nlopt_result outcome = nlopt_optimize(opt.get(), &x, &minf);

  result.report.iterations = state.evaluations;
  if (state.threw) {
    result.report.status = SolverStatus::Failed;
    result.report.message = result_name(outcome) + ": objective threw: " + state.exception_message;
  } else {
    result.report.status = status_of(outcome);
    result.report.message = result_name(outcome);
    if (result.report.status == SolverStatus::Converged && !std::isfinite(state.best_f)) {
      result.report.status = SolverStatus::NumericalFailure;
      result.report.message += " but no evaluation returned a finite value";
    }
  }
  // NLopt's x is its best point too, but our own record survives failures and forced stops.
  if (std::isfinite(state.best_f)) {
    result.x = state.best_x;
    result.f = state.best_f;
  } else {
    result.x = x;
    result.f = std::numeric_limits<double>::quiet_NaN();
  }
  result.report.objective = result.f;
  result.report.time_ms = elapsed_ms(start);
  return result;
}

ScalarMinimum minimize_scalar_multistart(const ScalarObjective& f, double lo, double hi,
                                         int starts, const ScalarMinimizerOptions& options) {
  const auto start = Clock::now();
  if (starts < 1) {
    return invalid_input("nlopt:" + options.algorithm,
                         "minimize_scalar_multistart: starts = " + std::to_string(starts) +
                             " must be >= 1");
  }
  if (!std::isfinite(lo) || !std::isfinite(hi) || lo >= hi) starts = 1;  // let it report

  ScalarMinimum best;
  bool have_best = false;
  int evaluations = 0;
  for (int k = 0; k < starts; ++k) {
    const double x0 = starts == 1 ? 0.5 * (lo + hi)
                                  : lo + (hi - lo) * static_cast<double>(k) / (starts - 1);
    ScalarMinimum local = minimize_scalar(f, lo, hi, x0, options);
    evaluations += local.report.iterations;
    const SolverStatus s = local.report.status;
    if (s == SolverStatus::InvalidInput || s == SolverStatus::Failed) {
      best = std::move(local);
      have_best = true;
      break;
    }
    if (!have_best || better_minimum(local, best)) {
      best = std::move(local);
      have_best = true;
    }
  }
  best.report.iterations = evaluations;
  best.report.time_ms = elapsed_ms(start);
  return best;
}

}  // namespace cti
