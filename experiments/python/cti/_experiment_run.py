"""The result of cti.run_experiment: the output folder `cti run` writes, read back."""
from __future__ import annotations

import json
import os
from dataclasses import dataclass, field


@dataclass
class ExperimentRun:
    """An experiment's output folder (see `cti run`): runs.jsonl, results.csv, manifest.json,
    summary.md and figures/.

    log is what `cti run` prints on its standard output, progress its per-case lines.
    """

    out_dir: str
    log: str
    progress: str
    manifest: dict = field(repr=False)

    @property
    def summary_path(self) -> str:
        return os.path.join(self.out_dir, "summary.md")

    @property
    def results_path(self) -> str:
        return os.path.join(self.out_dir, "results.csv")

    @property
    def cases(self) -> int:
        return self.manifest["cases"]

    @property
    def failed(self) -> int:
        return self.manifest["failed"]

    @property
    def not_run(self) -> int:
        return self.manifest["not_run"]

    @property
    def complete(self) -> bool:
        return self.manifest["complete"]

    @property
    def records(self) -> list[dict]:
        """One dict per recorded case (the lines of runs.jsonl), in the order they finished."""
        with open(os.path.join(self.out_dir, "runs.jsonl"), encoding="utf-8") as f:
            return [json.loads(line) for line in f if line.strip()]

    def to_dataframe(self):
        """results.csv as a pandas DataFrame: one row per case. Needs pandas."""
        import pandas

        return pandas.read_csv(self.results_path)

    @classmethod
    def read(cls, out_dir: str, log: str = "", progress: str = "") -> "ExperimentRun":
        with open(os.path.join(out_dir, "manifest.json"), encoding="utf-8") as f:
            manifest = json.load(f)
        return cls(out_dir=out_dir, log=log, progress=progress, manifest=manifest)
