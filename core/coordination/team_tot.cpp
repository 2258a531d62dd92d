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
  }
  return "exact";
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
      const std::vector<Interval> a = functions[i].feasible_set(), b = functions[j].feasible_set();
      if (!intersect(a, b).empty()) continue;
      // The gap: the least time between a TOT of one and a TOT of the other.
      double gap = std::numeric_limits<double>::infinity();
      for (const Interval& x : a)
        for (const Interval& y : b) gap = std::min(gap, std::max(x.lo - y.hi, y.lo - x.hi));
      msg += fmt::format(" vehicles {} ({}) and {} ({}) do not overlap (gap {:.6g} s);", name(i), ranges(a), name(j),
                         ranges(b), gap);
    }
  }
  if (msg.back() == ':') {
    msg += " every pair overlaps but no time suits all at once;";
    for (size_t i = 0; i < functions.size(); ++i)
      msg += fmt::format(" {}: {};", name(i), ranges(functions[i].feasible_set()));
  }
  msg.pop_back();
  return msg;
}

namespace {

double elapsed_ms(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Where two pieces of one vehicle cost the same inside [lo, hi]: the roots of
// h(tau) = da + db tau + dc / tau^2. h' = db - 2 dc / tau^3 changes sign at most once, so h
// has at most one root on each side of that point; bisection finds each to the last bit.
void piece_crossings(const CoordinationPiece& p, const CoordinationPiece& q, double t0, double lo,
                     double hi, std::vector<double>& out) {
  const double da = p.a - q.a, db = p.b - q.b, dc = p.c - q.c;
  auto h = [&](double theta) {
    const double tau = theta - t0;
    return da + db * tau + dc / (tau * tau);
  };
  std::vector<double> cuts{lo};
  if (db != 0.0 && dc != 0.0 && (db > 0.0) == (dc > 0.0)) {
    const double tc = t0 + std::cbrt(2.0 * dc / db);
    if (tc > lo && tc < hi) cuts.push_back(tc);
  }
  cuts.push_back(hi);
  for (size_t k = 0; k + 1 < cuts.size(); ++k) {
    double a = cuts[k], b = cuts[k + 1];
    double ha = h(a), hb = h(b);
    if (ha == 0.0) out.push_back(a);
    if (!((ha < 0.0 && hb > 0.0) || (ha > 0.0 && hb < 0.0))) continue;
    for (int it = 0; it < 200 && b - a > 0.0; ++it) {
      const double m = 0.5 * (a + b);
      if (m <= a || m >= b) break;
      const double hm = h(m);
      if ((hm < 0.0) == (ha < 0.0)) a = m, ha = hm;
      else b = m;
    }
    out.push_back(a);
    out.push_back(b);
  }
}

void fill_active(const std::vector<CoordinationFunction>& functions, TotSolution& s) {
  s.active_pieces.clear();
  for (const CoordinationFunction& f : functions) s.active_pieces.push_back(f.active_piece(s.theta));
}

}  // namespace

double minimise_convex_cell(const std::vector<const CoordinationPiece*>& active,
                        const std::vector<double>& t0, double lo, double hi) {
  auto slope = [&](double theta) {
    double d = 0.0;
    for (size_t i = 0; i < active.size(); ++i) {
      const double tau = theta - t0[i];
      d += active[i]->b - 2.0 * active[i]->c / (tau * tau * tau);
    }
    return d;
  };
  if (slope(lo) >= 0.0) return lo;
  if (slope(hi) <= 0.0) return hi;
  for (int it = 0; it < 200; ++it) {
    const double m = 0.5 * (lo + hi);
    if (m <= lo || m >= hi) break;
    (slope(m) < 0.0 ? lo : hi) = m;
  }
  return lo;
}

std::vector<double> local_breakpoints(const CoordinationFunction& f) {
  std::vector<double> out;
  const auto& ps = f.pieces();
  for (const CoordinationPiece& p : ps)
    for (double x : {p.tot_min, p.tot_max})
      if (std::isfinite(x)) out.push_back(x);
  for (size_t a = 0; a < ps.size(); ++a)
    for (size_t b = a + 1; b < ps.size(); ++b) {
      const double lo = std::max(ps[a].tot_min, ps[b].tot_min);
      const double hi = std::min(ps[a].tot_max, ps[b].tot_max);
      if (!(hi > lo)) continue;
      piece_crossings(ps[a], ps[b], f.t0(), lo, std::isfinite(hi) ? hi : lo + 1e6 * (lo - f.t0() + 1.0), out);
    }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

TotSolution solve_team_tot(const std::vector<CoordinationFunction>& functions, TotMethod method,
                           const ScalarMinimizerOptions& nlopt, const std::vector<std::string>& names) {
  const auto start = std::chrono::steady_clock::now();
  TotSolution sol;
  sol.feasible_set = team_feasible_set(functions);
  if (functions.empty()) throw PlanningError("no vehicles to coordinate");
  if (sol.feasible_set.empty()) throw PlanningError(describe_infeasibility(functions, names));

  bool monotone = true;
  for (const CoordinationFunction& f : functions)
    for (const CoordinationPiece& p : f.pieces()) monotone = monotone && p.c == 0.0 && p.b >= 0.0;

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
    // Add every point where one vehicle's cheapest piece can change (two of its pieces cost
    // the same): between consecutive points every phi_i is then one fixed piece, their sum is
    // convex, and its minimum has the closed-form slope condition solved below. With w_F = 0
    // every piece increases and the minimum is always a left end, the paper's rule.
    const size_t n_interval_breaks = breaks.size();
    for (const CoordinationFunction& f : functions)
      for (double c : local_breakpoints(f))
        for (const Interval& i : sol.feasible_set)
          if (i.contains(c)) breaks.push_back(c);
    std::sort(breaks.begin(), breaks.end());
    breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
    for (double x : breaks) consider(x);
    std::vector<double> t0;
    for (const CoordinationFunction& f : functions) t0.push_back(f.t0());
    int cells = 0;
    for (size_t k = 0; k + 1 < breaks.size(); ++k) {
      const double lo = breaks[k], hi = breaks[k + 1];
      bool inside = false;
      for (const Interval& i : sol.feasible_set) inside = inside || (i.lo <= lo && hi <= i.hi);
      if (!inside || !(hi > lo)) continue;
      const double mid = 0.5 * (lo + hi);
      std::vector<const CoordinationPiece*> active;
      for (const CoordinationFunction& f : functions) {
        const int p = f.active_piece(mid);
        if (p >= 0) active.push_back(&f.pieces()[p]);
      }
      if (active.size() != functions.size()) continue;
      ++cells;
      if (!monotone) consider(minimise_convex_cell(active, t0, lo, hi));
    }
    sol.report.solver = "exact";
    sol.report.status = SolverStatus::Converged;
    sol.report.message = fmt::format("{} breakpoints ({} where a vehicle's cheapest piece may change), {} convex cells",
                                     breaks.size(), breaks.size() - std::min(breaks.size(), n_interval_breaks), cells);
    sol.subintervals = cells;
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
