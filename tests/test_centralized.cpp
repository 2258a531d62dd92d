// The centralized joint formulations (centralized-enum, centralized-trajectory) against the
// decoupled method, their NLPs' derivatives and feasibility, and `cti compare`.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <tuple>

#include "core/model/planning_error.hpp"
#include "core/planning/combination_limit_error.hpp"
#include "core/planning/candidate_stage.hpp"
#include "core/trajectory/flown_path.hpp"
#include "core/planning/team_coordination.hpp"
#include "core/model/random_scenario.hpp"
#include "core/model/scenario_io.hpp"
#include "core/coordination/team_tot.hpp"
#include "experiments/commands/commands.hpp"
#include "experiments/commands/compare_command.hpp"
#include "formulations/centralized_common.hpp"
#include "formulations/centralized_enum.hpp"
#include "formulations/centralized_trajectory.hpp"
#include "formulations/joint_trajectory_nlp.hpp"
#include "formulations/decoupled.hpp"
#include "solvers/ipopt_solver.hpp"

namespace cti {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string magicc_path() {
  return std::string(CTI_SOURCE_DIR) + "/experiments/scenarios/magicc_lab.yaml";
}

// A small random mission in a 20 m x 20 m field from the one generator: 6 to 11 threats,
// vehicles crossing west to east. With `short_first`, vehicle 0's target is moved close to its
// start (clear of the threats), so that its TOT range misses the others' and the decoupled
// method needs loiter-loop pieces.
Scenario small_scenario(unsigned seed, int vehicles, int k, double w_F = 0.0,
                        bool short_first = false) {
  RandomScenarioParams p;
  p.width = p.height = 20.0;
  p.threats = 6 + static_cast<int>(seed % 6);
  p.vehicles = vehicles;
  p.k = k;
  p.v_min = 1.05;
  p.v_max = 1.45;
  p.speed_spread = 0.05;
  p.psi_dot_max = 2.0;
  p.lethal_radius = 0.3;
  p.w_L = 1.0;
  p.w_T = 2.0;
  Scenario s = random_scenario(p, seed, "small-" + std::to_string(seed));
  s.weights.w_F = w_F;
  if (short_first) {
    VehicleSpec& v = s.vehicles[0];
    for (double x = 9.0; x < 15.0; x += 0.5) {
      v.target = Vec2(x, v.start.y());
      bool clear = true;
      for (const Threat& t : s.threats) clear = clear && (t.position - v.target).norm() > 1.5;
      if (clear) break;
    }
  }
  validate_scenario(s);
  return s;
}

// --- Gauss-Legendre rule ----------------------------------------------------------------------

TEST(GaussLegendre, IntegratesPolynomialsOfDegreeTwoNMinusOneExactly) {
  for (int n : {1, 2, 3, 5, 8, 13}) {
    std::vector<double> x, w;
    gauss_legendre_unit(n, x, w);
    ASSERT_EQ(static_cast<int>(x.size()), n);
    for (int d = 0; d <= 2 * n - 1; ++d) {
      double sum = 0.0;
      for (int q = 0; q < n; ++q) sum += w[q] * std::pow(x[q], d);
      EXPECT_NEAR(sum, 1.0 / (d + 1), 1e-14) << "n = " << n << ", degree " << d;
    }
    EXPECT_TRUE(std::is_sorted(x.begin(), x.end()));
  }
}

// --- The joint trajectory NLP -----------------------------------------------------------------

TEST(JointTrajectoryNlp, AnalyticDerivativesMatchFiniteDifferences) {
  const Scenario s = load_scenario(magicc_path());
  const PlanningState st = PlanningState::initial(s);
  const TeamPlan base = DecoupledFormulation().plan(s, st);
  std::vector<TrajectoryNlpVehicle> vs;
  for (size_t i = 0; i < s.vehicles.size(); ++i) {
    const VehiclePlan& p = base.vehicles[i];
    vs.push_back({p.waypoints, 0.0, p.speed, s.vehicles[i].v_min, s.vehicles[i].v_max,
                  cost_parameters(s, s.vehicles[i])});
  }
  // Every sample against every threat, so that each kind of row is checked.
  const JointTrajectoryNlp probe(vs, st.known_threats, s.distance_floor(), s.field, 0.0, base.tot,
                                 8);
  for (size_t i = 0; i < vs.size(); ++i)
    vs[i].extra_length = base.vehicles[i].length - probe.model_length(vs[i].waypoints);
  Eigen::VectorXd x0(probe.num_variables());
  probe.initial_point(x0);
  const std::vector<KeepOutRow> rows = probe.samples_within(x0, kInf);
  ASSERT_GT(rows.size(), 1000u);
  const JointTrajectoryNlp nlp(vs, st.known_threats, s.distance_floor(), s.field, 0.0, base.tot, 8,
                               rows);
  ASSERT_EQ(nlp.num_constraints(), 3 + static_cast<int>(rows.size()));
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd x = x0;
    for (int c = 0; c < x.size(); ++c) x(c) += (trial == 0 ? 0.0 : 0.01) * n(rng);
    const DerivativeCheck d = check_derivatives(nlp, x, 1e-5);
    SCOPED_TRACE(testing::Message() << "trial " << trial);
    EXPECT_LT(d.max_grad_rel_err, 1e-5);
    EXPECT_LT(d.max_jac_rel_err, 1e-5);
    EXPECT_LT(d.max_hess_rel_err, 1e-5);
  }
  // At the decoupled plan the equal-TOT rows hold.
  Eigen::VectorXd g(nlp.num_constraints());
  nlp.constraints(x0, g);
  // (up to the decoupled plan's own TOT spread, when a vehicle's speed was clamped).
  for (int i = 0; i < nlp.n_veh(); ++i)
    EXPECT_NEAR(g(i), 0.0, 1e-9 + std::abs(base.vehicles[i].tot - base.tot) / base.tot)
        << "vehicle " << i;
  EXPECT_NEAR(nlp.objective(x0), 1.0, 1e-12);
}

