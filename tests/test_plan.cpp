// Coordination functions, the team-optimal TOT and the decoupled plan (`cti plan`).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "core/network/message_codec.hpp"
#include "core/model/input_error.hpp"
#include "core/model/planning_error.hpp"
#include "core/model/scenario_io.hpp"
#include "formulations/centralized_enum.hpp"
#include "formulations/centralized_trajectory.hpp"
#include "formulations/builtin.hpp"
#include "core/coordination/team_tot.hpp"
#include "core/trajectory/flown_path.hpp"
#include "experiments/commands/commands.hpp"
#include "experiments/runner/experiment.hpp"
#include "experiments/runner/runner.hpp"
#include "formulations/decoupled.hpp"
#include "formulations/independent.hpp"
#include "test_support.hpp"

namespace cti {
namespace {

using testing_support::random_scenario;
using testing_support::source_path;

// Random coordination functions with pieces a + b tau + c / tau^2 on random intervals.
std::vector<CoordinationFunction> random_functions(std::mt19937& rng, int vehicles, int pieces,
                                                   bool fuel, double t0 = 0.0) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<CoordinationFunction> fs;
  for (int i = 0; i < vehicles; ++i) {
    std::vector<CoordinationPiece> ps;
    for (int p = 0; p < pieces; ++p) {
      CoordinationPiece c;
      const double L = 80 + 60 * u(rng);
      const double vmin = 1.0, vmax = 1.3;
      c.tot_min = t0 + L / vmax;
      c.tot_max = t0 + L / vmin;
      c.a = L * u(rng);
      c.b = 0.5 * u(rng);
      c.c = fuel ? 2e5 * u(rng) * L : 0.0;
      c.candidate = p;
      ps.push_back(c);
    }
    fs.emplace_back(i, t0, ps);
  }
  return fs;
}

TEST(TeamTot, ExactAndNloptAgreeWithoutFuel) {
  std::mt19937 rng(11);
  int solved = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const auto fs = random_functions(rng, 2 + trial % 4, 3 + trial % 5, false, trial % 3 * 50.0);
    if (team_feasible_set(fs).empty()) continue;
    const TotSolution ex = solve_team_tot(fs, TotMethod::Exact);
    ScalarMinimizerOptions o;
    o.algorithm = "LN_COBYLA";
    const TotSolution nl = solve_team_tot(fs, TotMethod::NLopt, o);
    SCOPED_TRACE(testing::Message() << "trial " << trial << ": exact " << ex.theta << " / " << ex.team_cost
                                    << ", nlopt " << nl.theta << " / " << nl.team_cost);
    ASSERT_TRUE(ex.report.ok());
    ASSERT_TRUE(nl.report.ok()) << nl.report.BriefReport();
    EXPECT_NEAR(nl.team_cost, ex.team_cost, 1e-6 * std::abs(ex.team_cost));
    EXPECT_NEAR(nl.theta, ex.theta, 1e-6 * ex.theta);
    ++solved;
  }
  EXPECT_GT(solved, 100);
}

TEST(TeamTot, ExactAndNloptMatchDenseGridWithFuel) {
  std::mt19937 rng(5);
  int solved = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const auto fs = random_functions(rng, 2 + trial % 3, 4, true);
    const auto set = team_feasible_set(fs);
    if (set.empty()) continue;
    ScalarMinimizerOptions o;
    o.algorithm = "LN_COBYLA";
    const TotSolution nl = solve_team_tot(fs, TotMethod::NLopt, o);
    ASSERT_EQ(nl.report.solver, "nlopt:LN_COBYLA");
    // Auto is the closed-form solver: crossings of each vehicle's pieces, then the convex
    // minimum of every cell.
    const TotSolution ex = solve_team_tot(fs, TotMethod::Exact);
    ASSERT_EQ(ex.report.solver, "exact");
    // Oracle: a dense grid over the feasible set, then golden-section search within one grid
    // step of its best point (the sum is unimodal at that scale), and every interval end.
    double best = std::numeric_limits<double>::infinity(), best_x = 0;
    Interval best_iv{};
    const int n = 20000;
    for (const Interval& iv : set)
      for (int k = 0; k <= n; ++k) {
        const double x = iv.lo + (iv.hi - iv.lo) * k / n;
        const double f = team_cost(fs, x);
        if (f < best) best = f, best_x = x, best_iv = iv;
      }
    // The sum jumps down where a piece's interval begins: evaluate every interval end too.
    for (const CoordinationFunction& f : fs)
      for (const CoordinationPiece& p : f.pieces())
        for (double x : {p.tot_min, p.tot_max})
          for (const Interval& iv : set)
            if (iv.contains(x) && team_cost(fs, x) < best) best = team_cost(fs, x), best_x = x, best_iv = iv;
    const double h = (best_iv.hi - best_iv.lo) / n;
    double lo = std::max(best_iv.lo, best_x - h), hi = std::min(best_iv.hi, best_x + h);
    const double g = (std::sqrt(5.0) - 1) / 2;
    for (int it = 0; it < 200; ++it) {
      const double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
      (team_cost(fs, x1) < team_cost(fs, x2) ? hi : lo) = (team_cost(fs, x1) < team_cost(fs, x2) ? x2 : x1);
    }
    if (team_cost(fs, 0.5 * (lo + hi)) < best) best_x = 0.5 * (lo + hi), best = team_cost(fs, best_x);
    SCOPED_TRACE(testing::Message() << "trial " << trial << ": grid " << best_x << " / " << best << ", nlopt "
                                    << nl.theta << " / " << nl.team_cost);
    EXPECT_LE(nl.team_cost, best * (1 + 1e-9));
    EXPECT_NEAR(nl.team_cost, best, 1e-6 * std::abs(best));
    // The exact solver is never worse than the refined grid, and its objective is the team
    // cost at its theta.
    EXPECT_LE(ex.team_cost, best * (1 + 1e-12)) << "exact " << ex.theta << " / " << ex.team_cost;
    EXPECT_NEAR(ex.team_cost, best, 1e-9 * std::abs(best));
    EXPECT_EQ(ex.team_cost, team_cost(fs, ex.theta));
    ++solved;
  }
  EXPECT_GT(solved, 20);
}

