"""cti.plan is `cti plan`: the same TOT, paths and speeds on every shipped scenario, and the
same refusal (PlanningError, with the command line's message) where it exits 3."""
from __future__ import annotations

import json

import numpy as np
import pytest

import cti
from conftest import SCENARIOS, SHIPPED_SCENARIOS

REL = 1e-12


def without_timings(doc: dict) -> dict:
    """A plan document without what differs from run to run: wall times."""
    doc = dict(doc)
    doc.pop("timing_ms")
    doc["solver_reports"] = [{k: v for k, v in r.items() if k != "time_ms"} for r in doc["solver_reports"]]
    return doc


def assert_same_plan(plan: cti.Plan, ref: dict) -> None:
    assert plan.tot == pytest.approx(ref["tot"], rel=REL)
    assert plan.team_cost == pytest.approx(ref["team_cost"], rel=REL)
    assert plan.formulation == ref["formulation"]
    assert [v.id for v in plan.vehicles] == [v["id"] for v in ref["vehicles"]]
    for v, r in zip(plan.vehicles, ref["vehicles"]):
        assert v.candidate == r["chosen_candidate"]
        assert v.loops == r["loops"]
        np.testing.assert_allclose(v.waypoints, np.array(r["waypoints"]), rtol=REL, atol=0)
        assert v.speed == pytest.approx(r["speed"], rel=REL)
        assert v.arrival_time == pytest.approx(r["tot"], rel=REL)
        assert v.cost == pytest.approx(r["cost"], rel=REL)
        assert v.length == pytest.approx(r["length"], rel=REL)
    # Everything else the plan file holds, too.
    assert without_timings(json.loads(plan.to_json())) == without_timings(ref)


@pytest.mark.parametrize("path", SHIPPED_SCENARIOS)
def test_decoupled_plan_is_the_cli_plan(cli, path):
    r = cli.run("plan", path, "--json", "-")
    if r.returncode == 3:
        _, message = cli.error("plan", path)
        with pytest.raises(cti.PlanningError) as e:
            cti.plan(cti.load_scenario(path))
        assert str(e.value) == message
        return
    assert r.returncode == 0, r.stderr
    assert_same_plan(cti.plan(cti.load_scenario(path)), json.loads(r.stdout))


def test_some_shipped_scenario_cannot_be_planned(cli):
    # The refusal path above is exercised: walled_target.yaml has no safe candidate.
    path = SCENARIOS / "degenerate" / "walled_target.yaml"
    assert cli.run("plan", path).returncode == 3


@pytest.mark.parametrize("formulation", ["independent", "centralized-enum", "centralized-trajectory"])
def test_every_formulation_plans_as_the_cli(cli, magicc_lab, magicc_lab_path, formulation):
    ref = cli.plan_json(magicc_lab_path, "--formulation", formulation)
    assert_same_plan(cti.plan(magicc_lab, formulation), ref)


def test_options_are_the_clis_set(cli, magicc_lab, magicc_lab_path):
    ref = cli.plan_json(magicc_lab_path, "--set", "decoupled.tot_method=nlopt")
    assert_same_plan(cti.plan(magicc_lab, options={"tot_method": "nlopt"}), ref)
    assert_same_plan(cti.plan(magicc_lab, settings=["decoupled.tot_method=nlopt"]), ref)


def test_a_dict_scenario_plans_as_its_file(cli, magicc_lab, magicc_lab_path):
    ref = cli.plan_json(magicc_lab_path)
    assert_same_plan(cti.plan(cti.scenario_from_dict(magicc_lab.to_dict())), ref)
    assert_same_plan(cti.plan(str(magicc_lab_path)), ref)
