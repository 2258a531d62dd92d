#!/usr/bin/env bash
# Checks the installed package the way a downstream project uses it: installs build/ into a
# temporary prefix, checks that the public headers include no CGAL, Ceres, Ipopt, NLopt,
# yaml-cpp or CLI11 header, builds tests/consumer against the prefix with find_package(cti)
# and plans a shipped scenario with it; then configures tests/consumer embedding cti with
# add_subdirectory and a Debug parent (configure only: it checks the parent's build type).
set -euo pipefail
cd "$(dirname "$0")/.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
generator=()
command -v ninja >/dev/null 2>&1 && generator=(-G Ninja)

cmake --install build --prefix "$work/prefix" >/dev/null
if grep -rEn '#include [<"](CGAL|ceres|coin|IpIpopt|nlopt|yaml-cpp|CLI)' "$work/prefix/include"; then
  echo "check_install: a public header includes a heavy third-party header (above)" >&2
  exit 1
fi
cmake -S tests/consumer -B "$work/consumer" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/consumer" >/dev/null
out=$("$work/consumer/plan_scenario" experiments/scenarios/magicc_lab.yaml)
echo "$out"
grep -q '^theta\* = ' <<<"$out"
# CGAL's Debug performance notice is expected here; show the log only on failure.
if ! cmake -S tests/consumer -B "$work/embed" "${generator[@]}" -DCMAKE_BUILD_TYPE=Debug \
  -DCTI_EMBED_SOURCE="$PWD" >"$work/embed.log" 2>&1; then
  cat "$work/embed.log" >&2
  exit 1
fi
echo "check_install: passed (installed package builds and plans; embedding keeps the parent's build type)"
