"""The worked example of docs/notebooks.md (experiments/notebooks/example.py) runs and writes its figure."""
from __future__ import annotations

import os
import struct
import subprocess
import sys

import cti
from conftest import SOURCE_DIR

EXAMPLE = SOURCE_DIR / "experiments" / "notebooks" / "example.py"


def test_example_writes_its_figure(tmp_path):
    assert len(EXAMPLE.read_text().splitlines()) < 30
    out = tmp_path / "example.png"
    # From another folder, with the cti these tests import: the example finds its scenario itself.
    package_dir = os.path.dirname(os.path.dirname(os.path.abspath(cti.__file__)))
    env = dict(os.environ, PYTHONPATH=package_dir, MPLCONFIGDIR=str(tmp_path / "mpl"))
    r = subprocess.run([sys.executable, str(EXAMPLE), str(out)], capture_output=True, text=True, cwd=tmp_path, env=env)
    assert r.returncode == 0, r.stderr
    head = out.read_bytes()[:24]
    assert head[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = struct.unpack(">II", head[16:24])
    assert width > 1000 and height > 300
    # The sweep's table: two speeds x two latencies.
    lines = r.stdout.strip().splitlines()
    assert lines[0].split() == ["speed", "latency", "spread_s", "hits"] and len(lines) == 5
