"""`cti run`'s publication figures in an installed wheel: the program runs this file with the
environment's interpreter (cti/_command.py sets CTI_FIGURES_SCRIPT to it); it runs cti.figures
from the installation it lies in."""
import sys
from pathlib import Path

sys.dont_write_bytecode = True
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # the folder holding the package cti
sys.path = [p for p in sys.path if Path(p or ".").resolve() != Path(__file__).resolve().parent]

import cti.figures  # noqa: E402

sys.exit(cti.figures.main())
