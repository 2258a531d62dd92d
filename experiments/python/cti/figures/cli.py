"""Every figure of a results folder, and the command line (`python3 -m cti.figures`,
`scripts/figures.py`)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Sequence

from ._packages import EXIT_MISSING_PACKAGE, IMPORT_ERROR

if IMPORT_ERROR is None:  # else main() says which package is missing
    from .charts import experiment_chart, vehicle_distribution
    from .folders import Experiment, Simulation, _lethal_radius_reference, is_experiment_folder, is_simulation_folder
    from .maps import range_to_target, snapshot_sequence
    from .style import Figure, _save
    from .summary import summary_section, update_summary


def experiment_figures(exp: Experiment) -> list[Figure]:
    figs: list[Figure] = []
    lethal = _lethal_radius_reference(exp)
    for spec in exp.charts():
        f = experiment_chart(exp, spec, reference=lethal if spec.y == "min_threat_distance" else None)
        if f is not None:
            figs.append(f)
    if exp.mode == "simulate" and not exp.vehicles.empty:
        f = vehicle_distribution(exp, "tot_error_s")
        if f is not None:
            figs.append(f)
        f = vehicle_distribution(exp, "min_threat_distance", reference=lethal, log_y=False)
        if f is not None:
            figs.append(f)
    kinds = exp.case_figure_kinds()
    for case_dir in sorted(exp.folder.glob("cases/*")):
        if not is_simulation_folder(case_dir):
            continue
        sim = Simulation(case_dir)
        slug = case_dir.name
        if "map" in kinds or not kinds:
            f = snapshot_sequence(sim)
            f.stem = f"case_{slug}_snapshots"
            figs.append(f)
        if "range" in kinds or not kinds:
            f = range_to_target(sim)
            f.stem = f"case_{slug}_range"
            figs.append(f)
    return figs


def draw_folder(folder: str | Path, out: str | Path | None = None, formats: Sequence[str] = ("pdf", "png"),
                dpi: int = 200, summary: bool | None = None, prefix: str = "") -> list[Figure]:
    """Draws every figure of a results folder and writes it as each format; returns the figures
    (their `files` filled in). An experiment folder's figures go to out (default FOLDER/figures)
    and, when out is the default, summary.md links them; a simulation folder's go to out
    (default the folder itself) as PREFIXsnapshots.* and PREFIXrange.*."""
    folder = Path(folder)
    if is_experiment_folder(folder):
        exp = Experiment(folder)
        target = Path(out) if out else folder / "figures"
        figs = experiment_figures(exp)
        for f in figs:
            f.files = _save(f.figure, target / f.stem, formats, dpi)
        if summary if summary is not None else out is None:
            update_summary(folder / "summary.md", summary_section(exp, figs, target))
        return figs
    if is_simulation_folder(folder):
        sim = Simulation(folder)
        target = Path(out) if out else folder
        figs = [snapshot_sequence(sim), range_to_target(sim)]
        for f in figs:
            f.stem = prefix + f.stem
            f.files = _save(f.figure, target / f.stem, formats, dpi)
        return figs
    raise ValueError(f"{folder}: neither an experiment folder (runs.jsonl, experiment.yaml) nor a simulation "
                     "folder (summary.json, trajectory.csv)")


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="figures.py", description="Publication figures (PDF, PNG) of cti result folders: experiment folders "
        "of `cti run` and simulation folders of `cti simulate --out`.")
    parser.add_argument("folders", nargs="+", metavar="RESULTS_DIR")
    parser.add_argument("--out", help="write the figures here (default: FOLDER/figures, or the simulation folder); "
                        "summary.md is then left alone")
    parser.add_argument("--formats", default="pdf,png", help="comma-separated file formats (default: pdf,png)")
    parser.add_argument("--dpi", type=int, default=200, help="PNG resolution (default: 200)")
    parser.add_argument("--prefix", default="", help="a simulation folder's figures are PREFIXsnapshots and "
                        "PREFIXrange (e.g. case_latency-7.5_, the names cti run's case figures get)")
    args = parser.parse_args(argv)
    if IMPORT_ERROR is not None:
        print(f"figures.py: Python lacks a package the figures need ({IMPORT_ERROR}); on Debian: apt-get install "
              "python3-matplotlib python3-pandas python3-numpy python3-scipy python3-yaml", file=sys.stderr)
        return EXIT_MISSING_PACKAGE
    formats = [f.strip() for f in args.formats.split(",") if f.strip()]
    if len(args.folders) > 1 and args.out:
        parser.error("--out takes one RESULTS_DIR")
    status = 0
    total = 0
    for folder in args.folders:
        try:
            figs = draw_folder(folder, args.out, formats, args.dpi, prefix=args.prefix)
        except Exception as exc:  # one folder's failure does not stop the others
            print(f"figures.py: {folder}: {type(exc).__name__}: {exc}", file=sys.stderr)
            status = 1
            continue
        total += len(figs)
        where = Path(args.out) if args.out else (Path(folder) / "figures" if is_experiment_folder(Path(folder))
                                                  else Path(folder))
        for f in figs:
            print(f"wrote {', '.join(str(p) for p in f.files)}")
        linked = " (linked from summary.md)" if is_experiment_folder(Path(folder)) and not args.out else ""
        print(f"wrote {len(figs)} figures as {'/'.join(formats).upper()} to {where}{linked}")
    return status
