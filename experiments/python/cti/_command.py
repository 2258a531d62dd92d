"""The `cti` command of an installed wheel: runs the cti program inside the package.

The program draws its publication figures with this interpreter (and this package's
cti.figures, which it finds beside itself), so `cti run` in a virtual environment uses the
environment's matplotlib."""
from __future__ import annotations

import os
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
PROGRAM = HERE / "bin" / "cti"


def main() -> None:
    if not PROGRAM.is_file():
        sys.exit(f"cti: the cti program is not in this installation ({PROGRAM}); "
                 "it comes with `pip install .` of the cti repository")
    env = dict(os.environ)
    env.setdefault("CTI_PYTHON", sys.executable)
    os.execve(str(PROGRAM), [str(PROGRAM), *sys.argv[1:]], env)


if __name__ == "__main__":
    main()
