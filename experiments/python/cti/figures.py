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

This module needs numpy, pandas, matplotlib, scipy and PyYAML (Debian: python3-numpy,
python3-pandas, python3-matplotlib, python3-scipy, python3-yaml) and nothing of cti's
compiled module. Command line::

    python3 scripts/figures.py RESULTS_DIR [RESULTS_DIR ...] [--out DIR] [--formats pdf,png] [--dpi N]
                               [--prefix NAME_]

Exit codes: 0 figures written, 1 a folder could not be drawn, 2 bad arguments, 3 a package
is missing (``cti run`` reports that as "no publication figures", not as a failure).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Iterable, Sequence

EXIT_MISSING_PACKAGE = 3

try:
    import numpy as np
    import pandas as pd
    import yaml
    from scipy import stats as _scipy_stats
    import matplotlib

    if "MPLBACKEND" not in os.environ:
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib import ticker
    from matplotlib.legend_handler import HandlerBase
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle, Patch, Rectangle
    from matplotlib.collections import PatchCollection
    from mpl_toolkits.axes_grid1.anchored_artists import AnchoredSizeBar

    _IMPORT_ERROR: ImportError | None = None
except ImportError as _exc:  # reported by main() with exit code 3
    _IMPORT_ERROR = _exc

CONFIDENCE = 0.95
RAW_POINTS_UP_TO = 3  # groups this small also show their cases
BOOTSTRAP_RESAMPLES = 10_000
BOOTSTRAP_SEED = 20020901  # fixed: the same results give the same figures

# Colour-blind-safe (Okabe and Ito) for series; the map's vehicles avoid the threats' red and cyan.
SERIES_COLOURS = ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000", "#8C564B"]
SERIES_MARKERS = ["o", "s", "^", "D", "v", "P", "X", "<"]
VEHICLE_COLOURS = ["#0072B2", "#E69F00", "#009E73", "#CC79A7", "#000000", "#8C564B", "#7F7F7F", "#BCBD22"]
KNOWN_THREAT_COLOUR = "#C0392B"
POPUP_COLOUR = "#00A6C8"
POPUP_EDGE = "#007A94"

# ----------------------------------------------------------------------------------------------
# Quantities: axis labels with SI units.


@dataclass(frozen=True)
class Quantity:
    """A metric or parameter as an axis shows it: a label and its unit ("" when dimensionless)."""

    label: str
    unit: str = ""
    nonnegative: bool = True  # a confidence interval is truncated at 0
    symbol: str = ""  # a parameter's symbol, for panel titles: "k = 5"

    def axis_label(self) -> str:
        return f"{self.label} ({self.unit})" if self.unit else self.label


# cti's metrics (experiments/runner/metrics.cpp) with the units they are recorded in.
METRICS: dict[str, Quantity] = {
    # plan mode, team
    "team_cost": Quantity("Team cost J (dimensionless)"),
    "tot_s": Quantity("Time over target θ*", "s"),
    "tot_spread_s": Quantity("TOT spread (latest − earliest arrival)", "s"),
    "plan_ms": Quantity("Plan time", "ms"),
    "graph_ms": Quantity("Road-graph time", "ms"),
    "paths_ms": Quantity("k-best paths time", "ms"),
    "coordination_ms": Quantity("Coordination time", "ms"),
    "trajectory_ms": Quantity("Trajectory time", "ms"),
    "check_ms": Quantity("Plan-check time", "ms"),
    "peak_mb": Quantity("Peak memory added by the plan", "MB"),
    "search_ms": Quantity("Team-level step time", "ms"),
    "communication_bytes": Quantity("Data communicated", "bytes"),
    "solver_calls": Quantity("Solver calls"),
    "combinations": Quantity("Combinations spanned"),
    "combinations_evaluated": Quantity("Combinations solved (Ipopt)"),
    "search_nodes": Quantity("Search-tree nodes"),
    "extended_vehicles": Quantity("Vehicles with loiter loops"),
    "team_exposure": Quantity("Spatial exposure of the planned paths ∫Σ s/d⁴ ds"),
    "length_matched_vehicles": Quantity("Vehicles with length-matched paths"),
    "agreement_rounds": Quantity("Network rounds to agree"),
    "agreement_s": Quantity("Network time to agree", "s"),
    "disagreement_s": Quantity("Disagreement (max − min adopted TOT)", "s"),
    "network_messages": Quantity("Messages transmitted"),
    "network_loss_share": Quantity("Receptions lost (fraction)"),
    "unagreed_vehicles": Quantity("Vehicles that did not agree"),
    "network_components": Quantity("Groups of the communication graph"),
    "vehicles": Quantity("Vehicles"),
    "threats": Quantity("Known threats"),
    # simulate mode, team
    "tot_error_max_s": Quantity("Largest |arrival − planned TOT|", "s"),
    "arrival_max_s": Quantity("Last arrival", "s"),
    "planned_tot_s": Quantity("Initial planned TOT", "s"),
    "final_planned_tot_s": Quantity("Final planned TOT", "s"),
    "all_arrived": Quantity("Missions with every vehicle arrived (fraction)"),
    "hits": Quantity("Threat hits per mission"),
    "vehicles_hit": Quantity("Vehicles hit per mission"),
    "exposure": Quantity("Time exposure ∫Σ s/d⁴ dt", "s m⁻⁴"),
    "min_threat_distance": Quantity("Closest approach to a threat centre", "m"),
    "flown_length": Quantity("Flown length", "m"),
    "replans": Quantity("Replans per mission"),
    "replan_failures": Quantity("Failed replans per mission"),
    "planner_ms_initial": Quantity("Initial plan time", "ms"),
    "planner_ms_mean": Quantity("Replan time, mean", "ms"),
    "planner_ms_max": Quantity("Replan time, max", "ms"),
    "latency_s_mean": Quantity("Planning latency, mean", "s"),
    "latency_s_max": Quantity("Planning latency, max", "s"),
    "kept_previous_plans": Quantity("Vehicles that flew on their previous plan (per replan)"),
    "agreement_s_max": Quantity("Network time to agree on a replan, max", "s"),
}

# Per-vehicle metrics where they differ from the team ones of the same name (simulate mode's,
# then plan mode's; a plan's per-vehicle exposure is spatial, and not drawn).
VEHICLE_METRICS: dict[str, Quantity] = {
    "arrival_time_s": Quantity("Arrival time", "s"),
    "planned_tot_s": Quantity("Planned TOT", "s"),
    "tot_error_s": Quantity("|Arrival − planned TOT|", "s"),
    "miss_distance": Quantity("Miss distance", "m"),
    "exposure": Quantity("Time exposure ∫Σ s/d⁴ dt", "s m⁻⁴"),
    "min_threat_distance": Quantity("Closest approach to a threat centre", "m"),
    "hits": Quantity("Threat hits"),
    "flown_length": Quantity("Flown length", "m"),
    "tot_s": Quantity("Planned arrival", "s"),
    "speed": Quantity("Planned speed", "m/s"),
    "length": Quantity("Planned length", "m"),
    "cost": Quantity("Cost (dimensionless)"),
    "candidate": Quantity("Chosen candidate path (index)"),
    "extended": Quantity("Path lengthened by loiter loops (1 = yes)"),
}

# Experiment parameters (key paths): label, unit, and how a value is shown on an axis.
PARAMETERS: dict[str, Quantity] = {
    "formulation": Quantity("Planner"),
    "simulation.latency": Quantity("Planning latency"),
    "simulation.speed_scale": Quantity("Speed scale"),  # values shown as ×3: times the scenario's speeds
    "simulation.position_noise_std": Quantity("Position noise σ", "m"),
    "generator.vehicles": Quantity("Team size N", "vehicles", symbol="N"),
    "generator.threats": Quantity("Known threats"),
    "generator.popups": Quantity("Pop-up threats"),
    "planner.k": Quantity("Candidate paths per vehicle k", symbol="k"),
    "planner.m": Quantity("Graph attachments m", symbol="m"),
    "network.loss": Quantity("Message loss probability"),  # values shown as 30 %
    "network.topology": Quantity("Network topology"),
    "network.range": Quantity("Link range", "m"),
}

_SUFFIX_UNITS = [("_ms", "ms"), ("_s", "s"), ("_bytes", "bytes"), ("_m", "m")]


def metric_quantity(name: str, vehicle: bool = False) -> Quantity:
    """The axis quantity of a metric; an unknown one is labelled from its name and unit suffix."""
    table = {**METRICS, **VEHICLE_METRICS} if vehicle else METRICS
    if name in table:
        return table[name]
    for suffix, unit in _SUFFIX_UNITS:
        if name.endswith(suffix):
            return Quantity(name[: -len(suffix)].replace("_", " ").capitalize(), unit)
    return Quantity(name.replace("_", " ").capitalize())


def parameter_quantity(key: str) -> Quantity:
    if key in PARAMETERS:
        return PARAMETERS[key]
    leaf = key.rsplit(".", 1)[-1]
    for suffix, unit in _SUFFIX_UNITS:
        if leaf.endswith(suffix):
            return Quantity(leaf[: -len(suffix)].replace("_", " ").capitalize(), unit)
    return Quantity(leaf.replace("_", " ").capitalize())


def value_label(key: str, text: str) -> str:
    """A parameter value as a tick label: latencies in seconds, speed scales as ×3."""
    if key == "simulation.latency":
        if text == "none":
            return "none"
        if text.startswith("measured"):
            factor = text.partition(":")[2]
            return "measured" + (f" ×{factor}" if factor else "")
        if _number(text) is not None:
            return f"{text} s"
    if key == "simulation.speed_scale" and _number(text) is not None:
        return f"×{text}"
    if key == "network.loss" and _number(text) is not None:
        return f"{100 * float(text):g} %"
    if re.fullmatch(r"\d{4,}", text):  # 10000 -> 10,000
        return f"{int(text):,}"
    return text


