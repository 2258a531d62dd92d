"""What the figures call things: metrics and parameters as axis quantities with SI units, and
the labels, titles and tick texts made from them. Pure Python, so that it also imports where
numpy or matplotlib is missing."""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Iterable, Mapping, Sequence


@dataclass(frozen=True)
class Quantity:
    """A metric or parameter as an axis shows it: a label and its unit ("" when dimensionless)."""

    label: str
    unit: str = ""
    nonnegative: bool = True  # a confidence interval is truncated at 0
    symbol: str = ""  # a parameter's symbol, for panel titles: "k = 5"

    def axis_label(self) -> str:
        return f"{self.label} ({self.unit})" if self.unit else self.label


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


def metric_quantity(name: str, table: Mapping[str, Quantity] | None = None) -> Quantity:
    """The axis quantity of a metric: from `table` (a results folder's own, as cti recorded it:
    Experiment.metric_quantity), else labelled from its name and unit suffix."""
    if table and name in table:
        return table[name]
    for suffix, unit in _SUFFIX_UNITS:
        if name.endswith(suffix):
            return Quantity(name[: -len(suffix)].replace("_", " ").capitalize(), unit)
    return Quantity(name.replace("_", " ").capitalize())


def metric_table(entries: Iterable[Mapping[str, str]]) -> dict[str, Quantity]:
    """A manifest's metric table (name, unit, label per metric) as quantities."""
    return {e["name"]: Quantity(e.get("label") or metric_quantity(e["name"]).label, e.get("unit", "")) for e in entries}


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


def chart_title(y: Quantity, x: str, colour_key: str | None, facet_keys: Sequence[str]) -> str:
    """"Plan time against team size N, per planner, one panel per k": what the chart shows, from
    its metric's quantity and its keys."""
    def name(q: Quantity) -> str:
        return _without_brackets(q.label)

    title = f"{name(y)} against {_lower_first(name(parameter_quantity(x)))}"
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
