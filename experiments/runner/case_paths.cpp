#include "experiments/runner/case_paths.hpp"

#include <cctype>

#include <fmt/format.h>

#include "experiments/records/simulation_csv.hpp"
#include "experiments/replay/replay_html.hpp"

namespace cti {

std::string case_slug(const Experiment& e, const ExperimentCase& c) {
  std::string slug;
  for (size_t i = 0; i < e.group_by.size(); ++i) {
    const std::string& k = e.group_by[i];
    const std::string leaf = k.substr(k.find_last_of('.') == std::string::npos ? 0 : k.find_last_of('.') + 1);
    std::string v = c.value(k);
    for (char& ch : v)
      if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '.' && ch != '-') ch = '-';
    slug += (slug.empty() ? "" : "_") + (k == "formulation" ? v : leaf + "-" + v);
  }
  return slug.empty() ? "all" : slug;
}

std::string case_figure_path(const Experiment& e, const ExperimentCase& c, const std::string& kind) {
  return fmt::format("figures/case_{}_{}.svg", case_slug(e, c), kind);
}

std::string case_data_dir(const Experiment& e, const ExperimentCase& c) { return "cases/" + case_slug(e, c); }

std::vector<std::string> case_flight_file_names() {
  std::vector<std::string> names = simulation_data_file_names();
  names.push_back(kReplayFileName);
  return names;
}

std::string case_replay_path(const Experiment& e, const ExperimentCase& c) {
  return case_data_dir(e, c) + "/" + kReplayFileName;
}

}  // namespace cti
