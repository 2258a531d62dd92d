"""The publication figures (the package experiments/python/cti/figures): its statistics against
closed forms, its labels, and the figures it draws from result folders that `cti run` and `cti
simulate` write into a temporary folder and from the committed results/ folders; that `cti run`
makes them itself, without ever failing a run because of them; and that the package and its
command line need nothing of cti's compiled module.

Run by ctest (python_figures) through run_pytest.py; CTI_BINARY names the cti program
(default: build/experiments/cti of this source tree).
"""
import importlib.util
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
CTI = Path(os.environ.get("CTI_BINARY", REPO / "build" / "experiments" / "cti"))
SCENARIOS = REPO / "experiments" / "scenarios"
PACKAGE = REPO / "experiments" / "python" / "cti" / "figures"


def _load_figures():
    """This source tree's package under a name of its own: a `cti` that other tests import from
    a build tree (PYTHONPATH) is neither the one tested here nor replaced by it."""
    spec = importlib.util.spec_from_file_location("cti_figures_under_test", PACKAGE / "__init__.py",
                                                  submodule_search_locations=[str(PACKAGE)])
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


fig = _load_figures()
import matplotlib.pyplot as matplotlib_pyplot  # noqa: E402 (after the package set its backend)

needs_cti = pytest.mark.skipif(not CTI.exists(), reason=f"{CTI} is not built")


def cti(*args, env=None, cwd=None):
    e = dict(os.environ, **(env or {}))
    return subprocess.run([str(CTI), *map(str, args)], capture_output=True, text=True, env=e, cwd=cwd, timeout=300)


def assert_pdf_png(stem: Path):
    """Both files exist, are a PDF and a PNG, and the PNG shows data: axes, labels and grid
    lines are black or grey, every data series is drawn in colour, so an empty chart has no
    coloured pixels."""
    pdf, png = stem.parent / f"{stem.name}.pdf", stem.parent / f"{stem.name}.png"
    assert pdf.read_bytes()[:5] == b"%PDF-", pdf
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", png
    import matplotlib.image
    rgb = matplotlib.image.imread(png)[..., :3]
    coloured = (rgb.max(axis=-1) - rgb.min(axis=-1) > 0.25).mean()
    assert coloured > 1e-3, f"{png}: {coloured:.2e} of its pixels are coloured, so no data is drawn"


