#!/usr/bin/env python3
"""Cases per second of `cti run` at 1, 2 and 4 MPI ranks, and the MPI hand-out's cost per case.

For each experiment (a sweep of short plan cases and one of closed-loop cases) it runs, in turn
and `--repeat` times over, interleaved so that the machine's noise falls on every setting alike:

  one process, 1 job      cti run EXP --jobs 1          (what mpirun -np 1 runs: one rank is an
                                                         ordinary run)
  one process, 2 jobs     cti run EXP --jobs 2          (this process's own threads)
  2 processes side by side, 1 job each, half the cases each (no MPI: the same missions, seeds
                          1..N/2 and N/2+1..N of the same experiment; the time is the later one's)
  2 ranks, 1 job each     mpirun -np 2 cti run EXP --jobs 1
  4 ranks, 1 job each     mpirun -np 4 cti run EXP --jobs 1

The time is the run's own wall time from manifest.json (cases handed out and recorded, without
the launcher's start-up, which is given apart). The hand-out's cost per case is the extra time a
rank spends per case in the 2-rank run against the 2 processes side by side, which do the same
work on the same cores in the same way (a process or rank with 1 job measures each case's peak
memory, 2 jobs of one process do not) without MPI: (t_2ranks - t_2processes) x 2 / cases.

Writes OUT/throughput.md and OUT/throughput.json. Usage:
  python3 scripts/mpi_throughput.py [--cti build/experiments/cti] [--out results/cluster] [--repeat 3]
"""
import argparse
import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
EXPERIMENTS = [("plan", "experiments/cluster/throughput_plan.yaml"),
               ("closed loop", "experiments/cluster/throughput_simulate.yaml")]


def settings(mpirun):
    launch = [mpirun, "--allow-run-as-root", "--oversubscribe"] if os.geteuid() == 0 else [mpirun, "--oversubscribe"]
    return [("1 process, 1 job", [], ["--jobs", "1"], 1),
            ("1 process, 2 jobs", [], ["--jobs", "2"], 2),
            ("2 processes side by side, 1 job each", None, None, 2),
            ("2 ranks, 1 job each", launch + ["-np", "2"], ["--jobs", "1"], 2),
            ("4 ranks, 1 job each", launch + ["-np", "4"], ["--jobs", "1"], 4)]


def manifest_of(cmd, out, p):
    if p.returncode != 0:
        sys.exit(f"failed ({p.returncode}): {' '.join(cmd)}\n{p.stderr[-3000:]}")
    m = json.load(open(os.path.join(out, "manifest.json")))
    if m["recorded"] != m["cases"] or m["failed"]:
        sys.exit(f"{' '.join(cmd)}: {m['recorded']} of {m['cases']} recorded, {m['failed']} failed")
    return m


def one_run(cti, exp, prefix, args, work):
    out = os.path.join(work, "out")
    shutil.rmtree(out, ignore_errors=True)
    cmd = prefix + [cti, "run", os.path.join(ROOT, exp), "--out", out, "--no-figures"] + args
    t0 = time.monotonic()
    p = subprocess.run(cmd, capture_output=True, text=True)
    total = time.monotonic() - t0
    m = manifest_of(cmd, out, p)
    s = m["sessions"][-1]
    return {"wall_s": s["wall_s"], "process_s": total, "cases": m["cases"], "ranks": s.get("ranks", 1)}


