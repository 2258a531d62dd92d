"""The functions of cti's API that wrap its compiled module _cti (cti/__init__.py exports them)."""
from __future__ import annotations

import os
import warnings
from collections.abc import Iterable, Mapping
from typing import Callable, Optional, Union

import numpy as np

from . import _cti
from ._cti import Plan, Scenario, SimulationResult
from ._experiment_run import ExperimentRun
from ._progress import CaseProgress, _progress_reporter
from ._scenario_text import yaml_text

ScenarioLike = Union[Scenario, Mapping, str, os.PathLike]


def load_scenario(path: Union[str, os.PathLike]) -> Scenario:
    """Reads and validates a scenario file (YAML); InputError names the file, line, key and problem."""
    return _cti.load_scenario(os.fspath(path))


def scenario_from_dict(d: Mapping, name: str = "<dict>") -> Scenario:
    """A scenario from Python values laid out as a scenario file is (docs/scenario.md lists every key):
    {"field": {...}, "threats": [...], "vehicles": [...], ...}. Lists or NumPy arrays for
    points. Checked as a file is: an InputError names `name`, the key path and the problem
    (no line: the dict has none)."""
    if not isinstance(d, Mapping):
        raise TypeError(f"a scenario is a mapping, not a {type(d).__name__}")
    return _cti._scenario_from_text(yaml_text(d), name)


def _as_scenario(s: ScenarioLike) -> Scenario:
    if isinstance(s, Scenario):
        return s
    if isinstance(s, Mapping):
        return scenario_from_dict(s)
    if isinstance(s, (str, os.PathLike)):
        return load_scenario(s)
    raise TypeError(f"expected a cti.Scenario, a dict or a scenario file, not a {type(s).__name__}")


def _value_text(value: object) -> str:
    """An option value as a scenario file or `--set` would give it."""
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def _settings(formulation: str, options: Optional[Mapping], settings: Iterable[str]) -> list[str]:
    """`--set NAME.OPTION=VALUE` texts: `settings` as given, then `options` for `formulation`."""
    if isinstance(settings, str):
        settings = [settings]
    out = list(settings)
    for option, value in (options or {}).items():
        out.append(f"{formulation}.{option}={_value_text(value)}")
    return out


def plan(
    scenario: ScenarioLike,
    formulation: str = "decoupled",
    options: Optional[Mapping] = None,
    settings: Iterable[str] = (),
) -> Plan:
    """The team plan, as `cti plan SCENARIO --formulation NAME --set ...` computes it.

    options: {OPTION: value} for `formulation` (cti.formulations() lists them);
    settings: "NAME.OPTION=VALUE" texts as `--set` takes them. Both go after the scenario's
    own formulation_options (a later one wins). Raises InputError for bad options and
    PlanningError when no plan exists.
    """
    s = _as_scenario(scenario)
    return _cti._plan(s, formulation, _settings(formulation, options, settings))


def simulate(
    scenario: ScenarioLike,
    formulation: str = "decoupled",
    *,
    latency: Union[None, str, float] = None,
    speed_scale: Optional[float] = None,
    seed: Optional[int] = None,
    noise: Optional[float] = None,
    options: Optional[Mapping] = None,
    settings: Iterable[str] = (),
) -> SimulationResult:
    """The closed-loop mission, as `cti simulate` flies it.

    latency: "none", "measured", "measured:FACTOR" or seconds (a number or its text);
    speed_scale multiplies every speed range; seed seeds the position noise; noise is its
    standard deviation [m]. None keeps the scenario's simulation section. options and
    settings as for plan(). Raises InputError for bad values and PlanningError when the
    initial plan fails (a failed replan is recorded in the result instead).
    """
    s = _as_scenario(scenario)
    o = _cti._SimulationOverrides()
    if latency is not None:
        o.latency = latency if isinstance(latency, str) else _value_text(latency)
    if speed_scale is not None:
        o.speed_scale = float(speed_scale)
    if seed is not None:
        if int(seed) != seed or seed < 0:
            raise ValueError(f"seed must be a whole number >= 0, got {seed!r}")
        o.seed = int(seed)
    if noise is not None:
        o.noise = float(noise)
    return _cti._simulate(s, formulation, _settings(formulation, options, settings), o)


def run_experiment(
    config_path: Union[str, os.PathLike],
    out_dir: Union[str, os.PathLike],
    *,
    jobs: int = 0,
    resume: bool = False,
    force: bool = False,
    max_cases: Optional[int] = None,
    time_budget: Optional[float] = None,
    figures: bool = True,
    progress: Union[bool, Callable[[CaseProgress], object], None] = None,
) -> ExperimentRun:
    """Runs an experiment file as `cti run EXPERIMENT --out DIR` does and writes the same
    folder (runs.jsonl, results.csv, manifest.json, summary.md, figures/).

    jobs: cases at once (0: every core); resume finishes an interrupted run; force replaces
    earlier results; max_cases runs at most that many now; time_budget: seconds each case's
    planning may take, as `--time-budget` (part of the cases' ids); figures: draw the PDF and
    PNG figures as `cti run` does (`--no-figures` is figures=False; without matplotlib a
    UserWarning says why, and the results are complete).

    progress: None (the default) draws a progress bar with tqdm in a notebook or when
    standard error is a terminal (and tqdm is installed), and nothing otherwise; False draws
    none; True draws the bar wherever standard error goes; a callable is called after each case is
    recorded with a CaseProgress (done, total, failed, the case's id, ...), from the thread
    that ran the case, and an exception it raises stops the run (the cases recorded are kept)
    and is raised here.

    Ctrl-C stops the run within a fraction of a second: the cases running are not recorded,
    every case recorded is kept, and KeyboardInterrupt is raised once the folder's report is
    written; the same call with resume=True finishes the run. Raises InputError for a bad file
    (before anything is written); a case that fails is recorded, not raised.
    """
    config, out = os.fspath(config_path), os.fspath(out_dir)
    call = f"cti.run_experiment({config!r}, {out!r}, jobs={jobs}"
    options = (", resume=True" if resume else "") + (", force=True" if force else "")
    options += (f", max_cases={max_cases}" if max_cases is not None else "")
    options += (f", time_budget={time_budget!r}" if time_budget is not None else "")
    call += options + ")"
    again = f"cti.run_experiment({config!r}, {out!r}, jobs={jobs}, resume=True"
    again += (f", time_budget={time_budget!r}" if time_budget is not None else "") + ")"
    with _progress_reporter(progress) as on_case:
        log, lines, interrupted = _cti._run_experiment(config, out, jobs, resume, force, max_cases, time_budget, call,
                                                       f"`{again}`", on_case)
    run = ExperimentRun.read(out, log, lines)
    if interrupted:
        raise KeyboardInterrupt(f"run_experiment interrupted: {len(run.records)} of {run.cases} cases recorded in "
                                f"{out}; {again} finishes the run")
    if figures:
        from .figures._packages import IMPORT_ERROR

        if IMPORT_ERROR is not None:  # matplotlib or another plotting package missing
            warnings.warn(f"no publication figures (PDF, PNG): {IMPORT_ERROR}; the results are complete", UserWarning,
                          stacklevel=2)
        else:
            from .figures.cli import draw_folder

            draw_folder(out)
    return run