def test_the_figure_check_rejects_a_chart_without_data(tmp_path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    f, ax = plt.subplots()
    ax.set_xlabel("time (s)")
    ax.set_ylabel("cost")
    ax.grid(True)
    for ext in ("pdf", "png"):
        f.savefig(tmp_path / f"empty.{ext}")
    with pytest.raises(AssertionError, match="no data is drawn"):
        assert_pdf_png(tmp_path / "empty")
    ax.plot([0, 1, 2], [1, 3, 2])
    for ext in ("pdf", "png"):
        f.savefig(tmp_path / f"line.{ext}")
    plt.close(f)
    assert_pdf_png(tmp_path / "line")


def axis_labels(figure):
    return [(ax.get_xlabel(), ax.get_ylabel()) for ax in figure.figure.axes if ax.get_visible() and ax.axison]


def has_unit_or_is_dimensionless(label: str, exp) -> bool:
    """An axis label names its unit in brackets, or is one of the folder's dimensionless metrics."""
    labels = {q.axis_label() for q in [*exp.metrics.values(), *exp.vehicle_metrics.values()] if not q.unit}
    return label.endswith(")") or label in labels


# ---- statistics against closed forms ---------------------------------------------------------

# Student t quantiles t_{0.975, df} from the tables (not computed by the code under test).
T975 = {1: 12.706204736174698, 2: 4.302652729749464, 4: 2.7764451051977934, 9: 2.2621571628540993}


def test_t_interval_is_mean_plus_minus_t_s_over_root_n():
    x = [1.0, 2.0, 3.0, 4.0, 5.0]  # mean 3, s = sqrt(2.5)
    iv = fig.t_interval(x)
    half = T975[4] * math.sqrt(2.5) / math.sqrt(5)
    assert iv.n == 5
    assert iv.centre == pytest.approx(3.0, abs=1e-12)
    assert iv.lo == pytest.approx(3.0 - half, abs=1e-9)
    assert iv.hi == pytest.approx(3.0 + half, abs=1e-9)
    # Two values: t with one degree of freedom; s / sqrt(n) = |a - b| / 2.
    two = fig.t_interval([10.0, 12.0])
    assert two.lo == pytest.approx(11.0 - T975[1] * 1.0, abs=1e-9)
    assert two.hi == pytest.approx(11.0 + T975[1] * 1.0, abs=1e-9)


def test_t_interval_ignores_missing_values_and_has_no_bounds_for_one_value():
    iv = fig.t_interval([2.0, float("nan"), None, 4.0, float("inf"), 3.0])
    assert iv.n == 3 and iv.centre == pytest.approx(3.0)
    assert iv.hi - iv.centre == pytest.approx(T975[2] * 1.0 / math.sqrt(3), abs=1e-9)
    one = fig.t_interval([7.0])
    assert one.n == 1 and one.centre == 7.0 and math.isnan(one.lo) and math.isnan(one.hi)
    none = fig.t_interval([])
    assert none.n == 0 and math.isnan(none.centre)


def test_log_t_interval_is_the_geometric_mean_times_or_over_a_factor():
    iv = fig.log_t_interval([1.0, 10.0, 100.0])  # ln values: mean ln 10, sd ln 10
    factor = math.exp(T975[2] * math.log(10.0) / math.sqrt(3))
    assert iv.centre == pytest.approx(10.0)
    assert iv.lo == pytest.approx(10.0 / factor)
    assert iv.hi == pytest.approx(10.0 * factor)
    assert fig.log_t_interval([0.0, -1.0, 5.0]).n == 1  # values <= 0 have no logarithm


def test_small_groups_get_their_range_and_larger_ones_a_confidence_interval():
    iv = fig.min_max_interval([3.0, None, 1.0, float("nan"), 2.0], 2.0)
    assert (iv.centre, iv.lo, iv.hi, iv.n) == (2.0, 1.0, 3.0, 3)
    assert fig.min_max_interval([], 0.0).n == 0
    assert fig.MIN_INTERVAL_N == 5
    # Two values: a t-interval's half width is 12.7 standard errors, wider than their range.
    t = fig.t_interval([1.0, 2.0])
    assert t.hi - t.lo > 10 * (2.0 - 1.0)


def test_committed_charts_state_their_bars():
    """The committed studies have 5 or 10 seeds per group: confidence intervals, said so (the
    ranges of smaller groups are checked on the 3-seed runs above)."""
    for name, words in (("latency_vs_speed", "95 % CI"), ("scaling", "95 % CI")):
        folder = REPO / "results" / name
        if not (folder / "manifest.json").exists():
            pytest.skip(f"{folder} has no results")
        captions = [f.caption for f in fig.experiment_figures(fig.Experiment(folder)) if "Points:" in f.caption]
        assert captions and all(words in c for c in captions), (name, captions)


def test_bootstrap_interval_is_seeded_and_brackets_the_median():
    rng = np.random.default_rng(1)
    x = rng.normal(10.0, 2.0, size=400)
    a, b = fig.bootstrap_interval(x), fig.bootstrap_interval(x)
    assert (a.lo, a.hi) == (b.lo, b.hi)
    assert a.centre == pytest.approx(float(np.median(x)))
    assert a.lo < a.centre < a.hi
    # The median's asymptotic standard error is 1.2533 sigma / sqrt(n): the interval is about
    # 2 x 1.96 of it wide.
    width = 2 * 1.959964 * 1.2533 * 2.0 / math.sqrt(len(x))
    assert (a.hi - a.lo) == pytest.approx(width, rel=0.3)
    mean = fig.bootstrap_interval(x, statistic=np.mean)
    t = fig.t_interval(x)
    assert mean.lo == pytest.approx(t.lo, abs=0.06) and mean.hi == pytest.approx(t.hi, abs=0.06)


def test_estimators_name_their_interval():
    assert "Student t" in fig.estimator_for("mean_std", False).interval_words
    assert "log" in fig.estimator_for("mean_std", True).interval_words
    assert "bootstrap" in fig.estimator_for("median_iqr", False).interval_words


# ---- labels ----------------------------------------------------------------------------------

def result_columns(folder):
    header = (folder / "results.csv").read_text().split("\n", 1)[0].split(",")
    return header[header.index("wall_s") + 1: header.index("error")]


def test_every_metric_of_the_committed_results_has_ctis_label_and_unit():
    """cti writes its metric table into each folder's manifest; every column has its entry."""
    folders = [csv.parent for csv in (REPO / "results").glob("*/results.csv")]
    assert len(folders) >= 8
    for folder in folders:
        exp = fig.Experiment(folder)
        table = {m["name"]: m for m in exp.manifest["metrics"]["team"]}
        for m in result_columns(folder):
            assert m in table and table[m]["label"], f"{folder}: {m}"
            q = exp.metric_quantity(m)
            assert (q.label, q.unit) == (table[m]["label"], table[m]["unit"]), m


def test_parameter_values_are_shown_with_units():
    assert fig.value_label("simulation.latency", "7.5") == "7.5 s"
    assert fig.value_label("simulation.latency", "measured:2") == "measured ×2"
    assert fig.value_label("simulation.latency", "none") == "none"
    assert fig.value_label("simulation.speed_scale", "3") == "×3"
    assert fig.value_label("network.loss", "0.3") == "30 %"
    assert fig.parameter_quantity("generator.vehicles").axis_label() == "Team size N (vehicles)"


# ---- a small experiment run now --------------------------------------------------------------

PLAN_EXPERIMENT = """name: tiny_plan
generator: {field: [100, 100], threats: 12, vehicles: 3, speed: [1.0, 1.3], k: 4}
mode: plan
formulations: [decoupled, independent]
sweep:
  generator.threats: [10, 30, 100]
  planner.k: [2, 4]
seeds: 3
metrics: [team_cost, plan_ms]
figures:
  - {name: plan_time, x: generator.threats, y: plan_ms, log_x: true, log_y: true}
  - {name: cost, x: planner.k, y: team_cost}
"""

SIM_EXPERIMENT = """name: tiny_sim
generator: {field: [60, 60], threats: 8, popups: 2, vehicles: 2, speed: [2.0, 2.5], psi_dot_max: 1.0, k: 3,
            lethal_radius: 1.0, sensor_range: 25}
mode: simulate
formulations: [decoupled]
set: {simulation.position_noise_std: 0.01}
sweep:
  simulation.latency: [none, 1.5]
seeds: 3
figures:
  - {name: spread, x: simulation.latency, y: tot_spread_s}
case_figures: {kinds: [map, range], where: {simulation.latency: 1.5}}
"""


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """`cti run` of the two small experiments, making its figures itself with this interpreter."""
    if not CTI.exists():
        pytest.skip(f"{CTI} is not built")
    d = tmp_path_factory.mktemp("runs")
    out = {}
    for name, text in (("plan", PLAN_EXPERIMENT), ("sim", SIM_EXPERIMENT)):
        (d / f"{name}.yaml").write_text(text)
        r = cti("run", d / f"{name}.yaml", "--out", d / name, "--jobs", "2", env={"CTI_PYTHON": sys.executable})
        assert r.returncode == 0, r.stdout + r.stderr
        assert "figures: wrote" in r.stdout, r.stdout + r.stderr
        out[name] = d / name
    return out


def test_cti_run_writes_pdf_and_png_figures_and_links_them(runs):
    expected = {"plan": ["plan_time", "cost"],
                "sim": ["spread", "vehicles_tot_error_s", "vehicles_min_threat_distance",
                        "case_latency-1.5_snapshots", "case_latency-1.5_range"]}  # a dot in the name
    for name, stems in expected.items():
        summary = (runs[name] / "summary.md").read_text()
        assert summary.count(fig.SUMMARY_BEGIN) == 1 and summary.count(fig.SUMMARY_END) == 1
        assert summary.index(fig.SUMMARY_END) < summary.index("\n## Metrics\n"), "before the glossary"
        for stem in stems:
            assert_pdf_png(runs[name] / "figures" / stem)
            assert f"](figures/{stem}.png)" in summary, stem
            assert f"(figures/{stem}.pdf)" in summary, stem
        # One implementation of each chart: cti draws no SVG copy of it.
        assert not (runs[name] / "figures" / f"{stems[0]}.svg").exists()


def test_the_figures_take_labels_and_units_from_ctis_metric_table(runs):
    for folder in runs.values():
        exp = fig.Experiment(folder)
        table = exp.manifest["metrics"]
        assert [m["name"] for m in table["team"]] == result_columns(folder)
        for scope, vehicle in (("team", False), ("vehicle", True)):
            assert table[scope], scope
            for m in table[scope]:
                assert m["label"] and m["description"], m
                q = exp.metric_quantity(m["name"], vehicle=vehicle)
                assert (q.label, q.unit) == (m["label"], m["unit"]), m
                if m["unit"]:
                    assert q.axis_label() == f"{m['label']} ({m['unit']})"
    # A folder without a table (written before cti recorded one) labels metrics by their names.
    assert fig.metric_quantity("plan_ms") == fig.Quantity("Plan", "ms")


def test_chart_axes_carry_units_and_the_interval_is_stated(runs):
    exp = fig.Experiment(runs["plan"])
    figs = {f.stem: f for f in fig.experiment_figures(exp)}
    for stem, (x, y) in {"plan_time": ("Known threats", "Plan time (ms)"),
                         "cost": ("Candidate paths per vehicle k", "Team cost")}.items():
        labels = axis_labels(figs[stem])
        assert any(x in lx for lx, _ in labels), labels
        assert any(y in ly for _, ly in labels), labels
        # Three seeds per group: too few for a confidence interval to say anything.
        assert "smallest to largest value (fewer than 5 cases per group" in figs[stem].caption
        assert "CI" not in figs[stem].caption
    assert "geometric mean" in figs["plan_time"].caption  # a log axis
    assert "Points: mean" in figs["cost"].caption
    # Two series keys (threats, planner): a colour per planner, a panel per threat count.
    cost = figs["cost"].figure
    assert len([ax for ax in cost.axes if ax.get_visible()]) == 3
    assert {"decoupled", "independent"} <= set(legend_texts(cost))


def legend_texts(figure):
    legends = list(figure.legends) + [ax.get_legend() for ax in figure.axes if ax.get_legend()]
    return [t.get_text() for lg in legends for t in lg.get_texts()]


def test_categorical_axis_is_drawn_as_categories_without_lines(runs):
    exp = fig.Experiment(runs["sim"])
    spread = next(f for f in fig.experiment_figures(exp) if f.stem == "spread")
    ax = spread.figure.axes[0]
    assert [t.get_text() for t in ax.get_xticklabels()] == ["none", "1.5 s"]
    for line in ax.get_lines():
        assert line.get_linestyle() in ("None", "none", "") or len(line.get_xdata()) <= 2, "no line joins categories"
    assert ax.get_ylabel() == "TOT spread (latest − earliest arrival) (s)"


def test_snapshot_sequence_has_one_panel_per_plan_and_a_scale_bar(runs):
    case = runs["sim"] / "cases" / "latency-1.5"
    sim = fig.Simulation(case)
    snaps = fig.snapshot_sequence(sim)
    maps = [ax for ax in snaps.figure.axes if ax.axison and ax.get_xlabel() == "x (m)"]
    assert len(maps) == len(sim.summary["plans"])
    for ax in maps:
        assert ax.get_ylabel() == "y (m)"
        assert ax.get_aspect() == 1.0
        assert any(type(a).__name__ == "AnchoredSizeBar" for a in ax.artists)
    legend = legend_texts(snaps.figure)
    for entry in ("known threat (lethal radius)", "pop-up threat, detected", "pop-up threat, not yet detected",
                  "plan in force", "flown", "start", "target"):
        assert entry in legend
    rng = fig.range_to_target(sim)
    ax = rng.figure.axes[0]
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("Time (s)", "Range to target (m)")
    assert any("final planned TOT" in t.get_text() for t in ax.get_legend().get_texts())


def test_the_summary_section_is_replaced_not_repeated(runs, tmp_path):
    summary = tmp_path / "summary.md"
    summary.write_text((runs["plan"] / "summary.md").read_text())
    section = "<!-- figures.py: begin -->\nnew\n<!-- figures.py: end -->\n"
    fig.update_summary(summary, section)
    fig.update_summary(summary, section)
    text = summary.read_text()
    assert text.count("<!-- figures.py: begin -->") == 1 and "\nnew\n" in text
    assert "## Publication figures" not in text


# ---- cti run never fails because of the figures ----------------------------------------------

@needs_cti
def test_a_run_without_python_or_with_a_failing_script_succeeds_and_says_why(tmp_path):
    (tmp_path / "exp.yaml").write_text(PLAN_EXPERIMENT.replace("seeds: 3", "seeds: 1"))
    bad = tmp_path / "bad.py"
    bad.write_text("import sys\nprint('something broke')\nsys.exit(1)\n")
    for env, expect in (({"CTI_PYTHON": str(tmp_path / "no-python")}, "note: no publication figures"),
                        ({"CTI_PYTHON": sys.executable, "CTI_FIGURES_SCRIPT": str(bad)},
                         "warning: the publication figures failed: something broke")):
        out = tmp_path / f"out{len(expect)}"
        r = cti("run", tmp_path / "exp.yaml", "--out", out, env=env)
        assert r.returncode == 0, r.stdout + r.stderr
        assert expect in r.stderr, r.stderr
        assert len((out / "runs.jsonl").read_text().splitlines()) == 12
        assert (out / "summary.md").exists() and not list(out.glob("figures/*.png"))
    out = tmp_path / "nofig"
    r = cti("run", tmp_path / "exp.yaml", "--out", out, "--no-figures", env={"CTI_PYTHON": sys.executable})
    assert r.returncode == 0 and "figures:" not in r.stdout and not list(out.glob("figures/*.png"))


# ---- a simulation folder of cti simulate ------------------------------------------------------

@needs_cti
def test_simulate_folder_gives_the_papers_four_snapshots_and_the_range_plot(tmp_path):
    out = tmp_path / "sim"
    r = cti("simulate", SCENARIOS / "magicc_lab.yaml", "--latency", "7.5", "--out", out)
    assert r.returncode == 0, r.stderr
    figs = fig.draw_folder(out)
    assert [f.stem for f in figs] == ["snapshots", "range"]
    for f in figs:
        assert_pdf_png(out / f.stem)
    sim = fig.Simulation(out)
    panels = sim.panels()
    assert len(panels) == 4  # the initial plan and one per pop-up, detected by robots 2, 1 and 3
    assert [p["next"]["threats"] for p in panels[:3]] == [["P1"], ["P2"], ["P3"]]
    assert all(p["start"] == pytest.approx(p["requested"] + (7.5 if i else 0.0), abs=0.11) for i, p in enumerate(panels))


def test_a_summary_without_the_map_is_refused_with_the_reason(tmp_path):
    (tmp_path / "summary.json").write_text(json.dumps({"scenario": "old", "vehicles": []}))
    (tmp_path / "trajectory.csv").write_text("time,vehicle,x,y,heading,speed,desired_x,desired_y,range_to_target,in_latency\n")
    with pytest.raises(ValueError, match="no map"):
        fig.Simulation(tmp_path)


# ---- the committed results --------------------------------------------------------------------

@pytest.mark.parametrize("name", ["magicc_lab", "latency_vs_speed", "scaling"])
def test_committed_results_draw_without_touching_the_folder(name, tmp_path):
    folder = REPO / "results" / name
    before = {p: p.stat().st_mtime_ns for p in folder.rglob("*")}
    figs = fig.draw_folder(folder, out=tmp_path)
    assert figs
    for f in figs:
        assert_pdf_png(tmp_path / f.stem)
        for x, y in axis_labels(f):
            assert has_unit_or_is_dimensionless(y, fig.Experiment(folder)), (f.stem, y)
    assert {p: p.stat().st_mtime_ns for p in folder.rglob("*")} == before


COMMITTED_EXPERIMENTS = sorted(p.name for p in (REPO / "results").iterdir() if fig.is_experiment_folder(p))


@pytest.mark.parametrize("name", COMMITTED_EXPERIMENTS)
def test_no_text_of_a_committed_figure_runs_into_another(name):
    # Every figure an experiment folder of results/ draws, as drawn: titles, captions, legends,
    # axis and tick labels pairwise apart.
    figs = fig.experiment_figures(fig.Experiment(REPO / "results" / name))
    if not figs:
        pytest.skip(f"results/{name} declares no figure")
    bad = {f.stem: fig.text_collisions(f.figure) for f in figs}
    for f in figs:
        matplotlib_pyplot.close(f.figure)
    assert not {k: v for k, v in bad.items() if v}, {k: v[:3] for k, v in bad.items() if v}


def test_the_collision_check_sees_texts_written_over_each_other():
    figure, ax = matplotlib_pyplot.subplots()
    ax.set_title("a title")
    assert fig.text_collisions(figure) == []
    ax.text(0.5, 0.5, "here", transform=ax.transAxes)
    ax.text(0.5, 0.5, "and here", transform=ax.transAxes)
    assert fig.text_collisions(figure) == [("here", "and here")]
    matplotlib_pyplot.close(figure)


def test_a_zipped_sweep_of_lists_keeps_every_case():
    # scaling.yaml zips generator.threats with generator.field (a list); runs.jsonl writes the
    # list in flow style, which the sweep's values must match or every case is filtered out.
    assert fig._flow_text(["3162", "3162"]) == "[3162, 3162]"
    assert fig._flow_text([1, [2, 3]]) == "[1, [2, 3]]"
    folder = REPO / "results" / "scaling"
    exp = fig.Experiment(folder)
    records = [line for line in (folder / "runs.jsonl").read_text().splitlines() if line.strip()]
    assert len(records) > 0
    assert len(exp.cases) == len(records)


# ---- the package without cti's compiled module ------------------------------------------------

def python_without_compiled_cti(*args, pythonpath=(), cwd=None):
    """This interpreter with only the source tree's experiments/python (no compiled _cti there)
    on the path, after `pythonpath`."""
    source = REPO / "experiments" / "python"
    assert not list((source / "cti").glob("_cti*.so")), "a compiled module in the source tree"  # (its stubs, _cti.pyi, are there)
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([*map(str, pythonpath), str(source)]),
               PYTHONDONTWRITEBYTECODE="1", MPLBACKEND="Agg")
    return subprocess.run([sys.executable, *map(str, args)], capture_output=True, text=True, env=env, cwd=cwd,
                          timeout=300)


