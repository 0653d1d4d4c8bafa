#!/usr/bin/env python3
"""Runs afm's experiments on the bundled synthetic basin and writes docs/results.md.

Usage: scripts/results.py AFM_BINARY OUT_DIR RESULTS_MD

Every figure in the page comes from a run directory this script writes under OUT_DIR
(summary.json, hits.csv, track.csv) or from the JSON of `afm metrics`, `afm correct-nav` and
`afm contour-compare`; the command of each run is
printed under its table, so any row can be rerun by hand. Runs are deterministic
(seed 1), so rerunning the script gives the same page.
"""

import csv
import json
import math
import os
import shutil
import statistics
import subprocess
import sys

AFM, OUT, PAGE = sys.argv[1], sys.argv[2], sys.argv[3]
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BASIN = os.path.join(OUT, "basin.afmtin")
APPENDIX = "examples/thesis_appendix_a.msn"
SIX_H = 6 * 3600.0


def afm(*args):
    r = subprocess.run([AFM, *args], cwd=ROOT, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("afm " + " ".join(args) + " failed: " + r.stderr.strip())
    return r.stdout


def simulate(name, mission, *sets):
    """Runs a mission into OUT/runs/NAME; returns (summary, the command a user types)."""
    out = os.path.join(OUT, "runs", name)
    args = ["simulate", mission, "--terrain", BASIN, "-o", out]
    for s in sets:
        args += ["--set", s]
    afm(*args)
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    shown = ["afm", "simulate", mission, "--terrain", "basin.afmtin", "-o", "runs/" + name]
    for s in sets:
        shown += ["--set", s]
    return summary, " ".join(shown)


def run_dir(name):
    return os.path.join(OUT, "runs", name)


def hits(name):
    path = os.path.join(run_dir(name), "hits.csv")
    with open(path) as f:
        return [(float(r["t"]), int(r["feature_cells"]), int(r["true_cells_found"])) for r in csv.DictReader(f)]


def found_by(name, t):
    """True cells found by time t (s)."""
    n = 0
    for ht, _, found in hits(name):
        if ht <= t:
            n = found
    return n


def mapped_between(name, t0, t1):
    """Feature cells newly mapped in [t0, t1)."""
    return sum(1 for ht, _, _ in hits(name) if t0 <= ht < t1)


def error_at(name, t):
    with open(os.path.join(run_dir(name), "track.csv")) as f:
        for r in csv.DictReader(f):
            if float(r["t"]) >= t:
                return float(r["nav_error_m"])
    return float("nan")


def metrics(name, *extra):
    return json.loads(afm("metrics", run_dir(name), "--truth", BASIN, *extra))


def km(m):
    return "%.1f km" % (m / 1000.0)


def pct(x):
    return "%.0f %%" % (100.0 * x)


def hours(s):
    return "%.1f h" % (s / 3600.0)


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" if i == 0 else "---:" for i in range(len(header))) + "|"]
    for r in rows:
        out.append("| " + " | ".join(str(c) for c in r) + " |")
    return "\n".join(out)


WORDS = ["no", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten", "eleven", "twelve",
         "thirteen", "fourteen", "fifteen", "sixteen", "seventeen", "eighteen", "nineteen", "twenty"]


def words(n):
    return WORDS[n] if 0 <= n < len(WORDS) else str(n)


def minus(text):
    """A printed number with a typographic minus sign."""
    return text.replace("-", "\u2212")


def sig1(x):
    """x to one significant figure, as fixed-point text (0.004, 0.01, 0.2)."""
    if not x > 0:
        return "0"
    return "%.*f" % (max(0, -int(math.floor(math.log10(x)))), x)


def mission_value(name, key):
    """A `sensor:` or `b_arg:` value of the mission a run flew (its mission.msn, --set applied)."""
    with open(os.path.join(run_dir(name), "mission.msn")) as f:
        for line in f:
            parts = line.split()
            if len(parts) >= 3 and parts[0] in ("sensor:", "b_arg:") and parts[1].split("(")[0] == key:
                return float(parts[2])
    return None


def mean_log_speed(name):
    """The mean speed-log reading of a run while under way (above 0.1 m/s), m/s."""
    with open(os.path.join(run_dir(name), "track.csv")) as f:
        return statistics.mean(float(r["speed_log_mps"]) for r in csv.DictReader(f) if float(r["speed_log_mps"]) > 0.1)


def correct_nav(src, dst, *args):
    """afm correct-nav runs/SRC -o runs/DST ARGS; returns its JSON report."""
    report = os.path.join(OUT, "correct_nav_" + dst + ".json")
    afm("correct-nav", run_dir(src), "-o", run_dir(dst), *args, "--json", report)
    with open(report) as f:
        return json.load(f)


def zone_compare(name):
    """The run's mapped 7 m isobath (edgels) against the truth inside its zone: recon_to_truth."""
    gpkg = os.path.join(OUT, name + "_7m.gpkg")
    report = os.path.join(OUT, name + "_7m_compare.json")
    afm("contour", run_dir(name), "--level", "7", "-o", gpkg)
    afm("contour-compare", gpkg, "--truth", BASIN, "--level", "7", "--zone", run_dir(name), "--json", report)
    with open(report) as f:
        return json.load(f)["recon_to_truth"]


def param(report, name):
    return next(p for p in report["parameters"] if p["name"] == name)


def join_names(names):
    names = ["`%s`" % n for n in names]
    return names[0] if len(names) == 1 else ", ".join(names[:-1]) + " and " + names[-1]


def the_names(names):
    names = ["the " + n for n in names]
    return names[0] if len(names) == 1 else ", ".join(names[:-1]) + " and " + names[-1]


def suite_section(w):
    """The terrain suite's table and figures, as scripts/suite.py last wrote them into docs/suite.md."""
    with open(os.path.join(ROOT, "docs", "suite.md")) as f:
        lines = f.read().splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("| terrain | level"))
    end = next(i for i in range(start, len(lines)) if not lines[i].startswith("|"))
    rows = lines[start + 2:end]
    meets = next((i for i, line in enumerate(lines) if line.startswith("The acceptance the mapper")), None)
    figures = [line for line in lines if line.startswith("![")]
    w("## The terrain suite: trench_finder on terrain it was never tuned on\n")
    w("%s terrains (`examples/suite/suite.tsv`), synthetic and real surveys, each with one mission" % words(len(rows)).capitalize())
    w("that gives only its zone, level, start and mission time; every trench_finder tuning")
    w("argument at its default. The headline is the isobath mapped inside the zone against the")
    w("true one inside it, at the IHO S-44 order 1a tolerance; the baseline is a lawnmower")
    w("spaced to comb the whole zone in the same time, its soundings contoured through their")
    w("TIN. The columns are explained on [suite.md](suite.md), which also gives what the mission")
    w("time allows on each terrain.\n")
    w("\n".join(lines[start:end]))
    w("")
    if meets is not None:
        j = meets
        while j < len(lines) and lines[j].strip():
            w(lines[j])
            j += 1
        w("")
    for fig in figures:
        w(fig + "\n")
    w("    scripts/suite.py --seeds 10 --lawnmower-seeds 3   # the suite: docs/suite.md and its figures")
    w("    scripts/results.sh                                # this page, which copies the table from suite.md\n")


