#pragma once
// Where a case's files go in the output folder, named after its group (group_by values).
#include <string>
#include <vector>

#include "experiments/runner/case_grid.hpp"

namespace cti {

// A case's group as a file-name part: "latency-7.5", "speed_scale-3_latency-none", "all".
std::string case_slug(const Experiment& e, const ExperimentCase& c);
// Path of a case figure relative to the output folder: figures/case_<group>_<kind>.svg.
std::string case_figure_path(const Experiment& e, const ExperimentCase& c, const std::string& kind);
// Folder of a representative simulate case's flight data, relative to the output folder:
// cases/<group>.
std::string case_data_dir(const Experiment& e, const ExperimentCase& c);
// The files of a case's flight in that folder: simulation_data_files' and the replay page.
std::vector<std::string> case_flight_file_names();
// Its replay page: cases/<group>/replay.html.
std::string case_replay_path(const Experiment& e, const ExperimentCase& c);

}  // namespace cti