TEST(TeamTot, FeasibleSetIsIntersectionOfUnions) {
  CoordinationPiece a, b, c;
  a.tot_min = 10, a.tot_max = 20;
  b.tot_min = 30, b.tot_max = 40;
  c.tot_min = 15, c.tot_max = 35;
  const std::vector<CoordinationFunction> fs = {CoordinationFunction(0, 0, {a, b}),
                                                CoordinationFunction(1, 0, {c})};
  const auto set = team_feasible_set(fs);
  ASSERT_EQ(set.size(), 2u);
  EXPECT_EQ(set[0], (Interval{15, 20}));
  EXPECT_EQ(set[1], (Interval{30, 35}));
}

TEST(TeamTot, EmptyFeasibleSetNamesVehiclesAndRanges) {
  CoordinationPiece a, b;
  a.tot_min = 10, a.tot_max = 20;
  b.tot_min = 30, b.tot_max = 40;
  const std::vector<CoordinationFunction> fs = {CoordinationFunction(0, 0, {a}), CoordinationFunction(1, 0, {b})};
  const std::string msg = describe_infeasibility(fs, {"alpha", "bravo"});
  EXPECT_NE(msg.find("alpha ([10, 20] s) and bravo ([30, 40] s) do not overlap (gap 10 s)"), std::string::npos) << msg;
  EXPECT_THROW(solve_team_tot(fs, TotMethod::Exact), PlanningError);
}

// phi_i is the minimum over candidates of J(P, v) at v = L / tau, independently recomputed.
TEST(CoordinationFunction, EqualsDirectCostOfCheapestFeasibleCandidate) {
  const Scenario s = random_scenario(3, 40, 1);
  const DecoupledFormulation f;
  const TeamPlan plan = f.plan(s, PlanningState::initial(s));
  const CoordinationFunction& phi = plan.coordination[0];
  const CostParameters w = cost_parameters(s, s.vehicles[0]);
  for (const CoordinationPiece& p : phi.pieces()) {
    for (double q : {0.0, 0.3, 0.77, 1.0}) {
      const double th = p.tot_min + q * (p.tot_max - p.tot_min);
      const double v = p.length / th;
      EXPECT_NEAR(p.cost(th, 0.0), path_cost(w, p.length, p.exposure, v), 1e-9 * p.cost(th, 0.0));
    }
  }
  for (int k = 0; k < 50; ++k) {
    const double th = 60 + k * 2.0;
    double best = std::numeric_limits<double>::infinity();
    for (const CoordinationPiece& p : phi.pieces())
      if (th >= p.tot_min && th <= p.tot_max) best = std::min(best, path_cost(w, p.length, p.exposure, p.length / th));
    if (std::isinf(best)) EXPECT_TRUE(std::isinf(phi(th)));
    else EXPECT_NEAR(phi(th), best, 1e-9 * best);
  }
}

