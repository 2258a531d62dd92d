"""cti.run_experiment is `cti run`: the same cases and results in the same output folder."""
from __future__ import annotations

import pandas
import pytest

import cti
from conftest import SCENARIOS

EXPERIMENT = f"""\
name: tiny
description: Two plans of the lab mission, k = 3 and 10, and a simulated one.
scenario: {SCENARIOS / "magicc_lab.yaml"}
mode: plan
formulations: [decoupled, independent]
sweep:
  planner.k: [3, 10]
seeds: 1
metrics: [tot_s, team_cost]
figures:
  - {{name: cost_k, title: "Team cost against k", x: planner.k, y: team_cost}}
"""

# Columns that hold wall times or where they ran.
TIMES = ("_ms", "wall_s")


def stable_columns(df: pandas.DataFrame) -> pandas.DataFrame:
    return df[[c for c in df.columns if not c.endswith(TIMES)]]


def test_run_matches_the_cli(cli, tmp_path):
    config = tmp_path / "tiny.yaml"
    config.write_text(EXPERIMENT)
    r = cli.run("run", config, "--out", tmp_path / "cli", "--jobs", "2")
    assert r.returncode == 0, r.stderr
    run = cti.run_experiment(config, tmp_path / "py", jobs=2)
    assert isinstance(run, cti.ExperimentRun)
    # The same figures as `cti run` draws, by name and format.
    figures = lambda d: sorted(p.name for p in (d / "figures").glob("*") if p.suffix in (".pdf", ".png"))
    assert figures(tmp_path / "py") == figures(tmp_path / "cli") == ["cost_k.pdf", "cost_k.png"]
    assert run.cases == 4 and run.complete and run.failed == 0 and run.not_run == 0
    assert "4 of 4 cases recorded" in run.log
    assert len(run.records) == 4 and all(rec["error"] is None for rec in run.records)
    assert (tmp_path / "py" / "summary.md").is_file() and run.summary_path.endswith("summary.md")
    assert run.manifest["sessions"][0]["command"].startswith("cti.run_experiment(")

    ours = stable_columns(run.to_dataframe()).sort_values("case").reset_index(drop=True)
    theirs = stable_columns(pandas.read_csv(tmp_path / "cli" / "results.csv")).sort_values("case").reset_index(drop=True)
    pandas.testing.assert_frame_equal(ours, theirs)

    # The same output folder is refused a second time, as `cti run` refuses it, in Python's words.
    code, message = cli.error("run", config, "--out", tmp_path / "py")
    with pytest.raises(cti.InputError) as e:
        cti.run_experiment(config, tmp_path / "py")
    python_words = (message.replace(": --out:", ": out_dir:").replace("--resume", "resume=True")
                    .replace("--force", "force=True"))
    assert code == 2 and str(e.value) == python_words and "--" not in str(e.value)
    assert "add resume=True to finish it" in str(e.value)
    with pytest.raises(cti.InputError, match=r"resume=True finishes the run in the folder and force=True replaces it"):
        cti.run_experiment(config, tmp_path / "py", resume=True, force=True)
    assert cti.run_experiment(config, tmp_path / "py", resume=True).complete


def test_time_budget_and_no_figures_as_the_cli(cli, tmp_path):
    """time_budget is `--time-budget` (the same case ids, which it is part of) and figures=False
    is `--no-figures`."""
    import json

    config = tmp_path / "tiny.yaml"
    config.write_text(EXPERIMENT)
    r = cli.run("run", config, "--out", tmp_path / "cli", "--time-budget", "30", "--no-figures")
    assert r.returncode == 0, r.stderr
    ids = lambda d: sorted(json.loads(line)["case"] for line in (d / "runs.jsonl").read_text().splitlines())
    run = cti.run_experiment(config, tmp_path / "py", time_budget=30, figures=False)
    assert run.complete and ids(tmp_path / "py") == ids(tmp_path / "cli")
    assert not [p for p in (tmp_path / "py" / "figures").glob("*") if p.suffix in (".pdf", ".png")]
    plain = cti.run_experiment(config, tmp_path / "plain", figures=False)
    assert plain.complete and set(ids(tmp_path / "plain")).isdisjoint(ids(tmp_path / "py"))
    assert "time_budget=30" in run.manifest["sessions"][0]["command"]
