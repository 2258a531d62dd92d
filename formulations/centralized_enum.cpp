#include "formulations/centralized_enum.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "core/model/input_error.hpp"
#include "core/model/planning_error.hpp"
#include "core/planning/combination_limit_error.hpp"
#include "core/planning/candidate_stage.hpp"
#include "core/planning/plan_check.hpp"
#include "core/planning/team_coordination.hpp"
#include "core/coordination/team_tot.hpp"
#include "formulations/centralized_common.hpp"

namespace cti {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

const OptionTable<CentralizedEnumOptions>& CentralizedEnumOptions::table() {
  using O = CentralizedEnumOptions;
  static const auto t =
      OptionTable<O>()
          .integer("max_combinations", &O::max_combinations, 1, 1'000'000'000'000LL,
                   "a PlanningError when the candidates give more combinations")
          .boolean("branch_and_bound", &O::branch_and_bound, "prune combinations by exact per-vehicle lower bounds")
          .custom(OptionDeclaration::real("ipopt_tol", 0.0, 1e-14, 1e-2,
                                          "Ipopt tol of each combination's solve (scaled NLP error)"),
                  [](const O& o) { return OptionValue(o.ipopt.tol); },
                  [](O& o, const OptionValue& v) { o.ipopt.tol = std::get<double>(v); })
          .custom(OptionDeclaration::integer("ipopt_max_iter", 0, 1, 100'000,
                                             "Ipopt iteration limit of each combination's solve"),
                  [](const O& o) { return OptionValue(static_cast<long long>(o.ipopt.max_iter)); },
                  [](O& o, const OptionValue& v) { o.ipopt.max_iter = static_cast<int>(std::get<long long>(v)); });
  return t;
}

std::vector<PlanPropertyDeclaration> CentralizedEnumFormulation::plan_properties() {
  return {
      {"combinations", PlanPropertyType::Real, "", "Combinations spanned",
       "combinations of one piece per vehicle a joint search spans (the product of the piece counts, k^N for k "
       "each); for a case not run, the number it would have needed"},
      {"combinations_evaluated", PlanPropertyType::Count, "", "Combinations solved (Ipopt)",
       "combinations whose joint problem the search solved (one Ipopt solve each)"},
      {"search_nodes", PlanPropertyType::Count, "", "Search-tree nodes",
       "search-tree nodes the joint search entered (one vehicle's piece chosen), leaves included"},
  };
}

bool CentralizedEnumOptions::IsValid(std::string* why) const { return table().IsValid(*this, why) && ipopt.IsValid(why); }

// --- One combination's NLP ------------------------------------------------------------------

double CombinationTerm::cost(double u) const {
  return a + b * length / u + c * u * u / (length * length);
}

double CombinationTerm::cost_derivative(double u) const {
  return -b * length / (u * u) + 2.0 * c * u / (length * length);
}

double CombinationTerm::cost_second_derivative(double u) const {
  return 2.0 * b * length / (u * u * u) + 2.0 * c / (length * length);
}

CombinationTerm combination_term(const CoordinationPiece& piece, double t0) {
  CombinationTerm t;
  t.a = piece.a;
  t.b = piece.b;
  t.c = piece.c;
  t.tau_lo = piece.tot_min - t0;
  t.tau_hi = piece.tot_max - t0;
  t.length = piece.length;
  t.u_lo = piece.length / t.tau_hi;
  t.u_hi = piece.length / t.tau_lo;
  return t;
}

CombinationNlp::CombinationNlp(std::vector<CombinationTerm> terms, double t0)
    : terms_(std::move(terms)), t0_(t0) {
  if (terms_.empty()) throw std::invalid_argument("CombinationNlp: no vehicles");
  time_scale_ = 0.0;
  for (size_t i = 0; i < terms_.size(); ++i) {
    const CombinationTerm& t = terms_[i];
    const bool ok =
        t.tau_lo > 0.0 && std::isfinite(t.tau_lo) && t.tau_hi >= t.tau_lo && std::isfinite(t.a) &&
        std::isfinite(t.b) && std::isfinite(t.c) && t.length > 0.0 && std::isfinite(t.length) &&
        std::isfinite(t.tau_hi);
    if (!ok)
      throw std::invalid_argument(
          fmt::format("CombinationNlp: term {} is malformed (tau in [{}, {}], L = {})", i,
                      t.tau_lo, t.tau_hi, t.length));
    time_scale_ = std::max(time_scale_, t.tau_lo);
  }
  cost_scale_ = 0.0;
  for (const CombinationTerm& t : terms_) {
    u_scale_.push_back(t.u_hi);
    cost_scale_ += std::abs(t.cost(t.length / time_scale_));
  }
  if (!(cost_scale_ > 0.0) || !std::isfinite(cost_scale_)) cost_scale_ = 1.0;
}

bool CombinationNlp::intervals_intersect() const {
  double lo = -kInf, hi = kInf;
  for (const CombinationTerm& t : terms_) lo = std::max(lo, t.tau_lo), hi = std::min(hi, t.tau_hi);
  return lo <= hi;
}

void CombinationNlp::bounds(Eigen::VectorXd& x_lo, Eigen::VectorXd& x_hi, Eigen::VectorXd& g_lo,
                            Eigen::VectorXd& g_hi) const {
  // tau is bounded by the constraints; the explicit lower bound only keeps it positive.
  double min_lo = kInf;
  for (const CombinationTerm& t : terms_) min_lo = std::min(min_lo, t.tau_lo);
  x_lo(0) = 0.5 * min_lo / time_scale_;
  x_hi(0) = kInf;
  for (size_t i = 0; i < terms_.size(); ++i) {
    x_lo(1 + i) = terms_[i].u_lo / u_scale_[i];
    x_hi(1 + i) = terms_[i].u_hi / u_scale_[i];
  }
  g_lo.setZero();
  g_hi.setZero();
}

void CombinationNlp::initial_point(Eigen::VectorXd& x0) const {
  double lo = -kInf, hi = kInf;
  for (const CombinationTerm& t : terms_) lo = std::max(lo, t.tau_lo), hi = std::min(hi, t.tau_hi);
  double tau = 0.0;
  if (lo <= hi) {
    tau = std::isfinite(hi) ? 0.5 * (lo + hi) : 1.1 * lo;
  } else {  // no common time: a compromise, so that Ipopt can show the infeasibility
    for (const CombinationTerm& t : terms_)
      tau += 0.5 * (t.tau_lo + std::min(t.tau_hi, 2.0 * t.tau_lo)) / terms_.size();
  }
  x0(0) = tau / time_scale_;
  for (size_t i = 0; i < terms_.size(); ++i) {
    const CombinationTerm& t = terms_[i];
    x0(1 + i) = std::clamp(t.length / tau, t.u_lo, t.u_hi) / u_scale_[i];
  }
}

double CombinationNlp::team_cost(const Eigen::VectorXd& x) const {
  double f = 0.0;
  for (size_t i = 0; i < terms_.size(); ++i) f += terms_[i].cost(u(x, static_cast<int>(i)));
  return f;
}

double CombinationNlp::objective(const Eigen::VectorXd& x) const {
  return team_cost(x) / cost_scale_;
}

void CombinationNlp::gradient(const Eigen::VectorXd& x, Eigen::VectorXd& grad) const {
  grad(0) = 0.0;
  for (size_t i = 0; i < terms_.size(); ++i)
    grad(1 + i) = u_scale_[i] * terms_[i].cost_derivative(u(x, static_cast<int>(i))) / cost_scale_;
}

void CombinationNlp::constraints(const Eigen::VectorXd& x, Eigen::VectorXd& g) const {
  const double tau = time_scale_ * x(0);
  for (size_t i = 0; i < terms_.size(); ++i) {
    const CombinationTerm& t = terms_[i];
    const double ui = u(x, static_cast<int>(i));
    g(i) = (ui * tau - t.length) / t.length;
  }
}

std::vector<std::pair<int, int>> CombinationNlp::jacobian_structure() const {
  std::vector<std::pair<int, int>> s;
  for (int i = 0; i < num_constraints(); ++i) s.push_back({i, 0}), s.push_back({i, 1 + i});
  return s;
}

void CombinationNlp::jacobian_values(const Eigen::VectorXd& x, Eigen::VectorXd& values) const {
  for (size_t i = 0; i < terms_.size(); ++i) {
    const CombinationTerm& t = terms_[i];
    values(2 * i) = u_scale_[i] * x(1 + i) * time_scale_ / t.length;
    values(2 * i + 1) = u_scale_[i] * time_scale_ * x(0) / t.length;
  }
}

std::vector<std::pair<int, int>> CombinationNlp::hessian_structure() const {
  std::vector<std::pair<int, int>> s;
  for (int i = 0; i < num_constraints(); ++i) s.push_back({1 + i, 1 + i}), s.push_back({1 + i, 0});
  return s;
}

void CombinationNlp::hessian_values(const Eigen::VectorXd& x, double obj_factor,
                                    const Eigen::VectorXd& lambda, Eigen::VectorXd& values) const {
  for (size_t i = 0; i < terms_.size(); ++i) {
    const CombinationTerm& t = terms_[i];
    values(2 * i) = obj_factor * u_scale_[i] * u_scale_[i] *
                    t.cost_second_derivative(u(x, static_cast<int>(i))) / cost_scale_;
    values(2 * i + 1) = lambda(i) * u_scale_[i] * time_scale_ / t.length;
  }
}

// --- The search over combinations -------------------------------------------------------------

namespace {

// Minimum of a piece's cost a + b tau + c / tau^2 (convex for tau > 0, b, c >= 0) over
// tau in [lo, hi]; hi may be +inf.
double piece_minimum(const CoordinationPiece& p, double t0, double lo, double hi) {
  const double tl = lo - t0, th = hi - t0;
  double tau = tl;
  if (p.c > 0.0) {
    tau = p.b > 0.0 ? std::cbrt(2.0 * p.c / p.b) : th;
    tau = std::clamp(tau, tl, th);
    if (!std::isfinite(tau)) return p.b > 0.0 ? kInf : p.a;
  } else if (p.b < 0.0) {
    if (!std::isfinite(th)) return -kInf;
    tau = th;
  }
  return p.cost(tau + t0, t0);
}

// The product of the counts; throws CombinationLimitError naming k, N and k^N beyond the limit.
long long checked_combinations(const std::vector<size_t>& counts, long long limit) {
  long double total = 1.0L;
  size_t k_max = 0;
  for (size_t c : counts) total *= static_cast<long double>(c), k_max = std::max(k_max, c);
  if (total > static_cast<long double>(limit)) {
    std::string list;
    for (size_t c : counts) list += (list.empty() ? "" : ", ") + std::to_string(c);
    throw CombinationLimitError(fmt::format(
        "centralized-enum: N = {} vehicles with up to k = {} candidate pieces each ({}) give "
        "{:.0Lf} combinations (k^N = {:.0Lf}), more than max_combinations = {}; lower planner.k "
        "or use the decoupled method",
        counts.size(), k_max, list, total,
        std::pow(static_cast<long double>(k_max), static_cast<long double>(counts.size())), limit),
        static_cast<double>(total), static_cast<double>(limit));
  }
  return static_cast<long long>(total);
}

struct Failure {
  double bound = 0.0;
  SolverReport report;
  std::vector<int> pieces;
};

}  // namespace

CombinationSearch search_combinations(const std::vector<CoordinationFunction>& functions,
                                      const std::vector<VehicleSpec>& specs,
                                      const CentralizedEnumOptions& options, const Deadline& deadline) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("CentralizedEnumOptions: " + why);
  if (functions.size() != specs.size())
    throw std::invalid_argument(fmt::format("search_combinations: {} functions for {} vehicles",
                                            functions.size(), specs.size()));
  CombinationSearch out;
  const size_t n = functions.size();
  if (n == 0) return out;

