"""The arrays the module hands out have the documented shapes, dtypes and SI units."""
from __future__ import annotations

import numpy as np
import pytest

import cti


def test_trajectory_columns():
    assert cti.TRAJECTORY_COLUMNS == ("t", "x", "y", "heading", "turn_rate", "s")


def test_sampled_trajectory_is_the_flight(magicc_lab, magicc_lab_plan):
    rate = magicc_lab.simulation["control_rate_hz"]
    for v in magicc_lab_plan.vehicles:
        spec = magicc_lab.vehicles[v.index]
        traj = v.sample()
        assert traj.dtype == np.float64 and traj.ndim == 2 and traj.shape[1] == 6
        t, x, y, heading, turn_rate, s = traj.T
        duration = v.arrival_time - v.start_time
        # Every tick from the start to the arrival, the arrival itself included.
        assert traj.shape[0] == int(np.floor(duration * rate + 1e-9)) + 1 + (duration * rate % 1 > 1e-9)
        assert t[0] == v.start_time == 0.0
        assert t[-1] == pytest.approx(v.arrival_time, rel=1e-12) and v.arrival_time == pytest.approx(magicc_lab_plan.tot, rel=1e-12)
        assert np.all(np.diff(t) > 0)
        # Metres: from the start to the target, s the distance flown at the plan's speed.
        np.testing.assert_allclose(traj[0, 1:3], spec.start, atol=1e-12)
        np.testing.assert_allclose(traj[-1, 1:3], spec.target, atol=1e-9)
        assert s[-1] == pytest.approx(v.length, rel=1e-9)
        np.testing.assert_allclose(np.diff(s) / np.diff(t), v.speed, rtol=1e-9)
        chords = np.hypot(np.diff(x), np.diff(y)).sum()
        assert chords / duration == pytest.approx(v.speed, rel=1e-4)  # chords cut the arcs a little
        assert spec.v_min <= v.speed <= spec.v_max
        # Radians: headings in (-pi, pi], turn rates within the heading-rate limit.
        assert np.all((heading > -np.pi) & (heading <= np.pi))
        assert np.all(np.abs(turn_rate) <= spec.psi_dot_max * (1 + 1e-9))
        fx, fy = magicc_lab.field[0::2], magicc_lab.field[1::2]
        assert np.all((x >= fx[0]) & (x <= fx[1]) & (y >= fy[0]) & (y <= fy[1]))


def test_sample_rate_and_states_at_times(magicc_lab_plan):
    v = magicc_lab_plan.vehicles[0]
    coarse = v.sample(rate_hz=1.0)
    assert coarse.shape[1] == 6 and abs(coarse.shape[0] - (v.arrival_time - v.start_time) - 1) <= 1
    times = np.array([0.0, 10.0, v.arrival_time])
    states = v.at(times)
    assert states.shape == (3, 6)
    np.testing.assert_array_equal(states[:, 0], times)
    np.testing.assert_allclose(states[2, 1:3], v.waypoints[-1], atol=1e-9)


def test_plan_arrays(magicc_lab, magicc_lab_plan):
    p = magicc_lab_plan
    assert p.feasible_tot.dtype == np.float64 and p.feasible_tot.ndim == 2 and p.feasible_tot.shape[1] == 2
    assert any(lo <= p.tot <= hi for lo, hi in p.feasible_tot)
    assert p.graph_edges.dtype == np.float64 and p.graph_edges.shape[1:] == (2, 2) and p.graph_edges.shape[0] > 0
    for v in p.vehicles:
        assert v.waypoints.dtype == np.float64 and v.waypoints.ndim == 2 and v.waypoints.shape[1] == 2
        np.testing.assert_array_equal(v.waypoints[0], magicc_lab.vehicles[v.index].start)
        np.testing.assert_array_equal(v.waypoints[-1], magicc_lab.vehicles[v.index].target)
        assert 1 <= len(v.candidates) <= magicc_lab.planner["k"]
        assert all(c.ndim == 2 and c.shape[1] == 2 for c in v.candidates)
        assert sum(seg["length"] for seg in v.segments) == pytest.approx(v.length, rel=1e-12)
        assert {seg["type"] for seg in v.segments} <= {"line", "arc"}
        pieces = v.pieces
        assert pieces.dtype.names == ("tot_min", "tot_max", "a", "b", "c", "candidate", "loops", "length", "exposure")
        assert np.all(pieces["tot_min"] <= pieces["tot_max"])
        assert pieces["candidate"].dtype == np.int32
    assert set(p.timing) == {"graph", "paths", "coordination", "trajectory", "check", "search", "total"}