def _number(text: str) -> float | None:
    try:
        v = float(text)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


# ----------------------------------------------------------------------------------------------
# Statistics.


@dataclass(frozen=True)
class Interval:
    """A point estimate with a confidence interval (lo, hi); NaN bounds when n < 2."""

    centre: float
    lo: float
    hi: float
    n: int


def t_interval(values: Iterable[float], confidence: float = CONFIDENCE) -> Interval:
    """Mean and two-sided Student-t interval: mean ± t_{(1+c)/2, n-1} · s / √n (s: sample sd)."""
    x = _finite(values)
    n = len(x)
    if n == 0:
        return Interval(math.nan, math.nan, math.nan, 0)
    mean = float(np.mean(x))
    if n == 1:
        return Interval(mean, math.nan, math.nan, 1)
    half = float(_scipy_stats.t.ppf(0.5 + confidence / 2.0, n - 1)) * float(np.std(x, ddof=1)) / math.sqrt(n)
    return Interval(mean, mean - half, mean + half, n)


def log_t_interval(values: Iterable[float], confidence: float = CONFIDENCE) -> Interval:
    """Geometric mean and the t-interval of the mean of log(x), transformed back (x > 0 only)."""
    x = _finite(values)
    x = x[x > 0]
    if len(x) == 0:
        return Interval(math.nan, math.nan, math.nan, 0)
    t = t_interval(np.log(x), confidence)
    return Interval(math.exp(t.centre), math.exp(t.lo), math.exp(t.hi), t.n)


def bootstrap_interval(
    values: Iterable[float],
    statistic: Callable[[np.ndarray], float] | None = None,
    confidence: float = CONFIDENCE,
    resamples: int = BOOTSTRAP_RESAMPLES,
    seed: int = BOOTSTRAP_SEED,
) -> Interval:
    """A statistic (default: the median) and its percentile-bootstrap interval, seeded."""
    stat = statistic or np.median
    x = _finite(values)
    n = len(x)
    if n == 0:
        return Interval(math.nan, math.nan, math.nan, 0)
    centre = float(stat(x))
    if n == 1:
        return Interval(centre, math.nan, math.nan, 1)
    rng = np.random.default_rng(seed)
    samples = x[rng.integers(0, n, size=(resamples, n))]
    boot = np.apply_along_axis(stat, 1, samples) if stat is not np.median else np.median(samples, axis=1)
    lo, hi = np.quantile(boot, [0.5 - confidence / 2.0, 0.5 + confidence / 2.0])
    return Interval(centre, float(lo), float(hi), n)


def _finite(values: Iterable[float]) -> np.ndarray:
    x = np.asarray([v for v in values if v is not None], dtype=float)
    return x[np.isfinite(x)]


@dataclass(frozen=True)
class Estimator:
    """How a figure summarises a group: the interval function and the words for its note."""

    name: str
    compute: Callable[[Iterable[float]], Interval]
    centre_words: str
    interval_words: str


def estimator_for(statistic: str, log_axis: bool) -> Estimator:
    pct = f"{CONFIDENCE * 100:g} %"
    if statistic == "median_iqr":
        return Estimator("bootstrap", bootstrap_interval, "median",
                         f"{pct} CI, percentile bootstrap ({BOOTSTRAP_RESAMPLES:,} resamples)")
    if log_axis:
        return Estimator("log-t", log_t_interval, "geometric mean",
                         f"{pct} CI, Student t on log values")
    return Estimator("t", t_interval, "mean", f"{pct} CI, Student t")


# ----------------------------------------------------------------------------------------------
# An experiment folder.


@dataclass
class ChartSpec:
    name: str
    x: str
    y: str
    title: str = ""
    series: list[str] = field(default_factory=list)
    log_x: bool = False
    log_y: bool = False


def _json_number(v) -> float:
    """cti's JSON numbers: null is NaN, "inf" and "-inf" are infinities."""
    if v is None:
        return math.nan
    if isinstance(v, str):
        return {"inf": math.inf, "-inf": -math.inf}.get(v, math.nan)
    return float(v)


def _flow_text(v) -> str:
    """A value of the experiment file as runs.jsonl writes it: a list in YAML flow style
    ("[3162, 3162]"), anything else as its text."""
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_flow_text(x) for x in v) + "]"
    return str(v)


