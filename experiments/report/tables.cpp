#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include <fmt/format.h>

#include "core/model/number_text.hpp"
#include "experiments/report/markdown_cells.hpp"
#include "experiments/report/sections.hpp"

namespace cti::report {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// What pairs a case with its baseline case: the swept values and the seed.
std::string pair_key(const ExperimentCase& c) {
  std::string k;
  for (const auto& [pk, pv] : c.params) k += pk + "=" + pv.text + "\x1f";
  return k + std::to_string(c.mc_seed);
}

}  // namespace

std::string group_table(const ReportData& d) {
  const Experiment& e = d.e;
  if (!e.table_groups) return "";
  std::string md = fmt::format("\n## Results by group\n\nEach cell: {} over the group's successful cases; (k/n) when only k of them "
                               "have the value.{}\n\n",
                               stat_name(e.statistic),
                               d.not_run ? " Not run: cases the planner declined because their search exceeds the limit it was given, "
                                           "with the size of the searches they would have needed; they are not failures, and the "
                                           "cells leave them out."
                                         : "");
  std::vector<std::string> cols{"cases", "failed"};
  if (d.not_run) cols.push_back("not run");
  for (const std::string& m : e.metrics) cols.push_back(m);
  md += group_header(e, cols);
  for (const Group& g : d.groups) {
    std::string row = group_cells(g);
    const size_t nfail = g.records.size() - g.ok.size() - g.not_run.size();
    row += fmt::format(" {} | {} |", g.records.size() == g.cases.size() ? std::to_string(g.cases.size())
                                                                           : fmt::format("{}/{}", g.records.size(), g.cases.size()),
                       nfail);
    if (d.not_run) row += " " + not_run_cell(g) + " |";
    for (const std::string& m : e.metrics) row += " " + stat_cell(metric_stat(g, m, e.statistic), e.statistic, g.ok.size()) + " |";
    md += row + "\n";
  }
  return md;
}

std::string vehicle_table(const ReportData& d) {
  const Experiment& e = d.e;
  if (!e.table_vehicles) return "";
  std::string md = fmt::format("\n## Per vehicle\n\nEach cell: {} over the group's successful cases.\n\n", stat_name(e.statistic));
  std::vector<std::string> cols{"vehicle"};
  for (const std::string& m : e.vehicle_metrics) cols.push_back(m);
  md += group_header(e, cols, 1);
  for (const Group& g : d.groups) {
    std::vector<std::string> ids;
    for (const CaseRecord* r : g.ok)
      for (const auto& [id, m] : r->vehicles)
        if (std::find(ids.begin(), ids.end(), id) == ids.end()) ids.push_back(id);
    for (const std::string& id : ids) {
      std::string row = group_cells(g) + " " + md_escape(id) + " |";
      for (const std::string& m : e.vehicle_metrics) {
        std::vector<double> v;
        size_t of = 0;
        for (const CaseRecord* r : g.ok)
          for (const auto& [vid, vm] : r->vehicles)
            if (vid == id) {
              ++of;
              const auto it = vm.find(m);
              v.push_back(it == vm.end() ? kNaN : it->second);
            }
        row += " " + stat_cell(group_stat(v, e.statistic), e.statistic, of) + " |";
      }
      md += row + "\n";
    }
  }
  return md;
}

