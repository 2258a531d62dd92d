#!/usr/bin/env bash
# The sanitizer build: everything with AddressSanitizer and UndefinedBehaviorSanitizer
# (-DCTI_SANITIZE=ON) in ./build-sanitize, at -O1 (CGAL is far too slow unoptimised), without
# benchmarks or the Python module; then its unit and integration tests and the fuzz smoke
# (a few hundred generated scenarios, tests/fuzz). Extra arguments go to the configure step.
# Tests labelled slow other than fuzz_smoke are left to the Release build (scripts/test.sh).
# Without MPI: LeakSanitizer reports what Open MPI allocates in MPI_Init and keeps, and the
# build without MPI is the one that checks `cti run` refuses an MPI launch it cannot join; the
# Release build runs the MPI tests (tests/cluster).
set -euo pipefail
cd "$(dirname "$0")/.."
generator=()
command -v ninja >/dev/null 2>&1 && generator=(-G Ninja)
if [ ! -f build-sanitize/CMakeCache.txt ]; then
  cmake -S . -B build-sanitize "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" \
    -DCTI_SANITIZE=ON -DCTI_BUILD_BENCHMARKS=OFF -DCTI_BUILD_PYTHON=OFF -DCTI_WITH_MPI=OFF "$@"
fi
cmake --build build-sanitize -j"$(nproc)"
# Reports stop the test (UBSan's -fno-sanitize-recover does so already) and name the line.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0:print_summary=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
ctest --test-dir build-sanitize --output-on-failure -j"$(nproc)" -LE slow
ctest --test-dir build-sanitize --output-on-failure -R '^fuzz_smoke$'