  // The enumeration space, checked before any work (k^N grows quickly).
  std::vector<size_t> counts;
  for (const CoordinationFunction& f : functions) counts.push_back(f.pieces().size());
  out.combinations = checked_combinations(counts, options.max_combinations);
  if (out.combinations == 0) return out;

  const double t0 = functions[0].t0();
  // leaves[d]: combinations below a choice at depth d.
  std::vector<long long> leaves(n, 1);
  for (size_t d = n - 1; d > 0; --d)
    leaves[d - 1] = leaves[d] * static_cast<long long>(functions[d].pieces().size());

  auto piece_of = [&](size_t i, int p) -> const CoordinationPiece& {
    return functions[i].pieces()[p];
  };
  // Cheapest piece of vehicle i over [lo, hi], +inf when none of its intervals meets it.
  auto vehicle_bound = [&](size_t i, double lo, double hi) {
    double best = kInf;
    for (const CoordinationPiece& p : functions[i].pieces()) {
      const double l = std::max(lo, p.tot_min), h = std::min(hi, p.tot_max);
      if (l <= h) best = std::min(best, piece_minimum(p, t0, l, h));
    }
    return best;
  };

  double best = kInf;
  std::vector<Failure> failures;
  std::vector<int> chosen(n, -1);

  auto solve_leaf = [&](double lo, double hi) {
    deadline.check("combination search");
    double bound = 0.0;
    for (size_t i = 0; i < n; ++i) bound += piece_minimum(piece_of(i, chosen[i]), t0, lo, hi);
    if (options.branch_and_bound && out.found && bound >= best) {
      ++out.bound_pruned;
      return;
    }
    std::vector<CombinationTerm> terms;
    for (size_t i = 0; i < n; ++i)
      terms.push_back(combination_term(piece_of(i, chosen[i]), t0));
    const CombinationNlp nlp(std::move(terms), t0);
    const NlpSolution sol = solve_with_ipopt(nlp, options.ipopt);
    ++out.solved;
    if (!sol.report.ok()) {
      ++out.failed;
      failures.push_back({bound, sol.report, chosen});
      return;
    }
    const double value = nlp.team_cost(sol.x);
    if (value < best) {
      best = value;
      out.found = true;
      // Ipopt meets the bounds to its tolerance: where the combination's common interval
      // [lo, hi] is a point or nearly, its theta can land a rounding step outside, at a speed
      // just out of range. The interval is exact, so theta is put back into it.
      out.theta = std::clamp(nlp.theta(sol.x), lo, hi);
      out.team_cost = value;
      out.pieces = chosen;
      out.report = sol.report;
      out.u.clear();
      double residual = 0.0;
      const double tau = out.theta - t0;
      for (size_t i = 0; i < n; ++i) {
        const CombinationTerm& t = nlp.terms()[i];
        const double ui = nlp.u(sol.x, static_cast<int>(i));
        out.u.push_back(ui);
        residual = std::max(residual, std::abs(ui * tau - t.length) / t.length);
      }
      out.relative_tot_residual = residual;
    }
  };

