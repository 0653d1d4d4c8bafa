#!/usr/bin/env bash
# Installs the dependencies, lints the sources (scripts/lint.sh, clang-tidy included), builds
# afm with warnings as errors, runs every test twice (in a
# Release build and in an AddressSanitizer + UBSan build) and fuzzes the readers of outside
# input for a short while. Idempotent: the build directories are reused and rebuilt
# incrementally. Each stage's start is logged with the time, and their durations at the end
# (docs/performance.md, "CI time").
#
#   scripts/test.sh                          everything
#   AFM_TEST_SANITIZERS=0 scripts/test.sh    the Release build only (no sanitizer suite, no fuzzing)
#   AFM_TEST_FUZZ=0 scripts/test.sh          without the fuzz pass
#   AFM_TEST_FUZZ_SECONDS=N                  seconds per fuzz target (default 15)
#   AFM_TEST_TIDY=0 scripts/test.sh          lint without clang-tidy (formatting and flags only)
#
# The sanitizer build (build-asan/) is clang's, configured with -DAFM_FUZZ=ON: every library,
# the afm binary and the test programs are compiled with
# -fsanitize=fuzzer-no-link,address,undefined, so the same build runs the sanitizer suite and
# holds the libFuzzer targets of tests/fuzz (docs/reliability.md, "In CI").
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
jobs=${AFM_JOBS:-$(nproc)}

# stage NAME: logs NAME's start; the previous stage's duration goes to the summary at the end.
stages=()
stage_name=""
stage_start=$SECONDS
stage() {
  local now=$SECONDS
  if [ -n "$stage_name" ]; then stages+=("$(printf '%5d s  %s' $((now - stage_start)) "$stage_name")"); fi
  stage_name=$1
  stage_start=$now
  if [ -n "$stage_name" ]; then echo "== $(date -u '+%H:%M:%S') $stage_name" >&2; fi
}
summary() {
  stage ""
  echo "test.sh: stage times (${SECONDS} s in all):" >&2
  printf '  %s\n' "${stages[@]}" >&2
}
trap summary EXIT   # also when a stage fails: the times up to it

stage "install-deps"
scripts/install-deps.sh

# The committed .clang-format and .clang-tidy hold for every source: scripts/lint.sh, whole
# (formatting, the flag check, and clang-tidy with every committed check, the static
# analyser included, over the library's and the command's sources in batches: about 6
# minutes on 2 cores). AFM_TEST_TIDY=0 checks the formatting and the flags only.
stage "lint"
if [ "${AFM_TEST_TIDY:-1}" != 0 ]; then
  AFM_JOBS="$jobs" scripts/lint.sh
else
  AFM_TIDY=0 scripts/lint.sh
fi

run_suite() {
  local dir=$1
  shift
  stage "configure $dir ($*)"
  # The test programs at -O0 (AFM_TEST_COMPILE_OPTIONS; the libraries and the afm binary they
  # check keep the build type's options): half their compile time, none of their run time.
  cmake -S "$root" -B "$dir" -G Ninja -DAFM_WARNINGS_AS_ERRORS=ON -DAFM_BUILD_BENCHMARKS=OFF \
    -DAFM_TEST_COMPILE_OPTIONS=-O0 "$@" >/dev/null
  stage "build $dir"
  cmake --build "$dir" -j "$jobs"
  stage "test $dir"
  (cd "$dir" && ctest --output-on-failure -j "$jobs")
}

# The Release build with MPI (afm sweep under mpirun: afm_cli_sweep_mpi_tests); the sanitizer
# build without it (Open MPI's own allocations would be reported as leaks).
run_suite build-ci -DCMAKE_BUILD_TYPE=Release -DAFM_WITH_MPI=ON

# afm reads and writes numbers the same whatever the user's locale: run the
# command-line tests again under a decimal-comma locale.
if locale -a 2>/dev/null | grep -qi '^de_DE\.utf-\?8$'; then
  stage "test build-ci under LC_ALL=de_DE.UTF-8"
  (cd build-ci && LC_ALL=de_DE.UTF-8 ctest --output-on-failure -j "$jobs" -R 'cli|import|mission')
fi

if [ "${AFM_TEST_SANITIZERS:-1}" != 0 ]; then
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  # clang 14 with -DAFM_FUZZ=ON (which implies the sanitizers): one build for the sanitizer
  # suite and the fuzz targets, in place of a GCC sanitizer build and a separate clang fuzz
  # build (clang is about as fast as GCC here, translation unit for translation unit).
  # -O1 -g1: half the compile time of -O2 -g under the sanitizers, with the line tables
  # their reports need.
  run_suite build-asan -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" -DAFM_SANITIZERS=ON -DAFM_FUZZ=ON

  # The short fuzz pass on the same build: each target of tests/fuzz for
  # AFM_TEST_FUZZ_SECONDS, two at a time on 2 cores (scripts/fuzz.sh; docs/reliability.md).
  if [ "${AFM_TEST_FUZZ:-1}" != 0 ]; then
    seconds=${AFM_TEST_FUZZ_SECONDS:-15}
    stage "fuzz, ${seconds} s per target"
    AFM_FUZZ_BUILD="$root/build-asan" AFM_JOBS="$jobs" scripts/fuzz.sh "$seconds"
  fi
fi
echo "test.sh: all tests passed" >&2
