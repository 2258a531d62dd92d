// Experiments from Python: exactly what `cti run` does (cases, runs.jsonl, results.csv,
// manifest.json, summary.md), its report text returned instead of printed.
#include <pybind11/stl.h>

#include <sstream>

#include "experiments/commands/run_command.hpp"
#include "experiments/python/bindings.hpp"

namespace cti::python {

namespace {

// Returns what `cti run` would print: (its standard output, its progress lines).
std::pair<std::string, std::string> run(const RunArgs& args) {
  std::ostringstream out, err;
  {
    py::gil_scoped_release nogil;
    cmd_run(args, CommandIo{out, err});
  }
  return {out.str(), err.str()};
}

}  // namespace

void bind_experiment(py::module_& m) {
  m.def(
      "_run_experiment",
      [](const std::string& experiment, const std::string& out_dir, int jobs, bool resume, bool force,
         std::optional<size_t> max_cases, std::optional<double> time_budget, const std::string& command_line) {
        RunArgs a;
        a.experiment = experiment;
        a.out_dir = out_dir;
        a.jobs = jobs;
        a.resume = resume;
        a.force = force;
        a.max_cases = max_cases;
        a.time_budget = time_budget;
        a.command_line = command_line;
        a.interactive = false;  // no terminal progress bar, no SIGINT handler in the interpreter
        a.names = {"out_dir", "resume=True", "force=True"};
        return run(a);
      },
      py::arg("experiment"), py::arg("out_dir"), py::arg("jobs"), py::arg("resume"), py::arg("force"),
      py::arg("max_cases"), py::arg("time_budget"), py::arg("command_line"));
}

}  // namespace cti::python