  std::function<void(size_t, double, double)> visit = [&](size_t d, double lo, double hi) {
    if (d == n) {
      solve_leaf(lo, hi);
      return;
    }
    const std::vector<CoordinationPiece>& ps = functions[d].pieces();
    std::vector<int> order(ps.size());
    std::iota(order.begin(), order.end(), 0);
    std::vector<double> key(ps.size(), 0.0);
    for (size_t p = 0; p < ps.size(); ++p) {
      const double l = std::max(lo, ps[p].tot_min), h = std::min(hi, ps[p].tot_max);
      key[p] = l <= h ? piece_minimum(ps[p], t0, l, h) : kInf;
    }
    // Most promising first, so that the bound bites early; stable, so ties keep list order.
    if (options.branch_and_bound)
      std::stable_sort(order.begin(), order.end(), [&](int x, int y) { return key[x] < key[y]; });
    for (int p : order) {
      const double l = std::max(lo, ps[p].tot_min), h = std::min(hi, ps[p].tot_max);
      if (l > h) {
        out.interval_infeasible += leaves[d];
        continue;
      }
      // Every vehicle still to choose needs a piece meeting [l, h]: an interval check.
      double rest = 0.0;
      for (size_t j = d + 1; j < n && std::isfinite(rest); ++j) rest += vehicle_bound(j, l, h);
      if (!std::isfinite(rest)) {
        out.interval_infeasible += leaves[d];
        continue;
      }
      if (options.branch_and_bound && out.found) {
        double bound = rest + piece_minimum(ps[p], t0, l, h);
        for (size_t j = 0; j < d; ++j) bound += piece_minimum(piece_of(j, chosen[j]), t0, l, h);
        if (bound >= best) {
          out.bound_pruned += leaves[d];
          continue;
        }
      }
      chosen[d] = p;
      ++out.nodes;
      visit(d + 1, l, h);
    }
    chosen[d] = -1;
  };
  visit(0, -kInf, kInf);

