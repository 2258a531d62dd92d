"""The coordination functions as callables agree with their pieces and with the plan."""
from __future__ import annotations

import numpy as np
import pytest

import cti


def test_phi_sum_at_tot_is_the_team_cost(magicc_lab_plan):
    p = magicc_lab_plan
    assert len(p.coordination) == len(p.vehicles)
    assert sum(phi(p.tot) for phi in p.coordination) == pytest.approx(p.team_cost, rel=1e-9)
    assert p.team_cost_at(p.tot) == pytest.approx(p.team_cost, rel=1e-9)
    for v, phi in zip(p.vehicles, p.coordination):
        assert phi.vehicle_id == v.id and phi.vehicle == v.index and phi.t0 == 0.0
        assert phi(p.tot) == pytest.approx(v.cost, rel=1e-9)
        assert v.coordination.vehicle_id == v.id


def test_phi_on_arrays(magicc_lab_plan):
    phi = magicc_lab_plan.coordination[0]
    assert isinstance(phi(400.0), float) and isinstance(phi(400), float)
    grid = np.linspace(300.0, 600.0, 12).reshape(3, 4)
    out = phi(grid)
    assert out.shape == (3, 4) and out.dtype == np.float64
    np.testing.assert_array_equal(out.ravel(), [phi(t) for t in grid.ravel()])
    assert phi([400.0, 401.0]).shape == (2,)
    with pytest.raises(TypeError):
        phi("soon")


def test_phi_is_inf_where_no_candidate_makes_the_time(magicc_lab_plan):
    for phi in magicc_lab_plan.coordination:
        feasible = phi.feasible_set()
        assert feasible.ndim == 2 and feasible.shape[1] == 2
        assert phi(feasible[0, 0] * (1 - 1e-6)) == np.inf
        assert phi(0.0) == np.inf and phi(-1.0) == np.inf
        assert np.isfinite(phi(feasible[:, 0])).all()
        assert phi.active_piece(0.0) == -1


def test_phi_is_the_cheapest_feasible_piece(magicc_lab_plan):
    for phi in magicc_lab_plan.coordination:
        pc = phi.pieces
        theta = np.linspace(pc["tot_min"].min() * 0.9, min(pc["tot_max"].max(), 5 * pc["tot_min"].min()), 2001)
        tau = theta[:, None] - phi.t0
        cost = pc["a"] + pc["b"] * tau + pc["c"] / tau**2
        feasible = (theta[:, None] >= pc["tot_min"]) & (theta[:, None] <= pc["tot_max"])
        expected = np.where(feasible, cost, np.inf).min(axis=1)
        np.testing.assert_allclose(phi(theta), expected, rtol=1e-12)
        active = phi.active_piece(theta)
        assert active.dtype == np.int64
        hit = active >= 0
        np.testing.assert_allclose(cost[hit, active[hit]], expected[hit], rtol=1e-12)


def test_the_chosen_piece_is_flown(magicc_lab_plan):
    for v in magicc_lab_plan.vehicles:
        piece = v.pieces[v.piece]
        assert piece["tot_min"] <= magicc_lab_plan.tot <= piece["tot_max"]
        assert piece["candidate"] == v.candidate and piece["loops"] == v.loops
        assert piece["length"] == pytest.approx(v.length, rel=1e-9)


def test_tot_minimises_the_team_cost(magicc_lab_plan):
    p = magicc_lab_plan
    for lo, hi in p.feasible_tot:
        grid = np.linspace(lo, min(hi, lo + 1000.0), 5001)
        assert np.all(p.team_cost_at(grid) >= p.team_cost * (1 - 1e-9))
    assert p.team_cost_at(p.feasible_tot[0, 0] * (1 - 1e-6)) == np.inf


def test_a_formulation_without_coordination(magicc_lab):
    p = cti.plan(magicc_lab, "independent")
    assert p.coordination == []
    assert all(v.coordination is None and v.pieces is None and v.piece == -1 for v in p.vehicles)


@pytest.mark.parametrize("formulation", ["centralized-enum", "centralized-trajectory"])
def test_each_vehicle_has_its_own_function(magicc_lab, formulation):
    p = cti.plan(magicc_lab, formulation)
    for v in p.vehicles:
        if v.coordination is not None:
            assert v.coordination.vehicle_id == v.id
            assert v.coordination(p.tot) == pytest.approx(v.cost, rel=1e-9)


def test_replans_keep_functions_with_their_vehicles(magicc_lab):
    sim = cti.simulate(magicc_lab, latency=7.5)
    assert len(sim.plans) > 1
    for entry in sim.plans:
        p = entry["plan"]
        assert [phi.vehicle_id for phi in p.coordination] == [v.id for v in p.vehicles]
        assert [phi.t0 for phi in p.coordination] == pytest.approx([entry["requested_time"]] * len(p.vehicles))
        assert p.team_cost_at(p.tot) == pytest.approx(p.team_cost, rel=1e-9)
