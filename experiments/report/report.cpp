#include "experiments/report/report.hpp"

#include "experiments/records/output_files.hpp"
#include "experiments/report/report_data.hpp"
#include "experiments/report/sections.hpp"

namespace cti {

Report build_report(const ReportInput& in) {
  const report::ReportData d = report::report_data(in);
  Report rep;
  std::string& md = rep.summary_md;
  md += report::provenance_section(d, in);
  md += report::group_table(d);
  md += report::vehicle_table(d);
  md += report::versus_table(d);
  md += report::growth_tables(d);
  md += report::figures_section(d);
  md += report::failures_section(d);
  md += report::not_run_section(d);
  md += report::glossary_section(d);
  return rep;
}

void write_report(const ReportInput& in, const std::string& out_dir) {
  const Report rep = build_report(in);
  write_file_atomic(out_dir + "/summary.md", rep.summary_md);
}

}  // namespace cti
