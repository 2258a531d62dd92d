"""The figures of one closed-loop flight: the mission snapshot sequence (maps) and the range to
target against time."""

from __future__ import annotations

import math

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.collections import PatchCollection
from matplotlib.legend_handler import HandlerBase
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch, Rectangle
from mpl_toolkits.axes_grid1.anchored_artists import AnchoredSizeBar

from .folders import Simulation
from .quantities import _length_text
from .style import (ARRIVAL_MARKER, FAILURE_COLOUR, HIT_COLOUR, HIT_MARKER, KNOWN_THREAT_COLOUR, POPUP_COLOUR, POPUP_EDGE,
                    REFERENCE_COLOUR, START_MARKER, TARGET_MARKER, VEHICLE_MARKER, Figure, _wrap)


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
    hits = _hit_points(sim)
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
        # The hits so far (the title counts them): where each vehicle entered a lethal radius.
        for t_hit, x, y in hits:
            if t_hit <= t_end + 1e-9:
                ax.plot([x], [y], marker=HIT_MARKER, markersize=10 if not many else 6, color=HIT_COLOUR,
                        markeredgecolor="black", markeredgewidth=0.7, zorder=8, linestyle="none")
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
    handles, handler_map = _map_legend(sim, many, bool(hits))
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
               "stars: targets; triangles: the vehicles at the panel's end" + ("; red crosses: hits (where a vehicle "
               "entered a lethal radius)." if hits else "."))
    return Figure("snapshots", caption, fig)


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
            ax.plot(*v["start"], marker=START_MARKER, markersize=6 if not many else 3, color=sim.colour(vid),
                    markeredgecolor="black", markeredgewidth=0.6, zorder=6, linestyle="none")
        if "target" in v:
            ax.plot(*v["target"], marker=TARGET_MARKER, markersize=12 if not many else 5, color=sim.colour(vid),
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


def _hit_points(sim: Simulation) -> list[tuple[float, float, float]]:
    """(time, x, y) of each hit: the first sample of a hit vehicle inside that threat's lethal
    radius (the closest sample to it, should the crossing fall between two samples)."""
    traj = sim.trajectory
    threats = {t["id"]: t for t in sim.threats}
    out = []
    for v in sim.summary.get("vehicles", []):
        d = traj[traj["vehicle"] == str(v["id"])]
        for tid in v.get("hit_threats", []) or []:
            t = threats.get(tid)
            if t is None or d.empty:
                continue
            dist = np.hypot(d["x"].to_numpy() - t["position"][0], d["y"].to_numpy() - t["position"][1])
            inside = np.nonzero(dist <= float(t.get("lethal_radius", 0.0)))[0]
            k = int(inside[0]) if len(inside) else int(np.argmin(dist))
            out.append((float(d["time"].iloc[k]), float(d["x"].iloc[k]), float(d["y"].iloc[k])))
    return out


def _map_legend(sim: Simulation, many: bool, any_hit: bool = False) -> tuple[list, dict]:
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
    if any_hit:
        h.append(Line2D([], [], marker=HIT_MARKER, markersize=9, color=HIT_COLOUR, markeredgecolor="black",
                        linestyle="none", label="hit (entered a lethal radius)"))
    h += [
        Line2D([], [], marker=START_MARKER, color="#777777", markeredgecolor="black", linestyle="none", label="start"),
        Line2D([], [], marker=TARGET_MARKER, markersize=11, color="#777777", markeredgecolor="black", linestyle="none", label="target"),
        Line2D([], [], marker=VEHICLE_MARKER, markersize=8, color="#777777", markeredgecolor="black", linestyle="none",
               label="vehicle at the panel's end"),
    ]
    return h, {hollow: _HollowLineHandler()}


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
        ax.axvline(t0, color=FAILURE_COLOUR if e.get("status") != "ok" else REFERENCE_COLOUR, linestyle=":", linewidth=1.0, zorder=1)
        ax.text(t0, 1.0, " " + ",".join(e.get("threats", [])) + (" (failed)" if e.get("status") != "ok" else ""),
                transform=ax.get_xaxis_transform(), fontsize=7.5, va="bottom", ha="left", color="#444444",
                rotation=0, clip_on=False)
    for vid in sim.vehicle_ids:
        d = traj[traj["vehicle"] == vid]
        ax.plot(d["time"], d["range_to_target"], color=sim.colour(vid), linewidth=1.6, label=f"vehicle {vid}", zorder=3)
    for v in s["vehicles"]:
        t = v.get("arrival_time")
        if isinstance(t, (int, float)):
            ax.plot([t], [v.get("miss_distance") or 0.0], marker=ARRIVAL_MARKER, markersize=5, color=sim.colour(str(v["id"])),
                    markeredgecolor="black", markeredgewidth=0.6, zorder=5, linestyle="none", clip_on=False)
    tot = s.get("final_planned_tot")
    if isinstance(tot, (int, float)):
        ax.axvline(tot, color=REFERENCE_COLOUR, linestyle="--", linewidth=1.3, zorder=2)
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
                Line2D([], [], color=REFERENCE_COLOUR, linestyle="--", label=f"final planned TOT ({tot:.4g} s)"
                       if isinstance(tot, (int, float)) else "final planned TOT"),
                Line2D([], [], marker=ARRIVAL_MARKER, color="#777777", markeredgecolor="black", linestyle="none", label="arrival")]
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False, fontsize=8.5)
    fig.suptitle(f"{sim.name}: range to target, ×{s.get('speed_scale', 1):g} speed, {sim.latency_text()}", fontsize=11)
    fig.tight_layout()
    caption = (f"Range to target against time ({sim.name}, {sim.latency_text()}); the dashed line is the final "
               "planned time over target, dots the arrivals, shaded the planning latency, dotted the replans.")
    return Figure("range", caption, fig)
