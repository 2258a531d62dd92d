"""The documentation says what cti does: the tutorial's files (docs/tutorial.md) validate, plan
and run as the page says, and the scenario reference (docs/scenario.md) lists exactly the keys
the reader takes: each documented key with its example value is accepted, and every key the
reader gives back (Scenario.to_dict()) is documented."""
from __future__ import annotations

import copy
import re
import warnings

import pytest
import yaml

import cti
from conftest import SOURCE_DIR

DOCS = SOURCE_DIR / "docs"


def fenced_blocks(page: str, language: str) -> list[str]:
    text = (DOCS / page).read_text(encoding="utf-8")
    return re.findall(rf"```{language}\n(.*?)```", text, flags=re.S)


def tutorial_files(tmp_path) -> dict[str, str]:
    files = {}
    for block in fenced_blocks("tutorial.md", "yaml"):
        first = block.splitlines()[0]
        m = re.fullmatch(r"# (\S+\.yaml)", first)
        assert m, f"a tutorial YAML block does not start with its file name: {first!r}"
        files[m.group(1)] = block
        (tmp_path / m.group(1)).write_text(block, encoding="utf-8")
    return files


def test_the_tutorial_mission_validates_plans_and_flies(tmp_path, monkeypatch):
    files = tutorial_files(tmp_path)
    assert set(files) == {"first_mission.yaml", "first_experiment.yaml"}
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the tutorial's mission draws no warning
        s = cti.load_scenario(tmp_path / "first_mission.yaml")
    plan = cti.plan(s)
    assert len(plan.vehicles) == 2 and all(abs(v.arrival_time - plan.tot) < 1e-6 for v in plan.vehicles)
    sim = cti.simulate(s)
    assert sim.all_arrived and sim.total_hits == 0
    assert any(e["type"] == "detection" for e in sim.events), "the pop-up the tutorial describes is never seen"
    # The page's Python snippet, as written.
    monkeypatch.chdir(tmp_path)
    for block in fenced_blocks("tutorial.md", "python"):
        exec(compile(block, "docs/tutorial.md", "exec"), {})


def test_the_tutorial_experiment_runs_and_both_planners_agree(tmp_path):
    tutorial_files(tmp_path)
    run = cti.run_experiment(tmp_path / "first_experiment.yaml", tmp_path / "first_results", jobs=2, progress=False,
                             figures=False)
    assert run.complete and run.failed == 0 and run.cases == 6
    df = run.to_dataframe()
    cost = df.pivot(index="planner.k", columns="formulation", values="team_cost")
    # What the page claims: the decoupled method finds the exhaustive search's optimum.
    assert cost["decoupled"].to_numpy() == pytest.approx(cost["centralized-enum"].to_numpy(), rel=1e-6)


# ---- the scenario reference

def documented_keys() -> dict[str, dict[str, object]]:
    """section -> {key: example value}, from the tables under '### `section`'."""
    text = (DOCS / "scenario.md").read_text(encoding="utf-8")
    out: dict[str, dict[str, object]] = {}
    for m in re.finditer(r"^### `([a-z_\[\]]+)`.*?\n(.*?)(?=^### |^## |\Z)", text, flags=re.S | re.M):
        rows = re.findall(r"^\| `([a-z_A-Z]+)` \|.*\| `([^`]*)` \|$", m.group(2), flags=re.M)
        if rows:
            out[m.group(1)] = {k: yaml.safe_load(v) for k, v in rows}
    return out


# Keys that come with another: giving one sets or drops its companion.
COMPANIONS = {
    ("network", "range"): {"topology": "range"},
    ("network", "edges"): {"topology": "edges"},
}
TWINS = {"heading": "heading_deg", "heading_deg": "heading", "psi_dot_max": "psi_dot_max_deg",
         "psi_dot_max_deg": "psi_dot_max"}


def base_scenario(tmp_path) -> dict:
    tutorial_files(tmp_path)
    return yaml.safe_load((tmp_path / "first_mission.yaml").read_text())


def test_every_documented_key_is_read(tmp_path):
    base = base_scenario(tmp_path)
    sections = documented_keys()
    assert set(sections) == {"field", "weights", "planner", "simulation", "network", "threats[]", "vehicles[]"}
    for section, keys in sections.items():
        for key, example in keys.items():
            d = copy.deepcopy(base)
            if section.endswith("[]"):
                item = d[section[:-2]][0]
                item.pop(TWINS.get(key, ""), None)
                item[key] = example
            else:
                part = d.setdefault(section, {})
                part.update(COMPANIONS.get((section, key), {}))
                part[key] = example
            if (section, key) == ("network", "edges"):
                part[key] = [[v["id"] for v in d["vehicles"]]]
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    cti.scenario_from_dict(d)
            except cti.InputError as e:
                pytest.fail(f"docs/scenario.md: {section}.{key}: {example!r} is refused: {e}")


def test_every_key_the_reader_gives_back_is_documented():
    sections = documented_keys()
    for path in sorted(SOURCE_DIR.glob("experiments/scenarios/**/*.yaml")):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            d = cti.load_scenario(path).to_dict()
        for section in ("field", "weights", "planner", "simulation", "network"):
            missing = set(d.get(section, {})) - set(sections[section])
            assert not missing, f"{path.name}: {section} keys not in docs/scenario.md: {sorted(missing)}"
        for section in ("threats", "vehicles"):
            for item in d[section]:
                missing = set(item) - set(sections[section + "[]"])
                assert not missing, f"{path.name}: {section}[] keys not in docs/scenario.md: {sorted(missing)}"
