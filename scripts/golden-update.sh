#!/usr/bin/env bash
# Regenerates tests/golden/hashes.txt, the golden hashes of every example mission's run
# directory and of the product commands (tests/golden/GoldenTest.cpp), from the afm built
# in build/ (a Release build; the directory can be changed with AFM_BUILD_DIR). Run it when
# a change to afm's outputs is intended, look at what changed, and commit the table with
# the change. The table holds the library versions it was made with: make it on Debian 12.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${AFM_BUILD_DIR:-build}
[ -f "$build/CMakeCache.txt" ] || cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DAFM_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$build" -j "${AFM_JOBS:-$(nproc)}" --target afm afm_golden_tests
(cd "$build" && AFM_GOLDEN_UPDATE=1 ctest -R '^afm_golden_tests$' --output-on-failure)
git --no-pager diff --stat -- tests/golden/hashes.txt