def correct_nav_section(w):
    """The combined case of §4.2 flown with GPS surfacings and corrected after the mission."""
    surface_every = 7200
    gps = "gps_surface_every=%d" % surface_every
    mission = "examples/tf_combined.msn"
    runs = {}  # name -> (correct-nav report or None, recon_to_truth)
    simulate("comb", mission, gps)
    simulate("comb1m", mission, gps, "gps_noise=1")
    simulate("comb_noslip", mission, gps, "vehicle_sideslip=0")
    simulate("lr", mission)
    asked = ["--params", "heading,scale,current"]
    # The metre-class receiver's run, its speed-log error estimated as the offset it is.
    asked1m = ["--params", "heading,offset,current"]
    runs["comb1m"] = (None, zone_compare("comb1m"))
    runs["comb1m_lsq"] = (correct_nav("comb1m", "comb1m_lsq", "--no-ties", *asked1m), None)
    runs["comb1m_lin"] = (correct_nav("comb1m", "comb1m_lin", "--method", "linear"), None)
    runs["comb1m_ties"] = (correct_nav("comb1m", "comb1m_ties", *asked1m), None)
    for src in ("comb", "comb_noslip"):
        runs[src] = (None, zone_compare(src))
        runs[src + "_lsq"] = (correct_nav(src, src + "_lsq", "--no-ties", *asked), None)
        runs[src + "_lin"] = (correct_nav(src, src + "_lin", "--method", "linear"), None)
        runs[src + "_ties"] = (correct_nav(src, src + "_ties", *asked), None)
    runs["comb_ties1"] = (correct_nav("comb", "comb_ties1", *asked, "--tie-sigma-m", "1"), None)
    runs["lr"] = (None, zone_compare("lr"))
    runs["lr_lsq"] = (correct_nav("lr", "lr_lsq", "--no-ties"), None)
    runs["lr_ties"] = (correct_nav("lr", "lr_ties"), None)
    for name, (rep, cc) in list(runs.items()):
        if cc is None:
            runs[name] = (rep, zone_compare(name))
    rep = {name: r for name, (r, _) in runs.items()}
    cc = {name: c for name, (_, c) in runs.items()}

    # What the mission carries: its sensors' biases, the current, its length, the fixes' σ.
    compass = mission_value("comb", "compass_bias_noise")
    speed_bias = mission_value("comb", "speed_bias_noise")
    cur_n, cur_e = mission_value("comb", "real_current_north"), mission_value("comb", "real_current_east")
    duration = mission_value("comb", "time")
    with open(os.path.join(run_dir("comb"), "track.csv")) as f:
        logs = [float(r["speed_log_mps"]) for r in csv.DictReader(f) if float(r["speed_log_mps"]) > 0.1]
    log_speed = sum(logs) / len(logs)
    true_k = -speed_bias / log_speed
    true_heading = -compass
    with open(os.path.join(run_dir("comb"), "fixes.csv")) as f:
        sigmas = sorted({float(r["sigma_m"]) for r in csv.DictReader(f) if r["status"] == "ok"})
    fixes = rep["comb_lsq"]["fixes"]

    def deg(x, digits=2):
        return minus(("%+." + str(digits) + "f°") % x if x else "0°")

    def nav(name):
        """|true − navigated| RMS and max: the corrected run's from its report, a flown run's before correction."""
        e = rep[name]["navigation_error_m"]["after"] if rep[name] else rep[name + "_lsq"]["navigation_error_m"]["before"]
        return "%.1f m, %.1f m" % (e["rms"], e["max"])

    def estimate(r, pname, value, sigma):
        p = param(r, pname)
        if p["undetermined"]:
            return "held: undetermined"
        return value + ((" ± " + sigma) if p["sigma"] > 0 else "")

    def row(label, name):
        r = rep[name]
        c = cc[name]
        cells = ["", "", ""]
        if r and r["method"] == "lsq":
            th = r["theta"]
            hb = param(r, "heading bias")
            cells[0] = estimate(r, "heading bias", minus("%.2f°" % th["heading_bias_deg"]), "%.2f°" % math.degrees(hb["sigma"]))
            ks, kb = param(r, "speed scale"), param(r, "speed offset")
            if kb["estimated"] and not ks["estimated"]:
                cells[1] = estimate(r, "speed offset", "b " + minus("%.2f cm/s" % (100 * th["speed_offset_mps"])),
                                    "%.2f cm/s" % (100 * kb["sigma"]))
            else:
                cells[1] = estimate(r, "speed scale", "k " + minus("%.2f %%" % (100 * th["speed_scale"])),
                                    "%.2f %%" % (100 * ks["sigma"]))
            cn, ce = param(r, "current north"), param(r, "current east")
            if cn["undetermined"] and ce["undetermined"]:
                cells[2] = "held: undetermined"
            else:
                cells[2] = minus("%.2f, %.2f" % (100 * cn["value"], 100 * ce["value"]))
                s = max(cn["sigma"], ce["sigma"])
                if s > 0:
                    cells[2] += " ± " + sig1(100 * s)
        return [label] + cells + [nav(name), "%.1f m, %.1f m" % (c["median_m"], c["p95_m"])]

    ties = rep["comb_ties"]
    ties1m = rep["comb1m_ties"]
    rows = [row("fixes of σ 1 m, as flown (navigator reset at each fix)", "comb1m"),
            row("… `--method lsq --no-ties --params heading,offset,current`", "comb1m_lsq"),
            row("… `--method linear`", "comb1m_lin"),
            row("… `--method lsq` with relocation ties (%d ties from %d passes, σ 5 m)" % (
                ties1m["ties"], ties1m["contour_passes"]), "comb1m_ties"),
            row("fixes of σ 3 m, as flown", "comb"),
            row("… `--method lsq --no-ties --params heading,scale,current`", "comb_lsq"),
            row("… `--method linear`", "comb_lin"),
            row("… `--method lsq` with relocation ties (%d ties from %d passes, σ 5 m)" % (ties["ties"], ties["contour_passes"]), "comb_ties"),
            row("… the same with `--tie-sigma-m 1`", "comb_ties1"),
            row("fixes of σ 3 m, `vehicle_sideslip=0`, as flown", "comb_noslip"),
            row("… `--method lsq --no-ties`", "comb_noslip_lsq"),
            row("… `--method linear`", "comb_noslip_lin"),
            row("… `--method lsq` with relocation ties", "comb_noslip_ties")]

    w("## The combined case corrected after the mission (`afm correct-nav`, thesis §4.2)\n")
    minutes = int(round(duration / 60))
    w("The combined case of the table above (`%s`: compass %s, speed" % (mission, minus("%.1f°" % compass)))
    w("log %s cm/s, a current of %s cm/s north and %s cm/s east, %d h %d min of dead" % (
        minus("%+.0f" % (100 * speed_bias)), minus("%.1f" % (100 * cur_n)), minus("%.1f" % (100 * cur_e)), minutes // 60, minutes % 60))
    w("reckoning), flown with a GPS fix at launch, every %s (`gps_surface_every`: the vehicle" % ("%g h" % (surface_every / 3600)))
    w("surfaces, takes the fix, which resets its navigator, and dives again) and at recovery:")
    w("%s fixes, from a differential or SBAS receiver (σ 1 m, `--set gps_noise=1`), as a vehicle" % words(fixes))
    w("that surveys for a chart carries, or from a plain one (σ %s, afm's default `gps_noise`)." % (
        " to ".join("%g m" % s for s in sigmas)))
    w("`afm correct-nav` estimates θ from the %s fixes and the sensors' readings, and rebuilds" % words(fixes))
    w("the map from the corrected pings; `afm contour-compare --zone` judges the mapped 7 m")
    w("isobath (edgels) against the truth inside the zone. The log's error is an offset, %s cm/s" % (
        minus("%+.0f" % (100 * speed_bias))))
    w("(b = %s cm/s corrects it), and the metre-class run asks for it as one" % minus("%+.0f" % (-100 * speed_bias)))
    w("(`--params heading,offset,current`). At a nearly constant speed an offset and a scale can")
    w("hardly be told apart, and the plain receiver's rows ask for the scale: the log's %s cm/s" % (
        minus("%+.0f" % (100 * speed_bias))))
    w("at a mean reading of %.2f m/s is a scale k = %s = %s. The true heading bias is" % (
        log_speed, minus("−%.2f/%.2f" % (speed_bias, log_speed)), minus("%.2f %%" % (100 * true_k))))
    w("%s (the compass reads %.1f° %s).\n" % (deg(true_heading, 1), abs(compass), "low" if compass < 0 else "high"))
    w(table(["run", "δψ ± 1σ", "speed-log error ± 1σ", "current N, E ± 1σ (cm/s)", "nav. error RMS, max",
             "mapped 7 m isobath to the truth: median, p95"], rows))
    w("")
    w("    afm import data/synthetic/charles_basin.xyz -o basin.afmtin")
    w("    afm simulate %s --terrain basin.afmtin -o runs/comb1m --set %s --set gps_noise=1" % (mission, gps))
    w("    afm correct-nav runs/comb1m -o runs/comb1m_lsq --no-ties --params heading,offset,current --json lsq1m.json")
    w("    afm correct-nav runs/comb1m -o runs/comb1m_lin --method linear --json linear1m.json")
    w("    afm correct-nav runs/comb1m -o runs/comb1m_ties --params heading,offset,current --json ties1m.json")
    w("    afm simulate %s --terrain basin.afmtin -o runs/comb --set %s" % (mission, gps))
    w("    afm correct-nav runs/comb -o runs/comb_lsq --no-ties --params heading,scale,current --json lsq.json")
    w("    afm correct-nav runs/comb -o runs/comb_lin --method linear --json linear.json")
    w("    afm correct-nav runs/comb -o runs/comb_ties --params heading,scale,current --json ties.json")
    w("    afm correct-nav runs/comb -o runs/comb_ties1 --params heading,scale,current --tie-sigma-m 1 --json ties1.json")
    w("    afm contour runs/comb_lsq -o comb_lsq.gpkg")
    w("    afm contour-compare comb_lsq.gpkg --truth basin.afmtin --level 7 --zone runs/comb_lsq")
    w("    (the same for every run above; and with --set vehicle_sideslip=0)\n")
    figs = os.path.join(ROOT, "docs", "figures")
    os.makedirs(figs, exist_ok=True)
    afm("plot", run_dir("comb1m_lsq"), "--kind", "correction", "--truth", BASIN, "-o", os.path.join(figs, "correct_nav_combined.png"))
    w("![The combined case: the navigated track as flown (orange) and corrected (red) over the true one (black)](figures/correct_nav_combined.png)\n")
    w("    afm plot runs/comb1m_lsq --kind correction --truth basin.afmtin -o correct_nav_combined.png\n")

    m1 = rep["comb1m_lsq"]
    u1 = mean_log_speed("comb1m")
    b_off = abs(m1["theta"]["speed_offset_mps"] + speed_bias)
    c_off1 = max(abs(param(m1, "current north")["value"] - cur_n), abs(param(m1, "current east")["value"] - cur_e))
    w("With the metre-class fixes and the log's error asked for as the offset it is, the heading")
    w("bias comes out %.2f° from the truth (1σ %.2f°), the speed offset %.2f cm/s from it (%.1f %% of" % (
        abs(m1["theta"]["heading_bias_deg"] - true_heading), math.degrees(param(m1, "heading bias")["sigma"]),
        100 * b_off, 100 * b_off / u1))
    w("the mean logged speed), the current within %s cm/s, and the corrected map's isobath lies within" % (
        sig1(max(100 * c_off1, 0.001))))
    w("%.1f m (p95) of the truth, against %.0f m as flown; the linear method leaves %.0f m." % (
        cc["comb1m_lsq"]["p95_m"], cc["comb1m"]["p95_m"], cc["comb1m_lin"]["p95_m"]))
    w("As flown, each surfacing's fix reset the navigator; dead-reckoned from launch alone, with")
    w("no fix applied, the log misses the later fixes by %.0f m RMS, and its map would be hundreds" % (
        m1["residuals"]["before"]["fix_rms_m"]))
    w("of metres off, as the same mission without surfacings is below. The")
    w("test `CliCorrectNav.WithMetreFixesAndTheSpeedErrorAsAnOffsetTheHeadingBiasIsWithinATenthOfADegree`")
    w("(tests/cli) checks this case: δψ within 0.1°, the offset within 0.5 cm/s, the current")
    w("within 0.5 cm/s and the map corrected. How often another seed's fixes put δψ within 0.1°")
    w("is in the study of the fixes' σ below (`heading,offset,current` at 1 m).\n")

    lsq, lsq0 = rep["comb_lsq"], rep["comb_noslip_lsq"]
    w("With the plain receiver's fixes of σ 3 m and the scale asked for,")
    k_off = abs(lsq["theta"]["speed_scale"] - true_k)
    c_off = max(abs(param(lsq, "current north")["value"] - cur_n), abs(param(lsq, "current east")["value"] - cur_e))
    h_off = lsq["theta"]["heading_bias_deg"] - true_heading
    h_off0 = lsq0["theta"]["heading_bias_deg"] - true_heading
    h_sig = sorted(math.degrees(param(r, "heading bias")["sigma"]) for r in (lsq, lsq0))
    w("the estimate recovers the speed-log error to %.1f %% and the current to %.2f cm/s, and" % (100 * k_off, 100 * c_off))
    w("the corrected map's isobath lies within %.1f m (p95) of the truth where the flown one" % cc["comb_lsq"]["p95_m"])
    w("was %.0f m off; the linear method, which moves each stretch between fixes by a straight" % cc["comb"]["p95_m"])
    w("ramp, leaves %.0f m. The heading bias comes out %.2f° %s with the vehicle's default" % (
        cc["comb_lin"]["p95_m"], abs(h_off), "high" if h_off > 0 else "low"))
    s_slip = math.degrees(param(lsq, "heading bias")["sigma"])
    s_noslip = math.degrees(param(lsq0, "heading bias")["sigma"])
    w("side-slip and %.2f° %s without it: %.1f and %.1f of their σ. The side-slip the speed log" % (
        abs(h_off0), "high" if h_off0 > 0 else "low", abs(h_off) / s_slip, abs(h_off0) / s_noslip))
    w("does not see moves the vehicle sideways by about 1 m at most (twice its slip per unit of")
    w("curvature, 4° × 8 m, whatever the turns: ∫ψ̇·n(ψ) dt is the change of the heading's unit")
    w("vector), so the two runs differ by their tracks and by the fixes' noise, not by a slip.")
    h_span = ("%.2f" % h_sig[0] if "%.2f" % h_sig[0] == "%.2f" % h_sig[1]
              else "%.2f–%.2f" % (h_sig[0], h_sig[1]))
    w("%s fixes of σ %s give δψ only to ±%s° (1σ), so how close one run comes" % (
        words(fixes).capitalize(), " to ".join("%g m" % s for s in sigmas), h_span))
    w("is not what such fixes guarantee; the test `CliCorrectNav.TheThesisCombinedErrorCaseIsEstimatedAndTheMapCorrected`")
    w("(tests/cli) checks the side-slip-free case: δψ within two of its σ of the truth (σ under")
    w("0.5°), the scale within 0.5 %, the current within 0.5 cm/s, and p95 ≤ 10 m.\n")

    # The same estimate over many seeds: how often six fixes put each parameter within the
    # issue's tolerances (δψ 0.1°, k 0.5 %, c 0.5 cm/s).
    seeds = 20
    spread = []  # (label, δψ list, k list, current misfit list, δψ 1σ list)
    for label, extra in (("default side-slip", ()), ("`vehicle_sideslip=0`", ("vehicle_sideslip=0",))):
        hs, ks, cs, sig = [], [], [], []
        for seed in range(1, seeds + 1):
            name = "comb_seed%d%s" % (seed, "_noslip" if extra else "")
            args = ["simulate", mission, "--terrain", BASIN, "-o", run_dir(name), "--seed", str(seed), "--set", gps]
            for x in extra:
                args += ["--set", x]
            afm(*args)
            r = correct_nav(name, name + "_lsq", "--no-ties", *asked)
            hs.append(r["theta"]["heading_bias_deg"])
            ks.append(r["theta"]["speed_scale"])
            cs.append(max(abs(param(r, "current north")["value"] - cur_n), abs(param(r, "current east")["value"] - cur_e)))
            sig.append(math.degrees(param(r, "heading bias")["sigma"]))
        spread.append((label, hs, ks, cs, sig))

    def within(xs, truth, tol):
        return sum(1 for x in xs if abs(x - truth) <= tol)
    spread_rows = [[label,
                    "%.2f° ± %.2f°" % (statistics.mean(hs), statistics.stdev(hs)),
                    "%.2f°" % statistics.median(sig),
                    "%d of %d" % (within(hs, true_heading, 0.1), seeds),
                    "%s %% ± %.2f %%" % (minus("%.2f" % (100 * statistics.mean(ks))), 100 * statistics.stdev(ks)),
                    "%d of %d" % (within(ks, true_k, 0.005), seeds),
                    "%d of %d" % (within(cs, 0, 0.005), seeds)] for label, hs, ks, cs, sig in spread]
    best = max(within(hs, true_heading, 0.1) for _, hs, _, _, _ in spread)
    w("Over %d seeds (each changes the fixes' noise, the altimeter's and the track that follows" % seeds)
    w("from them), `--method lsq --no-ties --params heading,scale,current` on the same mission:")
    w("the estimates scatter about the truth (δψ %.1f°, k %s %%), δψ with a standard deviation of" % (
        true_heading, minus("%.2f" % (100 * true_k))))
    w("%s, somewhat more than the 1σ the solver reports." % " and ".join(
        "%.2f°" % statistics.stdev(hs) for _, hs, _, _, _ in spread))
    w("δψ within 0.1° is what at most %s runs of %s reach: six fixes of σ 3 m while the" % (words(best), words(seeds)))
    w("vehicle stays in its zone do not pin the heading bias down that far.\n")
    w(table(["runs", "δψ mean ± sd", "δψ median 1σ", "δψ within 0.1°", "k mean ± sd", "k within 0.5 %",
             "c within 0.5 cm/s"], spread_rows))
    w("")
    w("    afm simulate examples/tf_combined.msn --terrain basin.afmtin -o runs/comb_seedS --seed S --set gps_surface_every=7200")
    w("    afm correct-nav runs/comb_seedS -o runs/comb_seedS_lsq --no-ties --params heading,scale,current --json lsq_S.json")
    w("    (S = 1 to %d; and the same with --set vehicle_sideslip=0)\n" % seeds)

    # What it takes: the fixes' σ, and the speed error modelled as what it is. The thesis'
    # speed error is an offset (+5 cm/s); a scale stands in for it only at one speed.
    noises = (3, 1, 0.5)
    models = (("scale", "heading,scale,current"), ("offset", "heading,offset,current"),
              ("scale and offset", "heading,scale,offset,current"))
    study = {}  # (model, σ) -> (δψ list, speed error list, current misfit list, δψ 1σ list)
    for noise in noises:
        for seed in range(1, seeds + 1):
            name = "comb_fix%g_seed%d" % (noise, seed)
            afm("simulate", mission, "--terrain", BASIN, "-o", run_dir(name), "--seed", str(seed), "--set", gps,
                "--set", "gps_noise=%g" % noise)
            u = mean_log_speed(name)
            for label, params in models:
                r = correct_nav(name, name + "_c", "--no-ties", "--params", params)
                shutil.rmtree(run_dir(name + "_c"))
                th = r["theta"]
                hs, es, cs, ss = study.setdefault((label, noise), ([], [], [], []))
                hs.append(th["heading_bias_deg"])
                ss.append(math.degrees(param(r, "heading bias")["sigma"]))
                # The speed error at the mission's mean logged speed, as a share of it.
                es.append((th["speed_scale"] * u + th["speed_offset_mps"] + speed_bias) / u)
                cs.append(max(abs(param(r, "current north")["value"] - cur_n),
                              abs(param(r, "current east")["value"] - cur_e)))
            shutil.rmtree(run_dir(name))
    study_rows = [["`%s`" % params, "%g m" % noise,
                   "%.2f°" % statistics.stdev(study[(label, noise)][0]),
                   "%d of %d" % (within(study[(label, noise)][0], true_heading, 0.1), seeds),
                   "%d of %d" % (within(study[(label, noise)][1], 0, 0.005), seeds),
                   "%d of %d" % (within(study[(label, noise)][2], 0, 0.005), seeds)]
                  for label, params in models for noise in noises]
    sd = {(label, noise): statistics.stdev(study[(label, noise)][0]) for label, _ in models for noise in noises}
    w("What δψ within 0.1° takes: better fixes, and the speed error modelled as what it is.")
    w("The same %d seeds, with the fixes' σ (`gps_noise`) at 3, 1 and 0.5 m, each run corrected" % seeds)
    w("three ways. The thesis' speed error is an offset (+5 cm/s); a scale reproduces it only at")
    w("one speed, and the vehicle's speed through the water varies along the mission, so with")
    w("the scale alone δψ keeps a spread of %.2f° however good the fixes (%.2f° at 3 m)." % (
        sd[("scale", 0.5)], sd[("scale", 3)]))
    w("With the offset its spread falls with the fixes' σ: %.2f° at 3 m, %.2f° at 1 m, %.2f° at" % (
        sd[("offset", 3)], sd[("offset", 1)], sd[("offset", 0.5)]))
    w("0.5 m. Fixes of σ 1 m, a differential or SBAS receiver's, put δψ within 0.1° in %s" % (
        words(within(study[("offset", 1)][0], true_heading, 0.1))))
    w("runs of %s, and the speed within 0.5 %% in %s; afm's default `gps_noise` of 3 m, a plain" % (
        words(seeds), words(within(study[("offset", 1)][1], 0, 0.005))))
    w("receiver's, in %s. Asked for both, the scale and the offset are told apart only by the" % (
        words(within(study[("offset", 3)][0], true_heading, 0.1))))
    w("best fixes: δψ within 0.1° in %s runs at 1 m and %s at 0.5 m. The speed column is the" % (
        words(within(study[("scale and offset", 1)][0], true_heading, 0.1)),
        words(within(study[("scale and offset", 0.5)][0], true_heading, 0.1))))
    w("speed error at the mission's mean logged speed, within 0.5 % of that speed.\n")
    w(table(["`--params`", "fixes' σ", "δψ sd", "δψ within 0.1°", "speed within 0.5 %", "c within 0.5 cm/s"],
            study_rows))
    w("")
    w("    afm simulate examples/tf_combined.msn --terrain basin.afmtin -o runs/fixS --seed S --set gps_surface_every=7200 --set gps_noise=0.5")
    w("    afm correct-nav runs/fixS -o runs/fixS_c --no-ties --params heading,offset,current")
    w("    (S = 1 to %d; and the same with gps_noise 3 and 1, and --params heading,scale,current and heading,scale,offset,current)\n" % seeds)

    # Or more fixes from the plain receiver: the surfacing interval, fixes of σ 3 m, the
    # speed error as an offset (the 2 h row is the study's above).
    intervals = (7200, 3600, 1800, 900)
    often = {7200: (study[("offset", 3)][0], study[("offset", 3)][1], study[("offset", 3)][3], fixes)}
    for every in intervals[1:]:
        hs, es, sig = [], [], []
        nfix = 0
        for seed in range(1, seeds + 1):
            name = "comb_every%d_seed%d" % (every, seed)
            afm("simulate", mission, "--terrain", BASIN, "-o", run_dir(name), "--seed", str(seed),
                "--set", "gps_surface_every=%d" % every)
            u = mean_log_speed(name)
            r = correct_nav(name, name + "_c", "--no-ties", "--params", "heading,offset,current")
            shutil.rmtree(run_dir(name + "_c"))
            shutil.rmtree(run_dir(name))
            th = r["theta"]
            hs.append(th["heading_bias_deg"])
            es.append((th["speed_offset_mps"] + speed_bias) / u)
            sig.append(math.degrees(param(r, "heading bias")["sigma"]))
            nfix = r["fixes"]
        often[every] = (hs, es, sig, nfix)
    often_rows = [["%g h" % (every / 3600.0) if every >= 3600 else "%d min" % (every // 60), str(often[every][3]),
                   "%.2f°" % statistics.stdev(often[every][0]),
                   "%.2f°" % statistics.median(often[every][2]),
                   "%d of %d" % (within(often[every][0], true_heading, 0.1), seeds),
                   "%d of %d" % (within(often[every][1], 0, 0.005), seeds)] for every in intervals]
    n15, n1m = within(often[900][0], true_heading, 0.1), within(study[("offset", 1)][0], true_heading, 0.1)
    w("Or more fixes from the plain receiver (σ 3 m, `heading,offset,current`, the same %d seeds):" % seeds)
    w("surfacing every hour, half hour or quarter hour instead of every 2 h. The solver's 1σ of")
    w("δψ falls from %.2f° with %d fixes to %.2f° with %d; surfacing every 15 min puts δψ within" % (
        statistics.median(often[7200][2]), often[7200][3], statistics.median(often[900][2]), often[900][3]))
    w("0.1° in %s runs of %s, against %s for fixes of σ 1 m every 2 h." % (words(n15), words(seeds), words(n1m)))
    w("")
    w(table(["surfacing", "fixes", "δψ sd", "δψ median 1σ", "δψ within 0.1°", "speed within 0.5 %"], often_rows))
    w("")
    w("    afm simulate examples/tf_combined.msn --terrain basin.afmtin -o runs/everyS --seed S --set gps_surface_every=900")
    w("    afm correct-nav runs/everyS -o runs/everyS_c --no-ties --params heading,offset,current")
    w("    (S = 1 to %d; and the same every 3600 and 1800 s)\n" % seeds)

    lr, lrt = rep["lr_lsq"], rep["lr_ties"]
    lr_fixes = lr["fixes"]
    w("With the fixes at launch and recovery alone (the mission as printed, no surfacings), %s" % words(lr_fixes))
    if lr["undetermined"]:
        w("fixes cannot tell a heading bias, a speed scale and offset from a current: the report")
        w("names %s as undetermined (rank %d of %d) and" % (join_names(lr["undetermined"]), lr["rank"], lr["parameters_asked"]))
        w("holds them at zero, and the current alone (%s cm/s N, %s cm/s E) takes up the drift." % (
            minus("%.2f" % (100 * lr["theta"]["current"][0]["north_mps"])), minus("%.2f" % (100 * lr["theta"]["current"][0]["east_mps"]))))
    else:
        w("fixes determine every parameter asked (rank %d of %d)." % (lr["rank"], lr["parameters_asked"]))
    e = lr["navigation_error_m"]
    w("The correction still improves the map: the navigation error falls from %.0f m to %.0f m" % (e["before"]["rms"], e["after"]["rms"]))
    w("RMS, and the mapped isobath's p95 from %.0f m to %.0f m (median %.0f m to %.0f m).\n" % (
        cc["lr"]["p95_m"], cc["lr_lsq"]["p95_m"], cc["lr"]["median_m"], cc["lr_lsq"]["median_m"]))
    w("    afm simulate %s --terrain basin.afmtin -o runs/lr" % mission)
    w("    afm correct-nav runs/lr -o runs/lr_lsq --no-ties --json lr.json\n")

    t1 = rep["comb_ties1"]
    cur_sig = max(param(ties, "current north")["sigma"], param(ties, "current east")["sigma"])
    w("The relocation ties (on by default) add what the passes over the contour share: with")
    w("their default σ of 5 m along the contour's normal they tighten the current to ±%s cm/s" % sig1(100 * cur_sig))
    w("and bring the map to %.1f m (p95). Ties see a current but not a heading bias or a scale" % cc["comb_ties"]["p95_m"])
    w("(those rotate and scale the whole map), so the heading and scale still come from the")
    w("fixes. Made too tight (`--tie-sigma-m 1`, below the %.1f m RMS the ties actually scatter" % ties["residuals"]["after"]["tie_rms_m"])
    w("by: the altimeter's footprint, the depth filter's lag), %d ties outweigh %s fixes, the" % (t1["ties"], words(t1["fixes"])))
    if t1["undetermined"]:
        w("robust loss down-weights %d observations, and the estimator finds" % t1["down_weighted"])
        w("%s undetermined, names them and holds them at zero:" % the_names(t1["undetermined"]))
        w("the speed-log error stays in the map (p95 %.0f m).\n" % cc["comb_ties1"]["p95_m"])
    else:
        w("robust loss down-weights %d observations, and the map's p95 is %.1f m.\n" % (t1["down_weighted"], cc["comb_ties1"]["p95_m"]))

    w("With the launch and recovery fixes alone, the ties are what makes the correction: the")
    w("many passes over the contour, hours apart, tie the shape of the drift between the %s" % words(lrt["fixes"]))
    th = lrt["theta"]
    if not lrt["undetermined"]:
        w("fixes, and all %s parameters are determined (rank %d of %d: heading %s, speed offset" % (
            words(lrt["parameters_asked"]), lrt["rank"], lrt["parameters_asked"], minus("%.2f°" % th["heading_bias_deg"])))
    else:
        w("fixes, but the estimator names %s undetermined and holds %s at zero (numerical rank %d of %d; heading %s, speed offset" % (
            join_names(lrt["undetermined"]), "it" if len(lrt["undetermined"]) == 1 else "them", lrt["rank"],
            lrt["parameters_asked"], minus("%.2f°" % th["heading_bias_deg"])))
    w("%s cm/s, current %s cm/s N and %s cm/s E). The navigation error falls from %.0f m" % (
        minus("%.1f" % (100 * th["speed_offset_mps"])), minus("%.2f" % (100 * th["current"][0]["north_mps"])),
        minus("%.2f" % (100 * th["current"][0]["east_mps"])), lrt["navigation_error_m"]["before"]["rms"]))
    w("to %.1f m RMS and the mapped isobath's p95 from %.0f m to %.1f m, against %.0f m with" % (
        lrt["navigation_error_m"]["after"]["rms"], cc["lr"]["p95_m"], cc["lr_ties"]["p95_m"], cc["lr_lsq"]["p95_m"]))
    w("`--no-ties`. The speed scale is sought within ±25 % (`maxSpeedScale`): unbounded, the")
    w("solver could fall to a scale near −1, which shrinks the whole track to a point where")
    w("every tie holds; a scale that ends on the bound is named undetermined and held at zero.\n")
    w("    afm correct-nav runs/lr -o runs/lr_ties --json lr_ties.json\n")

    # Ties alone: the same launch-and-recovery run, its fixes withheld.
    no_fixes = os.path.join(OUT, "no_fixes.csv")
    with open(no_fixes, "w") as f:
        f.write("t,north,east,sigma_m\n")
    ta = correct_nav("lr", "lr_ties_alone", "--fixes", no_fixes)
    cc_ta = zone_compare("lr_ties_alone")
    tn, te = param(ta, "current north"), param(ta, "current east")
    w("With no fix at all (`--fixes` naming a file that holds none) only the ties are left.")
    w("They hold whatever the map's rotation and scale are, so the report names %s" % join_names(ta["undetermined"]))
    w("undetermined (rank %d of %d) and holds them at zero before any numerical test (models.md" % (ta["rank"], ta["parameters_asked"]))
    w("says why). The current comes from %d ties alone: %s cm/s N and %s cm/s E ± %s, against" % (
        ta["ties"], minus("%.2f" % (100 * tn["value"])), minus("%.2f" % (100 * te["value"])), sig1(100 * max(tn["sigma"], te["sigma"]))))
    w("the true %s and %s; it is the current in the dead-reckoned map's frame, R(−δψ)·c/(1 + k)," % (
        minus("%.1f" % (100 * cur_n)), minus("%.1f" % (100 * cur_e))))
    w("which the uncorrected heading bias and speed scale turn and stretch. The map's p95 falls")
    w("from %.0f m to %.0f m (median %.0f m to %.0f m); what is left is the rotation and scale no" % (
        cc["lr"]["p95_m"], cc_ta["p95_m"], cc["lr"]["median_m"], cc_ta["median_m"]))
    w("tie can see.\n")
    w("    printf 't,north,east,sigma_m\\n' > no_fixes.csv")
    w("    afm correct-nav runs/lr -o runs/lr_ties_alone --fixes no_fixes.csv --json ties_alone.json\n")

    # A stronger case: larger errors, hourly fixes, the vehicle's default side-slip.
    strong_sets = ["compass_bias_noise=2.5", "speed_scale_noise=-0.03", "speed_bias_noise=0",
                   "real_current_north=0.015", "real_current_east=0.026", "gps_surface_every=3600"]
    simulate("strong", mission, *strong_sets)
    srep = {"strong_lsq": correct_nav("strong", "strong_lsq", "--no-ties", *asked),
            "strong_lin": correct_nav("strong", "strong_lin", "--method", "linear"),
            "strong_ties": correct_nav("strong", "strong_ties", *asked)}
    scc = {name: zone_compare(name) for name in ("strong", "strong_lsq", "strong_lin", "strong_ties")}
    rep.update(srep)
    rep["strong"] = None
    cc.update(scc)
    s_scale = mission_value("strong", "speed_scale_noise")
    s_cn, s_ce = mission_value("strong", "real_current_north"), mission_value("strong", "real_current_east")
    s_true_k = 1 / (1 + s_scale) - 1
    srows = [row("as flown (navigator reset at each fix)", "strong"),
             row("`--method lsq --no-ties`", "strong_lsq"),
             row("`--method linear`", "strong_lin"),
             row("`--method lsq` with relocation ties (%d ties)" % srep["strong_ties"]["ties"], "strong_ties")]
    w("**A stronger case.** The same mission with the compass %s, the speed log reading" % minus("%+.1f°" % mission_value("strong", "compass_bias_noise")))
    w("%.0f %% low (`speed_scale_noise=%s`, so k = 1/(1 %s %.2f) − 1 = %s), no speed-log offset, a" % (
        -100 * s_scale, minus("%g" % s_scale), "−" if s_scale < 0 else "+", abs(s_scale), minus("%+.2f %%" % (100 * s_true_k))))
    w("current of %.0f cm/s (%s N, %s E), a GPS fix every hour (%s fixes) and the vehicle's" % (
        100 * math.hypot(s_cn, s_ce), minus("%.1f" % (100 * s_cn)), minus("%.1f" % (100 * s_ce)), words(srep["strong_lsq"]["fixes"])))
    w("default side-slip. The true heading bias is %s.\n" % deg(-mission_value("strong", "compass_bias_noise"), 1))
    w(table(["run", "δψ ± 1σ", "speed-log error ± 1σ", "current N, E ± 1σ (cm/s)", "nav. error RMS, max",
             "mapped 7 m isobath to the truth: median, p95"], srows))
    w("")
    w("    afm simulate %s --terrain basin.afmtin -o runs/strong %s" % (mission, " ".join("--set " + x for x in strong_sets)))
    w("    afm correct-nav runs/strong -o runs/strong_lsq --no-ties --params heading,scale,current --json strong_lsq.json")
    w("    afm correct-nav runs/strong -o runs/strong_lin --method linear --json strong_lin.json")
    w("    afm correct-nav runs/strong -o runs/strong_ties --params heading,scale,current --json strong_ties.json\n")
    sl = srep["strong_lsq"]
    w("Hourly fixes far apart along the track pin the heading bias down to %s ± %.2f° and the" % (
        minus("%.2f°" % sl["theta"]["heading_bias_deg"]), math.degrees(param(sl, "heading bias")["sigma"])))
    w("scale to %s; the corrected isobath lies within %.1f m (p95) of the truth, where the" % (
        minus("%.2f %%" % (100 * sl["theta"]["speed_scale"])), scc["strong_lsq"]["p95_m"]))
    w("flown one, reset every hour, was %.0f m off and the linear method leaves %.0f m. The" % (scc["strong"]["p95_m"], scc["strong_lin"]["p95_m"]))
    w("test `CliCorrectNav.AStrongerCaseWithHourlyFixesIsCorrectedToWithinTenMetres` checks it.\n")


class SweepStudy:
    """The summary of one of examples/NAME.sweep, flown over this page's TIN; writes its tables."""

    def __init__(self, name, w):
        self.name, self.w = name, w
        # The sweep file with its cases pointed at this page's mission and TIN.
        lines = []
        with open(os.path.join(ROOT, "examples", name + ".sweep")) as f:
            for line in f:
                words_ = line.split()
                if words_ and words_[0] == "case:":
                    words_[2] = os.path.join(ROOT, "examples", words_[2])
                    words_[3] = os.path.abspath(os.path.join(ROOT, BASIN))
                    line = " ".join(words_) + "\n"
                lines.append(line)
        sweep_file = os.path.join(OUT, name + ".sweep")
        with open(sweep_file, "w") as f:
            f.write("".join(lines))
        sweep_dir = os.path.join(OUT, "sweeps", name)
        shutil.rmtree(sweep_dir, ignore_errors=True)  # a fresh sweep, never one resumed from an older tree
        afm("--quiet", "sweep", sweep_file, "-o", sweep_dir)
        self.stats = {}
        with open(os.path.join(sweep_dir, "summary.csv")) as f:
            reader = csv.reader(f)
            header = next(reader)
            axes = header[1:header.index("metric")]
            for r in reader:
                row = dict(zip(header, r))
                self.stats[(row["case"], tuple(row[a] for a in axes), row["metric"])] = row

    def _row(self, setting, metric):
        return self.stats[(setting[0], tuple(setting[1]), metric)]

    def interval(self, setting, metric, scale=1.0, digits=2):
        r = self._row(setting, metric)
        fmt = "%." + str(digits) + "f"
        return (fmt + " [" + fmt + ", " + fmt + "]") % (scale * float(r["mean"]), scale * float(r["ci95_low"]),
                                                         scale * float(r["ci95_high"]))

    def spread(self, setting, metric, scale=1.0, digits=2):
        r = self._row(setting, metric)
        fmt = "%." + str(digits) + "f"
        return (fmt + "–" + fmt) % (scale * float(r["min"]), scale * float(r["max"]))

    def mean(self, setting, metric, digits=2):
        return ("%." + str(digits) + "f") % float(self._row(setting, metric)["mean"])

    def pct(self, setting):
        return "%.1f %%" % (100 * float(self._row(setting, "feature.recall")["mean"]))

    def table(self, rows_spec):
        """rows_spec: (label, case, the axes' values) per row."""
        rows = []
        for label, case, values in rows_spec:
            setting = (case, values)
            rows.append([label, self._row(setting, "feature.recall")["n"],
                         self.interval(setting, "feature.recall", 100, 1) + " %",
                         self.spread(setting, "feature.recall", 100, 1) + " %",
                         self.interval(setting, "feature.precision"),
                         self.interval(setting, "contour.completeness")])
        self.w(table(["setting", "runs", "recall", "recall, min–max", "precision", "zone completeness"], rows))
        self.w("")
        self.w("    afm sweep examples/%s.sweep -o sweeps/%s" % (self.name, self.name))
        self.w("")


def main():
    global BASIN
    os.makedirs(os.path.join(OUT, "runs"), exist_ok=True)
    afm("import", "data/synthetic/charles_basin.xyz", "-o", BASIN)
    page = []
    w = page.append
    w("# Results\n")
    w("What afm's examples produce on the bundled synthetic basin")
    w("(`afm import data/synthetic/charles_basin.xyz -o basin.afmtin`), seed 1. This page is")
    w("written by `scripts/results.sh`, which runs every experiment below (about two and a half minutes)")
    w("and takes each figure from the runs' `summary.json`, `hits.csv` and `track.csv` or from")
    w("`afm metrics`, `afm correct-nav` and `afm contour-compare`; the command under each")
    w("table reruns its rows. Recall is the share of the")
    w("true feature cells (the 10 m cells the true 7 m isobath crosses inside the zone) that")
    w("the vehicle mapped; precision the share of its mapped cells that are true ones.")
    w("These figures come from the terrain trench_finder was tuned on; the terrain suite below")
    w("(and [suite.md](suite.md)) judges it on terrains it was never tuned on, over many seeds.\n")
    suite_section(w)

    # ---------------------------------------------------------------- §4.1.1
    tf, tf_cmd = simulate("appendix_a", APPENDIX)
    lm8, lm8_cmd = simulate("lawnmower_8h", "examples/lawnmower_baseline.msn", "mission_timer.time=28800",
                            "setpoint.time=28800")
    lmall, lmall_cmd = simulate("lawnmower_whole_zone", "examples/lawnmower_baseline.msn",
                                "mission_timer.time=280000", "setpoint.time=280000")
    m_tf = metrics("appendix_a", "--baseline", run_dir("lawnmower_whole_zone"))
    m_lm8 = metrics("lawnmower_8h")
    f = tf["metrics"]["feature"]
    vs = m_tf["versus_baseline"]
    reached = m_tf["metrics"]["reached"]["0.95"]
    w("## trench_finder against the lawnmower (thesis §4.1.1)\n")
    w("The appendix A mission as printed — trench_finder on the 7 m contour, LBL navigation with")
    w("3 ms timing noise, 1 m/s — against the same vehicle flying 10 m lawnmower lanes along the")
    w("zone's long axis, mapped from its pings with the same detector and cells")
    w("(`detect_thresh 7` in `examples/lawnmower_baseline.msn`).\n")
    def versus_row(label, name, summary, evaluation):
        ff = summary["metrics"]["feature"]
        by6 = found_by(name, SIX_H)
        r95 = evaluation["reached"]["0.95"]
        return [label, ff["true_cells"], "%d (%s)" % (by6, pct(by6 / ff["true_cells"])), "%d (%s)" % (ff["found"], pct(ff["recall"])),
                "%.2f" % ff["precision"] if ff["mapped_cells"] else "–", km(summary["metrics"]["path_length_m"]),
                "%s, %s" % (hours(r95["t_s"]), km(r95["path_m"])) if r95 else "never"]

    rows = [versus_row("trench_finder, 6 h 40 min (appendix A)", "appendix_a", tf, m_tf["metrics"]),
            versus_row("lawnmower, 8 h", "lawnmower_8h", lm8, m_lm8["metrics"]),
            versus_row("lawnmower, the whole zone (78 h)", "lawnmower_whole_zone", lmall, m_tf["baseline"])]
    w(table(["run", "true cells", "found in 6 h", "found at the end", "precision", "path", "95 % recall at"], rows))
    w("")
    w("    " + tf_cmd)
    w("    " + lm8_cmd)
    w("    " + lmall_cmd)
    w("    afm metrics runs/appendix_a --truth basin.afmtin --baseline runs/lawnmower_whole_zone\n")
    at = vs["at_baseline_found"]
    w("trench_finder reaches 95 %% of the true cells after %s over %s of track. The lawnmower never" % (hours(reached["t_s"]), km(reached["path_m"])) if reached else "trench_finder does not reach 95 % of the true cells.")
    w("does: its lanes cross the contour only where they meet it, so a stretch of contour that runs")
    w("along a lane's cell row between two lanes is never crossed, and even after combing the")
    w("whole zone (%s) it has found %d cells (%s). To find as many as that, trench_finder needs %s," % (km(lmall["metrics"]["path_length_m"]), at["found"], pct(vs["baseline_recall"]), km(at["path_m"])))
    w("%s of the lawnmower's %s (`at_baseline_found.path_ratio` %.3f). The thesis reports" % (pct(at["path_ratio"]), km(at["baseline_path_m"]), at["path_ratio"]))
    w("trench_finder mapping the whole feature in 5 h over 14.3 km, and the 8 h lawnmower covering")
    w("27.5 km and two thirds of the feature; in this basin the 8 h lawnmower, starting at the zone's")
    w("southern edge, ends before its lanes reach the main trench.\n")
    w("How trench_finder follows a contour — crossing it back and forth and marking the cells")
    w("between successive crossings — is described in [models.md](models.md#trench_finder);")
    w("`contour_tracking 0` gives the thesis' cell-by-cell follow:\n")
    cbc, cbc_cmd = simulate("appendix_a_cell_by_cell", APPENDIX, "trench_finder.contour_tracking=0")
    nob, nob_cmd = simulate("appendix_a_no_buffer", APPENDIX, "trench_finder.track_buffer=0")
    rows = []
    for label, name, s in (("contour tracking (default)", "appendix_a", tf), ("tracking, no chord buffer (`track_buffer 0`)", "appendix_a_no_buffer", nob),
                           ("cell by cell (`contour_tracking 0`)", "appendix_a_cell_by_cell", cbc)):
        ff = s["metrics"]["feature"]
        rows.append([label, "%d (%s)" % (found_by(name, SIX_H), pct(found_by(name, SIX_H) / ff["true_cells"])), pct(ff["recall"]), "%.2f" % ff["precision"],
                     "%.1f" % ff["found_per_km"], pct(ff["time_on_target_share"])])
    w(table(["follow", "found in 6 h", "recall at the end", "precision", "found per km", "time on target"], rows))
    w("")
    w("    " + nob_cmd)
    w("    " + cbc_cmd + "\n")
    w("The 1 m buffer about each chord buys recall with precision: the chord between two")
    w("crossings is uncertain by about the navigation error (%.1f m RMS here), and a contour that" % tf["metrics"]["navigation_error_m"]["rms"])
    w("clips the corner of a cell beside the chord is only found with it.\n")

    # ---------------------------------------------------------------- the mapped isobath
    w("## The isobath the vehicle mapped\n")
    w("`afm contour` draws the 7 m isobath of the appendix A run from what the vehicle knew —")
    w("its navigated positions and filtered depths — and `afm contour-compare` judges it against")
    w("the TIN's isobath, at the IHO S-44 order 1a tolerance for 7 m (5 m + 5 % of the depth =")
    w("5.35 m):\n")
    recon = os.path.join(OUT, "appendix_a_7m.gpkg")
    afm("contour", run_dir("appendix_a"), "--level", "7", "--method", "both", "-o", recon)
    rows = []
    for method in ("edgels", "grid"):
        c = json.loads(afm("contour-compare", recon, "--truth", BASIN, "--level", "7", "--method", method))
        a2b, b2a = c["recon_to_truth"], c["truth_to_recon"]
        rows.append(["`%s`" % method, km(a2b["length_m"]), "%.1f m" % a2b["mean_m"], "%.1f m" % a2b["p95_m"], "%.1f m" % b2a["p95_m"],
                     "%.1f m" % c["hausdorff_m"], pct(c["completeness"]), pct(c["correctness"]), c["signed"]["shoal_violations"] if c.get("signed") else "–"])
    w(table(["method", "length", "mean distance to the truth", "p95 to the truth", "p95 of the truth to it", "Hausdorff",
             "completeness", "correctness", "shoal-side violations"], rows))
    w("")
    w("    afm contour runs/appendix_a --level 7 --method both -o appendix_a_7m.gpkg")
    w("    afm contour-compare appendix_a_7m.gpkg --truth basin.afmtin --level 7 --method edgels\n")
    w("Edgels are the crossings of 7 m between successive pings, chained into lines; `grid` is")
    w("marching squares over the mean depth of the visited cells. The edgels lie within a few")
    w("metres of the true line (the navigation error is %.1f m RMS); the grid line is only as good" % tf["metrics"]["navigation_error_m"]["rms"])
    w("as the cells the vehicle sampled on both sides of it, and contour tracking samples a narrow")
    w("band. Completeness is the share of the true line with a mapped line within T of it.\n")
    figs = os.path.join(ROOT, "docs", "figures")
    os.makedirs(figs, exist_ok=True)
    afm("plot", run_dir("appendix_a"), "--truth", BASIN, "-o", os.path.join(figs, "appendix_a.png"))
    afm("plot", run_dir("lawnmower_8h"), "--truth", BASIN, "-o", os.path.join(figs, "lawnmower_8h.png"))
    w("![The appendix A run: tracks over the true isobaths, the maps, the feature-hits curve and the navigation error](figures/appendix_a.png)\n")
    w("![The 8 h lawnmower](figures/lawnmower_8h.png)\n")
    w("    afm plot runs/appendix_a --truth basin.afmtin -o appendix_a.png\n")

    # ---------------------------------------------------------------- §4.2
    w("## Navigation and currents (thesis §4.2)\n")
    w("The appendix A mission with each error of chapter 4. Under dead reckoning the map is")
    w("drawn where the vehicle believes it is, so recall against the true cells falls as the")
    w("error grows; whether the vehicle keeps contact with the feature shows in when it mapped")
    w("its last new cell and in the share of time it spent over true feature cells (its true")
    w("position, whatever it believed).\n")
    def metres(m):
        return km(m) if m >= 1000 else "%.1f m" % m

    def nav_row(label, name, s):
        ff = s["metrics"]["feature"]
        e = s["metrics"]["navigation_error_m"]
        h = hits(name)
        return [label, "%s, %s" % (metres(e["rms"]), metres(e["final"])), ff["mapped_cells"], hours(h[-1][0]) if h else "–",
                pct(ff["recall"]), pct(ff["time_on_target_share"])]

    cases = [
        ("LBL, 3 ms timing noise (appendix A)", "appendix_a", None),
        ("LBL and a 10 cm/s easterly current", "tf_lbl_current_east", ["real_current_east=0.10"]),
        ("compass bias −1.88°, dead reckoning", "tf_heading_bias", ["nav_mode=dead_reckoning", "compass_bias_noise=-1.88"]),
        ("speed-log bias +17 cm/s, dead reckoning", "tf_speed_bias", ["nav_mode=dead_reckoning", "speed_bias_noise=0.17"]),
        ("15 cm/s current to the south, dead reckoning", "tf_current_south", ["nav_mode=dead_reckoning", "real_current_north=-0.15"]),
        ("15 cm/s current to the east, dead reckoning", "tf_current_east", ["nav_mode=dead_reckoning", "real_current_east=0.15"]),
    ]
    rows = []
    cmds = []
    for label, name, sets in cases:
        if sets is None:
            s = tf
        else:
            s, cmd = simulate(name, APPENDIX, *sets)
            cmds.append(cmd)
        ff = s["metrics"]["feature"]
        dur = s["metrics"]["duration_s"]
        rows.append(nav_row(label, name, s))
    comb, comb_cmd = simulate("tf_combined", "examples/tf_combined.msn")
    comb11, comb11_cmd = simulate("tf_combined_as_printed", "examples/tf_combined.msn", "real_current_east=0.11")
    cmds += [comb_cmd, comb11_cmd]
    for label, name, s in (("combined: −1.1°, +5 cm/s, 0.4 cm/s N and 1.1 cm/s E, 8 h 20 min", "tf_combined", comb),
                           ("the same with 11 cm/s E, as the text prints it", "tf_combined_as_printed", comb11)):
        rows.append(nav_row(label, name, s))
    w(table(["case", "navigation error: RMS, at the end", "cells mapped", "last new cell", "recall (true cells)", "time on target"], rows))
    w("")
    for c in cmds:
        w("    " + c)
    w("")
    hourly = [mapped_between("tf_combined", h * 3600, (h + 1) * 3600) for h in range(int(comb["metrics"]["duration_s"] // 3600) + 1)]
    w("In the combined case the vehicle keeps mapping the feature through the mission — new")
    w("feature cells in each hour: %s (the last entry is the mission's final %.0f min) — while" % (", ".join(str(x) for x in hourly), (comb["metrics"]["duration_s"] % 3600) / 60))
    w("its dead-reckoned position drifts %.0f m away from" % comb["metrics"]["navigation_error_m"]["final"])
    w("the truth: it follows the contour it senses, and as the drift shifts its map it goes round")
    w("the feature again, as the thesis describes (figures 4-24 to 4-26). The thesis prints the")
    w("easterly current as 11 cm/s, but its figure 4-24 shows a dead-reckoning error of about")
    w("350 m at the end; 11 cm/s would drift the estimate by %s in that time (last row), while" % km(comb11["metrics"]["navigation_error_m"]["final"]))
    w("1.1 cm/s gives %.0f m. With 11 cm/s the vehicle's believed position runs out of the zone's" % comb["metrics"]["navigation_error_m"]["final"])
    w("western edge again and again while it follows the contour, and after about three hours")
    w("it is carried off the basin.\n")

    # ---------------------------------------------------------------- §4.2, corrected after the mission
    correct_nav_section(w)

    # ---------------------------------------------------------------- §4.3
    def sweep_study(name):
        return SweepStudy(name, w)
    w("## Parameter sensitivity (thesis §4.3)\n")
    w("Each row is the appendix A mission with the settings its table names changed, flown with")
    w("seeds 1 to 20 by `afm sweep` from the sweep file under the table")
    w("(`examples/chapter4*.sweep`; settings that change together, such as region mapping's")
    w("detector and follow mode, are the cases of a sweep file, each with settings of its own).")
    w("Each figure is the mean of the runs with its 95 % interval (Student's t), beside the")
    w("spread of recall over the runs; zone completeness is the share of the true isobath inside")
    w("the zone that the run's contour matches within the IHO S-44 order 1a tolerance, as")
    w("`afm metrics` reports it.\n")
    w("### Map cell size, 2 h 40 min (§4.3.1)\n")
    cells = sweep_study("chapter4")
    cells.table([("5 m cells", "basin", ("9600", "9600", "5")), ("10 m cells", "basin", ("9600", "9600", "10")),
                 ("20 m cells", "basin", ("9600", "9600", "20"))])
    c5, c20 = ("basin", ("9600", "9600", "5")), ("basin", ("9600", "9600", "20"))
    w("Contour tracking follows the contour at the same pace whatever the cells, so the share of")
    w("the true cells found in the same time changes by a few points while their number changes")
    w("fourfold: %s of the %s true 5 m cells are found, %s of the %s 20 m ones."
      % (cells.pct(c5), cells.mean(c5, "feature.true_cells", 0), cells.pct(c20), cells.mean(c20, "feature.true_cells", 0)))
    w("Small cells map the outline finer but less precisely (the chord's 1 m buffer and the")
    w("navigation error are a larger part of a 5 m cell: precision %s against %s), large cells"
      % (cells.mean(c5, "feature.precision"), cells.mean(c20, "feature.precision")))
    w("coarser and more precisely.\n")
    w("### Contour against region (§4.3.2)\n")
    mode = sweep_study("chapter4_mode")
    mode.table([("contour (appendix A)", "contour", ()), ("region: deeper than 7 m", "region", ())])
    w("In region mode the feature is the area inside the contour; its cells are visited one by")
    w("one, and the true cells are the region's: %s of them in the mission's time, at a" % mode.pct(("region", ())))
    w("precision of %s.\n" % mode.mean(("region", ()), "feature.precision"))
    w("### A feature cut by the zone boundary (§4.3.3)\n")
    zone = sweep_study("chapter4_zone")
    zone.table([("the whole zone", "whole", ()), ("zone ending at east 1200 m, through the main trench", "cut", ())])
    w("Where the contour leaves the zone, the vehicle goes back to where it picked the contour")
    w("up and follows it the other way, so the cut costs no recall: %s of the cut feature's" % zone.pct(("cut", ())))
    w("true cells are found, against %s of the whole one's.\n" % zone.pct(("whole", ())))
    w("### Waypoint ranking on the 6 m contour (§4.3.4)\n")
    w("With contour tracking the ranking only chooses where to pick a contour up again; in the")
    w("thesis' cell-by-cell follow (`contour_tracking 0`) it chooses every step:\n")
    rank = sweep_study("chapter4_ranking")
    rank.table([("LOOKUP, tracking", "contour_6m", ("1", "lookup")),
                ("DIRECTIONAL, tracking", "contour_6m", ("1", "directional")),
                ("LOOKUP, cell by cell", "contour_6m", ("0", "lookup")),
                ("DIRECTIONAL, cell by cell", "contour_6m", ("0", "directional"))])
    lt, dt = ("contour_6m", ("1", "lookup")), ("contour_6m", ("1", "directional"))
    lc, dc = ("contour_6m", ("0", "lookup")), ("contour_6m", ("0", "directional"))
    w("With tracking the two rankings find the same share of the contour (%s and %s);" % (rank.pct(lt), rank.pct(dt)))
    w("cell by cell, where every step is the ranking's, the directional table, which favours")
    w("progress along the heading, finds a little more (%s against %s), and both find less" % (rank.pct(dc), rank.pct(lc)))
    w("than half of what tracking does.\n")
    w("### Cost-function ranking, W = α·d² + β·|Δψ| (eq. 4.1), cell by cell\n")
    cost = sweep_study("chapter4_cost")
    cost.table([("α:β = 1:1", "cost_1_1", ()), ("α:β = 50:1", "cost_50_1", ()), ("α:β = 1:50", "cost_1_50", ())])
    w("Weighting the turn (α:β = 1:50) finds the most of the contour, %s against %s with" % (cost.pct(("cost_1_50", ())), cost.pct(("cost_1_1", ()))))
    w("1:1; weighting the distance (50:1) finds %s, its interval overlapping that of 1:1.\n" % cost.pct(("cost_50_1", ())))
    w("### Adjacency radius (§4.3.5), cell by cell\n")
    adj = sweep_study("chapter4_adjacency")
    r1, r2 = ("cell_by_cell", ("1",)), ("cell_by_cell", ("2",))
    adj.table([("radius 1", r1[0], r1[1]), ("radius 2", r2[0], r2[1])])
    w("A wider radius makes more candidates about each feature cell: more of the band beside the")
    w("contour is visited, and more of the contour is found for the distance run (%s true cells" % adj.mean(r2, "feature.found_per_km", digits=1))
    w("per km with radius 2 against %s with radius 1).\n" % adj.mean(r1, "feature.found_per_km", digits=1))

    # ---------------------------------------------------------------- real surveys
    w("## Real surveys\n")
    w("The same comparison on two of the surveys bundled in `data/`, each trench_finder run")
    w("against a lawnmower over the same zone mapped with the same detector and cells; the")
    w("lawnmower is flown long enough to comb its whole zone.\n")
    pts = os.path.join(OUT, "portsmouth.afmtin")
    bos = os.path.join(OUT, "boston.afmtin")
    afm("import", "data/portsmouth_harbor_sh2007/sh2007.bag", "--max-edge-m", "1.5", "-o", pts)
    gpkg = "data/boston_harbor_enc/boston_harbor_enc_layers_utm19n.gpkg"
    afm("import", "data/boston_harbor_enc/boston_harbor_enc_points_utm19n.xyz", "--s-srs", "EPSG:32619", "--clip",
        gpkg + ":DEPARE", "--clip", gpkg + ":DRGARE", "--exclude", gpkg + ":LNDARE", "-o", bos)
    saved = BASIN
    rows = []
    cmds = []
    for label, tin, tf_msn, lm_msn, lm_time in (
            ("Portsmouth Harbor, 15 m contour, 5 m cells, 2 h", pts, "examples/portsmouth_trench_finder.msn",
             "examples/portsmouth_lawnmower.msn", 50000),
            ("Boston main ship channel, 10 m contour, 10 m cells, 4 h", bos, "examples/boston_trench_finder.msn",
             "examples/boston_lawnmower.msn", 400000)):
        BASIN = tin
        key = os.path.basename(tf_msn).split("_")[0]
        s_tf, c1 = simulate(key + "_tf", tf_msn)
        s_lm, c2 = simulate(key + "_lawnmower_whole_zone", lm_msn, "mission_timer.time=%d" % lm_time)
        ev = json.loads(afm("metrics", run_dir(key + "_tf"), "--truth", tin, "--baseline", run_dir(key + "_lawnmower_whole_zone")))
        v = ev["versus_baseline"]
        ff = s_tf["metrics"]["feature"]
        fl = s_lm["metrics"]["feature"]
        same = ("%s against %s (%s)" % (km(v["path_m"]), km(v["baseline_path_m"]), pct(v["path_ratio"])) if v.get("path_ratio") is not None
                else "the lawnmower never does")
        ab = v["at_baseline_found"]
        other = ("%s against %s (%s)" % (km(ab["path_m"]), km(ab["baseline_path_m"]), pct(ab["path_ratio"])) if ab.get("path_ratio") is not None
                 else "trench_finder does not, in its time")
        rows.append([label, ff["true_cells"], "%d (%s), %.2f" % (ff["found"], pct(ff["recall"]), ff["precision"]), km(s_tf["metrics"]["path_length_m"]),
                     "%d (%s), %.2f" % (fl["found"], pct(fl["recall"]), fl["precision"]), km(s_lm["metrics"]["path_length_m"]), same, other])
        cmds += [c1.replace("basin.afmtin", key + ".afmtin"), c2.replace("basin.afmtin", key + ".afmtin")]
    BASIN = saved
    w(table(["survey", "true cells", "trench_finder: found, precision", "its path", "lawnmower: found, precision", "its path",
             "path to find as many as trench_finder", "path to find as many as the lawnmower"], rows))
    w("")
    for c in cmds:
        w("    " + c)
    w("")
    w("Paths are trench_finder's against the lawnmower's. The TINs are imported as the")
    w("examples' headers say. Where both find as many cells, trench_finder does it over a small")
    w("part of the lawnmower's path; on the Boston chart the lawnmower, combing the whole square")
    w("for 400 km, ends with more of the contour than trench_finder finds in 4 h. trench_finder loses the")
    w("contour more often than on the synthetic basin: Portsmouth's 15 m isobath breaks into")
    w("many small rings over the 0.5 m multibeam grid, and the chart's channel edge is a steep")
    w("dredged slope drawn from sparse soundings, where a crossing at 45° runs quickly into")
    w("deep water; each loss costs a search for the contour again.\n")

    # ---------------------------------------------------------------- navigation error growth
    w("## Navigation error growth (thesis chapter 4)\n")
    w("The appendix A vehicle and zone flown as the 10 m lawnmower for 3 h (`examples/nav_*.msn`),")
    w("|true − navigated| from `track.csv`:\n")
    nav = [("LBL, 3 ms timing noise", "nav_lbl_3ms"), ("LBL and a 10 cm/s easterly current", "nav_lbl_current_east"),
           ("compass bias −1.88°, dead reckoning", "nav_heading_bias"), ("speed-log bias +17 cm/s, dead reckoning", "nav_speed_bias"),
           ("15 cm/s current to the south, dead reckoning", "nav_current_south"), ("15 cm/s current to the east, dead reckoning", "nav_current_east"),
           ("combined: −1.1°, +5 cm/s, 0.4 cm/s N and 11 cm/s E", "nav_combined")]
    rows = []
    for label, name in nav:
        s, _ = simulate(name, "examples/%s.msn" % name)
        e = s["metrics"]["navigation_error_m"]
        rows.append([label, "`%s`" % name, "%.2f m" % error_at(name, 3600), "%.2f m" % error_at(name, 7200), "%.2f m" % error_at(name, 10800),
                     "%.2f m" % e["rms"], "%.2f m" % e["max"]])
    w(table(["case", "example", "after 1 h", "after 2 h", "after 3 h", "RMS", "max"], rows))
    w("")
    w("    afm simulate examples/nav_current_east.msn --terrain basin.afmtin -o runs/nav_current_east\n")
    w("The bias errors follow the distance from the launch point, so over a lawnmower that")
    w("sweeps back and forth near it they grow slowly; on a track that moves away they grow")
    w("without bound. `tests/sim/NavErrorCasesTest.cpp` checks every row against these laws.")

    tmp = PAGE + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(page) + "\n")
    os.replace(tmp, PAGE)


if __name__ == "__main__":
    main()
