#!/usr/bin/env bash
# Installs the dependencies, builds afm, and runs the main job on the bundled
# data: the synthetic Charles River basin and the Portsmouth Harbor multibeam
# survey become TINs, and their isobaths GeoPackages you can open in QGIS.
# Idempotent: rerunning rebuilds incrementally and overwrites out/demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${AFM_JOBS:-$(nproc)}

scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DAFM_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build -j "$jobs" --target afm
afm=build/apps/afm/afm
out=out/demo
mkdir -p "$out"

summary() {  # one line from an afm JSON report: vertices, triangles, masked
  local v t m
  v=$(sed -n 's/^  "vertices": \([0-9]*\).*/\1/p' "$1")
  t=$(sed -n 's/^  "triangles": \([0-9]*\).*/\1/p' "$1")
  m=$(sed -n '/"masked_triangles"/,/}/s/^ *"total": \([0-9]*\).*/\1/p' "$1" | head -n 1)
  printf '   %9s vertices %9s triangles (%s masked)\n' "$v" "$t" "$m"
}

echo "== the synthetic basin: soundings along survey lines -> TIN -> 6 m and 7 m isobaths"
"$afm" import data/synthetic/charles_basin.xyz -o "$out/basin.afmtin" --json "$out/basin.import.json"
"$afm" info "$out/basin.afmtin" > "$out/basin.info.json"
"$afm" contour "$out/basin.afmtin" --levels 6,7 -o "$out/basin_isobaths.gpkg" --json "$out/basin.contour.json"
summary "$out/basin.info.json"

echo "== Portsmouth Harbor (BAG, 0.5 m cells, elevations) -> TIN -> isobaths every metre"
"$afm" import data/portsmouth_harbor_sh2007/sh2007.bag --max-edge-m 1.5 -o "$out/portsmouth.afmtin" --json "$out/portsmouth.import.json"
"$afm" info "$out/portsmouth.afmtin" > "$out/portsmouth.info.json"
"$afm" contour "$out/portsmouth.afmtin" --interval 1 -o "$out/portsmouth_isobaths.gpkg" --json "$out/portsmouth.contour.json"
summary "$out/portsmouth.info.json"

echo
echo "Files to open (QGIS, ogrinfo, gdalinfo):"
ls -1 "$out"/*.gpkg "$out"/*.afmtin | sed 's/^/  /'