// A candidate that passes its target before its end (out past it and back) would arrive at
// that pass: it is cut short there, straight to the target, and its piece is that path's.
TEST(CoordinationFunction, ACandidateThatPassesItsTargetEarlyIsCutShort) {
  Scenario s = random_scenario(3, 0, 1);
  VehicleSpec& v = s.vehicles[0];
  v.start = Vec2(10.0, 50.0);
  v.start_heading = 0.0;
  v.target = Vec2(50.0, 50.0);
  v.capture_radius = 0.5;
  const std::vector<Threat> none;
  const FlightEnvironment env = flight_environment(s, none);
  CandidatePath past;
  past.waypoints = {v.start, Vec2(70.0, 50.0), Vec2(70.0, 70.0), v.target};
  const CoordinationFunction f = build_coordination_function(0, v, PlanningState::initial(s).vehicles[0], 0.0, {past},
                                                             cost_parameters(s, v), env, CoordinationOptions{});
  ASSERT_EQ(f.pieces().size(), 1u);
  const FlownPath& flown = *f.pieces()[0].flown;
  EXPECT_NEAR(flown.length, 40.0, 1e-9);  // the direct line: the only cut that does not pass early
  EXPECT_EQ(remaining_at_first_capture(flown.segments, v.target, v.capture_radius), 0.0);
}

TEST(CoordinationFunction, MessageRoundTripAndSize) {
  std::mt19937 rng(2);
  const auto fs = random_functions(rng, 1, 7, true, 12.5);
  const auto bytes = encode_coordination_function(fs[0]);
  EXPECT_EQ(bytes.size(), 16u + 40u * 7u);
  const CoordinationFunction back = decode_coordination_function(bytes);
  ASSERT_EQ(back.pieces().size(), 7u);
  EXPECT_EQ(back.t0(), 12.5);
  for (size_t i = 0; i < 7; ++i) {
    EXPECT_EQ(back.pieces()[i].a, fs[0].pieces()[i].a);
    EXPECT_EQ(back.pieces()[i].c, fs[0].pieces()[i].c);
    EXPECT_EQ(back.pieces()[i].tot_max, fs[0].pieces()[i].tot_max);
  }
  for (double th : {100.0, 120.0, 140.0}) EXPECT_EQ(back(th), fs[0](th));
  auto truncated = bytes;
  truncated.pop_back();
  EXPECT_THROW(decode_coordination_function(truncated), std::invalid_argument);
}

void expect_coordinated(const Scenario& s, const TeamPlan& plan) {
  ASSERT_EQ(plan.vehicles.size(), s.vehicles.size());
  for (const VehiclePlan& v : plan.vehicles) {
    const VehicleSpec& spec = s.vehicles[v.vehicle];
    SCOPED_TRACE(testing::Message() << s.name << " vehicle " << v.id << (v.extended ? " (jog)" : "") << " speed "
                                    << v.speed << " in [" << spec.v_min << ", " << spec.v_max << "], trajectory: "
                                    << v.trajectory_report.message);
    EXPECT_NEAR(v.tot, plan.tot, 1e-9 * plan.tot);
    EXPECT_GE(v.speed, spec.v_min);
    EXPECT_LE(v.speed, spec.v_max);
    // The trajectory really is flown in the planned time.
    EXPECT_NEAR(v.trajectory.end_time(), plan.tot, 1e-9 * plan.tot);
  }
  // The TOT solver's objective is the team cost of the trajectories flown.
  ASSERT_FALSE(plan.solver_reports.empty());
  EXPECT_NEAR(plan.solver_reports[0].objective, plan.team_cost, 1e-9 * std::abs(plan.team_cost));
  bool inside = false;
  for (const Interval& i : plan.feasible_tot) inside = inside || i.contains(plan.tot);
  EXPECT_TRUE(inside);
}

TEST(DecoupledPlan, EveryVehicleArrivesAtThetaStarWithinItsSpeedRange) {
  for (unsigned seed = 1; seed <= 12; ++seed) {
    Scenario s = random_scenario(seed, 30 + 5 * seed, 2 + seed % 4);
    s.planner.allow_extension = true;
    const TeamPlan plan = DecoupledFormulation().plan(s, PlanningState::initial(s));
    expect_coordinated(s, plan);
    EXPECT_EQ(plan.communication_bytes % 8, 0u);
  }
  const Scenario lab = load_scenario(source_path("experiments/scenarios/magicc_lab.yaml"));
  expect_coordinated(lab, DecoupledFormulation().plan(lab, PlanningState::initial(lab)));
}

TEST(DecoupledPlan, WithFuelTermStaysExactAndCoordinated) {
  Scenario s = random_scenario(4, 40, 3);
  s.weights.w_F = 0.5;
  const TeamPlan plan = DecoupledFormulation().plan(s, PlanningState::initial(s));
  ASSERT_FALSE(plan.solver_reports.empty());
  EXPECT_EQ(plan.solver_reports[0].solver, "exact");
  expect_coordinated(s, plan);
  // No TOT in the feasible set is cheaper (dense grid over it).
  for (const Interval& iv : plan.feasible_tot)
    for (int k = 0; k <= 2000; ++k) {
      const double th = iv.lo + (iv.hi - iv.lo) * k / 2000.0;
      EXPECT_GE(team_cost(plan.coordination, th), plan.team_cost * (1 - 1e-12)) << "theta " << th;
    }
}

