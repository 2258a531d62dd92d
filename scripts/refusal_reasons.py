#!/usr/bin/env python3
"""Tallies the refusals of an experiment's cases by reason and writes refusals.md beside them.

    scripts/refusal_reasons.py results/completeness [--by KEY ...]

A failed case's error names why the planner refused: no safe path for some vehicle, no
common TOT, or something else. The table counts cases per group of the given parameter keys
(default: every swept key), with the share refused for each reason, and the mean team cost
over the cases that planned in every group's run (a paired comparison needs the same
missions: `--pair KEY` compares the values of KEY mission by mission).
"""
import argparse
import json
import os
import sys
import tempfile
from collections import defaultdict


def reason(error):
    if error is None:
        return None
    text = error if isinstance(error, str) else json.dumps(error)
    if "has no safe path" in text or "no candidate path it can fly safely" in text:
        return "no safe path"
    if "time-over-target" in text or "TOT" in text:
        return "no common TOT"
    return "other"


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder")
    ap.add_argument("--by", nargs="*", default=None, help="parameter keys to group by (default: all)")
    ap.add_argument("--pair", default=None, help="compare the team cost between this key's values, mission by mission")
    a = ap.parse_args(argv)
    rows = []
    with open(os.path.join(a.folder, "runs.jsonl"), encoding="utf-8") as f:
        for line in f:
            if line.strip():
                rows.append(json.loads(line))
    if not rows:
        sys.exit(f"{a.folder}/runs.jsonl: no cases")
    keys = a.by if a.by is not None else sorted(rows[0]["params"])
    groups = defaultdict(list)
    for r in rows:
        groups[tuple(str(r["params"].get(k)) for k in keys)].append(r)
    reasons = ["no safe path", "no common TOT", "other"]
    out = ["# Refusals by reason", "",
           f"From `{os.path.join(a.folder, 'runs.jsonl')}` ({len(rows)} cases). A refusal is a failed case "
           "(exit 3); its reason is read from its error.", "",
           "| " + " | ".join(keys) + " | cases | planned | " + " | ".join(reasons) + " |",
           "|" + "---|" * len(keys) + "---:|---:|" + "---:|" * len(reasons)]
    totals = defaultdict(lambda: defaultdict(int))
    for g in sorted(groups):
        cs = groups[g]
        n = defaultdict(int)
        for r in cs:
            n[reason(r.get("error")) or "planned"] += 1
        cells = [f"{n[x]} ({100.0 * n[x] / len(cs):.0f} %)" if n[x] else "0" for x in reasons]
        out.append("| " + " | ".join(g) + f" | {len(cs)} | {n['planned']} | " + " | ".join(cells) + " |")
    if a.pair:
        # Missions are the same when every other parameter and the seed are.
        by_mission = defaultdict(dict)
        for r in rows:
            other = tuple(sorted((k, str(v)) for k, v in r["params"].items() if k not in a.pair.split(",")))
            label = ", ".join(f"{k}={str(r['params'].get(k)).lower()}" for k in a.pair.split(","))
            by_mission[(other, r["mc_seed"])][label] = r
        values = sorted({v for m in by_mission.values() for v in m})
        out += ["", f"## Paired by `{a.pair}`", "",
                "| planner | planned | refused | planned where the other refused |", "|---|---:|---:|---:|"]
        for v in values:
            planned = sum(1 for m in by_mission.values() if v in m and m[v].get("error") is None)
            refused = sum(1 for m in by_mission.values() if v in m and m[v].get("error") is not None)
            only = sum(1 for m in by_mission.values() if v in m and m[v].get("error") is None and
                       any(w != v and m[w].get("error") is not None for w in m))
            out.append(f"| {v} | {planned} | {refused} | {only} |")
        if len(values) == 2:
            ratios = []
            for m in by_mission.values():
                if all(v in m and m[v].get("error") is None for v in values):
                    c0, c1 = (m[v]["metrics"]["team_cost"] for v in values)
                    if c0 and c1:
                        ratios.append(c0 / c1 - 1.0)
            if ratios:
                ratios.sort()
                med = ratios[len(ratios) // 2]
                out += ["", f"Team cost with {values[0]} relative to {values[1]} on the {len(ratios)} missions both "
                        f"planned: median {100 * med:+.2f} %, min {100 * ratios[0]:+.2f} %, max {100 * ratios[-1]:+.2f} %."]
    text = "\n".join(out) + "\n"
    target = os.path.join(a.folder, "refusals.md")
    fd, tmp = tempfile.mkstemp(dir=a.folder, prefix=".refusals.")
    with os.fdopen(fd, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, target)
    print(text, end="")
    print(f"wrote {target}")


if __name__ == "__main__":
    main(sys.argv[1:])
