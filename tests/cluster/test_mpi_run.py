#!/usr/bin/env python3
"""`cti run` under mpirun: the same records as one process, and faults that lose nothing.

Each check runs the real program under the real launcher (Open MPI's mpirun, as root with
--allow-run-as-root --oversubscribe) and reads the files it writes:

  same_records   mpirun -np 3 gives the records of a one-process run (wall times aside), each case
                 once, the same figures, and a manifest and summary that name the 3 ranks.
  refused        a folder holding results, without --resume: rank 0's error, and every rank ends.
  disagreement   ranks given another experiment file, or a missing one (mpirun's MPMD form): one
                 error, naming the rank, and nothing written.
  kill_worker    kill -9 of a rank mid-run: mpirun ends the job; --resume completes it with each
                 case once and the one-process records.
  recovery       the same kill under mpirun --enable-recovery: rank 0 takes the rank as lost, hands
                 its cases out again, and the same run completes, no case lost or twice.
  sigterm        SIGTERM to mpirun: rank 0 says so; --resume completes the run.

Usage: test_mpi_run.py --cti CTI --mpirun MPIRUN --sweep SWEEP.yaml --long LONG.yaml --work DIR
Exit 0 when every check passes, 1 otherwise (each failure printed).
"""
import argparse
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time

FAILURES = []


def check(cond, what):
    if not cond:
        FAILURES.append(what)
        print("FAIL:", what, flush=True)
    return cond


def launcher(args, np_, extra=()):
    return [args.mpirun, "--allow-run-as-root", "--oversubscribe", *extra, "-np", str(np_)]


def run(cmd, timeout=600, **kw):
    t0 = time.monotonic()
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, **kw)
    print(f"$ {' '.join(cmd)}  -> exit {p.returncode} in {time.monotonic() - t0:.1f} s", flush=True)
    return p


def records(folder):
    """runs.jsonl as a list of dicts; every line must be a whole record."""
    out = []
    with open(os.path.join(folder, "runs.jsonl")) as f:
        for n, line in enumerate(f, 1):
            check(line.endswith("\n"), f"{folder}/runs.jsonl line {n} is cut")
            out.append(json.loads(line))
    return out


def wall_time_metrics(folder):
    """The metrics summary.md's glossary marks as wall time (measured, not reproducible)."""
    text = open(os.path.join(folder, "summary.md")).read()
    return set(re.findall(r"^- `([^`]+)`: .*\(wall time\)$", text, re.M))


def comparable(rec, wall):
    r = {k: v for k, v in rec.items() if k not in ("wall_s", "finished")}
    r["metrics"] = {k: v for k, v in rec.get("metrics", {}).items() if k not in wall}
    r["vehicles"] = [{k: v for k, v in veh.items() if k not in wall} for veh in rec.get("vehicles", [])]
    return r


def compare_records(got_dir, ref_dir, label):
    ref = records(ref_dir)
    got = records(got_dir)
    wall = wall_time_metrics(ref_dir)
    ids = [r["case"] for r in got]
    dup = sorted({i for i in ids if ids.count(i) > 1})
    check(not dup, f"{label}: cases recorded twice: {dup}")
    ref_by = {r["case"]: comparable(r, wall) for r in ref}
    got_by = {r["case"]: comparable(r, wall) for r in got}
    missing = sorted(set(ref_by) - set(got_by))
    extra = sorted(set(got_by) - set(ref_by))
    check(not missing, f"{label}: {len(missing)} cases missing, e.g. {missing[:3]}")
    check(not extra, f"{label}: {len(extra)} cases no one-process run has, e.g. {extra[:3]}")
    differ = [i for i in ref_by if i in got_by and ref_by[i] != got_by[i]]
    if differ:
        i = differ[0]
        diff = {k: (ref_by[i].get(k), got_by[i].get(k)) for k in ref_by[i] if ref_by[i].get(k) != got_by[i].get(k)}
        check(False, f"{label}: {len(differ)} records differ from the one-process run; case {i}: {diff}")
    # results.csv holds the same rows as runs.jsonl.
    with open(os.path.join(got_dir, "results.csv")) as f:
        rows = f.read().splitlines()
    check(len(rows) == 1 + len(got), f"{label}: results.csv has {len(rows) - 1} rows for {len(got)} records")
    return len(got)


def rank_pids(rank):
    """PIDs of cti processes of the given MPI rank (from their environment)."""
    pids = []
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            cmd = open(f"/proc/{d}/cmdline", "rb").read().split(b"\0")
            env = open(f"/proc/{d}/environ", "rb").read().split(b"\0")
        except OSError:
            continue
        if not cmd or not cmd[0].endswith(b"/cti"):
            continue
        if f"OMPI_COMM_WORLD_RANK={rank}".encode() in env:
            pids.append(int(d))
    return pids