def halves(exp, work):
    """The experiment as two files of half its seeds each (same name: the same missions)."""
    text = open(os.path.join(ROOT, exp)).read()
    lines = text.splitlines()
    i = next(k for k, l in enumerate(lines) if l.startswith("seeds:"))
    n = int(lines[i].split(":")[1])
    files = []
    for h, seeds in enumerate((range(1, n // 2 + 1), range(n // 2 + 1, n + 1))):
        lines[i] = "seeds: [" + ", ".join(map(str, seeds)) + "]"
        path = os.path.join(work, f"half{h}.yaml")
        open(path, "w").write("\n".join(lines) + "\n")
        files.append(path)
    return files


def side_by_side(cti, exp, work):
    """Two 1-job processes at once, half the cases each; the time is the later one's."""
    procs = []
    t0 = time.monotonic()
    for h, half in enumerate(halves(exp, work)):
        out = os.path.join(work, f"out{h}")
        shutil.rmtree(out, ignore_errors=True)
        cmd = [cti, "run", half, "--out", out, "--no-figures", "--jobs", "1"]
        procs.append((cmd, out, subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)))
    walls, cases = [], 0
    for cmd, out, p in procs:
        so, se = p.communicate()
        p.stdout, p.stderr = so, se
        m = manifest_of(cmd, out, p)
        walls.append(m["sessions"][-1]["wall_s"])
        cases += m["cases"]
    return {"wall_s": max(walls), "process_s": time.monotonic() - t0, "cases": cases, "ranks": 1}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cti", default=os.path.join(ROOT, "build/experiments/cti"))
    ap.add_argument("--mpirun", default=shutil.which("mpirun") or "mpirun")
    ap.add_argument("--out", default=os.path.join(ROOT, "results/cluster"))
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    cti = os.path.abspath(a.cti)
    version = subprocess.run([cti, "--version"], capture_output=True, text=True).stdout.strip()
    mpi_version = subprocess.run([a.mpirun, "--version"], capture_output=True, text=True).stdout.splitlines()[0]
    work = tempfile.mkdtemp(prefix="cti_mpi_throughput_")
    table = {}
    try:
        for label, exp in EXPERIMENTS:
            runs = {name: [] for name, *_ in settings(a.mpirun)}
            for rep in range(a.repeat):
                for name, prefix, args, _ in settings(a.mpirun):
                    r = side_by_side(cti, exp, work) if prefix is None else one_run(cti, exp, prefix, args, work)
                    runs[name].append(r)
                    print(f"{label:12} {name:38} run {rep + 1}: {r['cases']} cases in {r['wall_s']:.3f} s "
                          f"({r['cases'] / r['wall_s']:.1f} cases/s; process {r['process_s']:.2f} s)", flush=True)
            table[label] = {"experiment": exp, "runs": runs}
    finally:
        shutil.rmtree(work, ignore_errors=True)

    lines = ["# `cti run` under MPI: cases per second", "",
             f"Measured by `python3 scripts/mpi_throughput.py` ({a.repeat} runs of each setting, interleaved; "
             "the median is shown, and the range of the runs).", "",
             f"- cti: {version}", f"- MPI: {mpi_version}", f"- host: {platform.node()}, {os.cpu_count()} cores, "
             f"{platform.machine()}", f"- date: {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}", "",
             "Time is the run's own wall time (manifest.json: cases handed out, run and recorded); "
             "`process` adds the launcher's start-up and the report. With more ranks than the machine's "
             f"{os.cpu_count()} cores the ranks share them (`--oversubscribe`).", ""]
    for label, t in table.items():
        runs = t["runs"]
        n = next(iter(runs.values()))[0]["cases"]
        lines += [f"## {label}: `{t['experiment']}` ({n} cases)", "",
                  "| setting | cases/s | range | vs 1 process, 1 job | process s |", "|---|---:|---:|---:|---:|"]
        base = statistics.median(n / r["wall_s"] for r in runs["1 process, 1 job"])
        for name, rs in runs.items():
            rates = [n / r["wall_s"] for r in rs]
            med = statistics.median(rates)
            lines.append(f"| {name} | {med:.1f} | {min(rates):.1f} to {max(rates):.1f} | {med / base:.2f}x | "
                         f"{statistics.median(r['process_s'] for r in rs):.2f} |")
        t1 = statistics.median(r["wall_s"] for r in runs["1 process, 1 job"])
        tp = statistics.median(r["wall_s"] for r in runs["2 processes side by side, 1 job each"])
        m2 = statistics.median(r["wall_s"] for r in runs["2 ranks, 1 job each"])
        cost = (m2 - tp) * 2 / n * 1e3
        per_case = t1 / n * 1e3
        t["handout_ms_per_case"] = cost
        t["case_ms"] = per_case
        formula = (f"(t(2 ranks) - t(2 processes side by side)) x 2 / {n}; medians {m2:.3f} and {tp:.3f} s")
        if cost > 0:
            lines += ["", f"Hand-out cost: {cost:.2f} ms per case, against {per_case:.1f} ms for a case alone "
                      f"({formula}).", ""]
        else:
            lines += ["", f"Hand-out cost: none measurable ({cost:.2f} ms per case, {formula}): the 2 ranks were as fast "
                      "as the 2 processes side by side, whose time is their slower half's (the halves' missions differ, "
                      "and cases handed out one at a time even that out).", ""]
    os.makedirs(a.out, exist_ok=True)
    for name, text in (("throughput.md", "\n".join(lines) + "\n"),
                       ("throughput.json", json.dumps({"cti": version, "mpi": mpi_version, "host": platform.node(),
                                                       "cores": os.cpu_count(), "table": table}, indent=1) + "\n")):
        tmp = os.path.join(a.out, f".{name}.tmp")
        with open(tmp, "w") as f:
            f.write(text)
        os.replace(tmp, os.path.join(a.out, name))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