def _param_text(v) -> str:
    """A runs.jsonl parameter value as the text the experiment file gave (numbers are their JSON text)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    return str(v)


class Experiment:
    """The result files of one `cti run` folder, read-only."""

    def __init__(self, folder: str | Path):
        self.folder = Path(folder)
        text = (self.folder / "experiment.yaml").read_text(encoding="utf-8")
        self.config: dict = yaml.safe_load(text) or {}
        self._raw: dict = yaml.load(text, Loader=yaml.BaseLoader) or {}  # scalars as written
        manifest = self.folder / "manifest.json"
        self.manifest: dict = json.loads(manifest.read_text(encoding="utf-8")) if manifest.exists() else {}
        self.name: str = self.config.get("name", self.folder.name)
        self.mode: str = self.config.get("mode", "simulate")
        self.statistic: str = self.config.get("statistic", "mean_std")
        self.formulations = [f if isinstance(f, str) else f.get("label", f.get("name")) for f in
                             self.config.get("formulations", [])]
        self.sweep = self._sweep_values()
        self.sweep_keys = list(self.sweep)
        default_group = self.sweep_keys + (["formulation"] if len(self.formulations) > 1 else [])
        self.group_by: list[str] = list(self.config.get("group_by", default_group))
        self.cases, self.vehicles = self._read_runs()

    # ---- the experiment file
    def _sweep_values(self) -> dict[str, list[str]]:
        out: dict[str, list[str]] = {}
        for axis, points in (self._raw.get("sweep") or {}).items():
            keys = [k.strip() for k in axis.split(",")]
            for j, key in enumerate(keys):
                values = [p[j] if len(keys) > 1 else p for p in points]
                out[key] = list(dict.fromkeys(_flow_text(v) for v in values))
        return out

    def key_values(self, key: str) -> list[str]:
        """The values a group key takes, in the order the experiment file lists them."""
        if key == "formulation":
            listed = self.formulations
        else:
            listed = self.sweep.get(key, [])
        seen = list(self.cases[key].dropna().unique()) if key in self.cases else []
        return [v for v in listed if v in seen] + [v for v in seen if v not in listed]

    def charts(self) -> list[ChartSpec]:
        specs = []
        for f in self.config.get("figures", []) or []:
            specs.append(ChartSpec(name=f["name"], x=f["x"], y=f["y"], title=f.get("title", ""),
                                   series=list(f.get("series", [])), log_x=bool(f.get("log_x", False)),
                                   log_y=bool(f.get("log_y", False))))
        return specs

    def case_figure_kinds(self) -> list[str]:
        return list((self.config.get("case_figures") or {}).get("kinds", []))

    def generator(self) -> dict:
        return self.config.get("generator") or {}

    # ---- the records
    def _read_runs(self) -> tuple[pd.DataFrame, pd.DataFrame]:
        rows, vrows = [], []
        path = self.folder / "runs.jsonl"
        lines = path.read_text(encoding="utf-8").split("\n") if path.exists() else []
        seen = set()
        for i, line in enumerate(lines):
            if not line.strip():
                continue
            try:
                rec = json.loads(line)
            except json.JSONDecodeError:
                if i == len(lines) - 1 or all(not rest.strip() for rest in lines[i + 1:]):
                    continue  # an interrupted write: cti run --resume drops it too
                raise
            if rec.get("case") in seen:
                continue
            seen.add(rec.get("case"))
            row = {"case": rec.get("case"), "index": rec.get("index", 0), "status": rec.get("status"),
                   "formulation": rec.get("formulation"), "mc_seed": rec.get("mc_seed")}
            for k, v in (rec.get("params") or {}).items():
                row[k] = _param_text(v)
            metrics = {f"m:{k}": _json_number(v) for k, v in (rec.get("metrics") or {}).items()}
            rows.append({**row, **metrics})
            for veh in rec.get("vehicles") or []:
                vm = {f"m:{k}": _json_number(v) for k, v in veh.items() if k != "id"}
                vrows.append({**row, "vehicle": str(veh.get("id")), **vm})
        cases = pd.DataFrame(rows)
        if not cases.empty:
            cases = cases.sort_values("index", kind="stable").reset_index(drop=True)
            # Records of cases that are no longer in the file (a value no longer swept).
            for key, values in self.sweep.items():
                if key in cases:
                    cases = cases[cases[key].isin(values) | cases[key].isna()]
        return cases, pd.DataFrame(vrows)

    def ok_cases(self) -> pd.DataFrame:
        return self.cases[self.cases["status"] == "ok"] if not self.cases.empty else self.cases

    def has_metric(self, metric: str) -> bool:
        return f"m:{metric}" in self.cases

    def values(self, metric: str, where: dict[str, str]) -> np.ndarray:
        """The metric over the successful cases whose keys have the given values."""
        df = self.ok_cases()
        for k, v in where.items():
            df = df[df[k] == v]
        col = f"m:{metric}"
        return df[col].to_numpy(dtype=float) if col in df else np.array([])

    def group_cases(self, where: dict[str, str]) -> int:
        df = self.cases
        for k, v in where.items():
            df = df[df[k] == v] if k in df else df.iloc[0:0]
        return len(df)


# ----------------------------------------------------------------------------------------------
# Axis helpers.


def _log_formatter(lo: float, hi: float) -> ticker.Formatter:
    """Plain numbers (0.01, 1, 1000) within 1e-3..1e5, powers of ten beyond."""
    if lo >= 1e-3 and hi <= 1e5:
        return ticker.FuncFormatter(lambda v, _: f"{v:g}")
    return ticker.LogFormatterSciNotation()


def style_log_axis(axis, lo: float, hi: float) -> None:
    """Decade ticks with readable labels; 2 and 5 labelled too when the data span under two decades."""
    axis.set_major_formatter(_log_formatter(lo, hi))
    decades = math.log10(hi / lo) if lo > 0 and hi > 0 else 10
    if decades < 2:
        axis.set_major_locator(ticker.LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
    else:
        axis.set_major_locator(ticker.LogLocator(base=10, numticks=12))
        if decades > 8:  # every other decade keeps the labels apart
            axis.set_major_locator(ticker.LogLocator(base=100, numticks=12))
    axis.set_minor_locator(ticker.LogLocator(base=10, subs=np.arange(2, 10), numticks=12))
    axis.set_minor_formatter(ticker.NullFormatter())


def _spans_decades(values: np.ndarray, decades: float = 3.0) -> bool:
    v = values[np.isfinite(values)]
    return len(v) > 0 and bool(np.all(v > 0)) and v.max() / v.min() > 10**decades


def _save(fig, path_stem: Path, formats: Sequence[str], dpi: int) -> list[Path]:
    written = []
    path_stem.parent.mkdir(parents=True, exist_ok=True)
    for fmt in formats:
        path = path_stem.parent / f"{path_stem.name}.{fmt}"  # not with_suffix: "latency-7.5_map" has a dot
        tmp = path.with_name(f".{path.name}.tmp.{os.getpid()}")
        # TrueType (Type 42) fonts in the PDF: publishers' checks (IEEE PDF eXpress) refuse Type 3.
        with matplotlib.rc_context({"pdf.fonttype": 42, "ps.fonttype": 42}):
            fig.savefig(tmp, format=fmt, dpi=dpi, bbox_inches="tight", metadata=_metadata(fmt))
        os.replace(tmp, path)
        written.append(path)
    plt.close(fig)
    return written


def _metadata(fmt: str) -> dict:
    # No creation date: the same results give the same files.
    if fmt == "pdf":
        return {"Creator": "cti figures.py", "CreationDate": None}
    if fmt == "png":
        return {"Software": "cti figures.py"}
    return {}


@dataclass
class Figure:
    """A drawn figure: its file stem (without extension), a caption, and the matplotlib figure."""

    stem: str
    caption: str
    figure: object
    files: list[Path] = field(default_factory=list)


# ----------------------------------------------------------------------------------------------
# Charts of a metric's group statistic against a key (the experiment file's `figures:`).


@dataclass
class _Series:
    """One series of one panel of a chart, computed before anything is drawn."""

    ax: object
    label: str
    colour: str
    marker: str
    x: list[float] = field(default_factory=list)
    centre: list[float] = field(default_factory=list)
    lo: list[float] = field(default_factory=list)
    hi: list[float] = field(default_factory=list)
    raw_x: list[float] = field(default_factory=list)  # the cases of small groups
    raw_y: list[float] = field(default_factory=list)
    gaps: list[float] = field(default_factory=list)   # x of groups without a value


def experiment_chart(exp: Experiment, spec: ChartSpec, reference: tuple[float, str] | None = None) -> Figure | None:
    """The chart of `spec`: points with confidence intervals, per series; categorical x axes as
    categories (dodged, not joined), numeric ones joined by lines; several series keys split
    into panels (one per value of the keys other than the colour key). The y axis shows every
    case's value; an interval that reaches far beyond them is cut at the axis and ends in an
    arrowhead."""
    if not exp.has_metric(spec.y) or spec.x not in exp.cases:
        return None
    series_keys = spec.series or [k for k in exp.group_by if k != spec.x]
    series_keys = [k for k in series_keys if k in exp.cases]
    colour_key = None
    facet_keys: list[str] = []
    if series_keys:
        colour_key = "formulation" if "formulation" in series_keys and len(series_keys) > 1 else series_keys[-1]
        facet_keys = [k for k in series_keys if k != colour_key]
    x_values = exp.key_values(spec.x)
    x_numeric = all(_number(v) is not None for v in x_values)
    colour_values = exp.key_values(colour_key) if colour_key else [None]
    # A series without a single value (a planner that does not record the metric) is left out.
    silent = [cv for cv in colour_values if cv is not None and
              not np.isfinite(exp.values(spec.y, {colour_key: cv})).any()]
    style_of = {cv: i for i, cv in enumerate(colour_values)}  # the same colour in every chart
    colour_values = [cv for cv in colour_values if cv not in silent]
    if not colour_values:
        return None
    facets = _combinations([(k, exp.key_values(k)) for k in facet_keys])

    all_y = exp.values(spec.y, {})
    log_y = spec.log_y or _spans_decades(all_y)
    log_x = spec.log_x and x_numeric
    est = estimator_for(exp.statistic, log_y)
    quantity = metric_quantity(spec.y)

    ncols = min(len(facets), 4)
    nrows = math.ceil(len(facets) / ncols)
    width = 6.4 if len(facets) == 1 else 3.1 * ncols + 0.6
    height = 4.0 if len(facets) == 1 else 2.9 * nrows + 0.9
    fig, axes = plt.subplots(nrows, ncols, figsize=(width, height), sharex=True, sharey=True, squeeze=False)
    truncated = False
    reasons: set[str] = set()
    dropped_nonpositive = 0
    n_seen: list[int] = []
    data: list[float] = []  # every case's value that is drawn: the y axis shows them all
    series: list[_Series] = []
    for fi, facet in enumerate(facets):
        ax = axes[fi // ncols][fi % ncols]
        nser = len(colour_values)
        for si, cv in enumerate(colour_values):
            sr = _Series(ax, _series_label(colour_key, cv) if colour_key else quantity.label,
                         SERIES_COLOURS[style_of[cv] % len(SERIES_COLOURS)],
                         SERIES_MARKERS[style_of[cv] % len(SERIES_MARKERS)])
            for xi, xv in enumerate(x_values):
                where = {spec.x: xv, **facet}
                if colour_key:
                    where[colour_key] = cv
                if exp.group_cases(where) == 0:
                    continue
                vals = exp.values(spec.y, where)
                vals = vals[np.isfinite(vals)]
                if log_y:
                    dropped_nonpositive += int(np.sum(vals <= 0))
                    vals = vals[vals > 0]
                iv = est.compute(vals)
                xpos = _x_position(xi, xv, x_numeric, log_x, si, nser, x_values)
                if iv.n == 0:
                    sr.gaps.append(xpos)
                    reasons.add(_missing_reason(exp, spec.y, where))
                    continue
                n_seen.append(iv.n)
                data += list(vals)
                if iv.n <= RAW_POINTS_UP_TO:
                    sr.raw_x += [xpos] * len(vals)
                    sr.raw_y += list(vals)
                lo, hi = iv.lo, iv.hi
                if quantity.nonnegative and not log_y and math.isfinite(lo) and lo < 0:
                    lo, truncated = 0.0, True
                sr.x.append(xpos), sr.centre.append(iv.centre), sr.lo.append(lo), sr.hi.append(hi)
            series.append(sr)
    if reference is not None:
        data.append(reference[0])

    # The y range: every value drawn; intervals within it, or up to one decade (a log axis) or a
    # quarter of the range (linear) beyond it, where they are cut.
    lim = _y_limits(data, [v for sr in series for v in sr.lo + sr.hi if math.isfinite(v)], log_y,
                    quantity.nonnegative)
    cut = False
    handles: dict[str, object] = {}
    for sr in series:
        ax = sr.ax
        if sr.x:
            lo = [min(max(v, lim[0]), lim[1]) if math.isfinite(v) else c for v, c in zip(sr.lo, sr.centre)]
            hi = [min(max(v, lim[0]), lim[1]) if math.isfinite(v) else c for v, c in zip(sr.hi, sr.centre)]
            yerr = np.array([[c - v for c, v in zip(sr.centre, lo)], [v - c for c, v in zip(sr.centre, hi)]])
            line = ax.errorbar(sr.x, sr.centre, yerr=yerr, fmt=sr.marker, color=sr.colour, ecolor=sr.colour,
                               elinewidth=1.1, capsize=3, markersize=5.5, markeredgecolor="white", markeredgewidth=0.6,
                               linestyle="-" if x_numeric else "none", linewidth=1.3, alpha=0.95, label=sr.label,
                               zorder=3)
            handles.setdefault(sr.label, line)
            for x, v, w in zip(sr.x, sr.lo, lo):
                if math.isfinite(v) and v < w:
                    ax.plot([x], [w], marker="v", color=sr.colour, markersize=5, zorder=4, clip_on=False)
                    cut = True
            for x, v, w in zip(sr.x, sr.hi, hi):
                if math.isfinite(v) and v > w:
                    ax.plot([x], [w], marker="^", color=sr.colour, markersize=5, zorder=4, clip_on=False)
                    cut = True
        if sr.raw_x:
            ax.plot(sr.raw_x, sr.raw_y, linestyle="none", marker=sr.marker, markersize=3.2, markerfacecolor="none",
                    markeredgecolor=sr.colour, markeredgewidth=0.7, alpha=0.6, zorder=2)
        for gx in sr.gaps:
            ax.plot([gx], [0.03], marker="x", color=sr.colour, markersize=7, mew=1.6,
                    transform=ax.get_xaxis_transform(), clip_on=False, zorder=4)
    for fi, facet in enumerate(facets):
        ax = axes[fi // ncols][fi % ncols]
        if reference is not None:
            ax.axhline(reference[0], color=KNOWN_THREAT_COLOUR, linestyle="--", linewidth=1.1, zorder=1)
            handles.setdefault(reference[1], Line2D([], [], color=KNOWN_THREAT_COLOUR, linestyle="--", linewidth=1.1))
        _style_chart_axes(ax, exp, spec, x_values, x_numeric, log_x, log_y)
        ax.set_ylim(*lim)
        if log_y:
            style_log_axis(ax.yaxis, *lim)
        if facet:
            ax.set_title(", ".join(_facet_title(k, v) for k, v in facet.items()), fontsize=9.5)
    for k in range(len(facets), nrows * ncols):
        axes[k // ncols][k % ncols].set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel(parameter_quantity(spec.x).axis_label() + (", log scale" if log_x else ""))
    for row in axes:
        row[0].set_ylabel(quantity.axis_label())

    note = f"Points: {est.centre_words} over {_n_text(n_seen)}; bars: {est.interval_words}"
    if truncated:
        note += ", truncated at 0"
    if dropped_nonpositive:
        note += f"; {dropped_nonpositive} values ≤ 0 left out of the log scale"
    note += "."
    if cut:
        note += " ▲▼: the interval goes on beyond the axis."
    if any(sr.raw_x for sr in series):
        note += f" Small hollow markers: the cases of groups of {RAW_POINTS_UP_TO} or fewer."
    if silent:
        note += f" Not shown: {', '.join(_series_label(colour_key, v) for v in silent)} (no value of this metric)."
    if any(sr.gaps for sr in series):
        note += f" ×: the group has no value ({'; '.join(sorted(reasons))})."
    legend_title = parameter_quantity(colour_key).axis_label() if colour_key else None
    title = chart_title(spec.y, spec.x, colour_key, facet_keys)
    _finish(fig, axes, handles, legend_title, title, note, multi=len(facets) > 1)
    return Figure(spec.name, f"{title}. {note}", fig)


def _y_limits(data: list[float], bounds: list[float], log: bool, nonnegative: bool) -> tuple[float, float]:
    """An axis range that holds every value in `data`, and the interval bounds up to one decade
    (log) or a quarter of the data's range (linear) beyond them, with a margin."""
    if log:
        pos = [v for v in data if v > 0] or [1.0]
        lo, hi = min(pos), max(pos)
        blo = min([b for b in bounds if b > 0] + [lo])
        bhi = max(bounds + [hi])
        lo, hi = max(blo, lo / 10), min(bhi, hi * 10)
        margin = 10 ** (0.05 * max(1.0, math.log10(hi / lo)))
        return lo / margin, hi * margin
    if not data:
        return 0.0, 1.0
    lo, hi = min(data), max(data)
    span = hi - lo if hi > lo else max(abs(hi) * 0.2, 1e-9)
    lo = max(min(bounds + [lo]), lo - 0.25 * span)
    hi = min(max(bounds + [hi]), hi + 0.25 * span)
    pad = 0.06 * (hi - lo)
    if nonnegative and lo >= 0 and lo < 0.5 * hi:
        return (0.0 if lo > 0 else -pad), hi + pad
    return lo - pad, hi + pad