TEST(DecoupledPlan, CommunicationBytesAreTheMessagesSent) {
  const Scenario s = random_scenario(8, 40, 3);
  const TeamPlan plan = DecoupledFormulation().plan(s, PlanningState::initial(s));
  size_t expected = 0;
  for (const CoordinationFunction& f : plan.coordination) expected += encode_coordination_function(f).size();
  // With extension allowed, one max-consensus double per vehicle counts the loiter loops, and
  // three per vehicle give the bound on the loop counts that can still pay.
  if (s.planner.allow_extension) expected += (8 + 3 * 8) * s.vehicles.size();
  EXPECT_EQ(plan.communication_bytes, expected);
}

// Two vehicles whose trips differ so much in length that no common time exists.
Scenario mismatched_pair() {
  Scenario s = random_scenario(21, 30, 2);
  s.vehicles[0].start = Vec2(5, 50);
  s.vehicles[0].target = Vec2(95, 50);
  s.vehicles[1].start = Vec2(80, 20);
  s.vehicles[1].target = Vec2(95, 25);
  s.vehicles[0].v_min = s.vehicles[1].v_min = 1.0;
  s.vehicles[0].v_max = s.vehicles[1].v_max = 1.2;
  s.threats.erase(std::remove_if(s.threats.begin(), s.threats.end(),
                                 [](const Threat& t) {
                                   return (t.position - Vec2(80, 20)).norm() < 5 ||
                                          (t.position - Vec2(95, 25)).norm() < 5;
                                 }),
                  s.threats.end());
  s.planner.k = 3;
  validate_scenario(s);
  return s;
}

TEST(DecoupledPlan, NoCommonTotIsAClearErrorWithoutExtension) {
  Scenario s = mismatched_pair();
  s.planner.allow_extension = false;
  try {
    DecoupledFormulation().plan(s, PlanningState::initial(s));
    FAIL() << "planned an infeasible mission";
  } catch (const PlanningError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("vehicles V0"), std::string::npos) << msg;
    EXPECT_NE(msg.find("and V1"), std::string::npos) << msg;
    EXPECT_NE(msg.find("do not overlap"), std::string::npos) << msg;
  }
}

TEST(DecoupledPlan, ExtensionMakesAnInfeasibleMissionFeasible) {
  Scenario s = mismatched_pair();
  s.planner.allow_extension = true;
  const TeamPlan plan = DecoupledFormulation().plan(s, PlanningState::initial(s));
  expect_coordinated(s, plan);
  EXPECT_TRUE(plan.vehicles[1].extended);
  EXPECT_FALSE(plan.vehicles[0].extended);
  // The short trip is lengthened by whole loiter loops of radius v_max / psi_dot_max.
  const VehiclePlan& v = plan.vehicles[1];
  ASSERT_GT(v.loops, 0);
  const double R = s.vehicles[1].v_max / s.vehicles[1].psi_dot_max;
  bool found = false;
  for (const CoordinationPiece& p : plan.coordination[1].pieces())
    if (!p.extension && p.candidate == v.candidate) {
      found = true;
      EXPECT_NEAR(v.length, p.length + 2.0 * M_PI * R * v.loops, 1e-9 * v.length);
    }
  EXPECT_TRUE(found);
}

TEST(DecoupledPlan, TheFullScaleTwinWithTheLabsWeightsPlansAsTheLab) {
  // magicc_full_scale is magicc_lab scaled by k = 12,600 (lengths and speeds; times and turn
  // rates kept) with the lab's weights and weights.length_scale k: every cost and decision must
  // be the lab's, the lengths k times its own.
  const std::string dir = std::string(CTI_SOURCE_DIR) + "/experiments/scenarios/";
  const Scenario lab = load_scenario(dir + "magicc_lab.yaml");
  const Scenario full = load_scenario(dir + "magicc_full_scale.yaml");
  const double k = 12600.0;
  const TeamPlan a = DecoupledFormulation().plan(lab, PlanningState::initial(lab));
  const TeamPlan b = DecoupledFormulation().plan(full, PlanningState::initial(full));
  EXPECT_NEAR(b.team_cost, a.team_cost, 1e-9 * a.team_cost);
  EXPECT_NEAR(b.tot, a.tot, 1e-9 * a.tot);
  ASSERT_EQ(a.vehicles.size(), b.vehicles.size());
  for (size_t i = 0; i < a.vehicles.size(); ++i) {
    SCOPED_TRACE("vehicle " + a.vehicles[i].id);
    EXPECT_EQ(b.vehicles[i].candidate, a.vehicles[i].candidate);
    EXPECT_EQ(b.vehicles[i].loops, a.vehicles[i].loops);
    EXPECT_NEAR(b.vehicles[i].length, k * a.vehicles[i].length, 1e-9 * k * a.vehicles[i].length);
    EXPECT_NEAR(b.vehicles[i].cost, a.vehicles[i].cost, 1e-9 * a.vehicles[i].cost);
  }
}

