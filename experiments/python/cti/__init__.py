"""cti: cooperative target intercept planning and simulation, from Python.

The same library as the `cti` program, called in-process. SI units throughout (metres,
seconds, radians, m/s).

Scenarios
    load_scenario(path) -> Scenario            a scenario file (YAML)
    scenario_from_dict(d) -> Scenario          the same schema as Python values
    Scenario.to_dict()                         back to a dict: edit it, read it again
    Scenario.weights, planner, simulation, network, formulation_options: read-only mappings, YAML keys

Planning
    formulations() -> [Formulation]            name, summary, options (name, type, default,
                                               min, max, choices, range, description),
                                               properties (name, type, unit, description, per_vehicle)
    plan(scenario, formulation="decoupled", options={...}, settings=[...]) -> Plan
        Plan.tot [s] (as `cti plan --json`'s "tot"), team_cost, feasible_tot (k, 2),
        vehicles [VehiclePlan], coordination [CoordinationFunction], graph_edges (m, 2, 2),
        team_cost_at(theta), timing [ms], communication_bytes, agreement_s [s], properties, to_json()
        Plan.properties: what the formulation reports, name -> value, as its Formulation.properties
        declare (decoupled over a network: agreement_rounds, disagreement_s, common_tot, ...;
        centralized-enum: combinations, combinations_evaluated, search_nodes)
        VehiclePlan: id, index, speed [m/s], cost, arrival_time [s], start_time [s], length [m],
        waypoints (n, 2) [m], candidate, pieces, piece, segments, candidates, adopted, properties,
        sample(rate_hz) -> (n, 6) float64, columns TRAJECTORY_COLUMNS =
        t [s], x [m], y [m], heading [rad], turn_rate [rad/s], s [m flown]
        CoordinationFunction: phi(theta) on a number or an array, inf where no candidate can
        make that TOT; pieces, feasible_set(), active_piece(theta)

Closed loop
    simulate(scenario, formulation="decoupled", latency=..., speed_scale=..., seed=...,
             noise=..., options=..., settings=...) -> SimulationResult
        samples, events (NumPy structured arrays), vehicles (metrics), plans, tot_spread [s],
        to_dataframe("samples" | "events" | "vehicles"), to_json(), write_replay(path)

Experiments
    run_experiment(config_path, out_dir, jobs=0, resume=False, force=False, max_cases=None,
                   time_budget=None, figures=True, progress=None) -> ExperimentRun
        progress: a tqdm bar by default, False for none, or a callable given a CaseProgress
        after each case.

Errors
    InputError (a ValueError): bad input, the message of the command line's exit 2 (file or
        option, line when known, key path, problem; attributes file, line, key, problem).
    PlanningError (a RuntimeError): no plan, the message of the command line's exit 3.
    CombinationLimitError (a PlanningError): a search declined beyond its limit.

Planning, simulation and run_experiment release the GIL; set_threads(n) caps cti's threads
as `cti --threads N` does. Ctrl-C stops them within a fraction of a second with
KeyboardInterrupt (run_experiment keeps every case recorded; resume=True finishes the run).

Publication figures
    cti.figures (`python3 -m cti.figures RESULTS_DIR`): pure Python, it imports without the
    compiled module; then `import cti` works too, and only the names above that need the
    compiled module raise ImportError, saying what is missing.
"""
from __future__ import annotations

from ._experiment_run import ExperimentRun
from ._progress import CaseProgress

__all__ = [
    "CaseProgress",
    "TRAJECTORY_COLUMNS",
    "CombinationLimitError",
    "CoordinationFunction",
    "ExperimentRun",
    "Formulation",
    "InputError",
    "Option",
    "Plan",
    "PlanningError",
    "Scenario",
    "SimulationResult",
    "Threat",
    "Vehicle",
    "VehiclePlan",
    "__version__",
    "formulations",
    "git_commit",
    "load_scenario",
    "plan",
    "run_experiment",
    "scenario_from_dict",
    "set_threads",
    "simulate",
]

try:
    from ._cti import (
        TRAJECTORY_COLUMNS,
        CombinationLimitError,
        CoordinationFunction,
        Formulation,
        InputError,
        Option,
        Plan,
        PlanningError,
        Scenario,
        SimulationResult,
        Threat,
        Vehicle,
        VehiclePlan,
        __version__,
        formulations,
        git_commit,
        set_threads,
    )
    from ._api import ScenarioLike  # noqa: F401 (the type plan() and simulate() take)
    from ._api import load_scenario, plan, run_experiment, scenario_from_dict, simulate
except ImportError as _error:
    # Without the compiled module (or NumPy) the pure-Python parts still import, cti.figures
    # above all: it is run where only the figures are wanted. The names that need it raise
    # this error when they are used.
    _compiled_error = _error

    def _why_not_compiled() -> str:
        try:
            import numpy  # noqa: F401  (the compiled module imports it as it loads)
        except ImportError:
            return ("NumPy is not installed for this interpreter: `pip install numpy`, or make the "
                    "environment with --system-site-packages where the system has it (Debian: python3-numpy)")
        return ("install cti into this environment with `pip install .` from its repository, or build it "
                "(scripts/build.sh) and put build/experiments/python on PYTHONPATH")

    def __getattr__(name: str):
        if name in __all__ or name in ("ScenarioLike", "_cti"):
            raise ImportError(
                f"cti.{name} needs cti's compiled module cti._cti, which did not import ({_compiled_error}); "
                + _why_not_compiled()) from _compiled_error
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
