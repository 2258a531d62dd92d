# summary.md of an experiment: statistics, tables, charts and provenance.
cti_add_library(report STATIC
  SOURCES report.cpp
  PUBLIC cti::runner
  PRIVATE fmt::fmt)
