#!/usr/bin/env python3
"""Runs afm's terrain suite and writes docs/suite.md: trench_finder on every terrain of
examples/suite/suite.tsv over many seeds, judged inside each mission's zone.

For each terrain: its TIN from the recipe; trench_finder as the mission says (every tuning
argument at its default) and with the thesis' cell-by-cell follow (contour_tracking 0); and
the surveyor's lawnmower over the same zone, its lanes spaced so that it combs the whole zone
in the same mission time, its soundings contoured through their TIN (a few other spacings
too, for the best a lawnmower can do). Every run is judged by `afm metrics`: the mapped
isobath inside the zone at the IHO S-44 order 1a tolerance, its p95 distance, and the path
flown when the completeness first reached 0.9.

    scripts/suite.py [--afm build/apps/afm/afm] [--seeds 10] [--jobs 2] [--out build/suite]
                     [--only NAME,...] [--doc docs/suite.md] [--figures docs/figures] [--layouts 5]

Only afm commands and options of this tree are used. A seed changes every noise source of a
run; the suite's missions all have altimeter range noise (u_bottom_noise 0.05 m), and the
basin's appendix A mission LBL timing noise as well.
"""

import argparse
import concurrent.futures
import json
import math
import resource
import os
import shlex
import shutil
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SUITE = os.path.join(ROOT, "examples", "suite")
TARGET = 0.9
# Lawnmower lane spacings tried besides the surveyor's, as factors of it (seed 1 only).
OTHER_SPACINGS = (0.5, 2.0)
TURN_MARGIN = 0.9  # share of the path a lawnmower spends on its lanes (the rest turning)


def read_manifest():
    rows = []
    with open(os.path.join(SUITE, "suite.tsv")) as f:
        header = None
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            cells = line.rstrip("\n").split("\t")
            if header is None:
                header = cells
                continue
            rows.append(dict(zip(header, cells)))
    return rows


def mission_values(path):
    """The zone, time, speed and level a suite mission gives (the first behavior with limits)."""
    v = {}
    behavior = None
    with open(path) as f:
        for line in f:
            line = line.split("#", 1)[0].strip()
            if line.startswith("behavior:"):
                behavior = line.split()[1]
            elif line.startswith("b_arg:"):
                key = line.split()[1].split("(")[0]
                val = float(line.split()[2])
                if behavior == "trench_finder" and key in ("north_lim", "south_lim", "east_lim", "west_lim",
                                                           "detect_thresh"):
                    v[key] = val
                if behavior == "mission_timer" and key == "time":
                    v["time"] = val
                if behavior == "setpoint" and key == "speed":
                    v["speed"] = val
    v.setdefault("speed", 1.0)
    return v


def surveyor_spacing(v):
    """The lane spacing that combs the mission's zone in its time at its speed (mission_values)."""
    area = (v["north_lim"] - v["south_lim"]) * (v["east_lim"] - v["west_lim"])
    return area / (v["speed"] * v["time"] * TURN_MARGIN)


def lawnmower_mission(tf_path, spacing):
    """The trench_finder mission with a lawnmower over the same zone instead."""
    out = []
    behavior = None
    with open(tf_path) as f:
        for raw in f:
            line = raw.split("#", 1)[0].strip()
            if line.startswith("behavior:"):
                behavior = line.split()[1]
                if behavior == "trench_finder":
                    out.append("behavior: lawnmower " + line.split()[2] + "\n")
                    out.append("b_arg: lane_spacing(m) %.2f\n" % spacing)
                    continue
            if behavior == "trench_finder" and line.startswith("b_arg:"):
                key = line.split()[1].split("(")[0]
                if key not in ("north_lim", "south_lim", "east_lim", "west_lim", "detect_thresh"):
                    continue
            out.append(raw)
    return "".join(out)


class Afm:
    def __init__(self, binary):
        self.binary = binary

    def __call__(self, *args, cwd=ROOT):
        r = subprocess.run([self.binary, *args], cwd=cwd, capture_output=True, text=True)
        if r.returncode != 0:
            raise RuntimeError("afm " + " ".join(args) + " failed (exit %d): %s" % (r.returncode, r.stderr.strip()))
        return r.stdout


# The terrains drawn by `afm synth`'s seed, and the synth kind that draws them: their suite
# TIN is one draw, so they are also flown over other draws (the basin's seed changes its floor
# and trench widths, the rings' seed places its pits; the other synthetic terrains are the same
# in every seed: features' pits are placed, and the trench, ridge, steep walls and pit are
# analytic).
LAYOUT_KINDS = {"basin": "basin", "rings": "rings"}