TEST(DecoupledPlan, ReplanningMidMissionOffsetsTheTimes) {
  const Scenario s = random_scenario(5, 40, 3);
  PlanningState st = PlanningState::initial(s);
  const TeamPlan first = DecoupledFormulation().plan(s, st);
  st.time = 17.0;
  for (size_t i = 0; i < s.vehicles.size(); ++i) {
    const TrajectoryState ts = first.vehicles[i].trajectory.at(17.0);
    st.vehicles[i] = {ts.position, ts.heading};
  }
  const TeamPlan second = DecoupledFormulation().plan(s, st);
  expect_coordinated(s, second);
  for (const CoordinationFunction& f : second.coordination) EXPECT_EQ(f.t0(), 17.0);
  // Halfway along the same roads, the team can still make (about) the same time.
  EXPECT_NEAR(second.tot, first.tot, 0.05 * first.tot);
}

TEST(IndependentPlan, EachVehicleFliesItsCheapestPathAtItsReferenceSpeed) {
  const Scenario s = random_scenario(6, 40, 3);
  const TeamPlan plan = IndependentFormulation().plan(s, PlanningState::initial(s));
  for (const VehiclePlan& v : plan.vehicles) {
    const VehicleSpec& spec = s.vehicles[v.vehicle];
    EXPECT_DOUBLE_EQ(v.speed, spec.v_mid());
    // Its cost is the lowest of its candidates' flown costs at that speed.
    const std::vector<Threat> known = s.known_threats();
    const FlightEnvironment env = flight_environment(s, known);
    const PlanningState st = PlanningState::initial(s);
    for (const CandidatePath& c : plan.candidates[v.vehicle]) {
      const FlownPath fp = flown_path_for(spec, st.vehicles[v.vehicle], c.waypoints, cost_parameters(s, spec), env);
      if (fp.safe()) {
        EXPECT_LE(v.cost, path_cost(cost_parameters(s, spec), fp.length, fp.exposure, v.speed) * (1 + 1e-12));
      }
    }
  }
}

TEST(Registry, BuildsEveryRegisteredFormulationByNameWithValidDefaults) {
  const auto& reg = builtin_formulations();
  for (const char* name : {"decoupled", "independent", "centralized-enum", "centralized-trajectory"})
    EXPECT_TRUE(reg.contains(name)) << name;
  for (const FormulationRegistry::Entry& e : reg.entries()) {
    SCOPED_TRACE(e.name);
    EXPECT_FALSE(e.summary.empty());
    const std::unique_ptr<Formulation> f = reg.create(e.name);
    ASSERT_TRUE(f);
    EXPECT_EQ(f->name(), e.name);
    EXPECT_EQ(e.make(reg.resolve(e.name, {}))->name(), e.name);
    for (const OptionDeclaration& o : e.options) {
      std::string why;
      EXPECT_TRUE(o.IsValid(&why)) << o.name << ": " << why;
      // The default survives its own text, so a file can restate it.
      EXPECT_EQ(o.parse(option_value_text(o.default_value)), o.default_value) << o.name;
    }
    std::string why;
    EXPECT_TRUE(reg.resolve(e.name, {}).IsValid(&why)) << why;
  }
  try {
    reg.create("decoupeld", {}, "--formulation");
    ADD_FAILURE() << "no error for an unknown name";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "--formulation");
    for (const FormulationRegistry::Entry& x : reg.entries())
      EXPECT_NE(e.problem().find(x.name), std::string::npos) << e.problem();
  }
}