// --- centralized-enum against the decoupled method ----------------------------------------------

// Both methods on the same candidates: the decoupled TOT solver on the coordination functions,
// and the enumeration's joint NLPs on every combination of the same pieces.
TEST(CentralizedEnum, SameOptimumAsDecoupledOnRandomInstances) {
  int compared = 0, with_fuel = 0, with_extension = 0, exhaustive_runs = 0;
  for (unsigned seed = 1; seed <= 24; ++seed) {
    const int vehicles = 2 + static_cast<int>(seed % 2);
    const int k = 3 + static_cast<int>(seed % 3);
    const double w_F = seed % 4 == 3 ? 0.5 : 0.0;
    const bool short_first = seed % 5 == 0;
    const Scenario s = small_scenario(seed, vehicles, k, w_F, short_first);
    SCOPED_TRACE(testing::Message()
                 << "seed " << seed << " (" << vehicles << " vehicles, k = " << k
                 << ", w_F = " << w_F << (short_first ? ", short first path" : "") << ")");
    const PlanningState st = PlanningState::initial(s);
    CandidateStage stage = build_candidate_stage(s, st);
    const TeamCoordination tc = build_team_coordination(s, st, stage);
    const std::string notes = tc.notes;
    const std::vector<CoordinationFunction>& fs = tc.functions;
    with_extension += !notes.empty();
    with_fuel += w_F > 0.0;

    const TotSolution dec = solve_team_tot(fs, TotMethod::Exact, DecoupledOptions().nlopt);
    ASSERT_TRUE(dec.report.ok()) << dec.report.BriefReport();
    const CombinationSearch cen = search_combinations(fs, s.vehicles, CentralizedEnumOptions{});
    ASSERT_TRUE(cen.found);
    ASSERT_FALSE(cen.failure_could_win) << cen.worst_failure.BriefReport();
    EXPECT_NEAR(cen.team_cost, dec.team_cost, 1e-6 * std::abs(dec.team_cost));
    EXPECT_NEAR(cen.theta, dec.theta, 1e-6 * dec.theta);
    // The winner's Ipopt solution is feasible: bounds and the equal-TOT rows.
    EXPECT_LT(cen.report.constraint_violation, 1e-8) << cen.report.BriefReport();
    EXPECT_LT(cen.relative_tot_residual, 1e-8);
    EXPECT_EQ(cen.combinations, cen.interval_infeasible + cen.bound_pruned + cen.solved);
    // The combination found costs what the coordination functions say at its theta (Ipopt
    // meets the speed bounds to 1e-8, so an optimum at an interval end may sit that far
    // outside it: project it back first).
    double at = cen.theta;
    for (const Interval& iv : team_feasible_set(fs))
      if (at < iv.lo && iv.lo - at <= 1e-8 * at) at = iv.lo;
      else if (at > iv.hi && at - iv.hi <= 1e-8 * at) at = iv.hi;
    EXPECT_NEAR(team_cost(fs, at), cen.team_cost, 1e-6 * std::abs(cen.team_cost));

    ++compared;
    // Exhaustive search (no bound) reaches the same optimum and solves every combination whose
    // intervals meet (on the smaller instances: it is k^N Ipopt solves).
    if (cen.combinations > 400) continue;
    CentralizedEnumOptions exhaustive;
    exhaustive.branch_and_bound = false;
    const CombinationSearch all = search_combinations(fs, s.vehicles, exhaustive);
    EXPECT_EQ(all.bound_pruned, 0);
    EXPECT_EQ(all.solved + all.interval_infeasible, all.combinations);
    EXPECT_NEAR(all.team_cost, dec.team_cost, 1e-6 * std::abs(dec.team_cost));
    EXPECT_GE(all.solved, cen.solved);
    ++exhaustive_runs;
  }
  EXPECT_EQ(compared, 24);
  EXPECT_GT(with_fuel, 0);
  EXPECT_GT(with_extension, 0);
  EXPECT_GT(exhaustive_runs, 0);
  std::cout << "compared 24 instances, " << with_fuel << " with w_F > 0, " << with_extension
            << " needing extension pieces\n";
}

