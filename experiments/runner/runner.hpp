#pragma once
// The runner as its callers use it: the case grid, where case files go, the run store, running
// one case and running a whole experiment.
#include "experiments/records/run_record.hpp"
#include "experiments/records/run_record_json.hpp"  // record_to_json_line, record_from_json
#include "experiments/runner/case_grid.hpp"
#include "experiments/runner/case_paths.hpp"
#include "experiments/runner/case_run.hpp"
#include "experiments/runner/experiment.hpp"
#include "experiments/runner/experiment_run.hpp"
#include "experiments/runner/folder_lock.hpp"
#include "experiments/runner/metrics.hpp"
#include "experiments/runner/run_store.hpp"
