"""What every figure shares: its colours and markers, log-axis ticks, text wrapping, and how a
figure is written to its files."""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Sequence

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
from matplotlib import ticker

# The one palette and marker set of every cti figure (also compiled into the C++ SVGs and given
# to the replay page): colour-blind safe (Okabe and Ito), vehicles never a threat's colour.
PALETTE = json.loads((Path(__file__).with_name("palette.json")).read_text(encoding="utf-8"))
# matplotlib's names for the palette's markers.
MARKER_SYMBOLS = {"circle": "o", "square": "s", "triangle_up": "^", "diamond": "D", "triangle_down": "v",
                  "plus": "P", "x": "X", "triangle_left": "<", "star": "*", "triangle_heading": (3, 0, -90)}
SERIES_COLOURS = list(PALETTE["series"])
SERIES_MARKERS = [MARKER_SYMBOLS[m] for m in PALETTE["markers"]["series"]]
VEHICLE_COLOURS = list(PALETTE["vehicles"])
KNOWN_THREAT_COLOUR = PALETTE["known_threat"]
POPUP_COLOUR = PALETTE["popup"]
POPUP_EDGE = PALETTE["popup_edge"]
HIT_COLOUR = PALETTE["hit"]
FAILURE_COLOUR = PALETTE["failure"]
# Reference lines (the final planned TOT): no vehicle's or series' colour.
REFERENCE_COLOUR = PALETTE["reference"]
START_MARKER = MARKER_SYMBOLS[PALETTE["markers"]["start"]]
TARGET_MARKER = MARKER_SYMBOLS[PALETTE["markers"]["target"]]
VEHICLE_MARKER = MARKER_SYMBOLS[PALETTE["markers"]["vehicle"]]
ARRIVAL_MARKER = MARKER_SYMBOLS[PALETTE["markers"]["arrival"]]
HIT_MARKER = MARKER_SYMBOLS[PALETTE["markers"]["hit"]]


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


def _drawn_tick_labels(axis) -> list:
    """The tick labels an axis draws: those of ticks within its view (matplotlib keeps the
    others' labels, undrawn, where they last were)."""
    lo, hi = sorted(axis.get_view_interval())
    slack = 1e-12 * abs(hi - lo)
    out = []
    for ticks in (axis.get_major_ticks(), axis.get_minor_ticks()):
        for t in ticks:
            loc = t.get_loc()
            if t.get_visible() and loc is not None and lo - slack <= loc <= hi + slack:
                out += [label for label in (t.label1, t.label2) if label.get_visible()]
    return out


def drawn_texts(fig) -> list:
    """Every text a figure draws: its own (the title, the caption), its legends', and each
    visible axes' titles, axis labels, texts, legend and drawn tick labels."""
    found = list(fig.texts)
    for lg in fig.legends:
        found += list(lg.get_texts()) + [lg.get_title()]
    for ax in fig.axes:
        if not ax.get_visible():
            continue
        found += [ax.title, ax._left_title, ax._right_title, ax.xaxis.label, ax.yaxis.label] + list(ax.texts)
        if ax.get_legend() is not None:
            found += list(ax.get_legend().get_texts()) + [ax.get_legend().get_title()]
        found += _drawn_tick_labels(ax.xaxis) + _drawn_tick_labels(ax.yaxis)
    unique = list({id(t): t for t in found}.values())
    return [t for t in unique if t.get_visible() and t.get_text().strip()]


def text_collisions(fig, tolerance_px: float = 1.0) -> list[tuple[str, str]]:
    """Pairs of drawn texts whose boxes overlap by more than tolerance_px both ways, as laid out
    when the figure is drawn: what a reader would see written over each other."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    boxes = [(t.get_text(), t.get_window_extent(renderer)) for t in drawn_texts(fig)]
    out = []
    for i, (a, ba) in enumerate(boxes):
        for b, bb in boxes[i + 1:]:
            if (min(ba.x1, bb.x1) - max(ba.x0, bb.x0) > tolerance_px
                    and min(ba.y1, bb.y1) - max(ba.y0, bb.y0) > tolerance_px):
                out.append((a, b))
    return out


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