// The declared defaults are the option structs' defaults, and settings reach the options.
TEST(Registry, SettingsReachTheFormulationsOptions) {
  const auto& reg = builtin_formulations();
  const CentralizedEnumOptions d;
  const CentralizedEnumOptions from_defaults = CentralizedEnumOptions::table().from(reg.resolve("centralized-enum", {}));
  EXPECT_EQ(from_defaults.max_combinations, d.max_combinations);
  EXPECT_EQ(from_defaults.branch_and_bound, d.branch_and_bound);
  EXPECT_EQ(from_defaults.ipopt.tol, d.ipopt.tol);
  EXPECT_EQ(from_defaults.ipopt.max_iter, d.ipopt.max_iter);
  const std::vector<FormulationSetting> settings = {
      {"centralized-enum", "max_combinations", "1000", "f.yaml", 3},
      {"centralized-enum", "branch_and_bound", "false", "f.yaml", 4},
      {"decoupled", "tot_method", "nlopt", "f.yaml", 6},
      {"centralized-enum", "max_combinations", "7", "--set", 0},  // a later one wins
  };
  reg.validate(settings);
  const CentralizedEnumOptions o = CentralizedEnumOptions::table().from(reg.resolve("centralized-enum", settings));
  EXPECT_EQ(o.max_combinations, 7);
  EXPECT_FALSE(o.branch_and_bound);
  EXPECT_EQ(DecoupledOptions::table().from(reg.resolve("decoupled", settings)).method, TotMethod::NLopt);
  const CentralizedTrajectoryOptions t = CentralizedTrajectoryOptions::table().from(reg.resolve("centralized-trajectory", {}));
  EXPECT_EQ(t.quadrature_points, CentralizedTrajectoryOptions{}.quadrature_points);
  EXPECT_EQ(t.tol, CentralizedTrajectoryOptions{}.tol);
  // Too few combinations allowed for magicc_lab (10 x 10 x 10): a PlanningError.
  const Scenario s = load_scenario(source_path("experiments/scenarios/magicc_lab.yaml"));
  EXPECT_THROW(reg.create("centralized-enum", settings)->plan(s, PlanningState::initial(s)), PlanningError);
}

TEST(Registry, BadSettingsNameTheFileLineKeyAndProblem) {
  const auto& reg = builtin_formulations();
  auto problem = [&](const FormulationSetting& s) -> InputError {
    try {
      reg.validate({s});
    } catch (const InputError& e) {
      return e;
    }
    ADD_FAILURE() << "no error for " << s.key() << " = " << s.value;
    return InputError("", 0, "", "");
  };
  InputError e = problem({"centralized-enum", "max_combinations", "0", "s.yaml", 12});
  EXPECT_EQ(e.file(), "s.yaml");
  EXPECT_EQ(e.line(), 12);
  EXPECT_EQ(e.key(), "formulation_options.centralized-enum.max_combinations");
  EXPECT_NE(e.problem().find("outside the allowed range [1,"), std::string::npos) << e.problem();
  e = problem({"centralized-enum", "max_combinations", "many", "s.yaml", 12});
  EXPECT_NE(e.problem().find("expected an integer, got 'many'"), std::string::npos) << e.problem();
  e = problem({"centralized-enum", "branch_and_bond", "true", "s.yaml", 13});
  EXPECT_NE(e.problem().find("unknown option 'branch_and_bond'"), std::string::npos) << e.problem();
  EXPECT_NE(e.problem().find("branch_and_bound"), std::string::npos) << e.problem();
  e = problem({"decoupled", "tot_method", "fastest", "s.yaml", 14});
  EXPECT_NE(e.problem().find("'fastest' is not one of exact, nlopt"), std::string::npos) << e.problem();
  e = problem({"independent", "k", "3", "s.yaml", 15});
  EXPECT_NE(e.problem().find("has no options"), std::string::npos) << e.problem();
  e = problem({"decoupeld", "tot_method", "exact", "s.yaml", 16});
  EXPECT_EQ(e.line(), 16);
  EXPECT_EQ(e.key(), "formulation_options.decoupeld");
  EXPECT_NE(e.problem().find("unknown formulation 'decoupeld'"), std::string::npos) << e.problem();
  e = problem({"centralized-trajectory", "keep_out_range", "inf", "s.yaml", 17});
  EXPECT_NE(e.problem().find("must be finite"), std::string::npos) << e.problem();
}

TEST(PlanCommand, WritesJsonWithTheDocumentedKeysAndFigures) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("cti_plan_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  std::ostringstream out, err;
  PlanArgs a;
  a.scenario = source_path("experiments/scenarios/magicc_lab.yaml");
  a.json_out = (dir / "plan.json").string();
  a.figures_dir = (dir / "figs").string();
  ASSERT_EQ(run_guarded({out, err}, [&] { return cmd_plan(a, {out, err}); }), kExitOk) << err.str();
  std::ifstream in(a.json_out);
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const char* k : {"formulation", "tot", "team_cost", "feasible_tot", "vehicles", "timing_ms", "communication_bytes"})
    EXPECT_TRUE(j.contains(k)) << k;
  for (const char* k : {"graph", "paths", "coordination", "total"}) EXPECT_TRUE(j["timing_ms"].contains(k)) << k;
  ASSERT_EQ(j["vehicles"].size(), 3u);
  for (const auto& v : j["vehicles"]) {
    for (const char* k : {"id", "chosen_candidate", "speed", "tot", "cost", "length", "exposure", "waypoints", "trajectory"})
      EXPECT_TRUE(v.contains(k)) << k;
    EXPECT_NEAR(v["tot"].get<double>(), j["tot"].get<double>(), 1e-6 * j["tot"].get<double>());
    EXPECT_NEAR(v["trajectory"]["length"].get<double>(), v["length"].get<double>(), 1e-9);
  }
  EXPECT_TRUE(fs::exists(dir / "figs" / "map.svg"));
  EXPECT_TRUE(fs::exists(dir / "figs" / "coordination.svg"));
  fs::remove_all(dir);
}

