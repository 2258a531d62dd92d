// Plans a scenario file with the decoupled formulation and prints the team's TOT and each
// vehicle's speed: the example of docs/development.md, kept compiling against the installed package.
#include <cstdio>
#include <exception>

#include "core/model/scenario_io.hpp"
#include "core/planning/formulation.hpp"
#include "formulations/builtin.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: plan_scenario SCENARIO.yaml\n");
    return 2;
  }
  try {
    const cti::Scenario scenario = cti::load_scenario(argv[1]);
    const auto planner = cti::builtin_formulations().create("decoupled");
    const cti::TeamPlan plan = planner->plan(scenario, cti::PlanningState::initial(scenario));
    std::printf("theta* = %.3f s, team cost = %.6g\n", plan.tot, plan.team_cost);
    for (const cti::VehiclePlan& v : plan.vehicles) std::printf("  %s: %.4f m/s\n", v.id.c_str(), v.speed);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "plan_scenario: %s\n", e.what());
    return 1;
  }
  return 0;
}