def test_the_package_and_python_m_cti_figures_need_no_compiled_module(tmp_path):
    check = ("import cti, cti.figures\n"
             "assert cti.figures.t_interval([1.0, 2.0, 3.0]).n == 3\n"
             "assert cti.ExperimentRun.__name__ == 'ExperimentRun'\n"
             "try:\n    cti.plan\nexcept ImportError as e:\n    print(e)\n"
             "else:\n    raise SystemExit('cti.plan without the compiled module')\n")
    r = python_without_compiled_cti("-c", check, cwd=tmp_path)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "cti.plan needs cti's compiled module cti._cti" in r.stdout, r.stdout
    r = python_without_compiled_cti("-m", "cti.figures", "--help", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "RESULTS_DIR" in r.stdout and "--prefix" in r.stdout
    # A case folder of the committed results, drawn by `python3 -m cti.figures`.
    case = REPO / "results" / "magicc_lab" / "cases" / "latency-7.5"
    r = python_without_compiled_cti("-m", "cti.figures", case, "--out", tmp_path, "--prefix", "case_", cwd=tmp_path)
    assert r.returncode == 0, r.stdout + r.stderr
    assert f"wrote 2 figures as PDF/PNG to {tmp_path}" in r.stdout, r.stdout
    for stem in ("case_snapshots", "case_range"):
        assert_pdf_png(tmp_path / stem)


def test_a_missing_package_gives_exit_code_3_and_names_it(tmp_path):
    # A matplotlib that cannot be imported, ahead of the real one.
    (tmp_path / "fake" / "matplotlib").mkdir(parents=True)
    (tmp_path / "fake" / "matplotlib" / "__init__.py").write_text("raise ImportError('no matplotlib here')\n")
    script = REPO / "scripts" / "figures.py"
    r = python_without_compiled_cti(script, REPO / "results" / "magicc_lab", pythonpath=[tmp_path / "fake"],
                                    cwd=tmp_path)
    assert r.returncode == fig.EXIT_MISSING_PACKAGE == 3, r.stdout + r.stderr
    assert "Python lacks a package the figures need (no matplotlib here)" in r.stderr, r.stderr
    assert "python3-matplotlib" in r.stderr
    r = python_without_compiled_cti(script, "--help", pythonpath=[tmp_path / "fake"], cwd=tmp_path)
    assert r.returncode == 0 and "RESULTS_DIR" in r.stdout, r.stderr
    r = python_without_compiled_cti("-m", "cti.figures", tmp_path, pythonpath=[tmp_path / "fake"], cwd=tmp_path)
    assert r.returncode == 3, r.stdout + r.stderr


def test_the_figures_draw_in_the_one_palette_and_vehicles_never_in_a_threats_colour():
    palette = json.loads((PACKAGE / "palette.json").read_text(encoding="utf-8"))
    assert fig.PALETTE == palette
    assert fig.VEHICLE_COLOURS == palette["vehicles"] and fig.SERIES_COLOURS == palette["series"]
    threat_colours = {c.lower() for c in (palette["known_threat"], palette["popup"], palette["popup_edge"],
                                          palette["hit"], palette["reference"])}
    assert not threat_colours & {c.lower() for c in palette["vehicles"]}
    assert len(fig.SERIES_MARKERS) == len(palette["series"])
    # The markers the maps draw are the palette's, each under a matplotlib name.
    from cti_figures_under_test import style
    for role in ("start", "target", "vehicle", "arrival", "hit"):
        assert palette["markers"][role] in style.MARKER_SYMBOLS, role
