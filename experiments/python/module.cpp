// The extension module _cti: the library's public API for the Python package cti
// (experiments/python/cti), which documents it and adds the conveniences written in Python.
#include <tbb/global_control.h>

#include <memory>

#include "core/model/version.hpp"
#include "experiments/python/bindings.hpp"

namespace {

// `cti --threads N`: caps the threads of per-vehicle work and of run_experiment's cases.
std::unique_ptr<tbb::global_control> g_thread_cap;

void set_threads(int n) {
  if (n < 0) throw pybind11::value_error("threads must be >= 0 (0: every core)");
  g_thread_cap.reset();
  if (n > 0)
    g_thread_cap = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                         static_cast<size_t>(n));
}

}  // namespace

PYBIND11_MODULE(_cti, m) {
  namespace python = cti::python;
  m.doc() = "cti's C++ library (use the package cti)";
  m.attr("__version__") = cti::cti_version();
  m.attr("git_commit") = cti::cti_git_commit();
  m.def("set_threads", &set_threads, pybind11::arg("n"),
        "Caps the threads cti uses (0: every core), as `cti --threads N`; plans do not depend on it.");
  python::bind_errors(m);
  python::bind_scenario(m);
  python::bind_formulations(m);
  python::bind_plan(m);
  python::bind_simulation(m);
  python::bind_experiment(m);
}
