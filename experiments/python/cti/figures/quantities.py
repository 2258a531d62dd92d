"""What the figures call things: metrics and parameters as axis quantities with SI units, and
the labels, titles and tick texts made from them. Pure Python, so that it also imports where
numpy or matplotlib is missing."""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Sequence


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


def _length_text(x: float) -> str:
    if x >= 1000:
        return f"{x / 1000:g} km"
    if x < 0.01:
        return f"{x * 1000:g} mm"
    if x < 1:
        return f"{x * 100:g} cm"
    return f"{x:g} m"
