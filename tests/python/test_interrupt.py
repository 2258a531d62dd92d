"""Ctrl-C during cti.plan, cti.simulate and cti.run_experiment: the call stops within 0.2 s
of the signal with KeyboardInterrupt, run_experiment keeps every case it recorded, and a run
resumed afterwards finishes with exactly the experiment's cases.

Each call runs in a child interpreter (a SIGINT to this one would stop pytest) that prints
when the call starts and when KeyboardInterrupt reaches Python; CLOCK_MONOTONIC is shared by
every process of the machine, so the delay is measured from the parent's kill()."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

from conftest import SCENARIOS, child_pythonpath

# How long after the signal the KeyboardInterrupt must reach Python (the promise).
MAX_DELAY_S = 0.2

# The 20-vehicle, 2000-threat mission with more candidates per vehicle: about 6 s to plan,
# spent in every stage in turn (road graph, candidate paths, coordination functions).
HEAVY = f"""
import yaml, cti
d = yaml.safe_load(open({str(SCENARIOS / "large_random.yaml")!r}))
d["planner"]["k"] = 100
heavy = cti.scenario_from_dict(d)
"""

CHILD = """
import json, sys, time
{setup}
print(json.dumps({{"started": time.monotonic()}}), flush=True)
try:
    {call}
    print(json.dumps({{"finished": time.monotonic()}}), flush=True)
except KeyboardInterrupt as e:
    t = time.monotonic()
    print(json.dumps({{"interrupted": t, "message": str(e)}}), flush=True)
# The interrupt is forgotten: the next call runs to its end.
p = cti.plan({lab!r})
print(json.dumps({{"after": p.tot}}), flush=True)
"""


def interrupt_child(setup: str, call: str, after_s: float, tmp_path, ready=None) -> tuple[float, dict, list[dict]]:
    """Runs `call` in a child, sends SIGINT `after_s` seconds after it starts (or, given
    `ready`, after ready() first holds: a loaded machine can make a call's first steps
    arbitrarily slow); returns the delay from the signal to KeyboardInterrupt, the interrupt's
    line and all lines."""
    script = tmp_path / "child.py"
    script.write_text(CHILD.format(setup=textwrap.dedent(setup), call=call, lab=str(SCENARIOS / "magicc_lab.yaml")))
    env = dict(os.environ, PYTHONUNBUFFERED="1", PYTHONPATH=child_pythonpath())
    proc = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=env, cwd=tmp_path)
    first = json.loads(proc.stdout.readline() or "{}")
    assert "started" in first, proc.stderr.read()
    deadline = time.monotonic() + 300
    while ready is not None and not ready() and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.02)
    time.sleep(after_s)
    sent = time.monotonic()
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=120)
    lines = [first] + [json.loads(line) for line in out.splitlines() if line.startswith("{")]
    assert proc.returncode == 0, f"child exited {proc.returncode}: {err[-3000:]}"
    stop = next((line for line in lines if "interrupted" in line or "finished" in line), None)
    assert stop is not None, err[-3000:]
    assert "interrupted" in stop, f"the call finished before the signal came ({after_s} s): make it longer"
    assert any("after" in line for line in lines), "a call after the interrupt did not run to its end"
    delay = stop["interrupted"] - sent
    print(f"{call}: KeyboardInterrupt {1000 * delay:.1f} ms after SIGINT")  # shown by pytest -s
    return delay, stop, lines


@pytest.mark.parametrize("after_s", [0.05, 0.5, 1.5, 3.0])
def test_ctrl_c_stops_a_plan(tmp_path, after_s):
    # Plans in a row, so that the last signal (3 s) still finds one running however fast one is.
    delay, stop, _ = interrupt_child(HEAVY, "for _ in range(50): cti.plan(heavy)", after_s, tmp_path)
    assert stop["message"].startswith("interrupted after ") and "in stage '" in stop["message"], stop["message"]
    assert delay <= MAX_DELAY_S, f"KeyboardInterrupt came {delay:.3f} s after SIGINT (at most {MAX_DELAY_S} s)"


LAB = f"""
import cti
lab = cti.load_scenario({str(SCENARIOS / "magicc_lab.yaml")!r})
"""


@pytest.mark.parametrize("call", [
    # The joint NLP of centralized-trajectory: Ipopt polls the interrupt every iteration.
    "for _ in range(1000): cti.plan(lab, 'centralized-trajectory')",
    # The closed loop: the simulator polls it every 64 control steps, each replan at its stages.
    "for _ in range(1000): cti.simulate(lab, latency='measured')",
], ids=["centralized_nlp", "simulation"])
def test_ctrl_c_stops_a_solve_and_a_flight(tmp_path, call):
    delay, stop, _ = interrupt_child(LAB, call, 1.0, tmp_path)
    assert delay <= MAX_DELAY_S, f"KeyboardInterrupt came {delay:.3f} s after SIGINT: {stop}"


EXPERIMENT = f"""\
name: interruptible
description: The large random mission at six values of k, one case at a time.
scenario: {SCENARIOS / "large_random.yaml"}
mode: plan
formulations: [decoupled]
sweep:
  planner.k: [10, 20, 30, 40, 50, 60]
