#!/usr/bin/env python3
"""Compares the plans of two results folders case by case (runs.jsonl, matched by case id):
whether each vehicle chose the same candidate and extension, and how far the team cost moved.

    python3 scripts/compare_plans.py OLD_RESULTS NEW_RESULTS [EXPERIMENT...]

Prints one line per experiment and every case whose choices differ; exits 1 if any does.
"""
import json
import pathlib
import sys


def records(folder):
    out = {}
    path = folder / "runs.jsonl"
    if not path.exists():
        return out
    for line in path.read_text().splitlines():
        if line.strip():
            r = json.loads(line)
            out[r["case"]] = r
    return out


def choices(r):
    return [(v.get("id"), v.get("candidate"), v.get("extended")) for v in r.get("vehicles") or []]


def main(argv):
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    old_root, new_root = pathlib.Path(argv[1]), pathlib.Path(argv[2])
    names = argv[3:] or sorted(p.name for p in new_root.iterdir() if (p / "runs.jsonl").exists())
    differing = 0
    for name in names:
        old, new = records(old_root / name), records(new_root / name)
        shared = [c for c in new if c in old and old[c].get("status") == "ok" and new[c].get("status") == "ok"]
        diff = [c for c in shared if choices(old[c]) != choices(new[c])]
        moves = []
        for c in shared:
            a, b = old[c]["metrics"].get("team_cost"), new[c]["metrics"].get("team_cost")
            if a and b:
                moves.append((b - a) / abs(a))
        status = [c for c in new if c in old and old[c].get("status") != new[c].get("status")]
        worst = max(moves, key=abs) if moves else 0.0
        print(f"{name}: {len(shared)} cases compared, {len(diff)} with other choices, "
              f"{len(status)} with another status; team cost moved by at most {worst:+.2e} of itself")
        for c in diff[:20]:
            print(f"  {c} ({new[c].get('params')}, seed {new[c].get('mc_seed')}): {choices(old[c])} -> {choices(new[c])}")
        differing += len(diff) + len(status)
    return 1 if differing else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
