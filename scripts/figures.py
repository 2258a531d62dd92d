#!/usr/bin/env python3
"""Publication figures (PDF, PNG) of cti result folders: `python3 scripts/figures.py RESULTS_DIR`.

RESULTS_DIR is an experiment folder of `cti run` or a simulation folder of `cti simulate --out`;
see experiments/python/cti/figures.py (`--help`). This wrapper loads that module from its file,
so it needs neither the `cti` package's compiled part nor an installed package: it looks
beside itself for ../experiments/python/cti/figures.py (the source tree) and
python/cti/figures.py (an installation's share/cti).
"""
import importlib.util
import sys
from pathlib import Path

sys.dont_write_bytecode = True  # no __pycache__ beside the module
here = Path(__file__).resolve().parent
for candidate in (here.parent / "experiments" / "python" / "cti" / "figures.py", here / "python" / "cti" / "figures.py"):
    if candidate.is_file():
        spec = importlib.util.spec_from_file_location("cti_figures", candidate)
        module = importlib.util.module_from_spec(spec)
        sys.modules["cti_figures"] = module
        spec.loader.exec_module(module)
        sys.exit(module.main())
print(f"figures.py: the figures module is not beside {here}", file=sys.stderr)
sys.exit(1)