// End to end: the two formulations plan the same TOT and the same paths.
TEST(CentralizedEnum, PlansLikeDecoupledEndToEnd) {
  std::vector<Scenario> scenarios = {load_scenario(magicc_path())};
  for (unsigned seed : {3u, 8u, 13u}) scenarios.push_back(small_scenario(seed, 3, 4));
  for (const Scenario& s : scenarios) {
    SCOPED_TRACE(s.name);
    const PlanningState st = PlanningState::initial(s);
    const TeamPlan d = DecoupledFormulation().plan(s, st);
    const TeamPlan c = CentralizedEnumFormulation().plan(s, st);
    EXPECT_EQ(c.formulation, "centralized-enum");
    EXPECT_NEAR(c.tot, d.tot, 1e-6 * d.tot);
    EXPECT_NEAR(team_cost(c.coordination, c.tot), team_cost(d.coordination, d.tot),
                1e-6 * team_cost(d.coordination, d.tot));
    EXPECT_NEAR(c.team_cost, d.team_cost, 1e-6 * d.team_cost);
    ASSERT_EQ(c.vehicles.size(), d.vehicles.size());
    for (size_t i = 0; i < c.vehicles.size(); ++i) {
      EXPECT_EQ(c.vehicles[i].candidate, d.vehicles[i].candidate) << "vehicle " << i;
      EXPECT_EQ(c.vehicles[i].extended, d.vehicles[i].extended) << "vehicle " << i;
    }
    EXPECT_GE(c.solver_calls, 1);
    ASSERT_FALSE(c.solver_reports.empty());
    EXPECT_TRUE(c.solver_reports.back().ok());
    EXPECT_LT(c.solver_reports.back().constraint_violation, 1e-8);
    // Uplink: state and every known threat from each vehicle; downlink: each plan.
    const size_t n = s.vehicles.size(), m = st.known_threats.size();
    size_t down = 0;
    for (const VehiclePlan& v : c.vehicles) down += 8 + 16 * v.waypoints.size() + 16;
    EXPECT_EQ(c.communication_bytes, n * (4 + 64 + 4 + 32 * m) + down);
  }
}

