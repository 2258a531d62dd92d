// Experiments from Python: exactly what `cti run` does (cases, runs.jsonl, results.csv,
// manifest.json, summary.md), its report text returned instead of printed.
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <sstream>

#include "core/model/interrupt.hpp"
#include "experiments/commands/run_command.hpp"
#include "experiments/python/bindings.hpp"

namespace cti::python {

namespace {

py::dict progress_dict(const CaseProgress& p) {
  py::dict d;
  d["done"] = p.done, d["total"] = p.total, d["ran"] = p.ran, d["to_run"] = p.to_run;
  d["failed"] = p.failed, d["not_run"] = p.not_run, d["elapsed_s"] = p.elapsed_s;
  if (p.record) {
    d["case"] = p.record->id;
    d["formulation"] = p.record->formulation;
    d["seed"] = p.record->mc_seed;
    d["ok"] = p.record->ok;
    d["error"] = p.record->error;
    d["wall_s"] = p.record->wall_s;
  }
  return d;
}

struct RunResult {
  std::string log, progress;
  bool interrupted = false;
};

// What `cti run` would print (its standard output, its progress lines) and whether Ctrl-C
// stopped it. `on_case` (None: no call) is called after each case is recorded, with the GIL;
// an exception it raises stops the run, as Ctrl-C does, and is raised once the run has
// written its report.
RunResult run(const RunArgs& given, const py::object& on_case) {
  RunArgs args = given;
  std::exception_ptr callback_error;
  if (!on_case.is_none())
    args.on_case_done = [&](const CaseProgress& p) {
      if (callback_error) return;
      py::gil_scoped_acquire gil;
      try {
        on_case(progress_dict(p));
      } catch (...) {
        callback_error = std::current_exception();
        request_interrupt();
      }
    };
  std::ostringstream out, err;
  RunResult r;
  InterruptScope ctrl_c;
  {
    py::gil_scoped_release nogil;
    r.interrupted = cmd_run(args, CommandIo{out, err}) == kExitInterrupted;
  }
  const bool by_ctrl_c = ctrl_c.take();
  if (callback_error) {
    clear_interrupt();  // the callback's stop, not a Ctrl-C
    std::rethrow_exception(callback_error);
  }
  r.interrupted = r.interrupted && by_ctrl_c;
  r.log = out.str(), r.progress = err.str();
  return r;
}

}  // namespace

void bind_experiment(py::module_& m) {
  m.def(
      "_run_experiment",
      [](const std::string& experiment, const std::string& out_dir, int jobs, bool resume, bool force,
         std::optional<size_t> max_cases, std::optional<double> time_budget, const std::string& command_line,
         const std::string& resume_hint, const py::object& on_case) {
        RunArgs a;
        a.experiment = experiment;
        a.out_dir = out_dir;
        a.jobs = jobs;
        a.resume = resume;
        a.force = force;
        a.max_cases = max_cases;
        a.time_budget = time_budget;
        a.command_line = command_line;
        a.resume_hint = resume_hint;
        a.interactive = false;  // no terminal progress bar; Ctrl-C through InterruptScope
        a.names = {"out_dir", "resume=True", "force=True"};
        const RunResult r = run(a, on_case);
        return py::make_tuple(r.log, r.progress, r.interrupted);
      },
      py::arg("experiment"), py::arg("out_dir"), py::arg("jobs"), py::arg("resume"), py::arg("force"),
      py::arg("max_cases"), py::arg("time_budget"), py::arg("command_line"), py::arg("resume_hint"),
      py::arg("on_case"));
}

}  // namespace cti::python
