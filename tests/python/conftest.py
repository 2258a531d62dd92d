"""Shared fixtures of the Python tests: where the sources and the cti program are, and the
command line run as a reference.

ctest sets CTI_SOURCE_DIR, CTI_BINARY (build/experiments/cti) and PYTHONPATH
(build/experiments/python); run by hand from the repository root,
    PYTHONPATH=build/experiments/python /usr/bin/python3 -m pytest tests/python
finds them from this file's place.
"""
from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import pytest

SOURCE_DIR = Path(os.environ.get("CTI_SOURCE_DIR", Path(__file__).resolve().parents[2]))
CTI_BINARY = Path(os.environ.get("CTI_BINARY", SOURCE_DIR / "build" / "experiments" / "cti"))
SCENARIOS = SOURCE_DIR / "experiments" / "scenarios"

# Every shipped scenario, the slow one marked.
SHIPPED_SCENARIOS = [
    pytest.param(p, id=str(p.relative_to(SCENARIOS)), marks=[pytest.mark.slow] if p.name == "large_random.yaml" else [])
    for p in sorted(SCENARIOS.rglob("*.yaml"))
]


def child_pythonpath() -> str:
    """PYTHONPATH for a child interpreter that must import the cti under test (the one this
    process imported) before anything else on the path."""
    import cti

    package_parent = str(Path(cti.__file__).resolve().parents[1])
    return os.pathsep.join([package_parent, *filter(None, [os.environ.get("PYTHONPATH")])])


def pytest_configure(config):
    config.addinivalue_line("markers", "slow: over about 2 s (ctest runs them under the label slow)")


class Cli:
    """The cti program, the reference the module is compared with."""

    def run(self, *args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
        return subprocess.run([str(CTI_BINARY), *map(str, args)], capture_output=True, text=True, cwd=cwd)

    def plan_json(self, scenario: Path, *args: str) -> dict:
        """`cti plan SCENARIO --json -`; fails the test unless it exits 0."""
        r = self.run("plan", scenario, "--json", "-", *args)
        assert r.returncode == 0, r.stderr
        return json.loads(r.stdout)

    def error(self, *args: str) -> tuple[int, str]:
        """Exit code and the message after "error: " or "planning failed: "."""
        r = self.run(*args)
        lines = r.stderr.strip().splitlines()
        assert lines, f"no message on stderr (exit {r.returncode})"
        message = lines[-1]
        for prefix in ("error: ", "planning failed: "):
            if message.startswith(prefix):
                return r.returncode, message[len(prefix):]
        return r.returncode, message


@pytest.fixture(scope="session")
def cli() -> Cli:
    assert CTI_BINARY.exists(), f"{CTI_BINARY} is not built"
    return Cli()


@pytest.fixture(scope="session")
def magicc_lab_path() -> Path:
    return SCENARIOS / "magicc_lab.yaml"


@pytest.fixture(scope="session")
def magicc_lab(magicc_lab_path):
    import cti

    return cti.load_scenario(magicc_lab_path)


@pytest.fixture(scope="session")
def magicc_lab_plan(magicc_lab):
    import cti

    return cti.plan(magicc_lab)
