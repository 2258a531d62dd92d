"""`python3 -m cti.figures RESULTS_DIR ...`: the command line of scripts/figures.py."""

import sys

from .cli import main

sys.exit(main())
