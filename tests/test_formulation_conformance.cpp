// The contract every registered formulation must meet, checked on its outputs: one
// value-parameterised suite instantiated over builtin_formulations().entries(), so a new
// formulation is checked the moment it is registered.
//
// On each scenario where a plan exists: every speed in [v_min, v_max]; every vehicle arrives
// at the plan's TOT, measured on the trajectory itself (start time + length / speed, end point
// at the target); every trajectory starts at the vehicle's state (position, heading, time);
// team_cost is the sum of the vehicles' costs; planning twice gives the same plan bit for bit;
// planning from the same state later shifts every time by the delay; and replanning from a
// mid-mission state (each vehicle advanced along its trajectory) meets the same invariants
// with its TOT intervals at or after that time. `independent` does not coordinate: its
// contract is that each vehicle arrives at its own TOT and the plan's TOT is the latest.
// Every scenario here has a plan, so a formulation that refuses one fails.
#include <algorithm>
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <tuple>
#include <vector>

#include "core/model/planning_error.hpp"
#include "core/model/scenario_io.hpp"
#include "core/planning/formulation.hpp"
#include "core/model/random_scenario.hpp"
#include "formulations/builtin.hpp"
#include "test_support.hpp"

namespace cti {

// Readable parameters in test output.
void PrintTo(const FormulationRegistry::Entry& e, std::ostream* os) { *os << e.name; }

namespace {

using testing_support::random_scenario;
using testing_support::source_path;

// Tolerances.
constexpr double kSpeedTol = 1e-9;    // relative, on the speed range
constexpr double kTotTol = 1e-6;      // s: arrival vs the plan's TOT (fixed-point speed fitting)
constexpr double kPointTol = 1e-6;    // m: trajectory ends vs the target, starts vs the state
constexpr double kHeadingTol = 1e-9;  // rad
constexpr double kCostTol = 1e-9;     // relative: team cost vs the sum of the vehicles' costs
constexpr double kShiftTol = 1e-9;    // relative: a time-shifted plan's times and costs
constexpr double kDelay = 50.0;       // s: the time shift
constexpr double kMidFraction = 0.3;  // of the earliest arrival: when the team replans

// The scenarios: the shipped lab mission, two small random ones and two generated ones with a
// large turn radius (about 6 s of CPU in one process).
const std::vector<std::string>& scenario_names() {
  static const std::vector<std::string> names = {"magicc_lab", "random_5", "random_29", "tight_1", "tight_3"};
  return names;
}

const Scenario& scenario(const std::string& name) {
  static std::map<std::string, Scenario> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  Scenario s;
  if (name == "magicc_lab") {
    s = load_scenario(source_path("experiments/scenarios/magicc_lab.yaml"));
  } else if (name.rfind("tight_", 0) == 0) {
    // The experiments' generator with a turn radius (v / psi_dot_max ~ 11.5 m) comparable
    // with the threat spacing (~29 m): where arrivals have been seen not to be
    // simultaneous.
    RandomScenarioParams g;
    g.threats = 12;
    g.k = 3;
    g.psi_dot_max = 0.1;
    s = cti::random_scenario(g, static_cast<unsigned>(std::stoul(name.substr(6))), name);
  } else {
    s = random_scenario(static_cast<unsigned>(std::stoul(name.substr(7))), 15, 3, 4);
  }
  return cache.emplace(name, std::move(s)).first->second;
}

double angle_difference(double a, double b) { return std::remainder(a - b, 2.0 * M_PI); }

class FormulationConformance
    : public ::testing::TestWithParam<std::tuple<FormulationRegistry::Entry, std::string>> {
 protected:
  const FormulationRegistry::Entry& entry() const { return std::get<0>(GetParam()); }
  const Scenario& s() const { return scenario(std::get<1>(GetParam())); }
  bool coordinates() const { return entry().name != "independent"; }

  TeamPlan plan(const PlanningState& state) const {
    return builtin_formulations().create(entry().name)->plan(s(), state);
  }
  // The initial plan, once per formulation and scenario; null (and why) when none exists.
  struct Initial {
    std::shared_ptr<const TeamPlan> plan;
    std::string no_plan;
  };
  const Initial& initial() const {
    static std::map<std::string, Initial> cache;
    const std::string key = entry().name + "/" + std::get<1>(GetParam());
    auto it = cache.find(key);
    if (it != cache.end()) return it->second;
    Initial r;
    try {
      r.plan = std::make_shared<const TeamPlan>(plan(PlanningState::initial(s())));
    } catch (const PlanningError& e) {
      r.no_plan = e.what();
    }
    return cache.emplace(key, std::move(r)).first->second;
  }

  // Every property the plan reports is one its formulation declares, at that scope and with
  // that type.
  void expect_declared_properties(const PlanProperties& reported, bool per_vehicle) const {
    for (const auto& [name, value] : reported.items()) {
      const auto& declared = entry().properties;
      const auto d = std::find_if(declared.begin(), declared.end(), [&, n = name](const PlanPropertyDeclaration& x) {
        return x.name == n && x.per_vehicle == per_vehicle;
      });
      ASSERT_NE(d, declared.end()) << "undeclared " << (per_vehicle ? "vehicle" : "team") << " property " << name;
      EXPECT_EQ(type_of(value), d->type) << name;
    }
  }

  // Every invariant of a plan made from `state`.
  void expect_plan_invariants(const TeamPlan& p, const PlanningState& state) const {
    EXPECT_EQ(p.formulation, entry().name);
    expect_declared_properties(p.properties, false);
    for (const VehiclePlan& v : p.vehicles) expect_declared_properties(v.properties, true);
    ASSERT_EQ(p.vehicles.size(), s().vehicles.size());
    double sum = 0.0, latest = -INFINITY, worst = 0.0;
    std::string worst_vehicle;
    for (size_t i = 0; i < p.vehicles.size(); ++i) {
      const VehiclePlan& v = p.vehicles[i];
      const VehicleSpec& spec = s().vehicles[i];
      SCOPED_TRACE("vehicle " + spec.id);
      EXPECT_EQ(v.vehicle, static_cast<int>(i));
      sum += v.cost;
      ASSERT_FALSE(v.trajectory.empty());
      // Speed in range, and the trajectory flown at it.
      EXPECT_GE(v.speed, spec.v_min * (1.0 - kSpeedTol));
      EXPECT_LE(v.speed, spec.v_max * (1.0 + kSpeedTol));
      EXPECT_EQ(v.trajectory.speed(), v.speed);
      // Starts at the state.
      EXPECT_NEAR(v.trajectory.start_time(), state.time, 1e-12);
      const TrajectoryState first = v.trajectory.at(v.trajectory.start_time());
      EXPECT_LT((first.position - state.vehicles[i].position).norm(), kPointTol);
      EXPECT_LT(std::abs(angle_difference(first.heading, state.vehicles[i].heading)), kHeadingTol);
      // Ends at the target, at the vehicle's TOT measured on the trajectory.
      const double arrival = v.trajectory.start_time() + v.trajectory.length() / v.trajectory.speed();
      EXPECT_NEAR(arrival, v.trajectory.end_time(), 1e-9);
      EXPECT_LT((v.trajectory.at(v.trajectory.end_time()).position - spec.target).norm(), kPointTol);
      EXPECT_NEAR(v.tot, arrival, kTotTol);
      EXPECT_NEAR(v.length, v.trajectory.length(), 1e-9 * v.length);
      EXPECT_GT(arrival, state.time);
      latest = std::max(latest, arrival);
      if (std::abs(arrival - p.tot) > worst) worst = std::abs(arrival - p.tot), worst_vehicle = spec.id;
    }
    EXPECT_NEAR(p.team_cost, sum, kCostTol * std::abs(sum));
    if (!coordinates()) {
      EXPECT_NEAR(p.tot, latest, kTotTol);  // independent: the latest arrival
      return;
    }
    // The TOT lies in the team-feasible set, which starts no earlier than the state's time.
    bool inside = p.feasible_tot.empty();
    for (const Interval& in : p.feasible_tot) {
      EXPECT_GE(in.lo, state.time);
      inside |= in.lo - kTotTol <= p.tot && p.tot <= in.hi + kTotTol;
    }
    EXPECT_TRUE(inside) << "TOT " << p.tot << " outside the team-feasible set";
    // Every vehicle at the plan's TOT, also where the turn radius is comparable with the
    // threat spacing (the tight_ scenarios).
    EXPECT_LE(worst, kTotTol) << "not simultaneous: vehicle " << worst_vehicle << " arrives " << worst
                              << " s from the plan's TOT " << p.tot << " s";
  }
};

TEST_P(FormulationConformance, PlanMeetsTheInvariants) {
  const TeamPlan* p = initial().plan.get();
  ASSERT_NE(p, nullptr) << "no plan: " << initial().no_plan;
  expect_plan_invariants(*p, PlanningState::initial(s()));
}

TEST_P(FormulationConformance, PlanningTwiceGivesTheSamePlan) {
  const TeamPlan* p = initial().plan.get();
  ASSERT_NE(p, nullptr) << "no plan: " << initial().no_plan;
  const TeamPlan q = plan(PlanningState::initial(s()));
  EXPECT_EQ(q.tot, p->tot);
  EXPECT_EQ(q.team_cost, p->team_cost);
  ASSERT_EQ(q.feasible_tot.size(), p->feasible_tot.size());
  for (size_t k = 0; k < q.feasible_tot.size(); ++k) {
    EXPECT_EQ(q.feasible_tot[k].lo, p->feasible_tot[k].lo);
    EXPECT_EQ(q.feasible_tot[k].hi, p->feasible_tot[k].hi);
  }
  ASSERT_EQ(q.vehicles.size(), p->vehicles.size());
  for (size_t i = 0; i < q.vehicles.size(); ++i) {
    EXPECT_EQ(q.vehicles[i].candidate, p->vehicles[i].candidate);
    EXPECT_EQ(q.vehicles[i].speed, p->vehicles[i].speed);
    EXPECT_EQ(q.vehicles[i].tot, p->vehicles[i].tot);
    EXPECT_EQ(q.vehicles[i].cost, p->vehicles[i].cost);
    EXPECT_EQ(q.vehicles[i].waypoints, p->vehicles[i].waypoints);
  }
  EXPECT_EQ(q.communication_bytes, p->communication_bytes);
  EXPECT_EQ(q.solver_calls, p->solver_calls);  // (the notes hold solve times, so they differ)
}

TEST_P(FormulationConformance, PlanningLaterShiftsEveryTimeByTheDelay) {
  const TeamPlan* p = initial().plan.get();
  ASSERT_NE(p, nullptr) << "no plan: " << initial().no_plan;
  PlanningState later = PlanningState::initial(s());
  later.time = kDelay;
  const TeamPlan q = plan(later);
  expect_plan_invariants(q, later);
  const double scale = std::max(1.0, p->tot + kDelay);
  EXPECT_NEAR(q.tot, p->tot + kDelay, kShiftTol * scale);
  EXPECT_NEAR(q.team_cost, p->team_cost, kShiftTol * std::abs(p->team_cost));
  ASSERT_EQ(q.feasible_tot.size(), p->feasible_tot.size());
  for (size_t k = 0; k < q.feasible_tot.size(); ++k) {
    EXPECT_NEAR(q.feasible_tot[k].lo, p->feasible_tot[k].lo + kDelay, kShiftTol * scale);
    if (std::isfinite(p->feasible_tot[k].hi))
      EXPECT_NEAR(q.feasible_tot[k].hi, p->feasible_tot[k].hi + kDelay, kShiftTol * scale);
    else
      EXPECT_EQ(q.feasible_tot[k].hi, p->feasible_tot[k].hi);
  }
  ASSERT_EQ(q.vehicles.size(), p->vehicles.size());
  for (size_t i = 0; i < q.vehicles.size(); ++i) {
    EXPECT_EQ(q.vehicles[i].candidate, p->vehicles[i].candidate);
    EXPECT_NEAR(q.vehicles[i].speed, p->vehicles[i].speed, kShiftTol * p->vehicles[i].speed);
  }
}

TEST_P(FormulationConformance, ReplanningFromMidMissionMeetsTheInvariants) {
  const TeamPlan* p = initial().plan.get();
  ASSERT_NE(p, nullptr) << "no plan: " << initial().no_plan;
  double earliest = INFINITY;
  for (const VehiclePlan& v : p->vehicles) earliest = std::min(earliest, v.trajectory.end_time());
  PlanningState mid;
  mid.time = kMidFraction * earliest;
  mid.known_threats = s().known_threats();
  for (const VehiclePlan& v : p->vehicles) {
    const TrajectoryState at = v.trajectory.at(mid.time);
    mid.vehicles.push_back({at.position, at.heading});
  }
  TeamPlan q;
  try {
    q = plan(mid);
  } catch (const PlanningError& e) {
    FAIL() << "no plan from the team's own plan at t = " << mid.time << " s: " << e.what();
  }
  expect_plan_invariants(q, mid);
  EXPECT_GT(q.tot, mid.time);
}

std::string case_name(
    const ::testing::TestParamInfo<std::tuple<FormulationRegistry::Entry, std::string>>& info) {
  std::string n = std::get<0>(info.param).name + "_" + std::get<1>(info.param);
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(Builtin, FormulationConformance,
                         ::testing::Combine(::testing::ValuesIn(builtin_formulations().entries()),
                                            ::testing::ValuesIn(scenario_names())),
                         case_name);

}  // namespace
}  // namespace cti