def chart_title(y: str, x: str, colour_key: str | None, facet_keys: Sequence[str]) -> str:
    """"Plan time against team size N, per planner, one panel per k": what the chart shows, from
    its keys (the experiment file's own title describes cti's SVG, whose encoding differs)."""
    def name(q: Quantity) -> str:
        return _without_brackets(q.label)

    title = f"{name(metric_quantity(y))} against {_lower_first(name(parameter_quantity(x)))}"
    if colour_key:
        title += f", per {_lower_first(name(parameter_quantity(colour_key)))}"
    if facet_keys:
        title += ", one panel per " + " and ".join(parameter_quantity(k).symbol or _lower_first(name(parameter_quantity(k)))
                                                  for k in facet_keys)
    return title


def _lower_first(text: str) -> str:
    # "Team size N" -> "team size N"; a leading symbol or acronym ("TOT spread", "k") is kept.
    return text[0].lower() + text[1:] if len(text) > 1 and text[0].isupper() and not text[1].isupper() else text


def _combinations(keys: list[tuple[str, list[str]]]) -> list[dict[str, str]]:
    out: list[dict[str, str]] = [{}]
    for key, values in keys:
        out = [{**o, key: v} for o in out for v in values]
    return out


def _facet_title(key: str, value: str) -> str:
    """A panel's title: "k = 5", "Speed scale ×3", "decoupled"."""
    q = parameter_quantity(key)
    if q.symbol:
        return f"{q.symbol} = {value}"
    if key == "formulation":
        return value
    return f"{_without_brackets(q.label)} {value_label(key, value)}"


def _without_brackets(label: str) -> str:
    """"Team cost J (dimensionless)" -> "Team cost J"."""
    return re.sub(r"\s*\([^)]*\)", "", label)


def _series_label(key: str, value: str) -> str:
    return value_label(key, value) if key != "planner.k" else f"k = {value}"


def _x_position(xi: int, xv: str, numeric: bool, log_x: bool, si: int, nser: int, x_values: list[str]) -> float:
    """Where series si of nser draws its point for x value xv: dodged so that none hides another."""
    offset = (si - (nser - 1) / 2.0)
    if not numeric:
        width = min(0.7, 0.16 * nser)
        return xi + offset * (width / max(nser, 1))
    x = float(xv)
    nums = sorted(float(v) for v in x_values)
    spread = 0.36 if nser > 1 else 0.0  # of the smallest step between x values, over all series
    if log_x:
        gaps = [math.log10(b / a) for a, b in zip(nums, nums[1:]) if a > 0 and b > a]
        step = min(gaps) if gaps else 1.0
        return x * 10 ** (offset * spread * step / max(nser - 1, 1))
    gaps = [b - a for a, b in zip(nums, nums[1:]) if b > a]
    step = min(gaps) if gaps else 1.0
    return x + offset * spread * step / max(nser - 1, 1)


def _style_chart_axes(ax, exp: Experiment, spec: ChartSpec, x_values, numeric, log_x, log_y) -> None:
    ax.grid(True, which="major", color="#dddddd", linewidth=0.6)
    ax.set_axisbelow(True)
    if not numeric:
        ax.set_xticks(range(len(x_values)))
        ax.set_xticklabels([value_label(spec.x, v) for v in x_values])
        ax.set_xlim(-0.5, len(x_values) - 0.5)
        ax.grid(False, axis="x")
    else:
        nums = [float(v) for v in x_values]
        if log_x:
            ax.set_xscale("log")
            lo, hi = min(nums), max(nums)
            ax.set_xlim(lo / 10 ** (0.08 * math.log10(hi / lo)), hi * 10 ** (0.08 * math.log10(hi / lo)))
            style_log_axis(ax.xaxis, lo, hi)
            ax.set_xticks(nums, minor=False)
            ax.xaxis.set_major_formatter(ticker.FuncFormatter(lambda v, _: f"{v:,.0f}" if v >= 1 else f"{v:g}"))
        else:
            ax.set_xticks(nums)
            ax.xaxis.set_major_formatter(ticker.FuncFormatter(lambda v, _: f"{v:g}"))
            span = max(nums) - min(nums) or 1.0
            ax.set_xlim(min(nums) - 0.06 * span, max(nums) + 0.06 * span)
    if log_y:
        ax.set_yscale("log")


def _n_text(ns: list[int]) -> str:
    if not ns:
        return "no cases"
    lo, hi = min(ns), max(ns)
    return f"{hi} cases each" if lo == hi else f"{lo} to {hi} cases"


def _finish(fig, axes, handles: dict, legend_title: str | None, title: str, note: str, multi: bool) -> None:
    """Title, one legend outside the axes, and the statistics note under the figure."""
    if handles:
        if multi:
            fig.legend(list(handles.values()), list(handles.keys()), title=legend_title, loc="lower center",
                       ncol=min(len(handles), 4), frameon=False, bbox_to_anchor=(0.5, -0.01), fontsize=9,
                       title_fontsize=9)
        else:
            axes[0][0].legend(list(handles.values()), list(handles.keys()), title=legend_title, loc="upper left",
                              bbox_to_anchor=(1.02, 1.0), frameon=False, fontsize=9, title_fontsize=9)
    width_chars = int(fig.get_figwidth() * 11)  # about what fits at 11 pt
    fig.suptitle(_wrap(title, width_chars), fontsize=11)
    fig.tight_layout(rect=(0, 0.1 if multi and handles else 0.0, 1, 1))
    fig.text(0.01, -0.02 if not multi else 0.0, _wrap(note, 120 if multi else 95), fontsize=7.5, color="#444444",
             ha="left", va="top")


def _wrap(text: str, width: int) -> str:
    words, lines, line = text.split(), [], ""
    for w in words:
        if len(line) + len(w) + 1 > width and line:
            lines.append(line)
            line = w
        else:
            line = f"{line} {w}".strip()
    if line:
        lines.append(line)
    return "\n".join(lines)


# ----------------------------------------------------------------------------------------------
# Per-vehicle distributions of a closed-loop experiment.


