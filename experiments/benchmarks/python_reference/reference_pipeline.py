#!/usr/bin/python3
"""A reference implementation of the paper's decoupled planner in plain Python (numpy,
scipy's Voronoi diagram and KD-tree, networkx's k shortest simple paths), written the way a
researcher would write it to try the method. It is the yardstick for cti's speed claims
(scripts/compare_with_python.sh) and a second opinion on theta*; it is not part of cti.

What it computes, on waypoint polylines (no start turn, no corner transitions, no loiter
loops, so its theta* differs a little from cti's, which plans on the flown paths):
the Voronoi road graph of the threats clipped to the field, without the edges that enter a
lethal radius; each vehicle's start and target joined to their m nearest graph vertices and
to each other; edge weights w_L L + w_T E with E by the three-point rule; the k best
loopless paths per vehicle (Yen's algorithm, networkx); per path the TOT interval
[L / v_max, L / v_min] and the cost w_L L + w_T E v_ref tau / L; the team optimum over the
intersection of the vehicles' intervals, exact for w_F = 0 (it lies at an interval's left end).

    reference_pipeline.py SCENARIO.yaml   -> one JSON line: theta, team_cost, stage times (ms)

Needs Debian's python3-numpy, python3-scipy, python3-networkx and python3-yaml.
"""
import itertools
import json
import math
import sys
import time

import networkx as nx
import numpy as np
import yaml
from scipy.spatial import QhullError, Voronoi, cKDTree


def read_scenario(path):
    with open(path) as f:
        doc = yaml.safe_load(f)
    field = doc["field"]
    box = (float(field["x_min"]), float(field["y_min"]), float(field["x_max"]), float(field["y_max"]))
    threats = [t for t in doc.get("threats", []) or [] if not t.get("popup") and not t.get("detection")]
    xy = np.array([t["position"] for t in threats], dtype=float).reshape(-1, 2)
    strength = np.array([float(t.get("strength", 1.0)) for t in threats])
    lethal = np.array([float(t.get("lethal_radius", 0.0)) for t in threats])
    w = doc.get("weights", {}) or {}
    if float(w.get("w_F", 0.0)) != 0.0:
        sys.exit("reference_pipeline: only w_F = 0 is implemented")
    planner = doc.get("planner", {}) or {}
    return {"box": box, "xy": xy, "strength": strength, "lethal": lethal,
            "w_L": float(w.get("w_L", 1.0)), "w_T": float(w.get("w_T", 0.0)), "v_ref": w.get("v_ref"),
            "k": int(planner.get("k", 10)), "m": int(planner.get("m", 3)), "vehicles": doc["vehicles"]}


def clip(p, q, box):
    """The part of segment p-q inside the box (Liang-Barsky), or None."""
    x0, y0, x1, y1 = box
    d = q - p
    lo, hi = 0.0, 1.0
    for num, den in ((p[0] - x0, -d[0]), (x1 - p[0], d[0]), (p[1] - y0, -d[1]), (y1 - p[1], d[1])):
        if den == 0.0:
            if num < 0.0:
                return None
        elif den < 0.0:
            lo = max(lo, num / den)
        else:
            hi = min(hi, num / den)
    if lo > hi:
        return None
    return p + lo * d, p + hi * d


def point_segment_distance(c, a, b):
    """Distances from points c (n x 2) to segments a-b (n x 2 each)."""
    ab = b - a
    t = np.clip(((c - a) * ab).sum(1) / np.maximum((ab * ab).sum(1), 1e-300), 0.0, 1.0)
    return np.linalg.norm(a + t[:, None] * ab - c, axis=1)


def three_point_exposure(a, b, xy, strength, chunk=4096):
    """E of each segment a-b by the paper's rule: L/3 times the sum over the points at 1/6, 1/2
    and 5/6 of sum_j s_j / d_j^4."""
    length = np.linalg.norm(b - a, axis=1)
    out = np.zeros(len(a))
    if len(xy) == 0:
        return length, out
    for s in range(0, len(a), chunk):
        e = slice(s, s + chunk)
        total = np.zeros(len(a[e]))
        for f in (1 / 6, 0.5, 5 / 6):
            pts = a[e] + f * (b[e] - a[e])
            d2 = np.maximum(((pts[:, None, :] - xy[None, :, :]) ** 2).sum(-1), 1e-12)
            total += (strength[None, :] / (d2 * d2)).sum(1)
        out[e] = length[e] / 3.0 * total
    return length, out


def road_graph(sc):
    """The Voronoi edges clipped to the field, without those that enter a lethal radius of
    their two threats (every other threat is farther from a Voronoi edge than they are)."""
    xy, box = sc["xy"], sc["box"]
    segments = []
    if len(xy) >= 3:
        try:
            vor = Voronoi(xy)
        except QhullError:
            vor = None
        if vor is not None:
            centre = xy.mean(axis=0)
            far = 4.0 * max(box[2] - box[0], box[3] - box[1])
            for (i, j), (u, v) in zip(vor.ridge_points, vor.ridge_vertices):
                if u >= 0 and v >= 0:
                    p, q = vor.vertices[u], vor.vertices[v]
                else:  # a ray from the finite end, away from the two threats' side of the centre
                    p = vor.vertices[max(u, v)]
                    t = xy[j] - xy[i]
                    n = np.array([-t[1], t[0]]) / np.linalg.norm(t)
                    if np.dot(0.5 * (xy[i] + xy[j]) - centre, n) < 0.0:
                        n = -n
                    q = p + far * n
                c = clip(p, q, box)
                if c is not None and np.linalg.norm(c[1] - c[0]) > 0.0:
                    segments.append((c[0], c[1], i, j))
    if not segments:
        return [], np.zeros((0, 2)), np.zeros((0, 2))
    a = np.array([s[0] for s in segments])
    b = np.array([s[1] for s in segments])
    ii = np.array([s[2] for s in segments])
    jj = np.array([s[3] for s in segments])
    keep = ((point_segment_distance(xy[ii], a, b) >= sc["lethal"][ii]) &
            (point_segment_distance(xy[jj], a, b) >= sc["lethal"][jj]))
    return segments, a[keep], b[keep]


