#include "core/coordination/team_tot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/model/planning_error.hpp"

namespace cti {

const char* to_string(TotMethod m) {
  switch (m) {
    case TotMethod::Exact: return "exact";
    case TotMethod::NLopt: return "nlopt";
    case TotMethod::Auto: return "auto";
  }
  return "auto";
}

std::vector<Interval> team_feasible_set(const std::vector<CoordinationFunction>& functions) {
  if (functions.empty()) return {};
  std::vector<Interval> set = functions[0].feasible_set();
  for (size_t i = 1; i < functions.size(); ++i) set = intersect(set, functions[i].feasible_set());
  return set;
}

double team_cost(const std::vector<CoordinationFunction>& functions, double theta) {
  double sum = 0.0;
  for (const CoordinationFunction& f : functions) sum += f(theta);
  return sum;
}

std::string describe_infeasibility(const std::vector<CoordinationFunction>& functions,
                                   const std::vector<std::string>& names) {
  auto name = [&](size_t i) { return i < names.size() ? names[i] : std::to_string(i); };
  auto ranges = [](const std::vector<Interval>& v) {
    std::string s;
    for (const Interval& i : v) s += fmt::format("{}[{:.6g}, {:.6g}] s", s.empty() ? "" : " u ", i.lo, i.hi);
    return s.empty() ? std::string("no feasible time (no candidate path)") : s;
  };
  std::string msg = "no common time-over-target:";
  for (size_t i = 0; i < functions.size(); ++i) {
    if (functions[i].pieces().empty()) {
      msg += fmt::format(" vehicle {} has no candidate path;", name(i));
      continue;
    }
    for (size_t j = i + 1; j < functions.size(); ++j) {
      if (intersect(functions[i].feasible_set(), functions[j].feasible_set()).empty())
        msg += fmt::format(" vehicles {} ({}) and {} ({}) do not overlap;", name(i),
                           ranges(functions[i].feasible_set()), name(j),
                           ranges(functions[j].feasible_set()));
    }
  }
  if (msg.back() == ':') {
    msg += " every pair overlaps but no time suits all at once;";
    for (size_t i = 0; i < functions.size(); ++i)
      msg += fmt::format(" {}: {};", name(i), ranges(functions[i].feasible_set()));
  }
  msg.pop_back();
  return msg + " (set planner.allow_extension: true to let vehicles lengthen their paths)";
}

namespace {

double elapsed_ms(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void fill_active(const std::vector<CoordinationFunction>& functions, TotSolution& s) {
  s.active_pieces.clear();
  for (const CoordinationFunction& f : functions) s.active_pieces.push_back(f.active_piece(s.theta));
}

}  // namespace

TotSolution solve_team_tot(const std::vector<CoordinationFunction>& functions, TotMethod method,
                           const ScalarMinimizerOptions& nlopt) {
  const auto start = std::chrono::steady_clock::now();
  TotSolution sol;
  sol.feasible_set = team_feasible_set(functions);
  if (functions.empty()) throw PlanningError("no vehicles to coordinate");
  if (sol.feasible_set.empty()) throw PlanningError(describe_infeasibility(functions, {}));

  bool monotone = true;
  for (const CoordinationFunction& f : functions)
    for (const CoordinationPiece& p : f.pieces()) monotone = monotone && p.c == 0.0 && p.b >= 0.0;
  if (method == TotMethod::Auto) method = monotone ? TotMethod::Exact : TotMethod::NLopt;

  // Breakpoints: every piece's interval ends inside the feasible set, and the set's own ends.
  std::vector<double> breaks;
  for (const Interval& i : sol.feasible_set) {
    breaks.push_back(i.lo);
    if (std::isfinite(i.hi)) breaks.push_back(i.hi);
  }
  for (const CoordinationFunction& f : functions)
    for (const CoordinationPiece& p : f.pieces())
      for (double x : {p.tot_min, p.tot_max})
        if (std::isfinite(x))
          for (const Interval& i : sol.feasible_set)
            if (i.contains(x)) breaks.push_back(x);
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());

  double best_x = std::numeric_limits<double>::quiet_NaN();
  double best_f = std::numeric_limits<double>::infinity();
  int evaluations = 0;
  auto consider = [&](double x) {
    const double f = team_cost(functions, x);
    ++evaluations;
    if (f < best_f || (f == best_f && x < best_x)) best_f = f, best_x = x;
  };

  if (method == TotMethod::Exact) {
    if (!monotone)
      throw std::invalid_argument("the exact TOT solver needs non-decreasing pieces (w_F = 0)");
    // Each phi_i is a minimum of non-decreasing pieces, so the sum only drops where a piece's
    // interval begins: the optimum is one of those left ends.
    for (double x : breaks) consider(x);
    sol.report.solver = "exact";
    sol.report.status = SolverStatus::Converged;
    sol.report.message = fmt::format("best of {} breakpoints", breaks.size());
    sol.subintervals = static_cast<int>(breaks.size());
  } else {
    for (double x : breaks) consider(x);
    // Between consecutive breakpoints the active piece sets are fixed: minimise there.
    SolverReport worst;
    worst.status = SolverStatus::Converged;
    int solves = 0;
    for (size_t k = 0; k + 1 < breaks.size(); ++k) {
      const double lo = breaks[k], hi = breaks[k + 1];
      bool inside = false;
      for (const Interval& i : sol.feasible_set) inside = inside || (i.lo <= lo && hi <= i.hi);
      if (!inside || !(hi > lo)) continue;
      const ScalarObjective f = [&functions](double x, double* g) {
        if (g) *g = 0.0;
        return team_cost(functions, x);
      };
      const ScalarMinimum m = minimize_scalar_multistart(f, lo, hi, 3, nlopt);
      ++solves;
      evaluations += m.report.iterations;
      if (!m.report.ok() && m.report.status != SolverStatus::MaxIterations) worst = m.report;
      if (std::isfinite(m.f) && (m.f < best_f)) best_f = m.f, best_x = m.x;
    }
    sol.report.solver = "nlopt:" + nlopt.algorithm;
    sol.report.status = worst.status;
    sol.report.message = worst.status == SolverStatus::Converged
                             ? fmt::format("{} bounded solves between {} breakpoints", solves, breaks.size())
                             : worst.message;
    sol.subintervals = solves;
  }
  sol.theta = best_x;
  sol.team_cost = best_f;
  sol.report.iterations = evaluations;
  sol.report.objective = best_f;
  sol.report.time_ms = elapsed_ms(start);
  if (!std::isfinite(best_f)) {
    sol.report.status = SolverStatus::Failed;
    sol.report.message = "no finite team cost found in the feasible set";
  }
  fill_active(functions, sol);
  return sol;
}

}  // namespace cti
