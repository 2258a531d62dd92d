// Per-vehicle work runs in parallel; the plan must not depend on how many threads ran it.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/model/planning_error.hpp"
#include "core/planning/per_vehicle.hpp"
#include "formulations/decoupled.hpp"
#include "test_support.hpp"

namespace cti {
namespace {

TEST(ForEachVehicle, RunsEveryVehicleOnceAndRethrowsTheLowestNumberedError) {
  std::vector<std::atomic<int>> runs(257);
  for_each_vehicle(runs.size(), [&](size_t i) { ++runs[i]; });
  for (size_t i = 0; i < runs.size(); ++i) EXPECT_EQ(runs[i].load(), 1) << "vehicle " << i;
  for (int trial = 0; trial < 20; ++trial) {
    try {
      for_each_vehicle(64, [](size_t i) {
        if (i == 7 || i == 40 || i == 63) throw std::runtime_error("vehicle " + std::to_string(i));
      });
      ADD_FAILURE() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "vehicle 7");
    }
  }
}

struct Fingerprint {
  double tot = 0.0, team_cost = 0.0;
  std::vector<double> numbers;  // per vehicle: candidate, speed, length, exposure, cost, loops
};

Fingerprint plan_with_threads(const Scenario& s, size_t threads) {
  tbb::global_control cap(tbb::global_control::max_allowed_parallelism, threads);
  const TeamPlan plan = DecoupledFormulation().plan(s, PlanningState::initial(s));
  Fingerprint f{plan.tot, plan.team_cost, {}};
  for (const VehiclePlan& v : plan.vehicles)
    f.numbers.insert(f.numbers.end(), {static_cast<double>(v.candidate), v.speed, v.length, v.exposure, v.cost,
                                       static_cast<double>(v.loops)});
  return f;
}

TEST(ParallelPlanning, SamePlanBitForBitAtOneAndTwoThreads) {
  int compared = 0;
  for (unsigned seed = 1; seed <= 6; ++seed) {
    Scenario s = testing_support::random_scenario(seed, 60 + 20 * static_cast<int>(seed), 6, 6);
    // Every one of these missions plans (extension on); half of them with the fuel term, whose
    // team optimum lies inside a cell rather than at an interval's end.
    s.planner.allow_extension = true;
    if (seed % 2 == 0) s.weights.w_F = 0.2;
    Fingerprint one, two;
    try {
      one = plan_with_threads(s, 1);
    } catch (const PlanningError& e) {
      ADD_FAILURE() << "seed " << seed << ": " << e.what();
      continue;
    }
    two = plan_with_threads(s, 2);
    ++compared;
    EXPECT_EQ(one.tot, two.tot) << "seed " << seed;
    EXPECT_EQ(one.team_cost, two.team_cost) << "seed " << seed;
    ASSERT_EQ(one.numbers.size(), two.numbers.size()) << "seed " << seed;
    for (size_t i = 0; i < one.numbers.size(); ++i) EXPECT_EQ(one.numbers[i], two.numbers[i]) << "seed " << seed << ", entry " << i;
  }
  EXPECT_EQ(compared, 6);
}

}  // namespace
}  // namespace cti
