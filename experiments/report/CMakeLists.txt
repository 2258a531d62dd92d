# summary.md of an experiment: statistics, tables, charts and provenance.
cti_add_library(report STATIC
  SOURCES report.cpp report_data.cpp statistics.cpp markdown_cells.cpp provenance.cpp tables.cpp
          figures_section.cpp failures.cpp glossary.cpp
  PUBLIC cti::runner
  PRIVATE fmt::fmt)