def build_layout_tin(afm, name, kind, layout, out):
    """The TIN of `afm synth --kind KIND --seed LAYOUT`, built once into `out` by build_tin."""
    base = "%s_layout%d" % (name, layout)
    return build_tin(afm, {"name": base, "tin": base + ".afmtin",
                           "recipe": "afm synth --kind %s --seed %d -o XYZ && afm import XYZ -o TIN" % (kind, layout)},
                     out)


def build_tin(afm, row, out):
    tin = os.path.join(out, row["tin"])
    if os.path.exists(tin):
        return tin
    xyz = os.path.join(out, row["name"] + ".xyz")
    tmp = tin + ".part.afmtin"
    for step in row["recipe"].split("&&"):
        args = shlex.split(step.strip())
        assert args[0] == "afm", step
        args = [xyz if a == "XYZ" else tmp if a == "TIN" else a for a in args[1:]]
        afm(*args)
    os.replace(tmp, tin)
    return tin


def run_one(afm, job):
    """Simulates one run and judges it; returns the figures of the table."""
    run_dir = job["dir"]
    if os.path.exists(run_dir):
        shutil.rmtree(run_dir)
    args = ["simulate", job["mission"], "--terrain", job["tin"], "-o", run_dir, "--seed", str(job["seed"])]
    for s in job.get("sets", []):
        args += ["--set", s]
    afm(*args)
    m = json.loads(afm("metrics", run_dir, "--truth", job["tin"], "--contour-from", job["contour_from"]))["metrics"]
    c = m.get("contour")
    res = {"key": job["key"], "seed": job["seed"], "recall": m["recall"],
           "recall_sensed": m["cells_by_source"]["recall_sensed"],
           "recall_interpolated": m["cells_by_source"]["recall_interpolated"],
           "path_m": m["path_length_m"]}
    if c is None:
        res["error"] = m.get("contour_unavailable", "no contour")
        return res
    res.update({"completeness": c["completeness"], "p95_m": c["p95_m"], "recon_p95_m": c["recon_to_truth_p95_m"],
                "recon_off_share": c["recon_off_truth_share"],
                "truth_length_m": c["truth_length_in_zone_m"],
                "path_to_target_m": c["reached"]["path_m"] if c["reached"] else None,
                "curve": c["curve"]})
    return res


def median(xs):
    return statistics.median(xs) if xs else None


# The checkpoints of the completeness-against-path table: shares of the mission's time.
CURVE_SHARES = (0.25, 0.5, 0.75, 1.0)


def curve_medians(runs):
    """The median completeness and true path (km) of `runs` at each of CURVE_SHARES of the
    mission's time, from the curve of `afm metrics` (checkpoints at equal steps of time)."""
    out = []
    for share in CURVE_SHARES:
        cs, ps = [], []
        for x in runs:
            curve = x.get("curve") or []
            if not curve:
                continue
            k = max(0, min(len(curve) - 1, int(round(share * len(curve))) - 1))
            ps.append(curve[k][0] / 1000.0)
            cs.append(curve[k][2])
        out.append((median(ps), median(cs)) if cs else (None, None))
    return out


def median_path(values):
    """The median path to the target over all runs, a run that never got there counting as infinite."""
    vals = sorted(math.inf if v is None else v for v in values)
    if not vals:
        return None
    m = statistics.median(vals)
    return None if math.isinf(m) else m


def fmt_share(x):
    return "—" if x is None else "%.2f" % x


def fmt_km(m):
    return "never" if m is None else "%.1f" % (m / 1000.0)


def fmt_percent(x):
    return "—" if x is None else "%.0f %%" % (100 * x)