std::string versus_table(const ReportData& d) {
  const Experiment& e = d.e;
  if (!e.versus) return "";
  const VersusSpec& vs = *e.versus;
  std::map<std::string, const CaseRecord*> base;
  for (const ExperimentCase& c : d.cases)
    if (c.formulation == vs.baseline && d.by_case[c.index]) base[pair_key(c)] = d.by_case[c.index];
  std::string md = fmt::format("\n## Versus {}\n\nPer paired case (same parameters and seed): ratio = metric / {}'s; relative "
                               "difference = (metric - {}'s) / |{}'s|, in percent. Cells: {}; max |.| is the largest relative "
                               "difference in absolute value.\n\n",
                               vs.baseline, vs.baseline, vs.baseline, vs.baseline, stat_name(e.statistic));
  std::vector<std::string> cols{"pairs"};
  for (const std::string& m : vs.ratio) cols.push_back(m + " ratio");
  for (const std::string& m : vs.relative_difference) cols.push_back(m + " rel. diff. %"), cols.push_back("max \\|.\\| %");
  md += group_header(e, cols);
  for (const Group& g : d.groups) {
    std::vector<std::pair<const CaseRecord*, const CaseRecord*>> pairs;
    size_t considered = 0;
    for (size_t ci : g.cases) {
      const ExperimentCase& c = d.cases[ci];
      if (c.formulation == vs.baseline) break;
      ++considered;
      const CaseRecord* r = d.by_case[ci];
      const auto it = base.find(pair_key(c));
      if (r && r->ok && it != base.end() && it->second->ok) pairs.emplace_back(r, it->second);
    }
    if (considered == 0) continue;
    std::string row = group_cells(g) + fmt::format(" {}/{} |", pairs.size(), considered);
    for (const std::string& m : vs.ratio) {
      std::vector<double> v;
      for (const auto& [r, b] : pairs) {
        const double x = metric_of(*r, m), y = metric_of(*b, m);
        v.push_back(y != 0.0 ? x / y : kNaN);
      }
      row += " " + stat_cell(group_stat(v, e.statistic), e.statistic, pairs.size()) + " |";
    }
    for (const std::string& m : vs.relative_difference) {
      std::vector<double> v;
      for (const auto& [r, b] : pairs) {
        const double x = metric_of(*r, m), y = metric_of(*b, m);
        v.push_back(y != 0.0 ? 100.0 * (x - y) / std::abs(y) : (x == y ? 0.0 : kNaN));
      }
      const GroupStat st = group_stat(v, e.statistic);
      row += " " + stat_cell(st, e.statistic, pairs.size()) + " |";
      row += " " + (st.n ? num(std::max(std::abs(st.min), std::abs(st.max))) : std::string("–")) + " |";
    }
    md += row + "\n";
  }
  return md;
}

std::string growth_tables(const ReportData& d) {
  const Experiment& e = d.e;
  std::string md;
  for (const GrowthSpec& gs : e.growth) {
    const size_t xi = std::find(e.group_by.begin(), e.group_by.end(), gs.x) - e.group_by.begin();
    md += fmt::format("\n## Growth with {}\n\nSlope b of log(metric) = a + b log({}), fitted by least squares over the groups' "
                      "{}s (b = 1: linear growth, 2: quadratic); in brackets the number of points.\n\n",
                      gs.x, gs.x, e.statistic == Statistic::MeanStd ? "mean" : "median");
    std::vector<std::string> others;
    for (size_t i = 0; i < e.group_by.size(); ++i)
      if (i != xi) others.push_back(e.group_by[i]);
    std::string h = "|", sep = "|";
    for (const std::string& k : others) h += " " + column_name(e, k) + " |", sep += "---|";
    for (const std::string& m : gs.metrics) h += " " + m + " |", sep += "---:|";
    md += h + "\n" + sep + "\n";
    std::vector<std::vector<std::string>> rows;
    std::map<std::vector<std::string>, std::vector<const Group*>> by_row;
    for (const Group& g : d.groups) {
      std::vector<std::string> key;
      for (size_t i = 0; i < g.values.size(); ++i)
        if (i != xi) key.push_back(g.values[i]);
      if (!by_row.count(key)) rows.push_back(key);
      by_row[key].push_back(&g);
    }
    for (const auto& key : rows) {
      std::string row = "|";
      for (const std::string& v : key) row += " " + md_escape(v) + " |";
      for (const std::string& m : gs.metrics) {
        std::vector<double> xs, ys;
        for (const Group* g : by_row[key]) {
          xs.push_back(parse_number(g->values[xi]).value_or(0.0));  // growth keys are checked numeric
          ys.push_back(metric_stat(*g, m, e.statistic).center);
        }
        size_t points = 0;
        for (size_t i = 0; i < xs.size(); ++i) points += xs[i] > 0 && ys[i] > 0;
        const double b = loglog_slope(xs, ys);
        row += std::isfinite(b) ? fmt::format(" {:.2f} ({}) |", b, points) : std::string(" – |");
      }
      md += row + "\n";
    }
  }
  return md;
}

}  // namespace cti::report
