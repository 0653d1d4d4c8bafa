#!/usr/bin/env bash
# Runs a short afm simulation, an import of a small XYZ, and an export-log/import-log round
# of that run under valgrind's memcheck (--error-exitcode=1 --leak-check=full), on a Release
# build with debug information in build-valgrind/. Exits 1 when valgrind reports an error (an
# invalid read or write, a use of an uninitialised value, a definite or possible leak) or a
# command fails; the logs are in build-valgrind/valgrind/. docs/reliability.md.
#
#   scripts/valgrind.sh
#
# Environment: AFM_BIN (an afm binary to check instead of building one), AFM_JOBS (build jobs,
# default 2). Not part of scripts/test.sh; needs valgrind (apt-get install valgrind).
set -euo pipefail

root="$(cd "$(dirname "$0")/.." && pwd)"
build="$root/build-valgrind"
jobs="${AFM_JOBS:-2}"

if ! command -v valgrind >/dev/null; then
  echo "valgrind.sh: valgrind is missing; apt-get install -y valgrind" >&2
  exit 1
fi

afm="${AFM_BIN:-}"
if [ -z "$afm" ]; then
  launcher=()
  if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS=-g \
    -DAFM_BUILD_TESTS=OFF -DAFM_BUILD_BENCHMARKS=OFF "${launcher[@]}" >/dev/null
  cmake --build "$build" -j"$jobs" --target afm
  afm="$build/apps/afm/afm"
fi

logs="$build/valgrind"
rm -rf "$logs"
mkdir -p "$logs"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# The basin for the simulation is imported without valgrind: the import under valgrind is
# the small one below.
"$afm" import "$root/data/synthetic/charles_basin.xyz" -o "$work/basin.afmtin" >/dev/null
# A small XYZ: the basin's header (CRS, origin) and its first 2 000 soundings.
head -n 2005 "$root/data/synthetic/charles_basin.xyz" >"$work/small.xyz"

status=0
check() {
  local name="$1"
  shift
  local start=$SECONDS
  if valgrind --error-exitcode=1 --leak-check=full --track-origins=yes --log-file="$logs/$name.log" \
    "$afm" "$@" >"$logs/$name.out" 2>&1; then
    echo "valgrind.sh: $name clean ($((SECONDS - start)) s)" >&2
  else
    echo "valgrind.sh: $name failed; see $logs/$name.log and $logs/$name.out" >&2
    grep -E '^==[0-9]+== (ERROR SUMMARY|[A-Z].*(Invalid|uninitialised|definitely|possibly))' "$logs/$name.log" >&2 || true
    status=1
  fi
}

check import import "$work/small.xyz" -o "$work/small.afmtin"
check simulate simulate "$root/examples/thesis_appendix_a.msn" --terrain "$work/basin.afmtin" -o "$work/run" \
  --set mission_timer.time=300 --set setpoint.time=300
if [ -d "$work/run" ]; then
  check export-log export-log "$work/run" -o "$work/log.csv"
  check import-log import-log "$work/log.csv" --level 7 -o "$work/imported"
fi
exit $status