def segment_is_clear(p, q, sc, tree):
    """p-q outside every lethal radius (threats near it found through the KD-tree)."""
    if tree is None:
        return True
    mid, half = 0.5 * (p + q), 0.5 * np.linalg.norm(q - p)
    near = tree.query_ball_point(mid, half + (sc["lethal"].max() if len(sc["lethal"]) else 0.0))
    if not near:
        return True
    near = np.array(near)
    d = point_segment_distance(sc["xy"][near], np.repeat(p[None], len(near), 0), np.repeat(q[None], len(near), 0))
    return bool((d >= sc["lethal"][near]).all())


def plan(sc):
    times = {}
    t = time.perf_counter()
    _, a, b = road_graph(sc)
    length, exposure = three_point_exposure(a, b, sc["xy"], sc["strength"])
    key = lambda p: (round(float(p[0]), 9), round(float(p[1]), 9))
    graph = nx.Graph()
    for pa, pb, L, E in zip(a, b, length, exposure):
        u, v = key(pa), key(pb)
        if u != v:
            graph.add_edge(u, v, L=float(L), E=float(E))
    times["graph"] = (time.perf_counter() - t) * 1e3

    t = time.perf_counter()
    nodes = list(graph.nodes)
    node_tree = cKDTree(np.array(nodes)) if nodes else None
    threat_tree = cKDTree(sc["xy"]) if len(sc["xy"]) else None
    pieces = []  # per vehicle: rows (lo, hi, a, b) of tau in [lo, hi] costing a + b tau
    for veh in sc["vehicles"]:
        g = graph.copy()
        start, target = np.array(veh["start"], float), np.array(veh["target"], float)
        links = [("S", "T")]
        for name, p in (("S", start), ("T", target)):
            if node_tree is not None:
                _, idx = node_tree.query(p, k=min(sc["m"], len(nodes)))
                for n in np.atleast_1d(idx):
                    links.append((name, np.array(nodes[n])) if name == "S" else (np.array(nodes[n]), "T"))
        for u, v in links:
            pu = start if isinstance(u, str) else u
            pv = target if isinstance(v, str) else v
            if not segment_is_clear(pu, pv, sc, threat_tree):
                continue
            L, E = three_point_exposure(pu[None], pv[None], sc["xy"], sc["strength"])
            g.add_edge(u if isinstance(u, str) else key(u), v if isinstance(v, str) else key(v), L=float(L[0]), E=float(E[0]))
        for _, _, d in g.edges(data=True):
            d["w"] = sc["w_L"] * d["L"] + sc["w_T"] * d["E"]
        v_min, v_max = float(veh["v_min"]), float(veh["v_max"])
        v_ref = float(sc["v_ref"]) if sc["v_ref"] is not None else 0.5 * (v_min + v_max)
        rows = []
        if "S" in g and "T" in g:
            try:
                for path in itertools.islice(nx.shortest_simple_paths(g, "S", "T", weight="w"), sc["k"]):
                    L = sum(g[x][y]["L"] for x, y in zip(path, path[1:]))
                    E = sum(g[x][y]["E"] for x, y in zip(path, path[1:]))
                    rows.append((L / v_max, L / v_min, sc["w_L"] * L, sc["w_T"] * E * v_ref / L))
            except nx.NetworkXNoPath:
                pass
        if not rows:
            sys.exit(f"reference_pipeline: vehicle {veh.get('id')} has no safe path in the road graph")
        pieces.append(np.array(rows))
    times["paths"] = (time.perf_counter() - t) * 1e3

    t = time.perf_counter()
    best_cost, best_theta = math.inf, None
    for theta in np.unique(np.concatenate([p[:, 0] for p in pieces])):
        cost = 0.0
        for p in pieces:
            on = (p[:, 0] <= theta) & (theta <= p[:, 1])
            if not on.any():
                cost = math.inf
                break
            cost += float((p[on, 2] + p[on, 3] * theta).min())
        if cost < best_cost:
            best_cost, best_theta = cost, float(theta)
    times["coordination"] = (time.perf_counter() - t) * 1e3
    return best_theta, best_cost, times


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    t = time.perf_counter()
    sc = read_scenario(sys.argv[1])
    read_ms = (time.perf_counter() - t) * 1e3
    theta, cost, times = plan(sc)
    if theta is None:
        sys.exit("reference_pipeline: no common time-over-target")
    print(json.dumps({"theta": theta, "team_cost": cost, "timing_ms": dict(read=read_ms, **times)}))


if __name__ == "__main__":
    main()
