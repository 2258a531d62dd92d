"""The decoupled formulation's agreement protocols from Python: Plan.properties and the
scenario's network section (Scenario.network, to_dict)."""
from __future__ import annotations

import math

import pytest

import cti
from conftest import SCENARIOS

PROTOCOLS = ("leader", "flooding", "consensus")


def magicc_lab_with_network(folder, network: str) -> cti.Scenario:
    """experiments/scenarios/magicc_lab.yaml's text with a `network:` section appended, read
    as a scenario file."""
    text = (SCENARIOS / "magicc_lab.yaml").read_text() + "\nnetwork:\n" + network
    path = folder / "magicc_lab_network.yaml"
    path.write_text(text)
    return cti.load_scenario(path)


@pytest.fixture(scope="module")
def lossy(tmp_path_factory) -> cti.Scenario:
    return magicc_lab_with_network(tmp_path_factory.mktemp("lossy"), "  loss: 0.3\n  delay_s: 0.01\n")


@pytest.fixture(scope="module")
def perfect(tmp_path_factory) -> cti.Scenario:
    return magicc_lab_with_network(tmp_path_factory.mktemp("perfect"), "  loss: 0.0\n")


def test_network_section_is_read(lossy):
    n = lossy.network
    assert n["topology"] == "all-to-all"
    assert n["loss"] == 0.3 and n["delay_s"] == 0.01 and n["delay_max_s"] == 0.01
    assert "range" not in n and "edges" not in n
    assert lossy.to_dict()["network"] == n


def test_network_round_trips_through_dicts(lossy):
    d = lossy.to_dict()
    d["network"] = {"topology": "edges", "edges": [["1", "2"], ["2", "3"]], "loss": 0.1, "delay_s": 0.01,
                    "delay_max_s": 0.02, "bandwidth_bytes_per_s": 1000.0, "seed": 7}
    s = cti.scenario_from_dict(d)
    assert s.network == d["network"]
    assert s.to_dict() == d
    d["network"] = {"topology": "range", "range": 2.5}
    n = cti.scenario_from_dict(d).network
    assert n["topology"] == "range" and n["range"] == 2.5 and "edges" not in n


def test_default_protocol_has_no_agreement(lossy):
    p = cti.plan(lossy, "decoupled")
    assert p.properties == {}
    assert p.agreement_s == 0.0
    assert all(v.adopted and v.properties == {} for v in p.vehicles)


def declared(name, per_vehicle):
    (f,) = [f for f in cti.formulations() if f.name == name]
    return {p.name: p for p in f.properties if p.per_vehicle == per_vehicle}


def test_flooding_over_a_lossy_network(lossy):
    p = cti.plan(lossy, "decoupled", options={"protocol": "flooding"})
    a = p.properties
    n = len(p.vehicles)
    assert n == len(lossy.vehicles) == 3
    team = declared("decoupled", per_vehicle=False)
    # Every property reported is declared, with its type; the graph is whole, so no groups.
    assert set(a) == set(team) - {"network_groups"}
    python_type = {"count": int, "real": float, "flag": bool, "text": str}
    for key, value in a.items():
        assert type(value) is python_type[team[key].type], key
    assert a["protocol"] == "flooding"
    assert a["network_bytes"] > 0
    assert a["network_messages"] >= n
    assert a["agreement_rounds"] >= 1
    assert a["network_components"] == 1
    assert p.agreement_s == a["agreement_s"] > 0.0
    assert p.communication_bytes >= a["network_bytes"]
    per_vehicle = declared("decoupled", per_vehicle=True)
    for v in p.vehicles:
        assert set(v.properties) == set(per_vehicle), v.id
        assert isinstance(v.adopted, bool)
        if v.adopted:
            assert v.arrival_time == pytest.approx(v.properties["adopted_tot_s"], rel=1e-9, abs=0), v.id
    assert p.tot == pytest.approx(max(v.properties["adopted_tot_s"] for v in p.vehicles), rel=1e-9, abs=0)


@pytest.mark.parametrize("protocol", PROTOCOLS)
def test_perfect_network_agrees_on_the_ideal_tot(perfect, protocol):
    ideal = cti.plan(perfect, "decoupled")
    assert ideal.properties == {}
    p = cti.plan(perfect, "decoupled", options={"protocol": protocol})
    a = p.properties
    assert a["protocol"] == protocol
    assert a["network_losses"] == 0 and a["unagreed_vehicles"] == 0 and a["common_tot"]
    assert all(v.adopted for v in p.vehicles)
    assert math.isfinite(p.tot)
    assert p.tot == pytest.approx(ideal.tot, rel=1e-9, abs=0)
    for v in p.vehicles:
        assert v.arrival_time == pytest.approx(ideal.tot, rel=1e-9, abs=0), v.id


def test_closed_loop_counts_vehicles_that_kept_their_previous_plan(tmp_path):
    """Over a network that loses most messages and 2 rounds to agree, some replan is missed by
    some vehicle; over a perfect one none is."""
    perfect_run = cti.simulate(magicc_lab_with_network(tmp_path, "  loss: 0.0\n"), "decoupled",
                               options={"protocol": "leader"})
    assert perfect_run.kept_previous_plans == 0
    kept = 0
    for seed in range(1, 7):
        s = magicc_lab_with_network(tmp_path, f"  loss: 0.6\n  delay_s: 0.05\n  seed: {seed}\n")
        r = cti.simulate(s, "decoupled", options={"protocol": "leader", "max_rounds": 2})
        assert isinstance(r.kept_previous_plans, int) and r.kept_previous_plans >= 0
        kept += r.kept_previous_plans
    assert kept > 0
