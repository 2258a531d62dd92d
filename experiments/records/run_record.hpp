#pragma once
// A finished case of an experiment, as recorded in runs.jsonl.
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace cti {

struct CaseRecord {
  std::string id;
  size_t index = 0;
  std::string formulation;
  std::vector<std::pair<std::string, std::string>> params;  // key path -> value text
  int mc_seed = 0;
  unsigned seed = 0;
  bool ok = false;
  // Not ok because the planner declined the case: the search it needs exceeds a limit the
  // experiment gave it (error says which). Not a failure; metrics holds only the search's size.
  bool not_run = false;
  std::string error;   // why the case failed or was not run
  std::string notes;   // the planner's notes
  std::map<std::string, double> metrics;  // NaN: not available (e.g. TOT spread when a vehicle never arrived)
  std::vector<std::pair<std::string, std::map<std::string, double>>> vehicles;  // per vehicle id
  double wall_s = 0.0;
  std::string finished;  // UTC, ISO 8601
};

}  // namespace cti
