# Sphinx configuration of cti's documentation: `bash scripts/build_docs.sh` (warnings are
# errors) writes build/docs/index.html. Markdown pages through MyST (Debian: python3-myst-parser);
# the Python API from the package's docstrings (autodoc), which needs the built module: the
# build tree's package is put first on sys.path.
import os
import sys
from pathlib import Path

root = Path(__file__).resolve().parents[1]
package = Path(os.environ.get("CTI_PYTHON_PACKAGE_DIR", root / "build" / "experiments" / "python"))
sys.path.insert(0, str(package))

project = "cti"
author = "The cti authors"
copyright = "2026, the cti authors"
version = release = next(line.split("VERSION")[1].split()[0] for line in (root / "CMakeLists.txt").read_text().splitlines()
                         if line.startswith("project(cti VERSION"))

extensions = ["myst_parser", "sphinx.ext.autodoc", "sphinx.ext.napoleon"]
myst_enable_extensions = ["dollarmath"]
myst_heading_anchors = 3
source_suffix = {".md": "markdown"}
exclude_patterns = ["_build"]
html_theme = "alabaster"
html_theme_options = {"description": "cooperative target intercept", "fixed_sidebar": True}
autodoc_member_order = "bysource"
autodoc_typehints = "signature"
nitpicky = False
