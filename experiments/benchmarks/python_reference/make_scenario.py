#!/usr/bin/python3
"""A random cti scenario at the laboratory mission's scale, for speed comparisons.

Threats are uniform over a square field sized to the density of experiments/scenarios/
magicc_lab.yaml (27 threats in 5 m x 5 m), each of strength 1 and lethal radius 0.1 m.
Vehicles start on the left edge (x = 5 % of the side) at random heights and fly east to
targets on the right edge (x = 95 %), each start and target at least two lethal radii from
every threat; the speeds, heading rate and weights are the laboratory mission's.

    make_scenario.py --threats 2000 --vehicles 3 --seed 1 --out s.yaml
"""
import argparse
import math
import random
import sys

DENSITY = 27 / 25.0  # threats per m^2, as in the laboratory mission
LETHAL = 0.1         # m


def scenario_text(threats, vehicles, seed, k):
    rng = random.Random(seed)
    side = max(5.0, math.sqrt(max(threats, 1) / DENSITY))
    points = [(rng.uniform(0, side), rng.uniform(0, side)) for _ in range(threats)]
    cell = 4 * LETHAL
    buckets = {}
    for p in points:
        buckets.setdefault((int(p[0] // cell), int(p[1] // cell)), []).append(p)

    def clear(q):
        i, j = int(q[0] // cell), int(q[1] // cell)
        return all(math.dist(q, p) >= 2 * LETHAL
                   for di in (-1, 0, 1) for dj in (-1, 0, 1) for p in buckets.get((i + di, j + dj), []))

    def clear_point(x, spread):
        for _ in range(10000):
            q = (x, rng.uniform(*spread))
            if clear(q):
                return q
        sys.exit(f"make_scenario: no clear point at x = {x:g} m after 10,000 tries")

    lines = [f"name: random_{threats}x{vehicles}_seed{seed}",
             f"description: \"make_scenario.py: {threats} threats uniform in {side:.6g} m x {side:.6g} m, "
             f"{vehicles} vehicles, seed {seed}\"",
             f"field: {{x_min: 0.0, y_min: 0.0, x_max: {side:.10g}, y_max: {side:.10g}}}",
             "weights: {w_L: 1.0, w_T: 0.05, w_F: 0.0}",
             f"planner: {{k: {k}}}",
             "threats:"]
    lines += [f"  - {{id: T{i + 1}, position: [{p[0]:.10g}, {p[1]:.10g}], lethal_radius: {LETHAL}}}"
              for i, p in enumerate(points)]
    lines.append("vehicles:")
    for i in range(vehicles):
        s = clear_point(0.05 * side, (0.1 * side, 0.9 * side))
        t = clear_point(0.95 * side, (max(0.05 * side, s[1] - 0.05 * side), min(0.95 * side, s[1] + 0.05 * side)))
        lines.append(f"  - {{id: V{i + 1}, start: [{s[0]:.10g}, {s[1]:.10g}], heading_deg: 0, v_min: 0.0096, "
                     f"v_max: 0.0117, psi_dot_max_deg: 10, sensor_range: 0.45, target: [{t[0]:.10g}, {t[1]:.10g}]}}")
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--threats", type=int, required=True)
    ap.add_argument("--vehicles", type=int, required=True)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--k", type=int, default=10)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    if a.threats < 0 or a.vehicles < 1 or a.k < 1:
        sys.exit("make_scenario: --threats must be >= 0, --vehicles and --k >= 1")
    text = scenario_text(a.threats, a.vehicles, a.seed, a.k)
    with open(a.out + ".tmp", "w") as f:
        f.write(text)
    import os
    os.replace(a.out + ".tmp", a.out)


if __name__ == "__main__":
    main()
