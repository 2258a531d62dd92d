#pragma once
// Publication figures (PDF and PNG, matplotlib) of a results folder, made by running the
// package cti.figures when Python is there. cti itself does not depend on Python: without it,
// or when the script fails, the run's results are complete (and its SVG figures, drawn by cti
// itself, are there); the outcome says why there are no publication figures.
#include <string>

namespace cti {

struct FiguresOutcome {
  enum class Status {
    Made,         // the script ran and wrote its figures (and linked them from summary.md)
    Unavailable,  // no Python interpreter, no script, or Python lacks a package the script needs
    Failed,       // the script ran and failed
  };
  Status status = Status::Unavailable;
  std::string message;  // the script's last line of output, or why it did not run
  std::string command;  // the command line, to run it again by hand
};

// The interpreter: $CTI_PYTHON when set, else /usr/bin/python3 (the system's, where Debian's
// python3-matplotlib lives), else python3 on PATH. What it runs: `PYTHON SCRIPT RESULTS_DIR`
// when $CTI_FIGURES_SCRIPT names a script, else `PYTHON -m cti.figures RESULTS_DIR` with the
// folder holding the package first on PYTHONPATH: share/cti/python of the installation the
// program belongs to, the site-packages of the wheel it came in, or the source tree it was
// built from. MPLBACKEND=Agg unless set; waits for it; its output is captured, not shown.
FiguresOutcome make_publication_figures(const std::string& results_dir);

}  // namespace cti
