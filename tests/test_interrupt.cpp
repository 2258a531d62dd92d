// Ctrl-C (core/model/interrupt.hpp): once a stop is requested, every formulation's plan, a
// flight and an experiment run stop with Interrupted at their next polling point, never with
// a PlanningError (nothing was decided about the mission), and an interrupted run records no
// case it did not finish. The delay from the signal is measured end to end, with a real
// SIGINT, in tests/python/test_interrupt.py.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "core/model/deadline.hpp"
#include "core/model/interrupt.hpp"
#include "core/model/planning_error.hpp"
#include "core/model/scenario_io.hpp"
#include "core/simulation/simulator.hpp"
#include "experiments/commands/run_command.hpp"
#include "experiments/runner/runner.hpp"
#include "formulations/builtin.hpp"

namespace cti {
namespace {

namespace fs = std::filesystem;

const std::string kScenarios = std::string(CTI_SOURCE_DIR) + "/experiments/scenarios/";

// Clears the request before and after each test, as the handlers' owners do.
class Interrupt : public ::testing::Test {
 protected:
  void SetUp() override { clear_interrupt(); }
  void TearDown() override { clear_interrupt(); }
};

TEST_F(Interrupt, DeadlinePollsItWithOrWithoutABudget) {
  const Deadline none, budget(100.0);
  EXPECT_NO_THROW(none.check("road graph"));
  request_interrupt();
  ASSERT_TRUE(interrupt_requested());
  for (const Deadline* d : {&none, &budget}) {
    try {
      d->check("candidate paths", "A");
      ADD_FAILURE() << "no Interrupted";
    } catch (const Interrupted& e) {
      EXPECT_EQ(e.stage(), "candidate paths");
      EXPECT_NE(std::string(e.what()).find("interrupted after"), std::string::npos) << e.what();
    }
  }
  clear_interrupt();
  EXPECT_NO_THROW(budget.check("road graph"));
}

TEST_F(Interrupt, EveryFormulationStopsWithInterruptedNotPlanningError) {
  const Scenario s = load_scenario(kScenarios + "magicc_lab.yaml");
  for (const FormulationRegistry::Entry& entry : builtin_formulations().entries()) {
    const std::string& name = entry.name;
    SCOPED_TRACE(name);
    const std::unique_ptr<Formulation> f = builtin_formulations().create(name, {});
    ASSERT_NO_THROW(f->plan(s, PlanningState::initial(s)));  // it plans when not interrupted
    request_interrupt();
    EXPECT_THROW(f->plan(s, PlanningState::initial(s)), Interrupted);
    clear_interrupt();
  }
}

TEST_F(Interrupt, APlanStopsMidwayWhenAnotherThreadAsks) {
  const Scenario s = load_scenario(kScenarios + "large_random.yaml");
  const std::unique_ptr<Formulation> f = builtin_formulations().create("decoupled", {});
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_NO_THROW(f->plan(s, PlanningState::initial(s)));
  const double whole_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::thread asker([&] {
    std::this_thread::sleep_for(std::chrono::duration<double>(0.3 * whole_s));
    request_interrupt();
  });
  const auto t1 = std::chrono::steady_clock::now();
  EXPECT_THROW(f->plan(s, PlanningState::initial(s)), Interrupted);
  const double stopped_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  asker.join();
  EXPECT_LT(stopped_s, whole_s) << "the interrupted plan ran to its end";
}

TEST_F(Interrupt, AFlightStopsWithInterrupted) {
  const Scenario s = load_scenario(kScenarios + "magicc_lab.yaml");
  const std::unique_ptr<Formulation> f = builtin_formulations().create("decoupled", {});
  request_interrupt();
  EXPECT_THROW(simulate(s, *f), Interrupted);
}

TEST_F(Interrupt, AnInterruptedRunRecordsNoUnfinishedCaseAndResumeFinishesIt) {
  const fs::path dir = fs::path(CTI_BINARY_DIR) / "test_interrupt_tmp";
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    std::ofstream(dir / "exp.yaml") << "name: stop\ndescription: four plans\nscenario: " << kScenarios
                                    << "magicc_lab.yaml\nmode: plan\nformulations: [decoupled]\nsweep:\n"
                                    << "  planner.k: [3, 4, 5, 6]\nseeds: 1\nmetrics: [team_cost]\n";
  }
  RunArgs a;
  a.experiment = (dir / "exp.yaml").string();
  a.out_dir = (dir / "out").string();
  a.jobs = 1;
  // After the second case is recorded, a stop is requested while nothing runs: the run
  // starts no further case and says it was interrupted.
  a.on_case_done = [](const CaseProgress& p) {
    if (p.done == 2) request_interrupt();
  };
  std::ostringstream out, err;
  EXPECT_EQ(cmd_run(a, CommandIo{out, err}), kExitInterrupted) << out.str() << err.str();
  clear_interrupt();
  std::ifstream runs(dir / "out/runs.jsonl");
  size_t lines = 0;
  for (std::string l; std::getline(runs, l);) lines += !l.empty();
  EXPECT_EQ(lines, 2u);
  EXPECT_NE(out.str().find("2 of 4 cases recorded"), std::string::npos) << out.str();

  a.on_case_done = nullptr;
  a.resume = true;
  std::ostringstream out2, err2;
  EXPECT_EQ(cmd_run(a, CommandIo{out2, err2}), kExitOk) << err2.str();
  EXPECT_NE(out2.str().find("4 of 4 cases recorded (2 run now"), std::string::npos) << out2.str();
}

}  // namespace
}  // namespace cti
