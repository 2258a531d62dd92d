// The cti command line. CLI11 is confined to this file; the commands live in commands.cpp.
#include <CLI/CLI.hpp>
#include <tbb/global_control.h>

#include <cmath>
#include <memory>
#include <string>
#include <functional>
#include <iostream>
#include <utility>

#include "core/model/version.hpp"
#include "experiments/commands/commands.hpp"
#include "experiments/commands/compare_command.hpp"
#include "experiments/commands/run_command.hpp"
#include "experiments/commands/simulate_command.hpp"

namespace {

// CLI11's own range checks print their bounds as %f of DBL_MAX: "must be >= N, got X" instead.
CLI::Validator at_least(double lo) {
  return CLI::Validator(
      [lo](std::string& text) -> std::string {
        double v = 0.0;
        size_t used = 0;
        try {
          v = std::stod(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == 0 || used != text.size() || !std::isfinite(v)) return "expected a number, got '" + text + "'";
        if (!(v >= lo)) return "must be >= " + CLI::detail::to_string(lo) + ", got " + text;
        return "";
      },
      "NUMBER >= " + CLI::detail::to_string(lo));
}

}  // namespace

int main(int argc, char** argv) {
  using namespace cti;
  CLI::App app{"cti: cooperative target intercept planning, simulation and comparison"};
  app.set_version_flag("--version", std::string("cti ") + cti::cti_version() + " (" + cti::cti_git_commit() + ")");
  app.require_subcommand(1);
  int threads = 0;
  app.add_option("--threads", threads,
                 "threads for per-vehicle work and `run`'s cases together (0: every core); the plan does not depend on it")
      ->check(CLI::Range(0, 4096));
  CommandIo io{std::cout, std::cerr};
  std::function<int()> action;
  const char* kBudgetHelp =
      "seconds planning may take (overrides planner.time_budget_s; 0: none); past it planning stops with exit 3";
  const char* kSetHelp =
      "formulation option, repeatable: --set centralized-enum.max_combinations=100000 (see `cti formulations`)";

  const char* kStrictHelp =
      "refuse the file (exit 2) for any warning: a value that is valid but probably a mistake";

  std::string validate_file;
  auto* validate = app.add_subcommand("validate", "Check a scenario file; exit 0 if valid, 2 if not");
  bool validate_strict = false;
  validate->add_option("SCENARIO", validate_file, "scenario YAML file")->required();
  validate->add_flag("--strict", validate_strict, kStrictHelp);
  validate->callback([&] { action = [&] { return cmd_validate(validate_file, io, validate_strict); }; });

  GraphArgs graph_args;
  auto* graph = app.add_subcommand("graph", "Build the road graph of a scenario and write it as JSON");
  graph->add_option("SCENARIO", graph_args.scenario, "scenario YAML file")->required();
  graph->add_option("--json", graph_args.json_out, "write the graph to this JSON file");
  graph->callback([&] { action = [&] { return cmd_graph(graph_args, io); }; });

  PathsArgs paths_args;
  int paths_k = 0;
  auto* paths = app.add_subcommand("paths", "List the k best candidate paths of a vehicle");
  paths->add_option("SCENARIO", paths_args.scenario, "scenario YAML file")->required();
  paths->add_option("--vehicle", paths_args.vehicle, "vehicle id (default: every vehicle)");
  auto* k_opt = paths->add_option("--k", paths_k, "number of paths (default: the scenario's planner.k)");
  paths->add_option("--json", paths_args.json_out, "write the paths to this JSON file (needs --vehicle)");
  paths->callback([&] {
    if (k_opt->count() > 0) paths_args.k = paths_k;
    action = [&] { return cmd_paths(paths_args, io); };
  });

  PlanArgs plan_args;
  auto* plan = app.add_subcommand("plan", "Plan the team's mission and print each vehicle's path, speed and TOT");
  plan->add_option("SCENARIO", plan_args.scenario, "scenario YAML file")->required();
  plan->add_option("--formulation", plan_args.formulation, "team planner (see `cti formulations`)")
      ->capture_default_str();
  plan->add_flag("--strict", plan_args.strict, kStrictHelp);
  plan->add_option("--json", plan_args.json_out, "write the plan to this JSON file");
  plan->add_option("--figures", plan_args.figures_dir, "write SVG figures (map, coordination functions) here");
  plan->add_option("--set", plan_args.settings, kSetHelp)->expected(1)->allow_extra_args(false)->take_all();
  double plan_budget = 0.0;
  auto* plan_budget_opt = plan->add_option("--time-budget", plan_budget, kBudgetHelp)->check(at_least(0));
  plan->callback([&] {
    if (plan_budget_opt->count()) plan_args.time_budget = plan_budget;
    action = [&] { return cmd_plan(plan_args, io); };
  });

  auto* formulations = app.add_subcommand("formulations", "List the team planners");
  formulations->callback([&] { action = [&] { return cmd_formulations(io); }; });

  SimulateArgs sim_args;
  std::string sim_latency;
  double sim_speed_scale = 1.0, sim_noise = 0.0;
  unsigned sim_seed = 1;
  auto* sim = app.add_subcommand("simulate", "Fly the mission closed loop, with pop-up threats and replanning");
  sim->add_option("SCENARIO", sim_args.scenario, "scenario YAML file")->required();
  sim->add_option("--formulation", sim_args.formulation, "team planner used to plan and replan")->capture_default_str();
  sim->add_option("--latency", sim_latency,
                  "replanning latency: none, measured[:FACTOR] (planner wall time x FACTOR) or seconds");
  auto* sim_scale_opt = sim->add_option("--speed-scale", sim_speed_scale, "multiply every speed range by X");
  auto* sim_seed_opt = sim->add_option("--seed", sim_seed, "seed of the position noise");
  auto* sim_noise_opt = sim->add_option("--noise", sim_noise, "position noise standard deviation (m)");
  sim->add_option("--out", sim_args.out_dir, "folder for summary.json, trajectory.csv, events.csv, map.svg, range.svg and replay.html")
      ->required();
  sim->add_flag("--strict", sim_args.strict, kStrictHelp);
  sim->add_option("--set", sim_args.settings, kSetHelp)->expected(1)->allow_extra_args(false)->take_all();
  double sim_budget = 0.0;
  auto* sim_budget_opt = sim->add_option("--time-budget", sim_budget, kBudgetHelp)->check(at_least(0));
  sim->callback([&] {
    if (sim_budget_opt->count()) sim_args.time_budget = sim_budget;
    if (sim_scale_opt->count()) sim_args.speed_scale = sim_speed_scale;
    if (sim_seed_opt->count()) sim_args.seed = sim_seed;
    if (sim_noise_opt->count()) sim_args.noise = sim_noise;
    sim_args.latency = sim_latency.empty() ? sim_args.latency : sim_latency;
    action = [&] { return cmd_simulate(sim_args, io); };
  });

  CompareArgs cmp_args;
  std::string cmp_list;
  auto* cmp = app.add_subcommand("compare", "Plan one scenario with several formulations and tabulate them");
  cmp->add_option("SCENARIO", cmp_args.scenario, "scenario YAML file")->required();
  cmp->add_option("--formulations", cmp_list, "comma-separated formulation names (default: all)");
  cmp->add_flag("--strict", cmp_args.strict, kStrictHelp);
  cmp->add_option("--json", cmp_args.json_out, "write the comparison to this JSON file");
  cmp->add_option("--set", cmp_args.settings, kSetHelp)->expected(1)->allow_extra_args(false)->take_all();
  double cmp_budget = 0.0;
  auto* cmp_budget_opt = cmp->add_option("--time-budget", cmp_budget, kBudgetHelp)->check(at_least(0));
  cmp->callback([&] {
    if (cmp_budget_opt->count()) cmp_args.time_budget = cmp_budget;
    std::string item;
    for (char ch : cmp_list + ",") {
      if (ch == ',') {
        if (!item.empty()) cmp_args.formulations.push_back(item);
        item.clear();
      } else if (ch != ' ') {
        item += ch;
      }
    }
    action = [&] { return cmd_compare(cmp_args, io); };
  });

  RunArgs run_args;
  size_t run_max_cases = 0;
  auto* run = app.add_subcommand("run", "Run an experiment file's cases in parallel, resumably, and write its tables and figures");
  run->add_option("EXPERIMENT", run_args.experiment, "experiment YAML file")->required();
  run->add_option("--out", run_args.out_dir, "folder for runs.jsonl, results.csv, summary.md and figures/")->required();
  run->add_option("--jobs,-j", run_args.jobs, "cases run at once (default: the hardware concurrency)")->check(at_least(0));
  auto* run_resume = run->add_flag("--resume", run_args.resume, "finish an interrupted run in --out, skipping recorded cases");
  run->add_flag("--force", run_args.force, "replace the results of an earlier run in --out")->excludes(run_resume);
  auto* run_max_opt = run->add_option("--max-cases", run_max_cases, "run at most N cases now (finish later with --resume)")
                          ->check(at_least(1));
  bool run_no_figures = false;
  run->add_flag("--no-figures", run_no_figures,
                "skip the publication figures (PDF, PNG) that scripts/figures.py makes when Python with matplotlib is there");
  double run_budget = 0.0;
  auto* run_budget_opt = run->add_option("--time-budget", run_budget,
                                         "seconds each case's planning may take (sets planner.time_budget_s for every "
                                         "case); a case past it is recorded as failed")
                            ->check(at_least(0));
  run->add_option("--rank-timeout", run_args.rank_timeout_s,
                  "under mpirun or srun: seconds a rank may stay silent before it is taken as lost and its cases "
                  "are handed out again (default 30)")
      ->check(CLI::PositiveNumber);
  run->callback([&] {
    if (run_max_opt->count()) run_args.max_cases = run_max_cases;
    if (run_budget_opt->count()) run_args.time_budget = run_budget;
    for (int i = 0; i < argc; ++i) run_args.command_line += (i ? " " : "") + std::string(argv[i]);
    run_args.interactive = true;
    run_args.publication_figures = !run_no_figures;
    action = [&] { return cmd_run(run_args, io); };
  });

  // CLI11 reports an unknown first word only as "A subcommand is required": name it.
  if (argc > 1 && argv[1][0] != '-') {
    std::string known;
    bool found = false;
    for (const CLI::App* sub : std::as_const(app).get_subcommands(std::function<bool(const CLI::App*)>())) {
      found = found || sub->check_name(argv[1]);
      known += (known.empty() ? "" : ", ") + sub->get_name();
    }
    if (!found) {
      std::cerr << "error: unknown subcommand '" << argv[1] << "' (subcommands: " << known << ")\n";
      return kExitBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    // Usage errors are bad input; --help and --version are not errors.
    return rc == 0 ? 0 : kExitBadInput;
  }
  std::unique_ptr<tbb::global_control> cap;
  if (threads > 0)
    cap = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
  return run_guarded(io, action);
}