def vehicle_distribution(exp: Experiment, metric: str, reference: tuple[float, str] | None = None,
                         log_y: bool | None = None) -> Figure | None:
    """Every vehicle's value of `metric` per group (categories), jittered points and the median,
    with an optional horizontal reference line (value, label)."""
    col = f"m:{metric}"
    v = exp.vehicles
    if v.empty or col not in v:
        return None
    v = v[v["status"] == "ok"]
    keys = [k for k in exp.group_by if k in v]
    groups = _combinations([(k, exp.key_values(k)) for k in keys])
    groups = [g for g in groups if len(_select(v, g)) > 0]
    if not groups:
        return None
    if len(groups) == 1 and v["mc_seed"].nunique() > 1:  # one group: its missions side by side
        v = v.assign(mc_seed=v["mc_seed"].astype(str))
        keys = ["mc_seed"]
        groups = [{"mc_seed": s} for s in dict.fromkeys(v["mc_seed"])]
    quantity = metric_quantity(metric, vehicle=True)
    allv = v[col].to_numpy(dtype=float)
    if log_y is None:
        log_y = _spans_decades(allv, 2.0)
    ids = list(dict.fromkeys(v["vehicle"]))
    per_vehicle_colour = len(ids) <= len(VEHICLE_COLOURS)
    width = max(4.8, min(11.0, 1.0 + 0.75 * len(groups)))
    fig, ax = plt.subplots(figsize=(width, 3.8))
    rng = np.random.default_rng(BOOTSTRAP_SEED)
    dropped = 0
    missing_total = 0
    hit_shown = False
    for gi, g in enumerate(groups):
        d = _select(v, g)
        vals = d[col].to_numpy(dtype=float)
        ok = np.isfinite(vals) & ((vals > 0) if log_y else True)
        dropped += int(np.sum(np.isfinite(vals) & ~ok))
        # Each record's x: its group, its vehicle's slot (when vehicles have colours), a jitter.
        vid_of = d["vehicle"].to_numpy()
        if per_vehicle_colour:
            slot = np.array([(ids.index(x) - (len(ids) - 1) / 2) * 0.5 / len(ids) for x in vid_of])
            xpos = gi + slot + rng.uniform(-0.04, 0.04, size=len(d))
            for vi, vid in enumerate(ids):
                sel = (vid_of == vid) & ok
                ax.plot(xpos[sel], vals[sel], linestyle="none", marker=SERIES_MARKERS[vi % len(SERIES_MARKERS)],
                        color=VEHICLE_COLOURS[vi], markersize=5, alpha=0.8, markeredgecolor="white", markeredgewidth=0.4,
                        label=f"vehicle {vid}" if gi == 0 else None, zorder=3)
        else:
            xpos = gi + rng.uniform(-0.28, 0.28, size=len(d))
            ax.plot(xpos[ok], vals[ok], linestyle="none", marker="o", color=SERIES_COLOURS[0], markersize=3.2,
                    alpha=0.45, markeredgewidth=0, label="one vehicle" if gi == 0 else None, zorder=3)
        unavailable = int(np.sum(~np.isfinite(vals)))
        if unavailable:
            missing_total += unavailable
            ax.text(gi, 0.02, f"n/a: {unavailable}", transform=ax.get_xaxis_transform(), ha="center", va="bottom",
                    fontsize=7.5, color="#666666")
        if "m:hits" in d:
            hit = ok & (d["m:hits"].to_numpy(dtype=float) > 0)
            if hit.any():
                ax.plot(xpos[hit], vals[hit], linestyle="none", marker="o", markersize=9, markerfacecolor="none",
                        markeredgecolor=KNOWN_THREAT_COLOUR, markeredgewidth=1.2, zorder=5,
                        label=None if hit_shown else "vehicle hit a threat")
                hit_shown = True
        if ok.sum() > 0:
            med = float(np.median(vals[ok]))
            ax.plot([gi - 0.38, gi + 0.38], [med, med], color="#555555", linewidth=1.4, alpha=0.8,
                    label="median" if gi == 0 else None, zorder=2)
    if reference is not None:
        ax.axhline(reference[0], color=KNOWN_THREAT_COLOUR, linestyle="--", linewidth=1.1, label=reference[1], zorder=2)
    ax.set_xticks(range(len(groups)))
    ax.set_xticklabels(["\n".join(value_label(k, g[k]) for k in keys) or "all" for g in groups])
    if keys == ["mc_seed"]:
        ax.set_xticklabels([f"seed {g['mc_seed']}" for g in groups])
    ax.set_xlim(-0.6, len(groups) - 0.4)
    if keys == ["mc_seed"]:
        ax.set_xlabel("Monte Carlo seed (one mission each)")
    elif keys:
        ax.set_xlabel(" / ".join(parameter_quantity(k).axis_label() for k in keys))
    ax.set_ylabel(quantity.axis_label())
    if log_y:
        ax.set_yscale("log")
        pos = allv[np.isfinite(allv) & (allv > 0)]
        if len(pos):
            lo, hi = pos.min(), pos.max()
            if reference is not None and reference[0] > 0:
                lo, hi = min(lo, reference[0]), max(hi, reference[0])
            ax.set_ylim(lo / 10 ** (0.08 * max(1, math.log10(hi / lo))), hi * 10 ** (0.08 * max(1, math.log10(hi / lo))))
            style_log_axis(ax.yaxis, lo, hi)
    else:
        ax.set_ylim(bottom=0 if quantity.nonnegative else None)
    ax.grid(True, axis="y", color="#dddddd", linewidth=0.6)
    ax.set_axisbelow(True)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False, fontsize=9)
    n_cases = len(exp.ok_cases())
    note = (f"Each point: one vehicle of one case ({len(v)} vehicle records over {n_cases} successful cases); "
            f"bar: the group's median over its vehicles.")
    if missing_total:
        why = " (vehicles that never arrived)" if metric in _ARRIVAL_METRICS else ""
        note += f" n/a: vehicle records without a value{why}."
    if dropped:
        note += f" {dropped} values ≤ 0 left out of the log scale."
    title = f"{quantity.label}, every vehicle"
    fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    fig.text(0.01, -0.02, _wrap(note, 100), fontsize=7.5, color="#444444", ha="left", va="top")
    return Figure(f"vehicles_{metric}", f"{title}. {note}", fig)


# Metrics that have no value unless the vehicle (or every vehicle) arrived.
_ARRIVAL_METRICS = {"tot_spread_s", "tot_error_max_s", "arrival_max_s", "tot_error_s", "arrival_time_s",
                    "miss_distance"}


def _missing_reason(exp: Experiment, metric: str, where: dict[str, str]) -> str:
    """Why a group has no value of a metric, in a few words."""
    df = _select(exp.cases, {k: v for k, v in where.items() if k in exp.cases})
    if len(df) and (df["status"] == "not_run").all():
        return "not run (beyond the search limit)"
    if len(df) and (df["status"] == "failed").all():
        return "every case failed"
    if metric in _ARRIVAL_METRICS and "m:all_arrived" in df and (df["m:all_arrived"] == 0).all():
        return "not every vehicle arrived"
    return "no value"


def _select(df: pd.DataFrame, where: dict[str, str]) -> pd.DataFrame:
    for k, val in where.items():
        df = df[df[k] == val]
    return df


# ----------------------------------------------------------------------------------------------
# A closed-loop flight (the output of `cti simulate --out`, or a case folder of `cti run`).


class Simulation:
    """summary.json, trajectory.csv and events.csv of one flight."""

    def __init__(self, folder: str | Path):
        self.folder = Path(folder)
        self.summary: dict = json.loads((self.folder / "summary.json").read_text(encoding="utf-8"))
        self.trajectory = pd.read_csv(self.folder / "trajectory.csv", dtype={"vehicle": str})
        events = self.folder / "events.csv"
        self.events = pd.read_csv(events, dtype={"vehicle": str, "threat": str}) if events.exists() else None
        if "threats" not in self.summary or "field" not in self.summary:
            raise ValueError(f"{self.folder / 'summary.json'} has no map (threats, field): it was written by a cti "
                             "older than the snapshot figures; run `cti simulate` again")
        self.vehicle_ids = [str(v["id"]) for v in self.summary["vehicles"]]
        self.threats = self.summary["threats"]
        self.field = self.summary["field"]

    @property
    def name(self) -> str:
        return self.summary.get("scenario") or self.folder.name

    def colour(self, vid: str) -> str:
        i = self.vehicle_ids.index(vid)
        if len(self.vehicle_ids) <= len(VEHICLE_COLOURS):
            return VEHICLE_COLOURS[i]
        return matplotlib.colormaps["tab20"](i % 20)

    def latency_text(self) -> str:
        lat = self.summary.get("latency", {})
        model = lat.get("model", "none")
        if model == "fixed":
            return f"{lat.get('latency_s', 0):g} s latency"
        if model == "measured":
            f = lat.get("factor", 1)
            return "measured latency" + (f" ×{f:g}" if f != 1 else "")
        return "no latency"

    def panels(self) -> list[dict]:
        """One panel per plan in force: [start, end) of its time, the plan, and the detections
        that end it (those that start the next replan)."""
        plans = self.summary.get("plans", [])
        events = self.summary.get("replan_events", [])
        end_time = float(self.summary.get("end_time", self.trajectory["time"].max()))
        ok = [e for e in events if e.get("status") == "ok" and e.get("plan") is not None]
        if len(ok) + 1 != len(plans):  # files without replan_events[].plan: plans follow the ok replans
            ok = [e for e in events if e.get("status") == "ok"][: len(plans) - 1]
        out = []
        for i, plan in enumerate(plans):
            start = float(plan.get("applied_time", 0.0))
            nxt = ok[i] if i < len(ok) else None
            end = float(nxt["requested_time"]) if nxt else end_time
            failed = [e for e in events if e.get("status") != "ok" and start <= float(e["requested_time"]) < end]
            out.append({"index": i, "plan": plan, "start": start, "end": end, "next": nxt, "failed": failed,
                        "requested": float(plan.get("requested_time", 0.0))})
        return out

    def detections_until(self, t: float) -> list[dict]:
        return [d for d in self.summary.get("detections", []) if float(d["time"]) <= t + 1e-9]