def wait_for_lines(folder, n, proc, timeout=120):
    path = os.path.join(folder, "runs.jsonl")
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if proc.poll() is not None:
            return False
        if os.path.exists(path):
            with open(path) as f:
                if sum(1 for _ in f) >= n:
                    return True
        time.sleep(0.05)
    return False


def start(cmd):
    print(f"$ {' '.join(cmd)} &", flush=True)
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cti", required=True)
    ap.add_argument("--mpirun", required=True)
    ap.add_argument("--sweep", required=True)
    ap.add_argument("--long", required=True)
    ap.add_argument("--work", required=True)
    args = ap.parse_args()
    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    w = lambda name: os.path.join(args.work, name)
    cti = args.cti

    # ---- same_records: three ranks against one process.
    p = run([cti, "run", args.sweep, "--out", w("one"), "--jobs", "1", "--no-figures"])
    check(p.returncode == 0, f"one-process run exit {p.returncode}: {p.stderr[-2000:]}")
    p = run(launcher(args, 3) + [cti, "run", args.sweep, "--out", w("three"), "--jobs", "1", "--no-figures"])
    check(p.returncode == 0, f"mpirun -np 3 exit {p.returncode}: {p.stderr[-2000:]}")
    if p.returncode == 0:
        n = compare_records(w("three"), w("one"), "mpirun -np 3")
        check(n == 12, f"mpirun -np 3 recorded {n} cases, not 12")
        check("on 3 MPI ranks" in p.stdout, f"the header does not name the ranks: {p.stdout[:300]}")
        manifest = json.load(open(w("three/manifest.json")))
        check(manifest["sessions"][-1].get("ranks") == 3, f"manifest ranks: {manifest['sessions'][-1]}")
        procs = manifest["sessions"][-1].get("processes", [])
        check(len(procs) == 3 and sum(p["cases"] for p in procs) == 12 and not any(p["lost"] for p in procs),
              f"the manifest's cases per rank: {procs}")
        check("3 MPI ranks" in open(w("three/summary.md")).read(), "summary.md does not name the 3 ranks")
        # The figures and flights the representative cases drew, sent by whichever rank ran them.
        def files(d):
            out = {}
            for root, _, names in os.walk(d):
                for name in names:
                    rel = os.path.relpath(os.path.join(root, name), d)
                    if rel.startswith(("figures", "cases")):
                        out[rel] = open(os.path.join(root, name), "rb").read()
            return out
        one, three = files(w("one")), files(w("three"))
        check(sorted(one) == sorted(three) and one, f"case files differ: {sorted(one)} vs {sorted(three)}")
        for rel in one:
            if rel.endswith((".svg", "trajectory.csv")) and rel in three:  # events.csv has planner times
                check(one[rel] == three[rel], f"{rel} differs between the runs")

    # ---- refused: rank 0's error ends every rank.
    p = run(launcher(args, 3) + [cti, "run", args.sweep, "--out", w("three"), "--no-figures"], timeout=120)
    check(p.returncode != 0 and "add --resume" in p.stderr,
          f"a second run on a folder with results: exit {p.returncode}, stderr {p.stderr[-800:]}")
    check(p.stderr.count("holds the results of an earlier run") == 1,
          f"the refusal should be said once (by rank 0): {p.stderr[-800:]}")

    # ---- disagreement: ranks that see another experiment, or none (mpirun's MPMD form gives
    # rank 0 one command line and ranks 1 and 2 another).
    base = launcher(args, 1)
    mpmd = lambda other: base + [cti, "run", args.sweep, "--out", w("mpmd")] + [":", "-np", "2", cti, "run", other,
                                                                              "--out", w("mpmd")]
    p = run(mpmd(args.long), timeout=120)
    check(p.returncode == 2 and "rank 1 of 3" in p.stderr and "expands the experiment to other cases than rank 0" in p.stderr,
          f"ranks with another experiment: exit {p.returncode}, stderr {p.stderr[-800:]}")
    p = run(mpmd(w("no_such.yaml")), timeout=120)
    check(p.returncode == 2 and "rank 1 of 3" in p.stderr and "could not load the experiment" in p.stderr
          and "no_such.yaml" in p.stderr, f"ranks without the experiment: exit {p.returncode}, stderr {p.stderr[-800:]}")
    check(p.stderr.count("could not load") == 1, f"the failure should be said once (by rank 0): {p.stderr[-800:]}")
    check(not os.path.exists(w("mpmd/runs.jsonl")), "a run the ranks disagreed on wrote runs.jsonl")

    # ---- the long experiment, one process: the reference records.
    p = run([cti, "run", args.long, "--out", w("long_one"), "--jobs", "2", "--no-figures"])
    check(p.returncode == 0, f"one-process long run exit {p.returncode}: {p.stderr[-2000:]}")
    total = len(records(w("long_one")))

    # ---- kill_worker: mpirun ends the job; --resume completes it.
    out = w("long_kill")
    proc = start(launcher(args, 3) + [cti, "run", args.long, "--out", out, "--jobs", "1", "--no-figures"])
    if check(wait_for_lines(out, 4, proc), "the MPI run recorded no 4 cases to kill a rank after"):
        victims = rank_pids(2)
        check(len(victims) == 1, f"rank 2's process: {victims}")
        for pid in victims:
            os.kill(pid, signal.SIGKILL)
    so, se = proc.communicate(timeout=120)
    check(proc.returncode != 0, f"after kill -9 of rank 2 mpirun exited {proc.returncode}")
    check("rank 2" in se and "signal 9" in se, f"no word of rank 2's death: {se[-1500:]}")
    before = len(records(out))
    check(before < total, f"the killed run recorded all {before} cases")
    p = run(launcher(args, 3) + [cti, "run", args.long, "--out", out, "--jobs", "1", "--no-figures", "--resume"])
    check(p.returncode == 0, f"--resume after the kill: exit {p.returncode}: {p.stderr[-2000:]}")
    compare_records(out, w("long_one"), "kill -9 of rank 2, then --resume")
    print(f"kill_worker: the killed run recorded {before} of {total} cases; --resume ran the rest", flush=True)

    # ---- recovery: under --enable-recovery the run itself finishes without the lost rank.
    out = w("long_recover")
    proc = start(launcher(args, 3, ["--enable-recovery"]) +
                 [cti, "run", args.long, "--out", out, "--jobs", "1", "--no-figures", "--rank-timeout", "3"])
    if check(wait_for_lines(out, 4, proc), "the recovery run recorded no 4 cases to kill a rank after"):
        for pid in rank_pids(1):
            os.kill(pid, signal.SIGKILL)
    so, se = proc.communicate(timeout=300)
    check(proc.returncode == 0, f"the run that lost rank 1 exited {proc.returncode}: {se[-2000:]}")
    check("rank 1 (on" in se and "taken as lost" in se, f"rank 0 did not report rank 1 lost: {se[-1500:]}")
    check(f"{total} of {total} cases recorded" in so, f"the run did not complete: {so[-600:]}")
    compare_records(out, w("long_one"), "rank 1 lost under --enable-recovery")
    check("rank 1 (on" in open(os.path.join(out, "summary.md")).read(), "summary.md does not say rank 1 was lost")
    notes = json.load(open(os.path.join(out, "manifest.json")))["sessions"][-1].get("notes", [])
    check(any("taken as lost" in n for n in notes), f"the manifest's session notes: {notes}")
    procs = json.load(open(os.path.join(out, "manifest.json")))["sessions"][-1].get("processes", [])
    check(len(procs) == 3 and procs[1]["lost"] and sum(p["cases"] for p in procs) == total,
          f"the manifest's cases per rank after losing rank 1: {procs}")

    # ---- sigterm: the launcher's stop; rank 0 says so; --resume completes.
    out = w("long_term")
    proc = start(launcher(args, 3) + [cti, "run", args.long, "--out", out, "--jobs", "1", "--no-figures"])
    if check(wait_for_lines(out, 4, proc), "the MPI run recorded no 4 cases to stop after"):
        proc.send_signal(signal.SIGTERM)
    so, se = proc.communicate(timeout=120)
    check(proc.returncode != 0, f"after SIGTERM mpirun exited {proc.returncode}")
    check("terminated (SIGTERM)" in se, f"rank 0 did not report the SIGTERM: {se[-1500:]}")
    check(se.count("terminated (SIGTERM)") == 1, "the SIGTERM is reported once, by rank 0")
    p = run(launcher(args, 2) + [cti, "run", args.long, "--out", out, "--jobs", "1", "--no-figures", "--resume"])
    check(p.returncode == 0, f"--resume after SIGTERM: exit {p.returncode}: {p.stderr[-2000:]}")
    compare_records(out, w("long_one"), "SIGTERM, then --resume on 2 ranks")

    if FAILURES:
        print(f"{len(FAILURES)} check(s) failed")
        return 1
    print("all MPI checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