  // A failed solve matters when its combination might have been the best one.
  double lowest = kInf;
  for (const Failure& f : failures) {
    if (out.found && f.bound >= best) continue;
    if (!out.failure_could_win || f.bound < lowest) {
      lowest = f.bound;
      out.failure_could_win = true;
      out.worst_failure = f.report;
      out.worst_failure_pieces = f.pieces;
    }
  }
  return out;
}

// --- The formulation
// ------------------------------------------------------------------------------

TeamPlan CentralizedEnumFormulation::plan(const Scenario& s, const PlanningState& state) const {
  std::string why;
  if (!options_.IsValid(&why)) throw InputError(std::string(kName) + " options", 0, "", why);
  const auto start = std::chrono::steady_clock::now();
  const Deadline deadline(s.planner.time_budget_s);
  CandidateStage stage = build_candidate_stage(s, state, deadline);

  const auto tc = std::chrono::steady_clock::now();
  // The limit is checked on the pieces (loiter-loop pieces included), not on the candidates:
  // building them costs only what the decoupled method spends, and the error then gives the
  // exact size of the search declined.
  TeamPlan plan;
  plan.formulation = name();
  TeamCoordination coordination = build_team_coordination(s, state, stage, deadline);
  plan.notes = coordination.notes;
  std::vector<CoordinationFunction> fs = std::move(coordination.functions);
  const auto ts = std::chrono::steady_clock::now();
  const CombinationSearch search = search_combinations(fs, s.vehicles, options_, deadline);
  plan.timing.search_ms = ms_since(ts);
  plan.solver_calls = static_cast<int>(search.solved);
  plan.properties.set("combinations", static_cast<double>(search.combinations));
  plan.properties.set("combinations_evaluated", search.solved);
  plan.properties.set("search_nodes", search.nodes);
  auto pieces_text = [&](const std::vector<int>& pieces) {
    std::string t;
    for (size_t i = 0; i < pieces.size(); ++i) {
      const CoordinationPiece& p = fs[i].pieces()[pieces[i]];
      t += fmt::format("{}{}: candidate {}{}", t.empty() ? "" : ", ", s.vehicles[i].id, p.candidate,
                       p.extension ? fmt::format(" ({} loop{})", p.loops, p.loops == 1 ? "" : "s") : "");
    }
    return t;
  };
  if (search.failure_could_win)
    throw PlanningError(fmt::format(
        "centralized-enum: Ipopt did not solve a combination that may be the optimum ({}): {}",
        pieces_text(search.worst_failure_pieces), search.worst_failure.BriefReport()));
  if (!search.found)
    throw PlanningError(fmt::format(
        "centralized-enum: none of the {} combinations of candidate paths has a common TOT",
        search.combinations));
  plan.solver_reports.push_back(search.report);
  plan.timing.coordination_ms = ms_since(tc);

  const auto tt = std::chrono::steady_clock::now();
  plan.tot = search.theta;
  plan.feasible_tot = team_feasible_set(fs);
  plan.vehicles = realise_team(s, state, fs, search.pieces, search.theta, deadline);
  plan.timing.trajectory_ms = ms_since(tt);
  plan.communication_bytes =
      centralized_uplink_bytes(state) + centralized_downlink_bytes(plan.vehicles);
  const std::string counts = fmt::format(
      "{} combinations: {} skipped (TOT intervals disjoint), {} pruned by bound, {} solved by "
      "Ipopt ({} failed{}); optimum at joint NLP cost {:.10g}",
      search.combinations, search.interval_infeasible, search.bound_pruned, search.solved,
      search.failed, search.failed > 0 ? ", none of which could win" : "", search.team_cost);
  plan.notes = plan.notes.empty() ? counts : plan.notes + "; " + counts;
  finish_plan(plan, std::move(stage), std::move(fs), start);
  enforce_plan_invariants(s, state, plan);
  return plan;
}

}  // namespace cti
