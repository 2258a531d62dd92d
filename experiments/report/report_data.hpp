#pragma once
// What the sections of a report are built from: the recorded cases, by case and by group.
#include <string>
#include <vector>

#include "experiments/records/run_record.hpp"
#include "experiments/report/report.hpp"
#include "experiments/report/statistics.hpp"

namespace cti::report {

// The cases of one combination of group_by values.
struct Group {
  std::vector<std::string> values;  // of group_by keys
  std::vector<size_t> cases;        // case indices
  std::vector<const CaseRecord*> records;  // recorded ones
  std::vector<const CaseRecord*> ok;
  std::vector<const CaseRecord*> not_run;  // declined by the planner (CaseRecord::not_run)
};

struct ReportData {
  const Experiment& e;
  const std::vector<ExperimentCase>& cases;
  const RunOutcome& out;
  std::vector<const CaseRecord*> by_case;  // per case, its record; null: not recorded
  std::vector<Group> groups;               // in the order of the group_by keys' values
  size_t failed = 0, not_run = 0;          // among the recorded cases
};
ReportData report_data(const ReportInput& in);

// A record's metric; NaN when it has none of that name.
double metric_of(const CaseRecord& r, const std::string& m);
// The statistic of a metric over the group's successful cases.
GroupStat metric_stat(const Group& g, const std::string& m, Statistic s);

}  // namespace cti::report
