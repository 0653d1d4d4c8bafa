#!/usr/bin/env bash
# Builds afm's benchmarks (Release, in build-bench), runs them, and times whole afm commands
# with hyperfine on a synthetic survey of about 1 M soundings; ends with a short table.
# docs/performance.md explains the budgets and the figures.
# Idempotent: the build is incremental, and every result is rewritten in build-bench/bench-results/.
#
#   scripts/bench.sh                   everything (about 6 minutes on 2 cores, after the build)
#   AFM_BENCH_QUICK=1 scripts/bench.sh one repetition and few runs: checks the script, not figures to quote
#
# Environment: AFM_JOBS (build jobs, default 2), AFM_BENCH_BUILD (build folder, default build-bench).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
build=${AFM_BENCH_BUILD:-$root/build-bench}
jobs=${AFM_JOBS:-2}
out=$build/bench-results
quick=${AFM_BENCH_QUICK:-0}

for tool in cmake ninja hyperfine; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "bench.sh: $tool is missing; run scripts/install-deps.sh first" >&2
    exit 1
  fi
done

# One run at a time in a build folder: a second would slow the first and overwrite its results.
mkdir -p "$build"
exec 9>"$build/.bench.lock"
if ! flock -n 9; then
  echo "bench.sh: another bench.sh is running in $build; waiting for it to finish" >&2
  flock 9
fi

echo "== configure and build $build (Release)" >&2
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DAFM_BUILD_TESTS=OFF -DAFM_BUILD_BENCHMARKS=ON >/dev/null
cmake --build "$build" -j "$jobs" --target afm afm_terrain_bench afm_sweep_bench
afm=$build/apps/afm/afm
bench=$build/tests/bench/afm_terrain_bench
sweep_bench=$build/tests/bench/afm_sweep_bench
mkdir -p "$out"
export AFM_NO_PROGRESS=1

# The machine, and whether something else is running on it.
cores=$(nproc)
cpu=$(grep -m1 '^model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')
load=$(cut -d' ' -f1 /proc/loadavg)
{
  echo "date:    $(date -u '+%Y-%m-%d %H:%M UTC')"
  echo "commit:  $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)$(git -C "$root" diff --quiet HEAD 2>/dev/null || echo ' (with local changes)')"
  echo "cpu:     $cpu, $cores cores (nproc)"
  echo "load:    $load (1-minute load average before the run)"
} | tee "$out/machine.txt"
if awk -v l="$load" -v n="$cores" 'BEGIN { exit !(l > 0.5 * n) }'; then
  echo "bench.sh: warning: the load average is $load on $cores cores; other work will slow the figures" >&2
fi

if [ "$quick" = 1 ]; then
  export AFM_BENCH_REPETITIONS=1
  hf_runs=(--warmup 0 --runs 2)
else
  export AFM_BENCH_REPETITIONS=5
  hf_runs=(--warmup 1 --min-runs 5)
fi

# 1. The Google Benchmark programs: all of them with fresh memory (as a new afm process gets
#    it), then the budgeted ones again with memory reused (the computation alone).
echo "== $bench (memory: fresh)" >&2
AFM_BENCH_MEMORY=fresh "$bench" --benchmark_out="$out/terrain-fresh.json" --benchmark_out_format=json |
  tee "$out/terrain-fresh.txt"
echo "== $bench (memory: reuse)" >&2
AFM_BENCH_MEMORY=reuse "$bench" --benchmark_filter='Import/|BareCgal/|TinFile/Read1M|Isolines/' \
  --benchmark_out="$out/terrain-reuse.json" --benchmark_out_format=json | tee "$out/terrain-reuse.txt"

# 1b. afm sweep: 40 eight-hour trench_finder missions (4 in quick mode) with 1 and 2 workers.
sweep_runs=40
[ "$quick" = 1 ] && sweep_runs=4
echo "== $sweep_bench ($sweep_runs runs)" >&2
"$sweep_bench" --benchmark_filter="BM_Sweep/runs:$sweep_runs/" --benchmark_out="$out/sweep.json" \
  --benchmark_out_format=json | tee "$out/sweep.txt"

# 2. Whole commands. The survey: afm synth's basin with 2 m line and ping spacing, about 1 M soundings.
xyz=$out/survey-1m.xyz
tin=$out/survey-1m.afmtin
iso=$out/survey-1m-isobaths.gpkg
echo "== afm synth: $xyz" >&2
soundings=$("$afm" synth -o "$xyz" --seed 1 --track-spacing-m 2 --ping-spacing-m 2 |
  sed -n 's/.*"soundings": *\([0-9]*\).*/\1/p')
"$afm" import "$xyz" -o "$tin" --json "$out/survey-1m-import.json"
vertices=$(sed -n 's/^  "vertices": *\([0-9]*\).*/\1/p' "$out/survey-1m-import.json")
triangles=$(sed -n 's/^  "triangles": *\([0-9]*\).*/\1/p' "$out/survey-1m-import.json")
"$afm" contour "$tin" -o "$iso" --interval 0.5 --json "$out/survey-1m-contour.json"
levels=$(grep -c '"level":' "$out/survey-1m-contour.json" || true)

q() { printf '%q' "$1"; }
echo "== hyperfine" >&2
hyperfine "${hf_runs[@]}" --export-json "$out/hyperfine.json" --export-markdown "$out/hyperfine.md" \
  -n "afm import" "$(q "$afm") import $(q "$xyz") -o $(q "$tin")" \
  -n "afm info" "$(q "$afm") info $(q "$tin")" \
  -n "afm contour --interval 0.5" "$(q "$afm") contour $(q "$tin") -o $(q "$iso") --interval 0.5"

# 3. The table.
medians() {  # the median of each benchmark in a console output: name, wall, CPU, fresh pages
  awk '$1 ~ /_median$/ {
    name = $1; sub(/\/(iterations|min_time|repeats).*/, "", name)
    faults = "-"; if (match($0, /page_faults=[^ ]+/)) faults = substr($0, RSTART + 12, RLENGTH - 12)
    printf "  %-32s %9s %-2s %9s %-2s %10s\n", name, $2, $3, $4, $5, faults
  }' "$1"
}
{
  echo
  echo "== Summary ($(date -u '+%Y-%m-%d'), $cpu, $cores cores)"
  for mode in fresh reuse; do
    echo "Medians, memory: $mode                  wall          CPU   fresh pages"
    medians "$out/terrain-$mode.txt"
    echo
  done
  sed -n '/^Budgets/,$p' "$out/terrain-fresh.txt"
  echo
  sed -n '/^Budgets/,$p' "$out/terrain-reuse.txt"
  echo
  echo "afm sweep, $sweep_runs eight-hour trench_finder missions (budget: 1000 on 2 cores in 180 s):"
  grep '^BM_Sweep' "$out/sweep.txt" | sed 's/^/  /'
  echo
  echo "Whole commands (hyperfine; survey of $soundings soundings, TIN of $vertices vertices and $triangles triangles, $levels isobath levels):"
  awk '
    /"command":/ { sub(/.*"command": *"/, ""); sub(/",? *$/, ""); cmd = $0 }
    /"median":/  { gsub(/[^0-9.e+-]/, "", $2); med = $2 }
    /"user":/    { gsub(/[^0-9.e+-]/, "", $2); usr = $2 }
    /"system":/  { gsub(/[^0-9.e+-]/, "", $2); sys = $2
                   printf "  %-28s median %7.3f s   (mean user %.3f s, system %.3f s)\n", cmd, med, usr, sys }
  ' "$out/hyperfine.json"
  echo
  echo "Results in $out"
} | tee "$out/summary.txt"
