#!/usr/bin/env bash
# Installs the dependencies, builds afm, and runs the main job on the bundled data:
# the synthetic Charles River basin becomes a TIN; trench_finder (the appendix A
# mission), a lawnmower planned as a surveyor would (lanes spaced to comb the zone in
# the same time) and the thesis' 8 h lawnmower of 10 m lanes fly over it; the 7 m
# isobath each mapped is judged against the truth inside the zone; the maps become GeoTIFFs
# and its figures a PNG. The Portsmouth Harbor survey is imported and contoured too.
# Ends with a short table and the files to open in QGIS or an image viewer.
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

echo "== trench_finder (appendix A), a surveyor's lawnmower and the thesis' 8 h lawnmower over the basin"
rm -rf "$out/runs" && mkdir -p "$out/runs"
"$afm" simulate examples/thesis_appendix_a.msn --terrain "$out/basin.afmtin" -o "$out/runs/trench_finder" > "$out/trench_finder.summary.json"
"$afm" simulate examples/lawnmower_baseline.msn --terrain "$out/basin.afmtin" -o "$out/runs/lawnmower" \
  --set mission_timer.time=28800 --set setpoint.time=28800 > "$out/lawnmower.summary.json"
"$afm" metrics "$out/runs/trench_finder" --truth "$out/basin.afmtin" --baseline "$out/runs/lawnmower" --json "$out/metrics.json"
# The lawnmower a surveyor would plan: the same zone and mission time as trench_finder's,
# its lanes spaced to comb the whole zone in that time (as the terrain suite plans it), and
# its soundings contoured through their TIN.
python3 - "$out/lawnmower_surveyor.msn" <<'PY'
import sys
sys.path.insert(0, "scripts")
import suite
spacing = suite.surveyor_spacing(suite.mission_values("examples/thesis_appendix_a.msn"))
with open(sys.argv[1], "w") as f:
    f.write(suite.lawnmower_mission("examples/thesis_appendix_a.msn", spacing))
PY
"$afm" simulate "$out/lawnmower_surveyor.msn" --terrain "$out/basin.afmtin" -o "$out/runs/lawnmower_surveyor" \
  > "$out/lawnmower_surveyor.summary.json"
"$afm" metrics "$out/runs/lawnmower_surveyor" --truth "$out/basin.afmtin" --contour-from tin \
  --json "$out/metrics_surveyor.json"

echo "== the 7 m isobath as the vehicle mapped it, against the truth (IHO S-44 order 1a)"
"$afm" contour "$out/runs/trench_finder" --level 7 --method both -o "$out/mapped_7m.gpkg" --json "$out/mapped_7m.json"
"$afm" contour-compare "$out/mapped_7m.gpkg" --truth "$out/basin.afmtin" --level 7 --json "$out/compare_7m.json"
"$afm" export-vector "$out/runs/trench_finder" -o "$out/trench_finder_run.gpkg" > /dev/null

echo "== maps and figures"
"$afm" export-geotiff "$out/runs/trench_finder" --layer feature -o "$out/feature.tif" > /dev/null
"$afm" export-geotiff "$out/runs/trench_finder" --layer depth -o "$out/mapped_depth.tif" > /dev/null
"$afm" export-geotiff "$out/basin.afmtin" --cell-size-m 2 -o "$out/truth_depth.tif" > /dev/null
"$afm" plot "$out/runs/trench_finder" --truth "$out/basin.afmtin" -o "$out/trench_finder.png" > /dev/null
"$afm" plot "$out/runs/lawnmower" --truth "$out/basin.afmtin" -o "$out/lawnmower.png" > /dev/null

python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
m = json.load(open(out + "/metrics.json"))
sv = json.load(open(out + "/metrics_surveyor.json"))["metrics"]
c = json.load(open(out + "/compare_7m.json"))
tf, lm = m["metrics"], m["baseline"]
lanes = [l for l in open(out + "/lawnmower_surveyor.msn") if l.startswith("b_arg: lane_spacing")]
spacing = float(lanes[0].split()[2])
runs = [tf, sv, lm]
row = lambda label, cells: print(("  %-24s" % label + "".join("%-24s" % x for x in cells)).rstrip())
print()
row("", ["trench_finder", "lawnmower, %.0f m lanes" % spacing, "lawnmower, 10 m lanes"])
row("", ["(appendix A)", "(a surveyor's plan)", "(the thesis', 8 h)"])
row("true 7 m cells", ["%d" % r["true_cells"] for r in runs])
row("found (recall)", ["%d (%.0f %%)" % (r["found"], 100 * r["recall"]) for r in runs])
row("path", ["%.1f km" % (r["path_length_m"] / 1000) for r in runs])
row("7 m isobath in the zone", ["%.0f %% complete" % (100 * r["contour"]["completeness"]) for r in runs])
print("  (the isobath from each run's crossings of the level; the surveyor's from its soundings'")
print("  TIN, as a hydrographer contours a survey; completeness at the S-44 order 1a tolerance)")
r = tf["reached"]["0.95"]
print("  trench_finder found 95 %% of the cells after %s" % ("%.1f h, %.1f km" % (r["t_s"] / 3600, r["path_m"] / 1000) if r else "not reached"))
d = c["recon_to_truth"]
print("  its mapped 7 m isobath: p95 %.1f m from the truth, completeness %.0f %% at T = %.2f m (S-44 1a)"
      % (d["p95_m"], 100 * c["completeness"], c["tolerance_m"]))
PY
echo
echo "Files to open (QGIS, ogrinfo, gdalinfo):"
ls -1 "$out"/*.gpkg "$out"/*.tif "$out"/*.png "$out"/*.afmtin | sed 's/^/  /'
