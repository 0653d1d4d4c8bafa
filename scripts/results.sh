#!/usr/bin/env bash
# Regenerates docs/results.md: builds afm if needed, runs every experiment of the page on
# the bundled synthetic basin into out/results/ (about two and a half minutes on two cores), and
# writes the tables from the runs. Deterministic: rerunning gives the same page.
set -euo pipefail
cd "$(dirname "$0")/.."
afm=${AFM:-build/apps/afm/afm}
if [[ -z ${AFM:-} ]]; then
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DAFM_BUILD_BENCHMARKS=OFF >/dev/null
  cmake --build build -j "${AFM_JOBS:-$(nproc)}" --target afm
fi
command -v python3 >/dev/null || { echo "results.sh: python3 is needed (scripts/install-deps.sh installs it)" >&2; exit 1; }
python3 scripts/results.py "$afm" out/results docs/results.md
echo "wrote docs/results.md from the runs in out/results/runs"