TEST(PlanCommand, BadInputExitsTwoAndWritesNothing) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("cti_plan_bad_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path scen = dir / "bad.yaml";
  std::ofstream(scen) << "field: {x_min: 0, y_min: 0, x_max: 10, y_max: 10}\nvehicles:\n"
                         "  - {id: A, start: [1, 1], v_min: 2, v_max: 1, psi_dot_max: 0.3, target: [9, 9]}\n";
  std::ostringstream out, err;
  PlanArgs a;
  a.scenario = scen.string();
  a.json_out = (dir / "plan.json").string();
  EXPECT_EQ(run_guarded({out, err}, [&] { return cmd_plan(a, {out, err}); }), kExitBadInput);
  EXPECT_NE(err.str().find("bad.yaml:3: vehicles[0].v_min"), std::string::npos) << err.str();
  EXPECT_FALSE(fs::exists(dir / "plan.json"));
  a.scenario = source_path("experiments/scenarios/magicc_lab.yaml");
  a.formulation = "nope";
  EXPECT_EQ(run_guarded({out, err}, [&] { return cmd_plan(a, {out, err}); }), kExitBadInput);
  EXPECT_FALSE(fs::exists(dir / "plan.json"));
  fs::remove_all(dir);
}


// formulation_options in a scenario file: kept as text with its line by the model layer,
// checked by the registry; `cti validate` reports file, line, key and problem (exit 2).
TEST(FormulationOptions, ScenarioFileSettingsAreCheckedWithTheirLine) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("cti_fopt_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string base =
      "field: {x_min: 0, y_min: 0, x_max: 10, y_max: 10}\n"
      "vehicles:\n"
      "  - {id: A, start: [1, 1], v_min: 1, v_max: 2, psi_dot_max: 0.3, target: [9, 9]}\n"
      "formulation_options:\n"
      "  decoupled: {tot_method: nlopt}\n"
      "  centralized-enum:\n"
      "    branch_and_bound: false\n";
  const Scenario good = load_scenario_from_string(base, "good.yaml");
  ASSERT_EQ(good.formulation_options.size(), 2u);
  EXPECT_EQ(good.formulation_options[1].formulation, "centralized-enum");
  EXPECT_EQ(good.formulation_options[1].option, "branch_and_bound");
  EXPECT_EQ(good.formulation_options[1].value, "false");
  EXPECT_EQ(good.formulation_options[1].line, 7);
  EXPECT_NO_THROW(builtin_formulations().validate(good.formulation_options));

  const fs::path bad = dir / "bad.yaml";
  std::ofstream(bad) << base << "    max_combinations: -3\n";
  std::ostringstream out, err;
  EXPECT_EQ(run_guarded({out, err}, [&] { return cmd_validate(bad.string(), {out, err}); }), kExitBadInput);
  EXPECT_NE(err.str().find("bad.yaml:8: formulation_options.centralized-enum.max_combinations"),
            std::string::npos) << err.str();
  EXPECT_NE(err.str().find("-3 is outside the allowed range"), std::string::npos) << err.str();
  EXPECT_EQ(out.str(), "");
  std::ofstream(bad) << base << "    max_combinations: [1, 2]\n";
  EXPECT_THROW(load_scenario(bad.string()), InputError);
  fs::remove_all(dir);
}

// --set reaches the planner and wins over the file; a bad --set is bad input (exit 2).
TEST(FormulationOptions, CommandLineOverridesReachThePlanner) {
  std::ostringstream out, err;
  PlanArgs a;
  a.scenario = source_path("experiments/scenarios/magicc_lab.yaml");
  a.formulation = "centralized-enum";
  a.settings = {"centralized-enum.max_combinations=1000000", "centralized-enum.max_combinations=5"};
  EXPECT_EQ(run_guarded({out, err}, [&] { return cmd_plan(a, {out, err}); }), kExitNoPlan);
  EXPECT_NE(err.str().find("more than max_combinations = 5"), std::string::npos) << err.str();
  for (const char* bad : {"centralized-enum.max_combinations=5x", "max_combinations=5",
                          "centralized-enum.nope=1", "decoupeld.tot_method=exact"}) {
    std::ostringstream o, e;
    a.settings = {bad};
    EXPECT_EQ(run_guarded({o, e}, [&] { return cmd_plan(a, {o, e}); }), kExitBadInput) << bad;
    EXPECT_NE(e.str().find("--set"), std::string::npos) << e.str();
  }
  std::ostringstream o, e;
  a.settings = {"centralized-enum.max_combinations=20000"};  // 20 x 37 x 21 with loiter loops
  EXPECT_EQ(run_guarded({o, e}, [&] { return cmd_plan(a, {o, e}); }), kExitOk) << e.str();
}