def _trajectory_points(traj: dict, step: float) -> np.ndarray:
    """Points along a planned trajectory (plan_json's segments: lines and arcs), at most `step` apart."""
    pts = []
    for seg in traj.get("segments", []):
        if seg["type"] == "line":
            p0, p1 = np.array(seg["from"], float), np.array(seg["to"], float)
            n = max(1, int(math.ceil(np.linalg.norm(p1 - p0) / step)))
            pts.extend(p0 + (p1 - p0) * t for t in np.linspace(0, 1, n + 1))
        else:
            c, r = np.array(seg["centre"], float), float(seg["radius"])
            a0, sweep = float(seg["start_angle"]), float(seg["sweep"])
            n = max(2, int(math.ceil(abs(sweep) * r / step)))
            a = a0 + sweep * np.linspace(0, 1, n + 1)
            pts.extend(np.c_[c[0] + r * np.cos(a), c[1] + r * np.sin(a)])
    return np.array(pts) if pts else np.zeros((0, 2))


def _nice_length(x: float) -> float:
    """The largest of 1, 2, 5 times a power of ten not above x."""
    e = 10 ** math.floor(math.log10(x))
    for m in (5, 2, 1):
        if m * e <= x:
            return m * e
    return e


def _length_text(x: float) -> str:
    if x >= 1000:
        return f"{x / 1000:g} km"
    if x < 0.01:
        return f"{x * 1000:g} mm"
    if x < 1:
        return f"{x * 100:g} cm"
    return f"{x:g} m"