TEST(CombinationNlp, AnalyticDerivativesMatchFiniteDifferences) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    SCOPED_TRACE(testing::Message() << "trial " << trial);
    std::vector<CombinationTerm> terms;
    const int n = 2 + trial % 4;
    for (int i = 0; i < n; ++i) {
      CoordinationPiece p;
      const double L = 50 + 100 * u(rng), vmin = 1.0, vmax = 1.3;
      p.length = L;
      p.tot_min = 10 + L / vmax;
      p.tot_max = 10 + L / vmin;
      p.a = L * u(rng);
      p.b = u(rng);
      p.c = trial % 2 ? 1e4 * u(rng) * L : 0.0;
      terms.push_back(combination_term(p, 10.0));
    }
    const CombinationNlp nlp(terms, 10.0);
    Eigen::VectorXd x(nlp.num_variables());
    nlp.initial_point(x);
    for (int c = 0; c < x.size(); ++c) x(c) *= 0.8 + 0.4 * u(rng);  // anywhere, feasible or not
    const DerivativeCheck d = check_derivatives(nlp, x);
    EXPECT_LT(d.max_grad_rel_err, 1e-5);
    EXPECT_LT(d.max_jac_rel_err, 1e-5);
    EXPECT_LT(d.max_hess_rel_err, 1e-5);
  }
}

// A combination whose TOT intervals do not overlap, forced into Ipopt, must come back as a
// failure, never as a solution.
TEST(CombinationNlp, InfeasibleCombinationIsReportedAsFailure) {
  CoordinationPiece a, b;
  a.length = 100.0, a.tot_min = 100.0 / 1.3, a.tot_max = 100.0 / 1.0;  // [76.9, 100] s
  b.length = 200.0, b.tot_min = 200.0 / 1.3, b.tot_max = 200.0 / 1.0;  // [153.8, 200] s
  a.b = b.b = 0.1;
  const CombinationNlp nlp({combination_term(a, 0.0), combination_term(b, 0.0)}, 0.0);
  EXPECT_FALSE(nlp.intervals_intersect());
  const NlpSolution sol = solve_with_ipopt(nlp);
  EXPECT_FALSE(sol.report.ok()) << sol.report.BriefReport();
  EXPECT_NE(sol.report.status, SolverStatus::Converged);
  EXPECT_GT(max_constraint_violation(nlp, sol.x), 1e-6) << sol.report.BriefReport();

  // The search skips such a combination without a solve, and counts it.
  const std::vector<CoordinationFunction> fs = {CoordinationFunction(0, 0.0, {a}),
                                                CoordinationFunction(1, 0.0, {b})};
  VehicleSpec v;
  v.v_min = 1.0, v.v_max = 1.3;
  const CombinationSearch search = search_combinations(fs, {v, v}, CentralizedEnumOptions{});
  EXPECT_FALSE(search.found);
  EXPECT_EQ(search.combinations, 1);
  EXPECT_EQ(search.interval_infeasible, 1);
  EXPECT_EQ(search.solved, 0);
}

// When the combination that may be optimal is not solved, there is no plan, only the report.
TEST(CentralizedEnum, FailedSolveOfBestCombinationIsPlanningError) {
  const Scenario s = small_scenario(4, 2, 3);
  CentralizedEnumOptions o;
  o.ipopt.max_iter = 1;  // the smallest limit the option allows: every solve stops unconverged
  try {
    CentralizedEnumFormulation(o).plan(s, PlanningState::initial(s));
    FAIL() << "expected a PlanningError";
  } catch (const PlanningError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("Ipopt did not solve"), std::string::npos) << msg;
    EXPECT_NE(msg.find("MaxIterations"), std::string::npos) << msg;
  }
}

TEST(CentralizedEnum, CombinationLimitGivesClearError) {
  const Scenario s = small_scenario(5, 3, 5);
  CentralizedEnumOptions o;
  o.max_combinations = 10;
  try {
    CentralizedEnumFormulation(o).plan(s, PlanningState::initial(s));
    FAIL() << "expected a CombinationLimitError";
  } catch (const CombinationLimitError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("N = 3"), std::string::npos) << msg;
    EXPECT_NE(msg.find("k^N"), std::string::npos) << msg;
    EXPECT_NE(msg.find("max_combinations = 10"), std::string::npos) << msg;
    EXPECT_EQ(e.limit(), 10.0);
    // The exact size of the search declined: the product of the pieces' counts, loiter-loop
    // pieces included.
    const PlanningState st = PlanningState::initial(s);
    CandidateStage stage = build_candidate_stage(s, st);
    const TeamCoordination tc = build_team_coordination(s, st, stage);
    double product = 1.0;
    for (const CoordinationFunction& f : tc.functions) product *= static_cast<double>(f.pieces().size());
    EXPECT_EQ(e.combinations(), product);
    EXPECT_NE(msg.find(fmt::format("give {:.0f} combinations", product)), std::string::npos) << msg;
  }
}

