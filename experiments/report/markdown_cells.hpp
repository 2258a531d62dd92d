#pragma once
// The text of the report's Markdown: numbers, statistics, durations and table rows.
#include <string>
#include <vector>

#include "experiments/report/report_data.hpp"

namespace cti::report {

// A number in four significant digits, or in scientific notation when very large or small;
// "–" when not finite.
std::string num(double v);
// A statistic as a table cell ("3.2 ± 0.4", "3.1 [2.9, 3.5]"), with (n/of) when some of `of`
// cases lack the value.
std::string stat_cell(const GroupStat& g, Statistic s, size_t of);
// Text that keeps a table cell whole: no '|' or line break.
std::string md_escape(const std::string& s);
std::string fmt_duration(double s);
// "mean ± standard deviation" or "median [first quartile, third quartile]".
std::string stat_name(Statistic s);
// Short column names: the last segment of a key path when that is unambiguous.
std::string column_name(const Experiment& e, const std::string& key);
// "5 (needs 1.2e+07 to 3.4e+09 combinations)": how many of the group's cases were not run and
// the size of the searches they would have needed (the metrics such a record keeps).
std::string not_run_cell(const Group& g);

// The header of a table with a column per group_by key and then `extra`: key columns (and the
// first `text_extra` extra ones) left-aligned, numbers right-aligned.
std::string group_header(const Experiment& e, const std::vector<std::string>& extra, size_t text_extra = 0);
// The start of a group's row: its group_by values.
std::string group_cells(const Group& g);

}  // namespace cti::report
