"""Runs tests/python/test_figures.py with pytest (ctest's python_figures test), or exits 77 (ctest: skipped)
naming what is missing when this interpreter lacks a package the figures need."""
import importlib
import os
import sys

missing = []
for name in ("pytest", "numpy", "pandas", "matplotlib", "scipy", "yaml"):
    try:
        importlib.import_module(name)
    except ImportError:
        missing.append(name)
if missing:
    print(f"skipped: {sys.executable} lacks {', '.join(missing)} (scripts/setup.sh installs Debian's python3 packages)")
    sys.exit(77)

import pytest  # noqa: E402

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
here = os.path.dirname(os.path.abspath(__file__))
# Only the figures: the module's tests (the other files) are ctests of their own.
sys.exit(pytest.main(["-q", "-p", "no:cacheprovider", os.path.join(here, "test_figures.py")] + sys.argv[1:]))