// Oracle for the search's node count: the prefixes (a piece for each of vehicles 0..d) whose
// TOT intervals meet and leave every later vehicle a piece meeting them, counted by depth.
void count_open_prefixes(const std::vector<CoordinationFunction>& fs, size_t d, double lo, double hi,
                         std::vector<long long>& by_depth) {
  for (const CoordinationPiece& p : fs[d].pieces()) {
    const double l = std::max(lo, p.tot_min), h = std::min(hi, p.tot_max);
    if (l > h) continue;
    bool open = true;
    for (size_t j = d + 1; j < fs.size() && open; ++j)
      open = std::any_of(fs[j].pieces().begin(), fs[j].pieces().end(),
                         [&](const CoordinationPiece& q) { return std::max(l, q.tot_min) <= std::min(h, q.tot_max); });
    if (!open) continue;
    ++by_depth[d];
    if (d + 1 < fs.size()) count_open_prefixes(fs, d + 1, l, h, by_depth);
  }
}

// The plan carries the search's own counts. The space is the product of the piece counts; each
// evaluated combination is one Ipopt solve; the exhaustive search enters exactly the open
// prefixes and solves every open complete combination, and branch and bound does no more.
TEST(CentralizedEnum, PlanCarriesTheSearchCounts) {
  for (const auto& [seed, vehicles, k] : {std::tuple{3u, 2, 3}, std::tuple{8u, 3, 2}}) {
    const Scenario s = small_scenario(seed, vehicles, k);
    SCOPED_TRACE(testing::Message() << "seed " << seed << ", N = " << vehicles << ", k = " << k);
    const PlanningState st = PlanningState::initial(s);
    CentralizedEnumOptions exhaustive;
    exhaustive.branch_and_bound = false;
    const TeamPlan all = CentralizedEnumFormulation(exhaustive).plan(s, st);
    const TeamPlan bnb = CentralizedEnumFormulation().plan(s, st);
    // The counts as the plans report them, by name.
    struct Counts {
      double combinations;
      long long evaluated, nodes;
    };
    auto counts = [](const TeamPlan& p) {
      const PlanProperties& q = p.properties;
      EXPECT_TRUE(q.real("combinations") && q.count("combinations_evaluated") && q.count("search_nodes"));
      return Counts{q.real("combinations").value_or(-1.0), q.count("combinations_evaluated").value_or(-1),
                    q.count("search_nodes").value_or(-1)};
    };
    const Counts a = counts(all), b = counts(bnb);

    double product = 1.0;
    for (const CoordinationFunction& f : all.coordination) product *= static_cast<double>(f.pieces().size());
    EXPECT_EQ(a.combinations, product);
    EXPECT_EQ(b.combinations, product);  // the same pieces
    EXPECT_EQ(a.evaluated, all.solver_calls);
    EXPECT_EQ(b.evaluated, bnb.solver_calls);

    std::vector<long long> by_depth(all.coordination.size(), 0);
    count_open_prefixes(all.coordination, 0, -kInf, kInf, by_depth);
    long long nodes = 0;
    for (long long n : by_depth) nodes += n;
    EXPECT_EQ(a.nodes, nodes);
    EXPECT_EQ(a.evaluated, by_depth.back());
    EXPECT_LE(b.nodes, a.nodes);
    EXPECT_LE(b.evaluated, a.evaluated);
    EXPECT_GE(b.evaluated, 1);

    for (const TeamPlan* p : {&all, &bnb}) {
      EXPECT_TRUE(std::isfinite(p->timing.search_ms));
      EXPECT_LE(p->timing.search_ms, p->timing.coordination_ms);
    }
    // The decoupled method searches no combinations; its team-level step is the TOT solve.
    const TeamPlan d = DecoupledFormulation().plan(s, st);
    EXPECT_FALSE(d.properties.find("combinations"));
    EXPECT_TRUE(std::isfinite(d.timing.search_ms));
    EXPECT_LE(d.timing.search_ms, d.timing.coordination_ms);
  }
}