def snapshot_sequence(sim: Simulation, max_columns: int = 2) -> Figure:
    """The mission as the paper's Figures 7 to 10: one panel per plan in force, with the path
    flown so far (bold; hollow where flown blind during planning latency), the plan in force
    (thin), known threats (red discs of their lethal radius), pop-ups detected so far (cyan),
    pop-ups not yet detected (dotted), the detection that ends the panel, starts, targets, the
    vehicles' positions, a scale bar and a legend."""
    panels = sim.panels()
    n = len(panels)
    ncols = min(max_columns if n > 1 else 1, n)
    nrows = math.ceil(n / ncols)
    fx0, fy0, fx1, fy1 = (float(sim.field[k]) for k in ("x_min", "y_min", "x_max", "y_max"))
    fw, fh = fx1 - fx0, fy1 - fy0
    panel_w = 4.4 if ncols > 1 else 5.6
    panel_h = panel_w * fh / fw + 0.55  # room for a two-line title and the x labels
    # The legend takes an empty panel slot when there is one, else a row of its own.
    spare_slot = n < nrows * ncols
    legend_h = 0.0 if spare_slot else 0.85
    fig = plt.figure(figsize=(panel_w * ncols + 0.3, panel_h * nrows + legend_h + 0.5))
    grid = fig.add_gridspec(nrows + (0 if spare_slot else 1), ncols,
                            height_ratios=[panel_h] * nrows + ([] if spare_slot else [legend_h]))
    axes = np.array([[fig.add_subplot(grid[r, c]) for c in range(ncols)] for r in range(nrows)])
    legend_ax = axes[-1][-1] if spare_slot else fig.add_subplot(grid[nrows, :])
    step = min(fw, fh) / 400
    traj = sim.trajectory
    det_by_threat = {d["threat"]: d for d in sim.summary.get("detections", [])}
    many = len(sim.vehicle_ids) > 12 or len(sim.threats) > 200
    for pi, panel in enumerate(panels):
        ax = axes[pi // ncols][pi % ncols]
        t_end = panel["end"]
        detected = {d["threat"] for d in sim.detections_until(t_end)}
        ending = {d["threat"] for d in sim.detections_until(t_end) if abs(float(d["time"]) - t_end) < 1e-6}
        _draw_threats(ax, sim, detected, ending, many)
        # The plan in force, thin.
        for v in panel["plan"].get("vehicles", []):
            pts = _trajectory_points(v.get("trajectory", {}), step) if v.get("trajectory") else \
                np.array(v.get("waypoints", []), float)
            if len(pts):
                ax.plot(pts[:, 0], pts[:, 1], color=sim.colour(str(v["id"])), linewidth=0.9, alpha=0.9, zorder=3)
        # Flown so far, bold; the blind stretches hollow.
        for vid in sim.vehicle_ids:
            d = traj[(traj["vehicle"] == vid) & (traj["time"] <= t_end + 1e-9)]
            if d.empty:
                continue
            _draw_flown(ax, d, sim.colour(vid), many)
            last = d.iloc[-1]
            ax.plot([last["x"]], [last["y"]], marker=(3, 0, math.degrees(last["heading"]) - 90), markersize=8 if not many else 4,
                    color=sim.colour(vid), markeredgecolor="black", markeredgewidth=0.6, zorder=7, linestyle="none")
        # The detection(s) that end this panel: the detecting vehicle, a line to the pop-up.
        for tid in ending:
            d = det_by_threat.get(tid)
            threat = next((t for t in sim.threats if t["id"] == tid), None)
            if d is None or threat is None or d["by"] == "schedule":
                continue
            at = traj[(traj["vehicle"] == str(d["by"])) & (traj["time"] <= float(d["time"]) + 1e-9)]
            if at.empty:
                continue
            p = at.iloc[-1]
            ax.plot([p["x"], threat["position"][0]], [p["y"], threat["position"][1]], color=POPUP_EDGE, linestyle=":",
                    linewidth=1.1, zorder=6)
            ax.plot([p["x"]], [p["y"]], marker="o", markersize=11, markerfacecolor="none", markeredgecolor=POPUP_EDGE,
                    markeredgewidth=1.3, zorder=6, linestyle="none")
        _draw_endpoints(ax, sim, many)
        # The field's border, with a margin so that paths along it stay visible.
        ax.add_patch(Rectangle((fx0, fy0), fw, fh, facecolor="none", edgecolor="#999999", linewidth=0.6, zorder=0))
        margin = 0.02 * max(fw, fh)
        ax.set_xlim(fx0 - margin, fx1 + margin)
        ax.set_ylim(fy0 - margin, fy1 + margin)
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.tick_params(labelsize=8)
        ax.set_title(_wrap(_panel_title(sim, panel, pi, n), 58), fontsize=9, loc="left")
        bar = _nice_length(fw / 5)
        ax.add_artist(AnchoredSizeBar(ax.transData, bar, _length_text(bar), _emptiest_corner(sim, t_end), pad=0.35,
                                      sep=3, borderpad=0.3, color="black", frameon=True, size_vertical=fh / 250,
                                      fontproperties={"size": 8}))
    for k in range(n, nrows * ncols):
        axes[k // ncols][k % ncols].axis("off")
    legend_ax.axis("off")
    handles, handler_map = _map_legend(sim, many)
    legend_ax.legend(handles=handles, handler_map=handler_map, loc="center", ncol=1 if spare_slot else 4,
                     frameon=False, fontsize=8.5)
    s = sim.summary
    spread = s.get("tot_spread_s")
    title = (f"{sim.name}: {s.get('formulation', '')} closed loop, ×{s.get('speed_scale', 1):g} speed, "
             f"{sim.latency_text()}; {len(s.get('replan_events', []))} replans, "
             + (f"TOT spread {spread:.3g} s" if isinstance(spread, (int, float)) else "not every vehicle arrived")
             + f", {s.get('hits', 0)} hits")
    fig.suptitle(_wrap(title, 110), fontsize=10.5)
    fig.tight_layout(h_pad=1.2, w_pad=1.5)
    caption = (f"Mission snapshots ({sim.name}, {sim.latency_text()}): one panel per plan in force, from its start "
               "to the detection that triggers the next replan (last panel: to the end). Thin: the plan in force; "
               "bold: flown so far; hollow: flown while a replan was computed (last commands held); red discs: known "
               "threats' lethal radii; cyan: pop-ups detected; dotted: pop-ups not yet detected; squares: starts; "
               "stars: targets; triangles: the vehicles at the panel's end.")
    return Figure("snapshots", caption, fig)


def _emptiest_corner(sim: Simulation, t_end: float) -> str:
    """The corner of the field where a scale bar hides the fewest threats and flown points."""
    f = sim.field
    fw, fh = f["x_max"] - f["x_min"], f["y_max"] - f["y_min"]
    pts = [np.array([t["position"] for t in sim.threats]).reshape(-1, 2)]
    d = sim.trajectory[sim.trajectory["time"] <= t_end]
    pts.append(d[["x", "y"]].to_numpy()[:: max(1, len(d) // 2000)])
    for v in sim.summary["vehicles"]:
        pts += [np.array([v.get("start", [np.nan, np.nan]), v.get("target", [np.nan, np.nan])], float)]
    xy = np.vstack(pts)
    best, best_count = "lower right", math.inf
    for name, (cx, cy) in {"lower right": (1, 0), "lower left": (0, 0), "upper right": (1, 1),
                           "upper left": (0, 1)}.items():
        x0 = f["x_min"] + (fw * 0.72 if cx else 0.0)
        y0 = f["y_min"] + (fh * 0.88 if cy else 0.0)
        inside = (xy[:, 0] >= x0) & (xy[:, 0] <= x0 + fw * 0.28) & (xy[:, 1] >= y0) & (xy[:, 1] <= y0 + fh * 0.12)
        count = int(np.sum(inside))
        if count < best_count:
            best, best_count = name, count
    return best


def _draw_threats(ax, sim: Simulation, detected: set[str], ending: set[str], many: bool) -> None:
    known, popup, hidden = [], [], []
    for t in sim.threats:
        circ = Circle(tuple(t["position"]), float(t["lethal_radius"]) or 1e-9)
        if t.get("detection", "known") == "known":
            known.append(circ)
        elif t["id"] in detected:
            popup.append(circ)
        else:
            hidden.append(circ)
    ax.add_collection(PatchCollection(known, facecolor=KNOWN_THREAT_COLOUR, edgecolor=KNOWN_THREAT_COLOUR, alpha=0.35,
                                      linewidth=0.5, zorder=1))
    ax.add_collection(PatchCollection(popup, facecolor=POPUP_COLOUR, edgecolor=POPUP_EDGE, alpha=0.55, linewidth=0.9,
                                      zorder=1))
    ax.add_collection(PatchCollection(hidden, facecolor="none", edgecolor=POPUP_EDGE, linestyle=":", linewidth=0.9,
                                      alpha=0.8, zorder=1))
    if not many:
        xy = np.array([t["position"] for t in sim.threats if t.get("detection", "known") == "known"])
        if len(xy):
            ax.plot(xy[:, 0], xy[:, 1], linestyle="none", marker=".", markersize=2.5, color=KNOWN_THREAT_COLOUR, zorder=2)
        for t in sim.threats:
            if t.get("detection", "known") != "known":
                r = float(t["lethal_radius"])
                ax.text(t["position"][0] + 1.15 * r, t["position"][1] + 1.15 * r, t["id"], fontsize=7.5,
                        color=POPUP_EDGE, fontweight="bold" if t["id"] in ending else "normal", zorder=8, clip_on=True)


def _draw_flown(ax, d: pd.DataFrame, colour, many: bool) -> None:
    x, y, lat = d["x"].to_numpy(), d["y"].to_numpy(), d["in_latency"].to_numpy().astype(bool)
    width = 2.6 if not many else 1.0
    # Runs of constant in_latency, each sharing its first point with the previous run's last.
    starts = np.flatnonzero(np.r_[True, lat[1:] != lat[:-1]])
    ends = np.r_[starts[1:], len(x)]
    for s, e in zip(starts, ends):
        s0 = max(s - 1, 0)
        if lat[s]:
            ax.plot(x[s0:e], y[s0:e], color=colour, linewidth=width + 1.8, solid_capstyle="butt", zorder=4)
            ax.plot(x[s0:e], y[s0:e], color="white", linewidth=width - 0.6, solid_capstyle="butt", zorder=5)
        else:
            ax.plot(x[s0:e], y[s0:e], color=colour, linewidth=width, solid_capstyle="round", zorder=4)


def _draw_endpoints(ax, sim: Simulation, many: bool) -> None:
    for v in sim.summary["vehicles"]:
        vid = str(v["id"])
        if "start" in v:
            ax.plot(*v["start"], marker="s", markersize=6 if not many else 3, color=sim.colour(vid),
                    markeredgecolor="black", markeredgewidth=0.6, zorder=6, linestyle="none")
        if "target" in v:
            ax.plot(*v["target"], marker="*", markersize=12 if not many else 5, color=sim.colour(vid),
                    markeredgecolor="black", markeredgewidth=0.6, zorder=6, linestyle="none")


def _panel_title(sim: Simulation, panel: dict, i: int, n: int) -> str:
    letter = "abcdefghijklmnopqrstuvwxyz"[i] if i < 26 else str(i + 1)
    # From the request of this panel's plan (the latency before it applies is flown blind).
    span = f"t = {panel['requested']:.1f}–{panel['end']:.1f} s"
    if i == 0:
        what = "initial plan"
    else:
        ev = next((e for e in sim.summary.get("replan_events", [])
                   if abs(float(e["requested_time"]) - panel["requested"]) < 1e-6), None)
        trig = ", ".join(ev.get("threats", [])) if ev else ""
        by = [d["by"] for d in sim.summary.get("detections", []) if d["threat"] in (ev or {}).get("threats", [])]
        what = f"replan for {trig}" + (f" (seen by {', '.join(str(b) for b in by)})" if by else "")
        if panel["start"] > panel["requested"] + 1e-9:
            what += f", applied at {panel['start']:.1f} s"
    if panel["failed"]:
        what += f"; {len(panel['failed'])} replan(s) failed"
    if i == n - 1 and sim.summary.get("all_arrived"):
        what += "; over targets"
    return f"({letter}) {span}: {what}"


def _map_legend(sim: Simulation, many: bool) -> tuple[list, dict]:
    """The map's legend entries and their handler map (the hollow latency stroke)."""
    h = []
    if not many:
        for vid in sim.vehicle_ids:
            h.append(Line2D([], [], color=sim.colour(vid), linewidth=2.6, label=f"vehicle {vid}"))
    hollow = Line2D([], [], color="#555555", linewidth=4.4, label="flown during planning latency")
    has_latency = bool(sim.trajectory["in_latency"].astype(bool).any())
    has_popups = any(t.get("detection", "known") != "known" for t in sim.threats)
    h += [Line2D([], [], color="#555555", linewidth=0.9, label="plan in force"),
          Line2D([], [], color="#555555", linewidth=2.6, label="flown")]
    if has_latency:
        h.append(hollow)
    h.append(Patch(facecolor=KNOWN_THREAT_COLOUR, edgecolor=KNOWN_THREAT_COLOUR, alpha=0.35,
                   label="known threat (lethal radius)"))
    if has_popups:
        h += [Patch(facecolor=POPUP_COLOUR, edgecolor=POPUP_EDGE, alpha=0.55, label="pop-up threat, detected"),
              Patch(facecolor="none", edgecolor=POPUP_EDGE, linestyle=":", label="pop-up threat, not yet detected"),
              Line2D([], [], marker="o", markersize=9, markerfacecolor="none", markeredgecolor=POPUP_EDGE,
                     linestyle=":", color=POPUP_EDGE, label="detection (vehicle, line to pop-up)")]
    h += [
        Line2D([], [], marker="s", color="#777777", markeredgecolor="black", linestyle="none", label="start"),
        Line2D([], [], marker="*", markersize=11, color="#777777", markeredgecolor="black", linestyle="none", label="target"),
        Line2D([], [], marker=(3, 0, -90), markersize=8, color="#777777", markeredgecolor="black", linestyle="none",
               label="vehicle at the panel's end"),
    ]
    return h, {hollow: _HollowLineHandler()}


if _IMPORT_ERROR is None:

    class _HollowLineHandler(HandlerBase):
        """Draws a legend line as the flown-during-latency stroke: a white core in a coloured outline."""

        def create_artists(self, legend, orig_handle, xdescent, ydescent, width, height, fontsize, trans):
            y = height / 2 - ydescent
            outer = Line2D([-xdescent, width - xdescent], [y, y], color=orig_handle.get_color(), linewidth=4.4,
                           solid_capstyle="butt", transform=trans)
            inner = Line2D([-xdescent, width - xdescent], [y, y], color="white", linewidth=2.0,
                           solid_capstyle="butt", transform=trans)
            return [outer, inner]


def range_to_target(sim: Simulation) -> Figure:
    """Range to target against time per vehicle (the paper's Figure 11): planning-latency
    windows shaded, replan requests dotted, the final planned TOT dashed, arrivals marked."""
    fig, ax = plt.subplots(figsize=(7.2, 4.0))
    traj = sim.trajectory
    s = sim.summary
    end = float(s.get("end_time", traj["time"].max()))
    for e in s.get("replan_events", []):
        t0 = float(e["requested_time"])
        t1 = e.get("applied_time")
        t1 = end if t1 is None or not isinstance(t1, (int, float)) else float(t1)
        if t1 > t0:
            ax.axvspan(t0, t1, color="#999999", alpha=0.25, linewidth=0, zorder=0)
        ax.axvline(t0, color="#d62728" if e.get("status") != "ok" else "#555555", linestyle=":", linewidth=1.0, zorder=1)
        ax.text(t0, 1.0, " " + ",".join(e.get("threats", [])) + (" (failed)" if e.get("status") != "ok" else ""),
                transform=ax.get_xaxis_transform(), fontsize=7.5, va="bottom", ha="left", color="#444444",
                rotation=0, clip_on=False)
    for vid in sim.vehicle_ids:
        d = traj[traj["vehicle"] == vid]
        ax.plot(d["time"], d["range_to_target"], color=sim.colour(vid), linewidth=1.6, label=f"vehicle {vid}", zorder=3)
    for v in s["vehicles"]:
        t = v.get("arrival_time")
        if isinstance(t, (int, float)):
            ax.plot([t], [v.get("miss_distance") or 0.0], marker="o", markersize=5, color=sim.colour(str(v["id"])),
                    markeredgecolor="black", markeredgewidth=0.6, zorder=5, linestyle="none", clip_on=False)
    tot = s.get("final_planned_tot")
    if isinstance(tot, (int, float)):
        ax.axvline(tot, color="#2ca02c", linestyle="--", linewidth=1.3, zorder=2)
    ax.set_xlim(0, end * 1.02)
    ax.set_ylim(0, None)
    ax.set_xlabel("Time (s)")
    ax.set_ylabel("Range to target (m)")
    ax.grid(True, color="#e3e3e3", linewidth=0.6)
    ax.set_axisbelow(True)
    handles, labels = ax.get_legend_handles_labels()
    if s.get("replan_events"):
        handles.append(Line2D([], [], color="#555555", linestyle=":", label="replan requested (pop-up id above)"))
    if any(isinstance(e.get("applied_time"), (int, float)) and e["applied_time"] > e["requested_time"]
           for e in s.get("replan_events", [])):
        handles.append(Patch(color="#999999", alpha=0.25, label="planning latency"))
    handles += [
                Line2D([], [], color="#2ca02c", linestyle="--", label=f"final planned TOT ({tot:.4g} s)"
                       if isinstance(tot, (int, float)) else "final planned TOT"),
                Line2D([], [], marker="o", color="#777777", markeredgecolor="black", linestyle="none", label="arrival")]
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False, fontsize=8.5)
    fig.suptitle(f"{sim.name}: range to target, ×{s.get('speed_scale', 1):g} speed, {sim.latency_text()}", fontsize=11)
    fig.tight_layout()
    caption = (f"Range to target against time ({sim.name}, {sim.latency_text()}); the dashed line is the final "
               "planned time over target, dots the arrivals, shaded the planning latency, dotted the replans.")
    return Figure("range", caption, fig)


# ----------------------------------------------------------------------------------------------
# Folders.


def is_experiment_folder(folder: Path) -> bool:
    return (folder / "runs.jsonl").exists() and (folder / "experiment.yaml").exists()


def is_simulation_folder(folder: Path) -> bool:
    return (folder / "summary.json").exists() and (folder / "trajectory.csv").exists()


def _lethal_radius_reference(exp: Experiment) -> tuple[float, str] | None:
    """The lethal radius when every threat has the same one: from the case data, the generator,
    or the scenario file the manifest names (looked up from the working folder or the
    repository the results folder sits in)."""
    radii: set[float] = set()
    for summary in sorted(exp.folder.glob("cases/*/summary.json")):
        radii |= {float(t["lethal_radius"]) for t in json.loads(summary.read_text()).get("threats", [])}
    if not radii and "lethal_radius" in exp.generator():
        radii = {float(exp.generator()["lethal_radius"])}
    if not radii and exp.manifest.get("scenario_file"):
        rel = Path(exp.manifest["scenario_file"])
        for base in (Path.cwd(), exp.folder.parent.parent):
            p = base / rel
            if p.exists():
                sc = yaml.safe_load(p.read_text()) or {}
                radii = {float(t.get("lethal_radius", 0.0)) for t in sc.get("threats", [])}
                break
    if len(radii) == 1 and (r := radii.pop()) > 0:
        return r, f"lethal radius ({_length_text(r)})"
    return None


def experiment_figures(exp: Experiment) -> list[Figure]:
    figs: list[Figure] = []
    lethal = _lethal_radius_reference(exp)
    for spec in exp.charts():
        f = experiment_chart(exp, spec, reference=lethal if spec.y == "min_threat_distance" else None)
        if f is not None:
            figs.append(f)
    if exp.mode == "simulate" and not exp.vehicles.empty:
        f = vehicle_distribution(exp, "tot_error_s")
        if f is not None:
            figs.append(f)
        f = vehicle_distribution(exp, "min_threat_distance", reference=lethal, log_y=False)
        if f is not None:
            figs.append(f)
    kinds = exp.case_figure_kinds()
    for case_dir in sorted(exp.folder.glob("cases/*")):
        if not is_simulation_folder(case_dir):
            continue
        sim = Simulation(case_dir)
        slug = case_dir.name
        if "map" in kinds or not kinds:
            f = snapshot_sequence(sim)
            f.stem = f"case_{slug}_snapshots"
            figs.append(f)
        if "range" in kinds or not kinds:
            f = range_to_target(sim)
            f.stem = f"case_{slug}_range"
            figs.append(f)
    return figs


SUMMARY_BEGIN = "<!-- figures.py: begin -->"
SUMMARY_END = "<!-- figures.py: end -->"


def summary_section(exp: Experiment, figs: list[Figure], figures_dir: Path) -> str:
    rel = os.path.relpath(figures_dir, exp.folder)
    lines = [SUMMARY_BEGIN, "", "## Publication figures", "",
             f"PDF (vector) and PNG, drawn by `scripts/figures.py` (matplotlib {matplotlib.__version__}) from this "
             "folder's result files; each caption says what the points and bars are. The SVG figures above are "
             "cti's own quick look.", ""]
    for f in figs:
        png = f"{rel}/{f.stem}.png"
        pdf = f"{rel}/{f.stem}.pdf"
        lines += [f"**{f.stem}**: {_md(f.caption)} ([PDF]({pdf}))", "", f"![{_md(f.caption.split('. ')[0])}]({png})", ""]
    lines.append(SUMMARY_END)
    return "\n".join(lines) + "\n"


def _md(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def update_summary(summary: Path, section: str) -> None:
    """Replaces this script's section of summary.md, or adds it before the metric glossary."""
    text = summary.read_text(encoding="utf-8") if summary.exists() else ""
    pattern = re.compile(re.escape(SUMMARY_BEGIN) + r".*?" + re.escape(SUMMARY_END) + r"\n?", re.S)
    if pattern.search(text):
        text = pattern.sub(lambda _: section, text, count=1)
    elif "\n## Metrics\n" in text:
        head, _, tail = text.partition("\n## Metrics\n")
        text = head.rstrip("\n") + "\n\n" + section + "\n## Metrics\n" + tail
    else:
        text = text.rstrip("\n") + ("\n\n" if text else "") + section
    fd, tmp = tempfile.mkstemp(prefix=".summary.md.", dir=summary.parent)
    with os.fdopen(fd, "w", encoding="utf-8") as out:
        out.write(text)
    os.replace(tmp, summary)


def draw_folder(folder: str | Path, out: str | Path | None = None, formats: Sequence[str] = ("pdf", "png"),
                dpi: int = 200, summary: bool | None = None, prefix: str = "") -> list[Figure]:
    """Draws every figure of a results folder and writes it as each format; returns the figures
    (their `files` filled in). An experiment folder's figures go to out (default FOLDER/figures)
    and, when out is the default, summary.md links them; a simulation folder's go to out
    (default the folder itself) as PREFIXsnapshots.* and PREFIXrange.*."""
    folder = Path(folder)
    if is_experiment_folder(folder):
        exp = Experiment(folder)
        target = Path(out) if out else folder / "figures"
        figs = experiment_figures(exp)
        for f in figs:
            f.files = _save(f.figure, target / f.stem, formats, dpi)
        if summary if summary is not None else out is None:
            update_summary(folder / "summary.md", summary_section(exp, figs, target))
        return figs
    if is_simulation_folder(folder):
        sim = Simulation(folder)
        target = Path(out) if out else folder
        figs = [snapshot_sequence(sim), range_to_target(sim)]
        for f in figs:
            f.stem = prefix + f.stem
            f.files = _save(f.figure, target / f.stem, formats, dpi)
        return figs
    raise ValueError(f"{folder}: neither an experiment folder (runs.jsonl, experiment.yaml) nor a simulation "
                     "folder (summary.json, trajectory.csv)")


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="figures.py", description="Publication figures (PDF, PNG) of cti result folders: experiment folders "
        "of `cti run` and simulation folders of `cti simulate --out`.")
    parser.add_argument("folders", nargs="+", metavar="RESULTS_DIR")
    parser.add_argument("--out", help="write the figures here (default: FOLDER/figures, or the simulation folder); "
                        "summary.md is then left alone")
    parser.add_argument("--formats", default="pdf,png", help="comma-separated file formats (default: pdf,png)")
    parser.add_argument("--dpi", type=int, default=200, help="PNG resolution (default: 200)")
    parser.add_argument("--prefix", default="", help="a simulation folder's figures are PREFIXsnapshots and "
                        "PREFIXrange (e.g. case_latency-7.5_, the names cti run's case figures get)")
    args = parser.parse_args(argv)
    if _IMPORT_ERROR is not None:
        print(f"figures.py: Python lacks a package the figures need ({_IMPORT_ERROR}); on Debian: apt-get install "
              "python3-matplotlib python3-pandas python3-numpy python3-scipy python3-yaml", file=sys.stderr)
        return EXIT_MISSING_PACKAGE
    formats = [f.strip() for f in args.formats.split(",") if f.strip()]
    if len(args.folders) > 1 and args.out:
        parser.error("--out takes one RESULTS_DIR")
    status = 0
    total = 0
    for folder in args.folders:
        try:
            figs = draw_folder(folder, args.out, formats, args.dpi, prefix=args.prefix)
        except Exception as exc:  # one folder's failure does not stop the others
            print(f"figures.py: {folder}: {type(exc).__name__}: {exc}", file=sys.stderr)
            status = 1
            continue
        total += len(figs)
        where = Path(args.out) if args.out else (Path(folder) / "figures" if is_experiment_folder(Path(folder))
                                                  else Path(folder))
        for f in figs:
            print(f"wrote {', '.join(str(p) for p in f.files)}")
        linked = " (linked from summary.md)" if is_experiment_folder(Path(folder)) and not args.out else ""
        print(f"wrote {len(figs)} figures as {'/'.join(formats).upper()} to {where}{linked}")
    return status


if __name__ == "__main__":
    sys.exit(main())
