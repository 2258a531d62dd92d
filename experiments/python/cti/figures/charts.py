"""The charts of an experiment: a metric's group statistic against a key (the experiment file's
`figures:`), and every vehicle's value per group for closed-loop experiments."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib import ticker
from matplotlib.lines import Line2D

from .folders import ChartSpec, Experiment
from .quantities import (_facet_title, _number, _series_label, chart_title, parameter_quantity,
                         value_label)
from .statistics import BOOTSTRAP_SEED, MIN_INTERVAL_N, estimator_for, min_max_interval
from .style import (KNOWN_THREAT_COLOUR, SERIES_COLOURS, SERIES_MARKERS, VEHICLE_COLOURS, Figure, _spans_decades, _wrap,
                    style_log_axis)

RAW_POINTS_UP_TO = 3  # groups this small also show their cases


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
    quantity = exp.metric_quantity(spec.y)

    ncols = min(len(facets), 4)
    nrows = math.ceil(len(facets) / ncols)
    width = 6.4 if len(facets) == 1 else 3.1 * ncols + 0.6
    height = 4.0 if len(facets) == 1 else 2.9 * nrows + 0.9
    fig, axes = plt.subplots(nrows, ncols, figsize=(width, height), sharex=True, sharey=True, squeeze=False)
    truncated = False
    reasons: set[str] = set()
    dropped_nonpositive = 0
    n_seen: list[int] = []
    ranges = intervals = 0  # groups drawn with min-max bars, with confidence intervals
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
                if 1 < iv.n < MIN_INTERVAL_N:
                    iv = min_max_interval(vals, iv.centre)
                    ranges += 1
                elif iv.n >= MIN_INTERVAL_N:
                    intervals += 1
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
        if facet:  # wrapped to its panel's width, so that neighbouring titles stay apart
            ax.set_title(_wrap(", ".join(_facet_title(k, v) for k, v in facet.items()), int(width / ncols * 12)),
                         fontsize=9.5)
    for k in range(len(facets), nrows * ncols):
        axes[k // ncols][k % ncols].set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel(parameter_quantity(spec.x).axis_label() + (", log scale" if log_x else ""))
    for row in axes:  # wrapped to a panel's height, so that the rows' labels stay apart
        row[0].set_ylabel(_wrap(quantity.axis_label(), int((height - 0.9) / nrows * 10)) if nrows > 1
                          else quantity.axis_label())

    if ranges and not intervals:
        bars = f"smallest to largest value (fewer than {MIN_INTERVAL_N} cases per group: no confidence interval)"
    elif ranges:
        bars = (f"{est.interval_words} for groups of {MIN_INTERVAL_N} or more cases, smallest to largest value for "
                f"smaller ones")
    else:
        bars = est.interval_words
    note = f"Points: {est.centre_words} over {_n_text(n_seen)}; bars: {bars}"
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
    title = chart_title(quantity, spec.x, colour_key, facet_keys)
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


def _combinations(keys: list[tuple[str, list[str]]]) -> list[dict[str, str]]:
    out: list[dict[str, str]] = [{}]
    for key, values in keys:
        out = [{**o, key: v} for o in out for v in values]
    return out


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
    quantity = exp.metric_quantity(metric, vehicle=True)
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
    labels = ["\n".join(value_label(k, g[k]) for k in keys) or "all" for g in groups]
    longest = max(len(line) for label in labels for line in label.split("\n"))
    if longest * 0.075 > 0.95 * (width - 1.0) / len(groups):  # 9 pt: about 0.075 in a character
        ax.set_xticklabels([label.replace("\n", " ") for label in labels], rotation=90, fontsize=8)
    else:
        ax.set_xticklabels(labels)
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