// --- centralized-trajectory ------------------------------------------------------------------

// A path pulled straight by its length cost against a harmless threat with a large lethal
// radius: the keep-out rows, and nothing else, hold it at the radius.
TEST(JointTrajectoryNlp, KeepOutRowsHoldSamplesAtTheLethalRadius) {
  Threat t;
  t.position = Vec2(5, 5);
  t.strength = 1e-12;
  t.lethal_radius = 2.0;
  CostParameters w;
  w.w_L = 1.0, w.w_T = 1.0, w.v_ref = 1.1;
  const std::vector<Vec2> wp = {Vec2(0, 5), Vec2(3, 7.5), Vec2(7, 7.5), Vec2(10, 5)};
  const std::vector<TrajectoryNlpVehicle> vs = {{wp, 0.0, 1.1, 1.0, 1.2, w}};
  const Rect field{0, 0, 10, 10};
  const double theta0 = polyline_length(wp) / 1.1;
  const JointTrajectoryNlp probe(vs, {t}, 1e-3, field, 0.0, theta0, 8);
  Eigen::VectorXd x0(probe.num_variables());
  probe.initial_point(x0);
  const std::vector<KeepOutRow> rows = probe.samples_within(x0, 3.0);
  ASSERT_FALSE(rows.empty());
  const JointTrajectoryNlp nlp(vs, {t}, 1e-3, field, 0.0, theta0, 8, rows);
  const NlpSolution sol = solve_with_ipopt(nlp);
  ASSERT_TRUE(sol.report.ok()) << sol.report.BriefReport();
  EXPECT_LT(sol.report.constraint_violation, 1e-8);
  EXPECT_TRUE(nlp.samples_within(sol.x, 1.0 - 1e-7).empty());   // none inside
  EXPECT_FALSE(nlp.samples_within(sol.x, 1.0 + 1e-6).empty());  // some on the circle
  EXPECT_LT(nlp.model_length(nlp.waypoints(sol.x, 0)), polyline_length(wp));
  // Without the rows the same solve goes through the threat.
  const JointTrajectoryNlp free_nlp(vs, {t}, 1e-3, field, 0.0, theta0, 8);
  const NlpSolution free_sol = solve_with_ipopt(free_nlp);
  ASSERT_TRUE(free_sol.report.ok()) << free_sol.report.BriefReport();
  EXPECT_FALSE(free_nlp.samples_within(free_sol.x, 1.0).empty());
}

