"""Scenarios built from Python values: the YAML schema as dicts, read by the same reader."""
from __future__ import annotations

import math

import numpy as np
import pytest

import cti


def minimal(**vehicle) -> dict:
    v = {"id": "A", "start": [10.0, 10.0], "v_min": 1.0, "v_max": 1.5, "psi_dot_max_deg": 20, "target": [90.0, 80.0]}
    v.update(vehicle)
    return {
        "field": {"x_min": 0, "y_min": 0, "x_max": 100, "y_max": 100},
        "threats": [{"id": "T1", "position": [40, 50], "lethal_radius": 3}, {"position": [60, 30]}, {"position": [55, 75]}],
        "vehicles": [v],
    }


def test_round_trip(magicc_lab):
    d = magicc_lab.to_dict()
    again = cti.scenario_from_dict(d)
    assert again.to_dict() == d
    assert d["vehicles"][0]["psi_dot_max"] == pytest.approx(math.radians(10), rel=1e-15)
    assert d["threats"][-1]["popup"] == {"detect": "sensor"}


def test_from_scratch_with_defaults():
    s = cti.scenario_from_dict(minimal(), name="mine")
    assert s.source_file == "mine"
    assert [t.id for t in s.threats] == ["T1", "T2", "T3"]  # the reader's default ids
    assert s.planner["k"] == 10 and s.weights["w_T"] == 1.0
    assert s.vehicles[0].psi_dot_max == pytest.approx(math.radians(20))
    p = cti.plan(s)
    assert p.vehicles[0].arrival_time == pytest.approx(p.tot)


def test_numpy_values():
    d = minimal(start=np.array([10.0, 10.0]), v_max=np.float64(1.5))
    d["planner"] = {"k": np.int64(4), "allow_extension": np.bool_(True)}
    s = cti.scenario_from_dict(d)
    assert s.planner["k"] == 4 and s.vehicles[0].v_max == 1.5


def test_formulation_options_keep_their_types(magicc_lab):
    d = magicc_lab.to_dict()
    d["formulation_options"] = {"centralized-enum": {"max_combinations": 1000, "branch_and_bound": False},
                                "decoupled": {"tot_method": "nlopt"}}
    s = cti.scenario_from_dict(d)
    assert s.formulation_options == d["formulation_options"]
    assert cti.plan(s).tot == pytest.approx(cti.plan(magicc_lab, options={"tot_method": "nlopt"}).tot, rel=1e-15)


def test_strings_are_quoted_not_read_as_yaml():
    s = cti.scenario_from_dict(minimal(id="1: {x"), name="quotes")
    assert s.vehicles[0].id == "1: {x"
    s = cti.scenario_from_dict(dict(minimal(), name='say "hi"\nnow', description="ünïcode"))
    assert s.name == 'say "hi"\nnow' and s.description == "ünïcode"


def test_a_k_sweep_through_dicts(magicc_lab):
    d = magicc_lab.to_dict()
    costs = []
    for k in (1, 3, 10):
        d["planner"]["k"] = k
        costs.append(cti.plan(cti.scenario_from_dict(d)).team_cost)
    # More candidates never make the team optimum worse.
    assert costs[0] >= costs[1] >= costs[2]


def test_every_planner_key_survives_a_round_trip(magicc_lab):
    d = magicc_lab.to_dict()
    # None of them the default, so a dropped key shows.
    changed = {"k": 7, "m": 4, "exposure": "gauss_legendre", "distance_floor": 0.01, "gl_rel_tol": 1e-6,
               "tail_tolerance": 1e-3, "allow_extension": False, "allow_lethal_crossing": True,
               "clearance_margin": 0.05, "boundary_edges": False, "time_budget_s": 30.0,
               "allow_leaving_field": True, "fallback_search": False, "candidate_overlap": 0.7,
               "repair_edges": True, "transitions": "inscribed", "joint_fit": False}
    assert set(changed) == set(d["planner"]), "a planner key this test does not change"
    d["planner"].update(changed)
    assert cti.scenario_from_dict(d).to_dict()["planner"] == changed


def test_sections_cannot_be_edited_in_place(magicc_lab):
    """A Scenario is read-only: assigning into a section raises instead of editing a copy;
    to_dict() is the copy to edit."""
    for section in ("weights", "planner", "simulation", "network", "formulation_options"):
        with pytest.raises(TypeError):
            getattr(magicc_lab, section)["k"] = 3
    with pytest.raises(TypeError):
        magicc_lab.planner["exposure"]["rule"] = "gauss_legendre"
    d = magicc_lab.to_dict()
    d["planner"]["k"] = 3
    assert cti.scenario_from_dict(d).planner["k"] == 3 and magicc_lab.planner["k"] == 10
