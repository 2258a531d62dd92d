#!/usr/bin/env python3
"""Publication figures (PDF, PNG) of cti result folders: `python3 scripts/figures.py RESULTS_DIR`.

RESULTS_DIR is an experiment folder of `cti run` or a simulation folder of `cti simulate --out`;
see the package experiments/python/cti/figures (`--help`). This wrapper runs that package's
main() from the copy beside it, so it needs neither the `cti` package's compiled part nor an
installed package: ../experiments/python (the source tree) or python (an installation's
share/cti) goes first on sys.path.
"""
import sys
from pathlib import Path

sys.dont_write_bytecode = True  # no __pycache__ beside the package
here = Path(__file__).resolve().parent
for candidate in (here.parent / "experiments" / "python", here / "python"):
    if (candidate / "cti" / "figures" / "__init__.py").is_file():
        sys.path.insert(0, str(candidate))
        import cti.figures

        sys.exit(cti.figures.main())
print(f"figures.py: the figures package (cti/figures) is not beside {here}", file=sys.stderr)
sys.exit(1)