void expect_trajectory_plan_sound(const Scenario& s, bool expect_improvement,
                                  const CentralizedTrajectoryOptions& options = {}) {
  const PlanningState st = PlanningState::initial(s);
  const TeamPlan d = DecoupledFormulation().plan(s, st);
  const TeamPlan c = CentralizedTrajectoryFormulation(options).plan(s, st);
  SCOPED_TRACE(c.notes);
  EXPECT_EQ(c.formulation, "centralized-trajectory");
  // Never worse than its starting point, both costed by the scenario's own rule.
  EXPECT_LE(c.team_cost, d.team_cost * (1.0 + 1e-12));
  double recomputed = 0.0;
  for (const VehiclePlan& v : c.vehicles) {
    // The exposure reported is the flown trajectory's (at a tighter arc tolerance here).
    double e = 0.0;
    for (const PathSegment& seg : v.trajectory.segments())
      e += path_segment_exposure(st.known_threats, seg, s.distance_floor(), 1e-12);
    EXPECT_NEAR(v.exposure, e, 1e-7 * e);
    recomputed +=
        path_cost(cost_parameters(s, s.vehicles[v.vehicle]), v.trajectory.length(), e, v.speed);
    EXPECT_GE(v.speed, s.vehicles[v.vehicle].v_min);
    EXPECT_LE(v.speed, s.vehicles[v.vehicle].v_max);
  }
  EXPECT_NEAR(c.team_cost, recomputed, 1e-9 * recomputed);
  size_t down = 0;
  for (const VehiclePlan& v : c.vehicles) down += 8 + 16 * v.waypoints.size() + 16;
  EXPECT_EQ(c.communication_bytes,
            s.vehicles.size() * (4 + 64 + 4 + 32 * st.known_threats.size()) + down);
  EXPECT_GT(c.solver_calls, d.solver_calls);  // the decoupled start's, then Ipopt's
  EXPECT_GE(c.timing.total_ms, c.timing.coordination_ms);
  const bool fell_back = c.notes.find("returned the decoupled plan") != std::string::npos;
  if (expect_improvement) {
    EXPECT_FALSE(fell_back);
  }
  std::cout << s.name << ": decoupled " << d.team_cost << ", centralized-trajectory " << c.team_cost
            << (fell_back ? " (" + c.notes + ")" : std::string()) << "\n";
  if (fell_back) {
    // The fallback contract: exactly the decoupled plan (the same deterministic planner on the
    // same state), relabelled.
    EXPECT_EQ(c.team_cost, d.team_cost);
    EXPECT_EQ(c.tot, d.tot);
    ASSERT_EQ(c.vehicles.size(), d.vehicles.size());
    for (size_t i = 0; i < c.vehicles.size(); ++i) {
      EXPECT_EQ(c.vehicles[i].candidate, d.vehicles[i].candidate) << i;
      EXPECT_EQ(c.vehicles[i].speed, d.vehicles[i].speed) << i;
      EXPECT_EQ(c.vehicles[i].cost, d.vehicles[i].cost) << i;
      EXPECT_EQ(c.vehicles[i].waypoints, d.vehicles[i].waypoints) << i;
    }
  } else {
    EXPECT_LT(c.team_cost, d.team_cost);
    // Equal TOTs: the speed fixing gives every vehicle the trajectory's true length over
    // theta - t0, so the arrivals agree to the fixed point's 1e-13 relative (1e-6 s here).
    EXPECT_LT(tot_spread(c.vehicles), 1e-6);
    for (const VehiclePlan& v : c.vehicles) {
      EXPECT_NEAR(v.tot, c.tot, 1e-6);
      EXPECT_NEAR(v.trajectory.end_time(), c.tot, 1e-6);
      for (const Threat& t : st.known_threats)
        for (size_t k = 0; k + 1 < v.waypoints.size(); ++k)
          EXPECT_GE(point_segment_distance(t.position, v.waypoints[k], v.waypoints[k + 1]),
                    t.lethal_radius);
    }
    // The plan comes from a converged solve, which is feasible.
    int converged = 0;
    for (const SolverReport& r : c.solver_reports) {
      if (r.solver != "ipopt" || !r.ok()) continue;
      ++converged;
      EXPECT_LT(r.constraint_violation, 1e-8) << r.BriefReport();
    }
    EXPECT_GE(converged, 1);
  }
}

TEST(CentralizedTrajectory, ImprovesMagiccLabWithEqualTots) {
  expect_trajectory_plan_sound(load_scenario(magicc_path()), true);
}

TEST(CentralizedTrajectory, SubdivisionsAndMoveLimitKeepThePlanSound) {
  const Scenario s = load_scenario(magicc_path());
  CentralizedTrajectoryOptions o;
  o.move_limit = 0.05;
  expect_trajectory_plan_sound(s, true, o);
  // Subdivided segments change what the three-point rule measures, so improvement is not
  // guaranteed; soundness is.
  o.move_limit = 0.0;
  o.subdivisions = 1;
  expect_trajectory_plan_sound(s, false, o);
  std::string why;
  o.move_limit = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("move_limit"), std::string::npos) << why;
}

TEST(CentralizedTrajectory, NeverCostsMoreThanDecoupledOnRandomInstances) {
  for (unsigned seed : {2u, 7u, 11u, 19u}) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    expect_trajectory_plan_sound(small_scenario(seed, 2 + seed % 2, 4), false);
  }
}

// --- cti compare -----------------------------------------------------------------------------

struct CapturedRun {
  int rc = 0;
  std::string out, err;
};

CapturedRun run_compare(const CompareArgs& a) {
  std::ostringstream out, err;
  CommandIo io{out, err};
  CapturedRun r;
  r.rc = run_guarded(io, [&] { return cmd_compare(a, io); });
  r.out = out.str();
  r.err = err.str();
  return r;
}

