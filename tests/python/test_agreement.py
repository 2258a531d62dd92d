"""The decoupled formulation's agreement protocols from Python: Plan.agreement and the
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
    assert p.agreement is None


def test_flooding_over_a_lossy_network(lossy):
    p = cti.plan(lossy, "decoupled", options={"protocol": "flooding"})
    a = p.agreement
    assert isinstance(a, dict)
    n = len(p.vehicles)
    assert n == len(lossy.vehicles) == 3
    expected = {"protocol", "rounds", "messages", "receptions", "losses", "bytes", "agreement_s", "disagreement_s", "common_tot",
                "components", "groups", "unagreed", "theta", "agreed", "adopted_s", "adopted_round"}
    assert set(a) == expected
    assert a["protocol"] == "flooding"
    for key in ("theta", "agreed", "adopted_s", "adopted_round"):
        assert isinstance(a[key], list) and len(a[key]) == n, key
    assert all(isinstance(x, float) for x in a["theta"])
    assert all(isinstance(x, bool) for x in a["agreed"])
    assert a["bytes"] > 0
    assert a["messages"] >= n
    assert a["rounds"] >= 1
    assert a["components"] == 1
    assert p.communication_bytes >= a["bytes"]
    for i, v in enumerate(p.vehicles):
        if a["agreed"][i]:
            assert v.arrival_time == pytest.approx(a["theta"][i], rel=1e-9, abs=0), v.id
    assert p.tot == pytest.approx(max(a["theta"]), rel=1e-9, abs=0)


@pytest.mark.parametrize("protocol", PROTOCOLS)
def test_perfect_network_agrees_on_the_ideal_tot(perfect, protocol):
    ideal = cti.plan(perfect, "decoupled")
    assert ideal.agreement is None
    p = cti.plan(perfect, "decoupled", options={"protocol": protocol})
    a = p.agreement
    assert a is not None and a["protocol"] == protocol
    assert a["losses"] == 0 and a["unagreed"] == 0 and all(a["agreed"])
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
