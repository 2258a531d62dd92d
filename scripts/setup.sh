#!/usr/bin/env bash
# Installs the Debian 12 packages cti builds with. Idempotent: installs only what is missing.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git ccache
  libeigen3-dev coinor-libipopt-dev libnlopt-dev libnlopt-cxx-dev libcgal-dev
  libboost-graph-dev libceres-dev libgtest-dev libgmock-dev libyaml-cpp-dev libyaml-dev libcli11-dev
  libfmt-dev nlohmann-json3-dev libbenchmark-dev libtbb-dev
  # The Python module and its tests, and the publication figures (scripts/figures.py).
  python3 python3-dev pybind11-dev python3-numpy python3-pandas python3-pytest python3-matplotlib
  python3-scipy python3-yaml python3-tqdm
  # `pip install .` into a virtual environment and `python3 -m build --wheel` (scripts/check_wheel.sh).
  python3-venv python3-pip python3-build
  # The documentation (scripts/build_docs.sh) and the notebooks' tests (tests/python/test_notebooks.py).
  python3-sphinx python3-myst-parser python3-nbclient python3-nbformat python3-ipykernel
  # The replay page's browser test (tests/browser) and scripts/replay_frame_rate.py.
  chromium chromium-driver
  # `cti run` across the ranks of mpirun or srun (experiments/cluster; optional: CTI_WITH_MPI).
  libopenmpi-dev openmpi-bin
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