TEST(CompareCommand, TabulatesFormulationsAndWritesJson) {
  const std::string json = std::string(CTI_BINARY_DIR) + "/test_centralized_compare.json";
  std::filesystem::remove(json);
  CompareArgs a;
  a.scenario = magicc_path();
  a.formulations = {"decoupled", "centralized-enum", "independent"};
  a.json_out = json;
  const CapturedRun r = run_compare(a);
  ASSERT_EQ(r.rc, kExitOk) << r.out << r.err;
  for (const char* f : {"decoupled", "centralized-enum", "independent", "gap (%)"})
    EXPECT_NE(r.out.find(f), std::string::npos) << r.out;
  std::ifstream in(json);
  const nlohmann::json doc = nlohmann::json::parse(in);
  ASSERT_EQ(doc["rows"].size(), 3u);
  EXPECT_EQ(doc["scenario"], "magicc_lab");
  double best = kInf;
  for (const auto& row : doc["rows"]) {
    ASSERT_TRUE(row["ok"].get<bool>()) << row.dump();
    for (const char* key : {"formulation", "error", "team_cost", "tot", "tot_spread", "plan_ms",
                            "solver_calls", "communication_bytes", "gap"})
      EXPECT_TRUE(row.contains(key)) << key;
    best = std::min(best, row["team_cost"].get<double>());
  }
  for (const auto& row : doc["rows"])
    EXPECT_NEAR(row["gap"].get<double>(), 100.0 * (row["team_cost"].get<double>() - best) / best,
                1e-9);
  // decoupled and centralized-enum agree, so both have the smallest gap.
  EXPECT_NEAR(doc["rows"][0]["team_cost"].get<double>(), doc["rows"][1]["team_cost"].get<double>(),
              1e-6 * best);
  EXPECT_GT(doc["rows"][2]["tot_spread"].get<double>(), doc["rows"][0]["tot_spread"].get<double>());
}

TEST(CompareCommand, UnknownFormulationIsBadInput) {
  CompareArgs a;
  a.scenario = magicc_path();
  a.formulations = {"decoupled", "nonsense"};
  const CapturedRun r = run_compare(a);
  EXPECT_EQ(r.rc, kExitBadInput);
  EXPECT_NE(r.err.find("nonsense"), std::string::npos) << r.err;
}

// Without extension and without a common TOT (two vehicles whose only roads are 3 m and 18 m
// long at 1-1.5 m/s), the coordinated formulations fail in their rows while the independent
// one still plans: exit 0. With only failing ones: exit 3.
TEST(CompareCommand, FailuresAreRowsAndAllFailingIsNoPlan) {
  const std::string file = std::string(CTI_SOURCE_DIR) + "/tests/data/no_common_tot_without_extension.yaml";
  const Scenario s = load_scenario(file);
  ASSERT_THROW(DecoupledFormulation().plan(s, PlanningState::initial(s)), PlanningError);
  CompareArgs a;
  a.scenario = file;
  a.formulations = {"decoupled", "centralized-enum", "independent"};
  a.json_out = std::string(CTI_BINARY_DIR) + "/test_centralized_compare_failures.json";
  std::filesystem::remove(a.json_out);
  CapturedRun r = run_compare(a);
  EXPECT_EQ(r.rc, kExitOk) << r.out << r.err;
  EXPECT_NE(r.out.find("planning failed"), std::string::npos) << r.out;
  std::ifstream in(a.json_out);
  const nlohmann::json doc = nlohmann::json::parse(in);
  ASSERT_EQ(doc["rows"].size(), 3u);
  int failed = 0;
  for (const auto& row : doc["rows"]) {
    if (row["formulation"] == "independent") {
      EXPECT_TRUE(row["ok"].get<bool>()) << row.dump();
    } else {
      EXPECT_FALSE(row["ok"].get<bool>()) << row.dump();
      EXPECT_NE(row["error"].get<std::string>().find("do not overlap"), std::string::npos) << row.dump();
      ++failed;
    }
  }
  EXPECT_EQ(failed, 2);
  a.formulations = {"decoupled", "centralized-enum"};
  r = run_compare(a);
  EXPECT_EQ(r.rc, kExitNoPlan) << r.out << r.err;
}

}  // namespace
}  // namespace cti