// An experiment's `set:` key paths write formulation options into every case's scenario.
TEST(FormulationOptions, ExperimentKeyPathsSetThem) {
  const std::string exp =
      "name: fopt\nmode: plan\nscenario: " + source_path("experiments/scenarios/magicc_lab.yaml") +
      "\nformulations: [centralized-enum]\n"
      "set: {formulation_options.centralized-enum.max_combinations: 5}\n"
      "sweep: {formulation_options.decoupled.tot_method: [exact, nlopt]}\n";
  const std::vector<ExperimentCase> cases = expand_cases(load_experiment_from_string(exp, "fopt.yaml", "."));
  ASSERT_EQ(cases.size(), 2u);
  for (const ExperimentCase& c : cases) {
    const OptionValues v = builtin_formulations().resolve("centralized-enum", c.scenario->formulation_options);
    EXPECT_EQ(v.integer("max_combinations"), 5);
  }
  EXPECT_EQ(builtin_formulations().resolve("decoupled", cases[1].scenario->formulation_options).choice("tot_method"),
            "nlopt");
  const std::string bad =
      "name: fopt\nmode: plan\nscenario: " + source_path("experiments/scenarios/magicc_lab.yaml") +
      "\nformulations: [decoupled]\n"
      "set: {formulation_options.decoupled.tot_method: fastest}\n";
  try {
    expand_cases(load_experiment_from_string(bad, "bad.yaml", "."));
    ADD_FAILURE() << "no error for a bad option value";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "bad.yaml");
    EXPECT_EQ(e.line(), 5);
    EXPECT_NE(e.problem().find("'fastest' is not one of exact, nlopt"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cti

namespace cti {
namespace {
using testing_support::source_path;

// planner.clearance_margin: every flown path stays that far outside every lethal radius
// (measured on the trajectory), and a margin no path can keep is a planning error naming it.
TEST(DecoupledPlan, ClearanceMarginIsKeptOnTheTrajectory) {
  Scenario s = load_scenario(source_path("experiments/scenarios/magicc_lab.yaml"));
  s.planner.clearance_margin = 0.02;
  const PlanningState st = PlanningState::initial(s);
  const TeamPlan plan = DecoupledFormulation().plan(s, st);
  for (const VehiclePlan& v : plan.vehicles) {
    double clearance = INFINITY;
    for (const PathSegment& seg : v.trajectory.segments())
      for (const Threat& t : st.known_threats)
        clearance = std::min(clearance, distance_to_segment(t.position, seg) - t.lethal_radius);
    EXPECT_GE(clearance, 0.02) << "vehicle " << v.id;
  }
  s.planner.clearance_margin = 10.0;
  try {
    DecoupledFormulation().plan(s, st);
    FAIL() << "planned with a 10 m margin in a 5 m field";
  } catch (const PlanningError& e) {
    EXPECT_NE(std::string(e.what()).find("clearance_margin"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cti

namespace cti {
namespace {

// walled_target.yaml: every road to A's target crosses a lethal radius. That is a planning
// error naming the vehicle, unless planner.allow_lethal_crossing, which plans and flags it in
// the plan, its vehicles and its notes.
TEST(DecoupledPlan, ALethalCrossingIsAnErrorUnlessAllowedAndThenFlagged) {
  Scenario s = load_scenario(testing_support::source_path("experiments/scenarios/degenerate/walled_target.yaml"));
  const PlanningState st = PlanningState::initial(s);
  try {
    DecoupledFormulation().plan(s, st);
    FAIL() << "planned through a lethal radius";
  } catch (const PlanningError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("vehicle A"), std::string::npos) << msg;
    EXPECT_NE(msg.find("allow_lethal_crossing"), std::string::npos) << msg;
  }
  // Vehicle A alone.
  s.vehicles.resize(1);
  s.planner.allow_lethal_crossing = true;
  const TeamPlan plan = DecoupledFormulation().plan(s, PlanningState::initial(s));
  EXPECT_TRUE(plan.lethal_crossing);
  EXPECT_NE(plan.notes.find("LETHAL CROSSING"), std::string::npos) << plan.notes;
  int flagged = 0;
  for (const VehiclePlan& v : plan.vehicles) flagged += v.lethal_crossing ? 1 : 0;
  EXPECT_GT(flagged, 0);
}

}  // namespace
}  // namespace cti
