"""The result folders the figures are drawn from, read-only: an experiment folder of `cti run`
(Experiment) and a simulation folder of `cti simulate --out` or a case of `cti run` (Simulation)."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import matplotlib
import numpy as np
import pandas as pd
import yaml

from .quantities import Quantity, _length_text, metric_quantity, metric_table
from .style import VEHICLE_COLOURS


def is_experiment_folder(folder: Path) -> bool:
    return (folder / "runs.jsonl").exists() and (folder / "experiment.yaml").exists()


def is_simulation_folder(folder: Path) -> bool:
    return (folder / "summary.json").exists() and (folder / "trajectory.csv").exists()


@dataclass
class ChartSpec:
    name: str
    x: str
    y: str
    title: str = ""
    series: list[str] = field(default_factory=list)
    log_x: bool = False
    log_y: bool = False


def _json_number(v) -> float:
    """cti's JSON numbers: null is NaN, "inf" and "-inf" are infinities."""
    if v is None:
        return math.nan
    if isinstance(v, str):
        return {"inf": math.inf, "-inf": -math.inf}.get(v, math.nan)
    return float(v)


def _flow_text(v) -> str:
    """A value of the experiment file as runs.jsonl writes it: a list in YAML flow style
    ("[3162, 3162]"), anything else as its text."""
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_flow_text(x) for x in v) + "]"
    return str(v)


