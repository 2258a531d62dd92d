"""cti.simulate is `cti simulate`: the same samples, events and summary, override for override."""
from __future__ import annotations

import json
import re

import numpy as np
import pandas
import pytest

import cti


def without_wall_times(value):
    """A summary without what differs from run to run: planner wall times (keys with an `ms`
    word, and the solve times in solver messages)."""
    if isinstance(value, dict):
        return {k: without_wall_times(v) for k, v in value.items() if not re.search(r"(^|_)ms($|_)", k)}
    if isinstance(value, list):
        return [without_wall_times(v) for v in value]
    if isinstance(value, str):
        return re.sub(r"\b[0-9.]+ ms\b", "... ms", value)
    return value


CASES = {
    "scenario's own": ([], {}),
    "fast, late, noisy": (["--speed-scale", "3", "--latency", "5", "--seed", "4", "--noise", "0.002"],
                          {"speed_scale": 3, "latency": 5, "seed": 4, "noise": 0.002}),
    "independent": (["--formulation", "independent", "--latency", "2.5"], {"formulation": "independent", "latency": "2.5"}),
}


@pytest.mark.parametrize("case", CASES)
def test_simulation_is_the_cli_simulation(cli, magicc_lab_path, tmp_path, case):
    args, kwargs = CASES[case]
    out = tmp_path / "cli"
    r = cli.run("simulate", magicc_lab_path, "--out", out, *args)
    assert r.returncode == 0, r.stderr
    sim = cti.simulate(cti.load_scenario(str(magicc_lab_path)), **kwargs)

    # trajectory.csv holds the samples, rounded as it prints them.
    csv = pandas.read_csv(out / "trajectory.csv", dtype={"vehicle": str})
    df = sim.to_dataframe()
    assert list(df.columns) == list(csv.columns)
    assert len(df) == len(csv)
    assert (df["vehicle"] == csv["vehicle"]).all()
    assert (df["in_latency"].astype(int) == csv["in_latency"]).all()
    np.testing.assert_allclose(df["time"], csv["time"], atol=0.5e-4 + 1e-12)
    for column in ("x", "y", "heading", "desired_x", "desired_y", "range_to_target"):
        np.testing.assert_allclose(df[column], csv[column], atol=0.5e-7 + 1e-12, err_msg=column)
    np.testing.assert_allclose(df["speed"], csv["speed"], rtol=0.5e-7)

    events = pandas.read_csv(out / "events.csv", dtype={"vehicle": str, "threat": str}, keep_default_na=False)
    ev = sim.events
    assert list(events.columns) == list(ev.dtype.names)
    assert list(events["type"]) == list(ev["type"])
    assert list(events["vehicle"]) == list(ev["vehicle"]) and list(events["threat"]) == list(ev["threat"])
    np.testing.assert_allclose(events["time"], ev["time"], atol=0.5e-4 + 1e-12)

    ours = json.loads(sim.to_json())
    theirs = json.loads((out / "summary.json").read_text())
    assert without_wall_times(ours) == without_wall_times(theirs)
    assert sim.tot_spread == pytest.approx(theirs["tot_spread_s"], rel=1e-12)
    assert [v["arrival_time"] for v in sim.vehicles] == pytest.approx([v["arrival_time"] for v in theirs["vehicles"]], rel=1e-12)


def test_the_initial_plan_is_plans_plan(magicc_lab):
    sim = cti.simulate(magicc_lab)
    first = sim.plans[0]
    assert first["requested_time"] == first["applied_time"] == 0.0
    assert first["plan"].tot == pytest.approx(cti.plan(magicc_lab).tot, rel=1e-15)
    assert first["plan"].tot == sim.planned_tot
    # A replan's vehicles are indexed into the mission's scenario, and their trajectories sample.
    last = sim.plans[-1]["plan"]
    assert last.vehicles[0].sample().shape[1] == 6
    assert {v.index for v in last.vehicles} <= set(range(len(magicc_lab.vehicles)))


def test_an_initial_plan_that_fails_raises(cli, tmp_path):
    from conftest import SCENARIOS

    path = SCENARIOS / "degenerate" / "walled_target.yaml"
    code, message = cli.error("simulate", path, "--out", tmp_path / "out")
    assert code == 3
    with pytest.raises(cti.PlanningError) as e:
        cti.simulate(cti.load_scenario(path))
    assert str(e.value) == message


def replay_data(path):
    """The data embedded in a replay page, without what differs from run to run."""
    page = path.read_text(encoding="utf-8")
    start = page.index('id="cti-replay-data">') + len('id="cti-replay-data">')
    data = json.loads(page[start:page.index("</script>", start)])
    data.pop("source")
    return without_wall_times(data)


def test_write_replay_is_the_cli_replay(cli, magicc_lab_path, tmp_path):
    out = tmp_path / "cli"
    r = cli.run("simulate", magicc_lab_path, "--out", out, "--latency", "7.5")
    assert r.returncode == 0, r.stderr
    sim = cti.simulate(cti.load_scenario(str(magicc_lab_path)), latency=7.5)
    sim.write_replay(str(tmp_path / "replay.html"))
    ours, theirs = replay_data(tmp_path / "replay.html"), replay_data(out / "replay.html")
    assert ours["tracks"] == theirs["tracks"]
    assert ours == theirs
    (tmp_path / "a_file").write_text("")
    with pytest.raises(Exception, match="a_file"):
        sim.write_replay(str(tmp_path / "a_file" / "replay.html"))
