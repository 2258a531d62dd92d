"""Publication figures of cti results, drawn with matplotlib from the result files alone.

Two kinds of folder are understood:

* an experiment folder written by ``cti run`` (``runs.jsonl``, ``experiment.yaml``,
  ``manifest.json``, ``summary.md``, and in simulate mode ``cases/GROUP/`` with the flight of
  each group's representative case): one figure per chart the experiment file declares
  (``figures:``), per-vehicle distributions for closed-loop experiments, and the mission
  snapshot sequence and range-to-target plot of each representative case; the PNGs are
  linked from ``summary.md`` (a section between ``<!-- figures.py: begin -->`` and
  ``<!-- figures.py: end -->``, replaced on every run);
* a simulation folder written by ``cti simulate --out DIR`` (``summary.json``,
  ``trajectory.csv``, ``events.csv``): the snapshot sequence (one panel per plan in force, as
  the MAGICC Lab paper's Figures 7 to 10) and the range to target (its Figure 11).

Every figure is written as PDF (vector, for a paper) and PNG. Statistics: a group's points
are the mean over its cases with a 95 % Student-t confidence interval of the mean (on a
logarithmic axis the geometric mean with the t-interval of the mean of the logarithms), or,
for ``statistic: median_iqr``, the median with a 95 % percentile-bootstrap interval; each
figure's note says which, and how many cases a point has.

Modules: quantities (metric and parameter labels with units), statistics (intervals),
folders (reading result folders), style (colours, axes, writing files), charts (experiment
charts), maps (snapshots and range to target), summary (summary.md's section), cli (every
figure of a folder, the command line).

This package needs numpy, pandas, matplotlib, scipy and PyYAML (Debian: python3-numpy,
python3-pandas, python3-matplotlib, python3-scipy, python3-yaml) and nothing of cti's
compiled module. Command line::

    python3 scripts/figures.py RESULTS_DIR [RESULTS_DIR ...] [--out DIR] [--formats pdf,png] [--dpi N]
                               [--prefix NAME_]
    PYTHONPATH=experiments/python python3 -m cti.figures RESULTS_DIR ...   (the same)

Exit codes: 0 figures written, 1 a folder could not be drawn, 2 bad arguments, 3 a package
is missing (``cti run`` reports that as "no publication figures", not as a failure).
"""

from ._packages import EXIT_MISSING_PACKAGE, IMPORT_ERROR
from .cli import main

__all__ = [
    "BOOTSTRAP_RESAMPLES",
    "BOOTSTRAP_SEED",
    "CONFIDENCE",
    "EXIT_MISSING_PACKAGE",
    "MIN_INTERVAL_N",
    "KNOWN_THREAT_COLOUR",
    "PALETTE",
    "PARAMETERS",
    "POPUP_COLOUR",
    "POPUP_EDGE",
    "RAW_POINTS_UP_TO",
    "SERIES_COLOURS",
    "SERIES_MARKERS",
    "SUMMARY_BEGIN",
    "SUMMARY_END",
    "VEHICLE_COLOURS",
    "ChartSpec",
    "Estimator",
    "Experiment",
    "Figure",
    "Interval",
    "Quantity",
    "Simulation",
    "bootstrap_interval",
    "chart_title",
    "draw_folder",
    "estimator_for",
    "experiment_chart",
    "experiment_figures",
    "is_experiment_folder",
    "is_simulation_folder",
    "log_t_interval",
    "min_max_interval",
    "main",
    "metric_quantity",
    "metric_table",
    "parameter_quantity",
    "range_to_target",
    "snapshot_sequence",
    "style_log_axis",
    "summary_section",
    "t_interval",
    "text_collisions",
    "update_summary",
    "value_label",
    "vehicle_distribution",
]

if IMPORT_ERROR is None:
    from .charts import RAW_POINTS_UP_TO, experiment_chart, vehicle_distribution
    from .cli import draw_folder, experiment_figures
    from .folders import ChartSpec, Experiment, Simulation, is_experiment_folder, is_simulation_folder
    from .folders import _flow_text  # noqa: F401 (tests/python/test_figures.py checks it)
    from .maps import range_to_target, snapshot_sequence
    from .quantities import (PARAMETERS, Quantity, chart_title, metric_quantity, metric_table,
                             parameter_quantity, value_label)
    from .statistics import (BOOTSTRAP_RESAMPLES, BOOTSTRAP_SEED, CONFIDENCE, MIN_INTERVAL_N, Estimator, Interval,
                             bootstrap_interval, estimator_for, log_t_interval, min_max_interval, t_interval)
    from .style import (KNOWN_THREAT_COLOUR, PALETTE, POPUP_COLOUR, POPUP_EDGE, SERIES_COLOURS, SERIES_MARKERS, VEHICLE_COLOURS,
                        Figure, style_log_axis, text_collisions)
    from .summary import SUMMARY_BEGIN, SUMMARY_END, summary_section, update_summary
else:
    # main() still runs (--help, and exit code 3 naming the package); the rest says what is missing.
    def __getattr__(name: str):
        if name in __all__:
            raise ImportError(f"cti.figures.{name} needs numpy, pandas, matplotlib, scipy and PyYAML, and Python "
                              f"lacks one: {IMPORT_ERROR}") from IMPORT_ERROR
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