seeds: 1
metrics: [team_cost]
"""


def test_ctrl_c_stops_a_run_and_resume_finishes_it(tmp_path):
    config = tmp_path / "interruptible.yaml"
    config.write_text(EXPERIMENT)
    out = tmp_path / "out"
    setup = "import cti"
    call = f"cti.run_experiment({str(config)!r}, {str(out)!r}, jobs=1, progress=False, figures=False)"
    runs = out / "runs.jsonl"
    # The signal comes during a case after the first is recorded.
    delay, stop, _ = interrupt_child(setup, call, 0.2, tmp_path,
                                     ready=lambda: runs.is_file() and runs.read_text().count("\n") >= 1)
    assert delay <= MAX_DELAY_S, f"KeyboardInterrupt came {delay:.3f} s after SIGINT: {stop}"
    assert "resume=True) finishes the run" in stop["message"], stop["message"]

    # What was recorded is kept, whole: each line a case, no case twice, the manifest says so.
    import cti

    lines = (out / "runs.jsonl").read_text().splitlines()
    ids = [json.loads(line)["case"] for line in lines]
    manifest = json.loads((out / "manifest.json").read_text())
    assert 1 <= len(ids) < 6 and len(set(ids)) == len(ids), ids
    assert manifest["recorded"] == len(ids) and not manifest["complete"]
    assert f"{len(ids)} of 6 cases recorded" in stop["message"], stop["message"]
    assert not list(out.glob("*.tmp*")), "a temporary file was left behind"

    seen = []
    run = cti.run_experiment(config, out, jobs=1, resume=True, figures=False, progress=seen.append)
    assert run.complete and run.cases == 6 and run.failed == 0
    done = [json.loads(line)["case"] for line in (out / "runs.jsonl").read_text().splitlines()]
    assert done[: len(ids)] == ids and len(set(done)) == 6, done
    # The callback saw each case this session ran, in the order they were recorded.
    assert [p.case for p in seen] == done[len(ids):]
    assert [p.done for p in seen] == list(range(len(ids) + 1, 7)) and all(p.total == 6 and p.ok for p in seen)


def test_a_progress_callback_that_raises_stops_the_run(tmp_path):
    import cti

    config = tmp_path / "interruptible.yaml"
    config.write_text(EXPERIMENT.replace("[10, 20, 30, 40, 50, 60]", "[3, 4, 5]").replace("large_random", "magicc_lab"))

    class Enough(Exception):
        pass

    def stop_after_one(p):
        raise Enough(p.case)

    with pytest.raises(Enough):
        cti.run_experiment(config, tmp_path / "out", jobs=1, figures=False, progress=stop_after_one)
    records = (tmp_path / "out" / "runs.jsonl").read_text().splitlines()
    assert len(records) == 1
    run = cti.run_experiment(config, tmp_path / "out", jobs=1, resume=True, figures=False, progress=False)
    assert run.complete and len(run.records) == 3


def test_ctrl_c_stops_cti_run_and_resume_finishes_it(tmp_path):
    # The command line: Ctrl-C stops the running case too, exit 130 once the report is written.
    from conftest import CTI_BINARY

    config = tmp_path / "interruptible.yaml"
    config.write_text(EXPERIMENT)
    out = tmp_path / "out"
    proc = subprocess.Popen([str(CTI_BINARY), "run", str(config), "--out", str(out), "--jobs", "1", "--no-figures"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert proc.stdout.readline().startswith("interruptible: 6 cases")
    time.sleep(2.5)
    sent = time.monotonic()
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    delay = time.monotonic() - sent
    print(f"cti run: exit {1000 * delay:.1f} ms after SIGINT")
    assert proc.returncode == 130, err[-2000:]
    assert "interrupt: stopping the running cases" in err, err[-2000:]
    assert delay <= MAX_DELAY_S, f"cti run exited {delay:.3f} s after SIGINT (at most {MAX_DELAY_S} s)"
    kept = len((out / "runs.jsonl").read_text().splitlines())
    assert 1 <= kept < 6
    r = subprocess.run([str(CTI_BINARY), "run", str(config), "--out", str(out), "--resume", "--no-figures"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr[-2000:]
    assert "6 of 6 cases recorded" in r.stdout and f"resuming: {kept} of 6" in r.stderr
