#pragma once
// Running one case of the grid: its formulation built, the plan or the flight, the metrics or
// the error recorded, and the case figures drawn.
#include <string>
#include <vector>

#include "experiments/records/run_record.hpp"
#include "experiments/runner/case_grid.hpp"
#include "experiments/runner/run_store.hpp"

namespace cti {

// A case that neither succeeded nor was declined by its planner.
inline bool failed_case(const CaseRecord& r) { return !r.ok && !r.not_run; }

// Runs one case: builds its formulation, plans or simulates, and records metrics or the error.
// A CombinationLimitError (the planner declines a search beyond its limit) records the case as
// not run, with the metric `combinations` set to the size of the search declined.
// When `figures_out_dir` is not empty, writes the case figures `figure_kinds` there
// (atomically, before returning, so a recorded case always has its figures), and for a
// simulate case with any figure kind its flight data (case_data_dir).
// measure_memory (only meaningful when no other case runs at the same time) records the
// case's peak resident memory as the metric peak_mb.
CaseRecord run_case(const Experiment& e, const ExperimentCase& c, const std::string& figures_out_dir = "",
                    const std::vector<std::string>& figure_kinds = {}, bool measure_memory = false);

// run_case without writing: the figures of `figure_kinds` (none when empty) are returned.
CaseOutput run_case_output(const Experiment& e, const ExperimentCase& c, const std::vector<std::string>& figure_kinds,
                           bool measure_memory);

}  // namespace cti
