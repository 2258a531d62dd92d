"""How the module behaves inside an interpreter: the GIL is released while cti works, and the
library prints nothing (results are returned, not written to the terminal)."""
from __future__ import annotations

import json
import threading
import time

import pytest

import cti
from test_plan_matches_cli import without_timings
from test_run_experiment import EXPERIMENT


class Ticker:
    """A Python thread that counts while it can run: it needs the GIL for every tick."""

    def __init__(self):
        self.ticks = 0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def _run(self):
        while not self._stop.is_set():
            self.ticks += 1
            time.sleep(0.0002)  # lets go of the GIL between ticks

    def __enter__(self):
        self._thread.start()
        return self

    def __exit__(self, *exc):
        self._stop.set()
        self._thread.join()


def ticks_during(call) -> tuple[int, float]:
    with Ticker() as ticker:
        time.sleep(0.01)
        before, t0 = ticker.ticks, time.perf_counter()
        call()
        return ticker.ticks - before, time.perf_counter() - t0


def test_the_gil_is_released_while_simulating(magicc_lab):
    # A few tenths of a second of closed loop: a ticker that can run meanwhile ticks hundreds
    # of times; one locked out by a held GIL does not tick until the call returns.
    ticks, _ = ticks_during(lambda: cti.simulate(magicc_lab, speed_scale=0.25))
    assert ticks > 20


def test_the_gil_is_released_while_planning(magicc_lab):
    d = magicc_lab.to_dict()
    d["planner"]["k"] = 40
    heavy = cti.scenario_from_dict(d)
    ticks, _ = ticks_during(lambda: [cti.plan(heavy) for _ in range(10)])
    assert ticks > 20


def test_nothing_is_printed(capfd, magicc_lab, tmp_path):
    config = tmp_path / "tiny.yaml"
    config.write_text(EXPERIMENT)
    cti.plan(magicc_lab)
    cti.simulate(magicc_lab, latency="measured")
    run = cti.run_experiment(config, tmp_path / "out", jobs=1)
    out, err = capfd.readouterr()
    assert out == "" and err == ""  # standard error is no terminal here: no progress bar
    assert run.log and run.progress  # what `cti run` would have printed, kept
    # Asked for, the bar is drawn (tqdm's, on standard error) and ends at the last case.
    pytest.importorskip("tqdm")
    cti.run_experiment(config, tmp_path / "bar", jobs=1, progress=True, figures=False)
    out, err = capfd.readouterr()
    assert out == "" and "4/4" in err and "100%" in err, err


def test_threads_plan_side_by_side(magicc_lab, magicc_lab_plan):
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(max_workers=4) as pool:
        plans = list(pool.map(lambda _: cti.plan(magicc_lab), range(8)))
    assert {p.tot for p in plans} == {magicc_lab_plan.tot}
    assert {p.team_cost for p in plans} == {magicc_lab_plan.team_cost}


def test_the_plan_does_not_depend_on_the_thread_cap(magicc_lab, magicc_lab_plan):
    cti.set_threads(1)
    try:
        capped = json.loads(cti.plan(magicc_lab).to_json())
        assert without_timings(capped) == without_timings(json.loads(magicc_lab_plan.to_json()))
    finally:
        cti.set_threads(0)
