"""The packages the figures need, imported before any module of this package: a missing one is
recorded here for main() to report (exit code 3: `cti run` then says "no publication figures"
instead of failing), and matplotlib's backend is chosen before pyplot is first imported."""

from __future__ import annotations

import os
import sys

EXIT_MISSING_PACKAGE = 3

try:
    import numpy  # noqa: F401
    import pandas  # noqa: F401
    import yaml  # noqa: F401
    import scipy.stats  # noqa: F401
    import matplotlib

    # Off-screen unless the user chose a backend (or a notebook already has pyplot running).
    if "MPLBACKEND" not in os.environ and "matplotlib.pyplot" not in sys.modules:
        matplotlib.use("Agg")
    import matplotlib.pyplot  # noqa: F401
    import mpl_toolkits.axes_grid1.anchored_artists  # noqa: F401

    IMPORT_ERROR: ImportError | None = None
except ImportError as _exc:
    IMPORT_ERROR = _exc
