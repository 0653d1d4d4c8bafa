#!/usr/bin/env bash
# Builds afm's libFuzzer targets (tests/fuzz) in build-fuzz/ with clang and runs each for
# SECONDS (default 30), AFM_JOBS of them at a time (default: the number of cores), each on one
# core. Fails on a finding; the input that found it is left in build-fuzz/findings/<target>/.
# docs/reliability.md.
#
#   scripts/fuzz.sh [SECONDS [TARGET ...]]
#
# With TARGETs, only those run (e.g. scripts/fuzz.sh 30 fuzz_sweep fuzz_rundir).
#   AFM_FUZZ_BUILD=DIR   use DIR, a build configured with -DAFM_FUZZ=ON (scripts/test.sh's
#                        build-asan/, which holds the targets and the test suite), instead of
#                        configuring build-fuzz/; the targets are built there when missing
#   AFM_JOBS=N           targets fuzzed at once (default: the number of cores)
#   AFM_FUZZ_TIMEOUT=S   an input running longer than S seconds of wall time is a finding
#                        (default 10; raise it on a machine loaded by other work, where a
#                        starved target can exceed it on an ordinary input)
#
# scripts/test.sh runs it (20 s per target) on its sanitizer build; standalone, it installs
# clang and libFuzzer when they are missing.
set -euo pipefail

seconds="${1:-30}"
shift || true
only=("$@")
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${AFM_FUZZ_BUILD:-$root/build-fuzz}"
jobs="${AFM_JOBS:-$(nproc)}"
corpus="$root/tests/fuzz/corpus"
dicts="$root/tests/fuzz"

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
need=()
command -v clang++-14 >/dev/null || need+=(clang-14)
dpkg-query -W -f='${Status}' libclang-rt-14-dev 2>/dev/null | grep -q "install ok installed" || need+=(libclang-rt-14-dev)
if [ "${#need[@]}" -gt 0 ]; then
  echo "fuzz: installing ${need[*]}" >&2
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
fi
bash "$root/scripts/install-deps.sh"

if [ -z "${AFM_FUZZ_BUILD:-}" ]; then
  launcher=()
  if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 \
    -DAFM_FUZZ=ON -DAFM_BUILD_TESTS=OFF -DAFM_BUILD_BENCHMARKS=OFF "${launcher[@]}" >/dev/null
fi
cmake --build "$build" -j"$jobs" --target afm_fuzz

# target  max_len  dictionary
targets=(
  "fuzz_text 4096 text.dict"
  "fuzz_mission 4096 mission.dict"
  "fuzz_override 512 mission.dict"
  "fuzz_afmtin 16384 -"
  "fuzz_units 64 units.dict"
  "fuzz_sweep 4096 sweep.dict"
  "fuzz_fixes 4096 csv.dict"
  "fuzz_rundir 16384 csv.dict"
  "fuzz_vehicle_log 8192 vehicle_log.dict"
  "fuzz_vector 8192 vector.dict"
)

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$root/tests/lsan-suppressions.txt}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

# One target: its output in $build/<target>.log, exit status that of libFuzzer.
fuzz_one() {
  local name=$1 maxlen=$2 dict=$3
  local work="$build/corpus/$name"   # the grown corpus, kept between runs, never committed
  local findings="$build/findings/$name"
  mkdir -p "$work" "$findings"
  local args=(-max_len="$maxlen" -max_total_time="$seconds" -timeout="${AFM_FUZZ_TIMEOUT:-10}" -rss_limit_mb=2048
              -print_final_stats=1 -artifact_prefix="$findings/")
  if [ "$dict" != "-" ]; then args+=(-dict="$dicts/$dict"); fi
  (cd "$build" && "$build/tests/fuzz/$name" "${args[@]}" "$work" "$corpus/$name" >"$build/$name.log" 2>&1)
}

# After a target ends: its last status line, e.g. "#123456 DONE cov: 812 ft: 2345 corp:
# 210/30Kb exec/s: 4115 ...", or, on a finding, the end of its log.
report() {
  local name=$1 rc=$2 log="$build/$1.log"
  if [ "$rc" -ne 0 ]; then
    echo "fuzz: $name found a problem; see $log and $build/findings/$name/" >&2
    tail -n 40 "$log" >&2
    return 1
  fi
  grep -E '^#[0-9]+[[:space:]]+DONE' "$log" | tail -n 1 | sed "s/^/fuzz: $name /" >&2 || true
}

# Up to $jobs targets at a time (libFuzzer runs one input at a time: one core each). After a
# finding no new target starts; those running finish.
status=0
declare -A running=()   # pid -> target
wait_one() {
  local pid rc=0
  wait -n -p pid "${!running[@]}" || rc=$?
  report "${running[$pid]}" "$rc" || status=1
  unset "running[$pid]"
}
for entry in "${targets[@]}"; do
  read -r name maxlen dict <<<"$entry"
  if [ "${#only[@]}" -gt 0 ] && [[ " ${only[*]} " != *" $name "* ]]; then continue; fi
  while [ "${#running[@]}" -ge "$jobs" ]; do wait_one; done
  [ "$status" -eq 0 ] || break
  echo "fuzz: $name for ${seconds}s (max_len $maxlen)" >&2
  fuzz_one "$name" "$maxlen" "$dict" &
  running[$!]=$name
done
while [ "${#running[@]}" -gt 0 ]; do wait_one; done
exit $status
