#!/usr/bin/env bash
# Installs the dependencies, builds afm with warnings as errors, and runs every
# test twice: in a Release build and in an AddressSanitizer + UBSan build.
# Idempotent: the build directories are reused and rebuilt incrementally.
#
#   scripts/test.sh            both builds
#   AFM_TEST_SANITIZERS=0 scripts/test.sh   the Release build only
#   AFM_TEST_FUZZ=1 scripts/test.sh   also a short fuzz pass, 20 s per target (scripts/fuzz.sh;
#                                     off by default: docs/reliability.md, "In CI")
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
jobs=${AFM_JOBS:-$(nproc)}

scripts/install-deps.sh

# The committed .clang-format holds for every source (seconds; clang-tidy, minutes of CPU
# on 2 cores, is scripts/lint.sh's other half and runs outside CI).
echo "== format check" >&2
AFM_TIDY=0 scripts/lint.sh

run_suite() {
  local dir=$1
  shift
  echo "== configure $dir ($*)" >&2
  cmake -S "$root" -B "$dir" -G Ninja -DAFM_WARNINGS_AS_ERRORS=ON -DAFM_BUILD_BENCHMARKS=OFF "$@" >/dev/null
  echo "== build $dir" >&2
  cmake --build "$dir" -j "$jobs"
  echo "== test $dir" >&2
  (cd "$dir" && ctest --output-on-failure -j "$jobs")
}

# The Release build with MPI (afm sweep under mpirun: afm_cli_sweep_mpi_tests); the sanitizer
# build without it (Open MPI's own allocations would be reported as leaks).
run_suite build-ci -DCMAKE_BUILD_TYPE=Release -DAFM_WITH_MPI=ON

# afm reads and writes numbers the same whatever the user's locale: run the
# command-line tests again under a decimal-comma locale.
if locale -a 2>/dev/null | grep -qi '^de_DE\.utf-\?8$'; then
  echo "== test build-ci under LC_ALL=de_DE.UTF-8" >&2
  (cd build-ci && LC_ALL=de_DE.UTF-8 ctest --output-on-failure -j "$jobs" -R 'cli|import|mission')
fi

if [ "${AFM_TEST_SANITIZERS:-1}" != 0 ]; then
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  # -O1 -g1: half the compile time of -O2 -g under the sanitizers (NavCorrection.cpp: 44 s of
  # CPU against 103 s), with the line tables their reports need.
  run_suite build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" \
    -DAFM_SANITIZERS=ON
fi
if [ "${AFM_TEST_FUZZ:-0}" != 0 ]; then
  echo "== fuzz, 20 s per target" >&2
  AFM_JOBS="$jobs" scripts/fuzz.sh 20
fi
echo "test.sh: all tests passed" >&2