def test_scenario_points_are_arrays(magicc_lab):
    t = magicc_lab.threats[0]
    assert t.position.shape == (2,) and t.position.dtype == np.float64
    assert magicc_lab.vehicles[0].start.shape == (2,)
    assert magicc_lab.field == (0.0, 0.0, 5.0, 5.0)
    assert [t.popup for t in magicc_lab.threats].count(True) == 3


@pytest.fixture(scope="module")
def fast_mission(magicc_lab):
    return cti.simulate(magicc_lab, speed_scale=3, latency=5)


def test_simulation_samples(magicc_lab, fast_mission):
    r = fast_mission
    smp = r.samples
    assert smp.ndim == 1
    assert smp.dtype.names == ("time", "vehicle_index", "x", "y", "heading", "speed", "desired_x", "desired_y",
                               "range_to_target", "in_latency")
    assert smp["time"].dtype == np.float64 and smp["vehicle_index"].dtype == np.int32 and smp["in_latency"].dtype == np.bool_
    assert np.all(np.diff(smp["time"]) >= 0)
    assert set(np.unique(smp["vehicle_index"])) == set(range(len(magicc_lab.vehicles)))
    # Where a column is called vehicle it holds the id: the events', the samples DataFrame's.
    ids = [v.id for v in r.scenario.vehicles]
    assert set(r.events["vehicle"]) - {""} <= set(ids)
    assert list(r.to_dataframe("samples")["vehicle"].astype(str)) == [ids[i] for i in smp["vehicle_index"]]
    # Speeds in m/s within the speed-scaled ranges; ticks at the control period.
    assert r.scenario.vehicles[0].v_max == pytest.approx(3 * magicc_lab.vehicles[0].v_max, rel=1e-15)
    for i, spec in enumerate(r.scenario.vehicles):
        mine = smp[smp["vehicle_index"] == i]
        assert np.all((mine["speed"] >= spec.v_min * (1 - 1e-12)) & (mine["speed"] <= spec.v_max * (1 + 1e-12)))
        # Every tick, then the arrival (within the last tick).
        np.testing.assert_allclose(np.diff(mine["time"])[:-1], r.control_period, rtol=1e-6)
        assert 0 < np.diff(mine["time"])[-1] <= r.control_period * (1 + 1e-9)
        np.testing.assert_allclose(mine["range_to_target"], np.hypot(mine["x"] - spec.target[0], mine["y"] - spec.target[1]),
                                   atol=1e-12)
    assert smp["in_latency"].any()  # a 5 s latency holds the last commands for a while
    assert r.all_arrived and r.tot_spread >= 0


def test_simulation_events(fast_mission):
    ev = fast_mission.events
    assert ev.dtype.names == ("time", "type", "vehicle", "threat", "planner_ms", "latency_s", "detail")
    assert ev["time"].dtype == np.float64 and ev["type"].dtype.kind == "U"
    assert np.all(np.diff(ev["time"]) >= 0)
    assert ev["type"][0] == "plan" and ev["type"][-1] == "end"
    assert set(ev["type"]) <= {"plan", "detection", "replan", "plan_applied", "plan_kept", "arrival", "end"}
    replans = ev[ev["type"] == "replan"]
    np.testing.assert_array_equal(replans["latency_s"], 5.0)
    assert np.all(np.isnan(ev[ev["type"] == "detection"]["planner_ms"]))
    arrivals = ev[ev["type"] == "arrival"]
    assert sorted(arrivals["time"]) == sorted(v["arrival_time"] for v in fast_mission.vehicles)
    assert len(fast_mission.plans) == 1 + len(replans)


def test_data_frames(fast_mission):
    pandas = pytest.importorskip("pandas")
    df = fast_mission.to_dataframe()
    assert isinstance(df, pandas.DataFrame) and len(df) == len(fast_mission.samples)
    # The array's columns, its vehicle index given as the id (the column trajectory.csv has).
    assert list(df.columns) == [n.replace("vehicle_index", "vehicle") for n in fast_mission.samples.dtype.names]
    assert set(df["vehicle"]) == {v.id for v in fast_mission.scenario.vehicles}
    assert len(fast_mission.to_dataframe("events")) == len(fast_mission.events)
    assert list(fast_mission.to_dataframe("vehicles")["id"]) == [v.id for v in fast_mission.scenario.vehicles]
    with pytest.raises(ValueError):
        fast_mission.to_dataframe("nope")