def fmt_m(m):
    return "—" if m is None else "%.1f" % m


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--afm", default=os.path.join(ROOT, "build", "apps", "afm", "afm"))
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--lawnmower-seeds", type=int, default=3)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "suite"))
    ap.add_argument("--only", default="")
    ap.add_argument("--doc", default=os.path.join(ROOT, "docs", "suite.md"))
    ap.add_argument("--figures", default=os.path.join(ROOT, "docs", "figures"))
    ap.add_argument("--figure-terrains", default="trench,rings,portsmouth")
    ap.add_argument("--layouts", type=int, default=5,
                    help="other draws (afm synth seeds 2..N+1) of the basin and rings, flown over --seeds seeds")
    a = ap.parse_args()
    afm = Afm(os.path.abspath(a.afm))
    os.makedirs(a.out, exist_ok=True)
    rows = read_manifest()
    if a.only:
        keep = set(a.only.split(","))
        rows = [r for r in rows if r["name"] in keep]
    started = time.time()

    tins = {}
    for r in rows:
        tins[r["name"]] = build_tin(afm, r, a.out)
    layout_tins = {}
    for r in rows:
        if r["name"] in LAYOUT_KINDS:
            for layout in range(2, a.layouts + 2):
                layout_tins[(r["name"], layout)] = build_layout_tin(afm, r["name"], LAYOUT_KINDS[r["name"]], layout,
                                                                    a.out)
    print("TINs ready after %.0f s" % (time.time() - started), file=sys.stderr)

    jobs = []
    spacing = {}
    for r in rows:
        name = r["name"]
        msn = os.path.join(SUITE, r["mission"])
        s0 = surveyor_spacing(mission_values(msn))
        spacing[name] = s0
        base = os.path.join(a.out, "runs", name)
        os.makedirs(base, exist_ok=True)
        for factor in (1.0,) + OTHER_SPACINGS:
            path = os.path.join(base, "lawnmower_x%g.msn" % factor)
            with open(path, "w") as f:
                f.write(lawnmower_mission(msn, s0 * factor))
        for seed in range(1, a.seeds + 1):
            common = {"tin": tins[name], "seed": seed, "terrain": name}
            jobs.append(dict(common, key=(name, "tf"), mission=msn, dir=os.path.join(base, "tf_%d" % seed),
                             contour_from="edgels"))
            jobs.append(dict(common, key=(name, "tf_cbc"), mission=msn, dir=os.path.join(base, "tf_cbc_%d" % seed),
                             contour_from="edgels", sets=["trench_finder.contour_tracking=0"]))
            if seed <= a.lawnmower_seeds:
                jobs.append(dict(common, key=(name, "lm"), mission=os.path.join(base, "lawnmower_x1.msn"),
                                 dir=os.path.join(base, "lm_%d" % seed), contour_from="tin"))
        for factor in OTHER_SPACINGS:
            jobs.append({"tin": tins[name], "seed": 1, "terrain": name, "key": (name, "lm_x%g" % factor),
                         "mission": os.path.join(base, "lawnmower_x%g.msn" % factor),
                         "dir": os.path.join(base, "lm_x%g_1" % factor), "contour_from": "tin"})

    for (name, layout), tin in sorted(layout_tins.items()):
        msn = os.path.join(SUITE, [r for r in rows if r["name"] == name][0]["mission"])
        base = os.path.join(a.out, "runs", "%s_layout%d" % (name, layout))
        os.makedirs(base, exist_ok=True)
        for seed in range(1, a.seeds + 1):
            jobs.append({"tin": tin, "seed": seed, "terrain": name, "key": (name, "layout%d" % layout),
                         "mission": msn, "dir": os.path.join(base, "tf_%d" % seed), "contour_from": "edgels"})

    results = {}
    failures = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        futures = {pool.submit(run_one, afm, j): j for j in jobs}
        for k, fut in enumerate(concurrent.futures.as_completed(futures), 1):
            j = futures[fut]
            try:
                res = fut.result()
            except RuntimeError as e:
                failures.append(str(e))
                res = {"key": j["key"], "seed": j["seed"], "error": str(e)}
            results.setdefault(tuple(res["key"]), []).append(res)
            if k % 20 == 0:
                print("%d of %d runs after %.0f s" % (k, len(jobs), time.time() - started), file=sys.stderr)
    elapsed = time.time() - started
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = usage.ru_utime + usage.ru_stime

    table = []
    for r in rows:
        name = r["name"]

        def ok(kind):
            return [x for x in results.get((name, kind), []) if "completeness" in x]

        tf, cbc, lm = ok("tf"), ok("tf_cbc"), ok("lm")
        comp = [x["completeness"] for x in tf]
        best_lm = [x["path_to_target_m"] for kind in ("lm",) + tuple("lm_x%g" % f for f in OTHER_SPACINGS)
                   for x in ok(kind) if x["path_to_target_m"] is not None and (kind != "lm" or x["seed"] == 1)]
        table.append({
            "name": name, "what": r["what"], "level": r["level"],
            "length": tf[0]["truth_length_m"] if tf else None,
            "runs": len(tf), "errors": len(results.get((name, "tf"), [])) - len(tf),
            "tf_median": median(comp), "tf_worst": min(comp) if comp else None,
            "tf_p95": median_path([x["p95_m"] for x in tf]),  # a run that mapped nothing: infinite
            "tf_recon_p95": median_path([x["recon_p95_m"] for x in tf]),
            "tf_recon_off": median([x["recon_off_share"] for x in tf if x["recon_off_share"] is not None]),
            "tf_path": median_path([x["path_to_target_m"] for x in tf]),
            "tf_reached": sum(1 for x in tf if x["path_to_target_m"] is not None),
            "tf_recall_sensed": median([x["recall_sensed"] for x in tf]),
            "tf_recall_interp": median([x["recall_interpolated"] for x in tf]),
            "cbc_median": median([x["completeness"] for x in cbc]),
            "lm_spacing": spacing[name],
            "lm_median": median([x["completeness"] for x in lm]),
            "lm_path": median_path([x["path_to_target_m"] for x in lm]),
            "lm_best_path": min(best_lm) if best_lm else None,
            "tf_curve": curve_medians(tf), "lm_curve": curve_medians(lm),
        })

    # Figures of three terrains: seed 1 of trench_finder over its truth.
    figs = []
    os.makedirs(a.figures, exist_ok=True)
    for name in a.figure_terrains.split(","):
        if name not in tins:
            continue
        run_dir = os.path.join(a.out, "runs", name, "tf_1")
        if not os.path.isdir(run_dir):
            continue
        png = os.path.join(a.figures, "suite_%s.png" % name)
        afm("plot", run_dir, "--truth", tins[name], "-o", png)
        figs.append(name)

    lines = []
    w = lines.append
    w("# The terrain suite\n")
    w("trench_finder on terrains it was never tuned on, judged as a surveyor judges a chart of")
    w("the zone it was sent to: the isobath it mapped inside the mission's zone against the true")
    w("isobath inside that zone, at the IHO S-44 order 1a tolerance at the level (5 m + 5 % of")
    w("the depth). Every terrain is one line of `examples/suite/suite.tsv`: its TIN recipe and one")
    w("mission (`examples/suite/*.msn`) that gives the zone, the level, the start and the mission")
    w("time; every trench_finder tuning argument is at its default. %d seeds a terrain; a seed" % a.seeds)
    w("changes every noise source of the run (the altimeter's range noise of 5 cm in every")
    w("mission, and the appendix A mission's LBL timing noise on the basin). The whole page is")
    def minutes(seconds):
        n = max(1, round(seconds / 60.0))
        return "%d minute%s" % (n, "" if n == 1 else "s")
    w("regenerated by the command below (%d runs, %s of CPU; %s on the shared" % (len(jobs), minutes(cpu), minutes(elapsed)))
    w("2-core machine with two runs at a time):\n")
    w("    scripts/suite.py --seeds %d --lawnmower-seeds %d\n" % (a.seeds, a.lawnmower_seeds))
    w("Columns: the true isobath's length inside the zone; trench_finder's zone-clipped")
    w("completeness (median and worst over the seeds), the median p95 distance of both")
    w("directions (\"—\" when most runs mapped no line in the zone) and of the recon to the truth alone,")
    w("judged where the survey has data (the truth has no isobath in a survey's holes and beyond")
    w("its edges), and the median share of the recon that lies off the data and is not judged;")
    w("the median true path flown when its completeness first reached 0.9 (\"never\"")
    w("when most seeds did not; how many did in brackets); the same for the surveyor's lawnmower,")
    w("whose lanes are spaced so that it combs the whole zone in the mission time (spacing in")
    w("metres; median over %d seeds), its soundings contoured through their TIN, and the shortest" % a.lawnmower_seeds)
    w("path to 0.9 of any")
    w("lawnmower tried (%s of that spacing, seed 1); and the median completeness of the" %
      ", ".join(["1×"] + ["%g×" % f for f in OTHER_SPACINGS]))
    w("thesis-faithful cell-by-cell follow (`contour_tracking 0`). Path in km.\n")
    w("| terrain | level (m) | contour in zone (m) | tf median | tf worst | tf p95 (m) | tf recon p95 (m) | tf recon off the data | tf path to 0.9 | "
      "lawnmower spacing (m) | lawnmower median | lawnmower path to 0.9 | best lawnmower path to 0.9 | "
      "cell-by-cell median |")
    w("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for t in table:
        w("| %s (%s) | %s | %s | %s | %s | %s | %s | %s | %s (%d/%d) | %.0f | %s | %s | %s | %s |" % (
            t["name"], t["what"], t["level"], "—" if t["length"] is None else "%.0f" % t["length"],
            fmt_share(t["tf_median"]), fmt_share(t["tf_worst"]), fmt_m(t["tf_p95"]), fmt_m(t["tf_recon_p95"]),
            fmt_percent(t["tf_recon_off"]),
            fmt_km(t["tf_path"]),
            t["tf_reached"], t["runs"], t["lm_spacing"], fmt_share(t["lm_median"]), fmt_km(t["lm_path"]),
            fmt_km(t["lm_best_path"]), fmt_share(t["cbc_median"])))
    passing = [t for t in table if t["tf_median"] is not None and t["tf_median"] >= 0.9 and t["tf_worst"] >= 0.8
               and t["tf_p95"] is not None and t["tf_p95"] <= 5.35]
    w("")
    w("The acceptance the mapper is to meet on every terrain (median ≥ 0.90, worst ≥ 0.80, p95 ≤")
    w("5.35 m, path to 0.9 at most half the best lawnmower's): today %d of %d terrains meet the" %
      (len(passing), len(table)))
    w("completeness and p95 part%s." % ((": " + ", ".join(t["name"] for t in passing)) if passing else ""))
    literal = [t for t in table if t["tf_median"] is not None and t["tf_median"] >= 0.9 and t["tf_worst"] >= 0.8
               and t["tf_recon_p95"] is not None and t["tf_recon_p95"] <= 5.35]
    w("The p95 of both directions is the stricter reading: the truth's distances to the recon")
    w("count too, so below a completeness of about 0.95 the unmapped rest decides it. Read as")
    w("the acceptance words it (the recon lies within 5.35 m of the truth: the recon's distances")
    w("alone), %d of %d meet it%s." % (len(literal), len(table),
                                   (": " + ", ".join(t["name"] for t in literal)) if literal else ""))
    # The path part: half the best lawnmower's path to 0.9, or a lawnmower that never gets there.
    whole = [t for t in literal if t["tf_path"] is not None
             and (t["lm_best_path"] is None or t["tf_path"] <= 0.5 * t["lm_best_path"])]
    short = [t["name"] for t in literal if t not in whole]
    w("With the path part too, %d of %d meet the whole acceptance in that reading%s.\n" % (
        len(whole), len(table),
        ("; %s, whose path to 0.9 is more than half the best lawnmower's, %s not" % (
            ", ".join(short), "does" if len(short) == 1 else "do")) if short else ""))
    w("What the mission time allows: the path the mission flies (time × speed) against the path")
    w("a tracker needs only to follow 90 % of the contour in the zone, crossing it at the")
    w("tracking angle of 45° (0.9 × length / cos 45°), before any search for it. Where that")
    w("share is large, no first search and no seeking leaves time to reach 0.9; where the")
    w("contour is many small pieces (rings, the Boston channel, Bering Strait), finding the")
    w("pieces, not following them, takes the path: on `rings` a track finds a pit only within")
    w("some 47 m of its centre, so no search meets more than about half of them in the mission's")
    w("path ([models.md](models.md#trench_finder), \"What a search can find on `rings` at all\").")
    w("On Bering Strait the level lies on a flat bed: 56 % of the zone is within 0.3 m of it,")
    w("the survey's own stated uncertainty there, so the survey does not fix where its isobath")
    w("runs either ([models.md](models.md#trench_finder), \"What the real surveys miss\").")
    w("On Admiralty Inlet about 200 m of the 1 103 m run along the zone's northern edge on a")
    w("wall of 14 to 25°, steeper than the altimeter's 10° half cone from the isobath up to the")
    w("survey's data edge 8 to 24 m beyond it: its shoal side gives no return, so no crossing")
    w("of the level can be made there, and an altimeter maps at most about 0.82 of that")
    w("contour (models.md, the same section).\n")
    w("| terrain | mission path (km) | path to follow 0.9 of the contour (km) | share of the mission path |")
    w("|---|---|---|---|")
    for t in table:
        mv = mission_values(os.path.join(SUITE, next(r["mission"] for r in rows if r["name"] == t["name"])))
        path_km = mv["time"] * mv["speed"] / 1000.0
        if t["length"] is None:
            w("| %s | %.1f | — | — |" % (t["name"], path_km))
            continue
        follow_km = 0.9 * t["length"] / math.cos(math.radians(45.0)) / 1000.0
        w("| %s | %.1f | %.1f | %.0f %% |" % (t["name"], path_km, follow_km, 100.0 * follow_km / path_km))
    w("")
    w("Completeness against path: the zone-clipped completeness at a quarter, half, three")
    w("quarters and the whole of the mission's time, with the true path flown by then (km),")
    w("medians over the seeds, for trench_finder and the surveyor's lawnmower (its soundings")
    w("contoured through their TIN at each checkpoint). The checkpoints are those of the")
    w("`contour` block's `curve` of `afm metrics`.\n")
    head = " | ".join("%d %%" % round(100 * f) for f in CURVE_SHARES)
    w("| terrain | vehicle | " + head + " |")
    w("|---|---|" + "---|" * len(CURVE_SHARES))

    def cell(point):
        path_km, c = point
        return "—" if c is None else "%.2f (%.1f km)" % (c, path_km)

    for t in table:
        for label, key in (("trench_finder", "tf_curve"), ("lawnmower", "lm_curve")):
            w("| %s | %s | %s |" % (t["name"], label, " | ".join(cell(p) for p in t[key])))
    w("")
    layout_rows = []
    for (name, layout) in sorted(layout_tins):
        comp = [x["completeness"] for x in results.get((name, "layout%d" % layout), []) if "completeness" in x]
        if comp:
            layout_rows.append((name, layout, median(comp), min(comp), len(comp)))
    if layout_rows:
        w("Other draws of the synthetic terrains: the basin and `rings` are one draw each of")
        w("`afm synth`'s generator (`--seed`; the suite's basin is the bundled `charles_basin.xyz`,")
        w("seed 1, and its `rings` seed 1), so trench_finder flies other draws too, with the same")
        w("mission and every tuning argument at its default: `afm synth --kind KIND --seed L -o XYZ`,")
        w("then `afm import XYZ -o TIN`. The basin's seed changes its floor and the width of its")
        w("trenches, not their course; the rings' seed places its sixteen pits anew. Completeness")
        w("inside the zone, median and worst over the seeds. The other synthetic terrains are the")
        w("same in every seed (`features`' pits are placed; the trench, ridge, walls and pit are")
        w("analytic).\n")
        w("| terrain | layout (synth seed) | median | worst | runs |")
        w("|---|---|---|---|---|")
        for name, layout, med, worst, n in layout_rows:
            w("| %s | %d | %.2f | %.2f | %d |" % (name, layout, med, worst, n))
        w("")
    w("Feature cells, counted apart by where they came from (`afm metrics` `cells_by_source`,")
    w("medians over the seeds): the cells whose true feature trench_finder sensed with its own")
    w("pings, and those its contour tracking filled in between crossings.\n")
    w("| terrain | recall, sensed | recall, interpolated |")
    w("|---|---|---|")
    for t in table:
        w("| %s | %s | %s |" % (t["name"], fmt_share(t["tf_recall_sensed"]), fmt_share(t["tf_recall_interp"])))
    w("")
    if any(t["errors"] for t in table) or failures:
        w("Runs that failed (they count in no figure above):\n")
        for f in failures:
            w("    " + f.replace(ROOT + "/", "")[:300])
        w("")
    for name in figs:
        w("![trench_finder, seed 1, on %s](figures/suite_%s.png)\n" % (name, name))
    w("Each run alone: `afm simulate examples/suite/NAME.msn --terrain TIN --seed S -o RUN`, then")
    w("`afm metrics RUN --truth TIN` (its `contour` block); a lawnmower's with `--contour-from tin`.")
    tmp = a.doc + ".part"
    with open(tmp, "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tmp, a.doc)
    with open(os.path.join(a.out, "suite.json"), "w") as f:
        runs = [dict(x, curve=None) for xs in results.values() for x in xs]
        json.dump({"table": table, "runs": runs, "failures": failures, "elapsed_s": elapsed, "cpu_s": cpu}, f, indent=1)
    print("wrote %s after %.0f s (%d runs, %d failed)" % (a.doc, elapsed, len(jobs), len(failures)), file=sys.stderr)


if __name__ == "__main__":
    main()
