#pragma once
// The sections of summary.md, in the order build_report puts them; each returns its Markdown
// ("" when the experiment asks for none of it).
#include <string>
#include <utility>
#include <vector>

#include "experiments/report/report_data.hpp"

namespace cti::report {

// Title, description, the table of provenance (files, cases, seeds, version, host, sessions)
// and the notes on orphan records and reproducibility.
std::string provenance_section(const ReportData& d, const ReportInput& in);

// Results by group: the group statistics of the experiment's metrics.
std::string group_table(const ReportData& d);
// Per vehicle: the statistics of the vehicle metrics, per group and vehicle.
std::string vehicle_table(const ReportData& d);
// Versus the baseline formulation: ratios and relative differences over paired cases.
std::string versus_table(const ReportData& d);
// Growth with a key: the log-log slopes of metrics against it, one table per growth entry.
std::string growth_tables(const ReportData& d);

// What the figures are: the experiment's charts (drawn by the figures package) and the links
// to each representative case's figures.
std::string figures_section(const ReportData& d);

// The failed cases by error, and the cases the planner declined.
std::string failures_section(const ReportData& d);
std::string not_run_section(const ReportData& d);

// What each metric of the tables and charts means.
std::string glossary_section(const ReportData& d);

}  // namespace cti::report