def _param_text(v) -> str:
    """A runs.jsonl parameter value as the text the experiment file gave (numbers are their JSON text)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    return str(v)


class Experiment:
    """The result files of one `cti run` folder, read-only."""

    def __init__(self, folder: str | Path):
        self.folder = Path(folder)
        text = (self.folder / "experiment.yaml").read_text(encoding="utf-8")
        self.config: dict = yaml.safe_load(text) or {}
        self._raw: dict = yaml.load(text, Loader=yaml.BaseLoader) or {}  # scalars as written
        manifest = self.folder / "manifest.json"
        self.manifest: dict = json.loads(manifest.read_text(encoding="utf-8")) if manifest.exists() else {}
        # What cti calls each metric, from the table it recorded them by (none in folders
        # written before the manifest carried it: labels then come from the names).
        table = self.manifest.get("metrics", {})
        self.metrics = metric_table(table.get("team", []))
        self.vehicle_metrics = metric_table(table.get("vehicle", []))
        self.name: str = self.config.get("name", self.folder.name)
        self.mode: str = self.config.get("mode", "simulate")
        self.statistic: str = self.config.get("statistic", "mean_std")
        self.formulations = [f if isinstance(f, str) else f.get("label", f.get("name")) for f in
                             self.config.get("formulations", [])]
        self.sweep = self._sweep_values()
        self.sweep_keys = list(self.sweep)
        default_group = self.sweep_keys + (["formulation"] if len(self.formulations) > 1 else [])
        self.group_by: list[str] = list(self.config.get("group_by", default_group))
        self.cases, self.vehicles = self._read_runs()

    # ---- the experiment file
    def _sweep_values(self) -> dict[str, list[str]]:
        out: dict[str, list[str]] = {}
        for axis, points in (self._raw.get("sweep") or {}).items():
            keys = [k.strip() for k in axis.split(",")]
            for j, key in enumerate(keys):
                values = [p[j] if len(keys) > 1 else p for p in points]
                out[key] = list(dict.fromkeys(_flow_text(v) for v in values))
        return out

    def metric_quantity(self, name: str, vehicle: bool = False) -> Quantity:
        """A metric as an axis shows it: label and unit as cti recorded it."""
        return metric_quantity(name, self.vehicle_metrics if vehicle else self.metrics)

    def key_values(self, key: str) -> list[str]:
        """The values a group key takes, in the order the experiment file lists them."""
        if key == "formulation":
            listed = self.formulations
        else:
            listed = self.sweep.get(key, [])
        seen = list(self.cases[key].dropna().unique()) if key in self.cases else []
        return [v for v in listed if v in seen] + [v for v in seen if v not in listed]

    def charts(self) -> list[ChartSpec]:
        specs = []
        for f in self.config.get("figures", []) or []:
            specs.append(ChartSpec(name=f["name"], x=f["x"], y=f["y"], title=f.get("title", ""),
                                   series=list(f.get("series", [])), log_x=bool(f.get("log_x", False)),
                                   log_y=bool(f.get("log_y", False))))
        return specs

    def case_figure_kinds(self) -> list[str]:
        return list((self.config.get("case_figures") or {}).get("kinds", []))

    def generator(self) -> dict:
        return self.config.get("generator") or {}

    # ---- the records
    def _read_runs(self) -> tuple[pd.DataFrame, pd.DataFrame]:
        rows, vrows = [], []
        path = self.folder / "runs.jsonl"
        lines = path.read_text(encoding="utf-8").split("\n") if path.exists() else []
        seen = set()
        for i, line in enumerate(lines):
            if not line.strip():
                continue
            try:
                rec = json.loads(line)
            except json.JSONDecodeError:
                if i == len(lines) - 1 or all(not rest.strip() for rest in lines[i + 1:]):
                    continue  # an interrupted write: cti run --resume drops it too
                raise
            if rec.get("case") in seen:
                continue
            seen.add(rec.get("case"))
            row = {"case": rec.get("case"), "index": rec.get("index", 0), "status": rec.get("status"),
                   "formulation": rec.get("formulation"), "mc_seed": rec.get("mc_seed")}
            for k, v in (rec.get("params") or {}).items():
                row[k] = _param_text(v)
            metrics = {f"m:{k}": _json_number(v) for k, v in (rec.get("metrics") or {}).items()}
            rows.append({**row, **metrics})
            for veh in rec.get("vehicles") or []:
                vm = {f"m:{k}": _json_number(v) for k, v in veh.items() if k != "id"}
                vrows.append({**row, "vehicle": str(veh.get("id")), **vm})
        cases = pd.DataFrame(rows)
        if not cases.empty:
            cases = cases.sort_values("index", kind="stable").reset_index(drop=True)
            # Records of cases that are no longer in the file (a value no longer swept).
            for key, values in self.sweep.items():
                if key in cases:
                    cases = cases[cases[key].isin(values) | cases[key].isna()]
        return cases, pd.DataFrame(vrows)

    def ok_cases(self) -> pd.DataFrame:
        return self.cases[self.cases["status"] == "ok"] if not self.cases.empty else self.cases

    def has_metric(self, metric: str) -> bool:
        return f"m:{metric}" in self.cases

    def values(self, metric: str, where: dict[str, str]) -> np.ndarray:
        """The metric over the successful cases whose keys have the given values."""
        df = self.ok_cases()
        for k, v in where.items():
            df = df[df[k] == v]
        col = f"m:{metric}"
        return df[col].to_numpy(dtype=float) if col in df else np.array([])

    def group_cases(self, where: dict[str, str]) -> int:
        df = self.cases
        for k, v in where.items():
            df = df[df[k] == v] if k in df else df.iloc[0:0]
        return len(df)


def _lethal_radius_reference(exp: Experiment) -> tuple[float, str] | None:
    """The lethal radius when every threat has the same one: from the case data, the generator,
    or the scenario file the manifest names (looked up from the working folder or the
    repository the results folder sits in)."""
    radii: set[float] = set()
    for summary in sorted(exp.folder.glob("cases/*/summary.json")):
        radii |= {float(t["lethal_radius"]) for t in json.loads(summary.read_text()).get("threats", [])}
    if not radii and "lethal_radius" in exp.generator():
        radii = {float(exp.generator()["lethal_radius"])}
    if not radii and exp.manifest.get("scenario_file"):
        rel = Path(exp.manifest["scenario_file"])
        for base in (Path.cwd(), exp.folder.parent.parent):
            p = base / rel
            if p.exists():
                sc = yaml.safe_load(p.read_text()) or {}
                radii = {float(t.get("lethal_radius", 0.0)) for t in sc.get("threats", [])}
                break
    if len(radii) == 1 and (r := radii.pop()) > 0:
        return r, f"lethal radius ({_length_text(r)})"
    return None


class Simulation:
    """summary.json, trajectory.csv and events.csv of one flight."""

    def __init__(self, folder: str | Path):
        self.folder = Path(folder)
        self.summary: dict = json.loads((self.folder / "summary.json").read_text(encoding="utf-8"))
        self.trajectory = pd.read_csv(self.folder / "trajectory.csv", dtype={"vehicle": str})
        events = self.folder / "events.csv"
        self.events = pd.read_csv(events, dtype={"vehicle": str, "threat": str}) if events.exists() else None
        if "threats" not in self.summary or "field" not in self.summary:
            raise ValueError(f"{self.folder / 'summary.json'} has no map (threats, field): it was written by a cti "
                             "older than the snapshot figures; run `cti simulate` again")
        self.vehicle_ids = [str(v["id"]) for v in self.summary["vehicles"]]
        self.threats = self.summary["threats"]
        self.field = self.summary["field"]

    @property
    def name(self) -> str:
        return self.summary.get("scenario") or self.folder.name

    def colour(self, vid: str) -> str:
        i = self.vehicle_ids.index(vid)
        if len(self.vehicle_ids) <= len(VEHICLE_COLOURS):
            return VEHICLE_COLOURS[i]
        return matplotlib.colormaps["tab20"](i % 20)

    def latency_text(self) -> str:
        lat = self.summary.get("latency", {})
        model = lat.get("model", "none")
        if model == "fixed":
            return f"{lat.get('latency_s', 0):g} s latency"
        if model == "measured":
            f = lat.get("factor", 1)
            return "measured latency" + (f" ×{f:g}" if f != 1 else "")
        return "no latency"

    def panels(self) -> list[dict]:
        """One panel per plan in force: [start, end) of its time, the plan, and the detections
        that end it (those that start the next replan)."""
        plans = self.summary.get("plans", [])
        events = self.summary.get("replan_events", [])
        end_time = float(self.summary.get("end_time", self.trajectory["time"].max()))
        ok = [e for e in events if e.get("status") == "ok" and e.get("plan") is not None]
        if len(ok) + 1 != len(plans):  # files without replan_events[].plan: plans follow the ok replans
            ok = [e for e in events if e.get("status") == "ok"][: len(plans) - 1]
        out = []
        for i, plan in enumerate(plans):
            start = float(plan.get("applied_time", 0.0))
            nxt = ok[i] if i < len(ok) else None
            end = float(nxt["requested_time"]) if nxt else end_time
            failed = [e for e in events if e.get("status") != "ok" and start <= float(e["requested_time"]) < end]
            out.append({"index": i, "plan": plan, "start": start, "end": end, "next": nxt, "failed": failed,
                        "requested": float(plan.get("requested_time", 0.0))})
        return out

    def detections_until(self, t: float) -> list[dict]:
        return [d for d in self.summary.get("detections", []) if float(d["time"]) <= t + 1e-9]
