#include "experiments/report/report_data.hpp"

#include "experiments/runner/case_run.hpp"  // failed_case

#include <algorithm>
#include <limits>
#include <map>

namespace cti::report {

namespace {

std::vector<Group> make_groups(const Experiment& e, const std::vector<ExperimentCase>& cases,
                               const std::vector<const CaseRecord*>& by_case) {
  std::map<std::vector<size_t>, Group> sorted;
  std::vector<std::vector<std::string>> key_vals;
  for (const std::string& k : e.group_by) key_vals.push_back(e.key_values(k));
  for (const ExperimentCase& c : cases) {
    const std::vector<std::string> v = group_values(e, c);
    std::vector<size_t> rank;
    for (size_t i = 0; i < v.size(); ++i)
      rank.push_back(std::find(key_vals[i].begin(), key_vals[i].end(), v[i]) - key_vals[i].begin());
    Group& g = sorted[rank];
    g.values = v;
    g.cases.push_back(c.index);
    if (const CaseRecord* r = by_case[c.index]) {
      g.records.push_back(r);
      if (r->ok) g.ok.push_back(r);
      if (r->not_run) g.not_run.push_back(r);
    }
  }
  std::vector<Group> out;
  for (auto& [rank, g] : sorted) out.push_back(std::move(g));
  return out;
}

}  // namespace

ReportData report_data(const ReportInput& in) {
  ReportData d{*in.experiment, *in.cases, *in.outcome, {}, {}, 0, 0};
  d.by_case.assign(d.cases.size(), nullptr);
  std::map<std::string, size_t> index;
  for (const ExperimentCase& c : d.cases) index[c.id] = c.index;
  for (const CaseRecord& r : d.out.records) {
    const auto it = index.find(r.id);
    if (it != index.end()) d.by_case[it->second] = &r;
  }
  d.groups = make_groups(d.e, d.cases, d.by_case);
  for (const CaseRecord& r : d.out.records) d.failed += failed_case(r), d.not_run += r.not_run;
  return d;
}

double metric_of(const CaseRecord& r, const std::string& m) {
  const auto it = r.metrics.find(m);
  return it == r.metrics.end() ? std::numeric_limits<double>::quiet_NaN() : it->second;
}

GroupStat metric_stat(const Group& g, const std::string& m, Statistic s) {
  std::vector<double> v;
  for (const CaseRecord* r : g.ok) v.push_back(metric_of(*r, m));
  return group_stat(v, s);
}

}  // namespace cti::report
