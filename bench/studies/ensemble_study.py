#!/usr/bin/python3
"""Studies as ensembles: every setting one `icepd -ensemble_size N` run, every comparison judged
over the members (postprocess/ensemble_compare.py: the exact Mann-Whitney test and a bootstrap
interval of the difference of the medians), so a difference is called real only where it
exceeds fracture's own spread.

    python3 bench/studies/ensemble_study.py STUDY [STUDY ...] [--members N] [--ranks R] [--out DIR] [--fresh]
    python3 bench/studies/ensemble_study.py --list

Each setting runs as `mpiexec -n R build/bin/icepd -scene SCENE -ensemble_size N -output_dir
DIR/STUDY/LABEL -write_fields 0 -monitor_progress 0 OPTIONS` (members side by side, one rank
each; the default variation, s0 times 1 + 1e-4 k; a setting two studies share runs once).  Per setting the metrics as median [min - max]
(n); per setting after the first its difference from the first (the spacing series: from the previous, the next coarser): the median difference's 95 %
interval and p, and the verdict (beyond the spread when p < 0.05 and the interval excludes 0).
The sheets' load metrics come from load.csv (every 10th step) with a 10 ms running mean, as
postprocess/sheet_report.py reads them (summary.txt's body0_peak_N is the largest |F| of any
step and catches single-step contact spikes).  Writes DIR/STUDY/study.md and study.json and
prints the table; the load average is printed at the start and the end.  A benchmark, not a test.
"""
import argparse, json, os, subprocess, sys, time

import numpy as np

from icepd import ROOT
from icepd import fpb, stats as ec
from icepd.launch import loadavg, mpiexec
from icepd.results import table as read_csv
from icepd.series import running_mean

SHEET = [("peak_10ms_kN", "load peak, 10 ms mean (kN)"), ("peak_10ms_time_s", "its time (s)"),
         ("cracks_first_radial_time_s", "first radial crack (s)"), ("cracks_max_radial", "most radial cracks"),
         ("cracks_closed_time_s", "ring closed (s)"), ("broken_bonds", "broken bonds")]
SUB = [("sail_peak_kN", "the sail's peak, 10 ms mean, before 0.5 s (kN)"), ("sail_peak_time_s", "its time (s)"),
       ("sail_through_time_s", "the sail through: the load below 5 % of its peak (s)"),
       ("hull_peak_kN", "the hull's peak, 10 ms mean, from 0.5 s (kN)"), ("hull_peak_time_s", "its time (s)"),
       ("broken_bonds", "broken bonds")]
BEAM = [("supports_peak_kN", "peak, both lower supports (kN)"), ("supports_peak_time_s", "its time (s)"),
        ("first_break_kN", "load at the first broken bond (kN)"), ("broken_bonds", "broken bonds")]
STUDIES = {
    # the cylinder's spacing series
    # each spacing against the next coarser one: a trend only where every step exceeds the spread
    "cyl_spacing": ("the cylinder's spacing series (Table 1 ice, the preset at each spacing), each against the next coarser",
                    SHEET, [("dx = 0.05 m", "cylinder_penetration_dx050", []),
                            ("dx = 0.033 m", "cylinder_penetration_dx033", []),
                            ("dx = 0.025 m", "cylinder_penetration_dx025", [])], "previous"),
    "cyl_step": ("the step fraction on the cylinder at dx = 0.05 m", SHEET, [
        ("0.9 of the limit (preset)", "cylinder_penetration_dx050", []),
        ("0.6", "cylinder_penetration_dx050", ["-pd_dt_safety", "0.6"]),
        ("0.75", "cylinder_penetration_dx050", ["-pd_dt_safety", "0.75"])]),
    "cyl_precision": ("the bond kernel's precision on the cylinder at dx = 0.05 m", SHEET, [
        ("single (preset)", "cylinder_penetration_dx050", []),
        ("double", "cylinder_penetration_dx050", ["-pd_bond_precision", "double"])]),
    "cyl_sweep": ("the single-precision sweep's form on the cylinder at dx = 0.05 m: each pair once or from both ends", SHEET, [
        ("half (the preset's)", "cylinder_penetration_dx050", ["-pd_bond_sweep", "half"]),
        ("full", "cylinder_penetration_dx050", ["-pd_bond_sweep", "full"])]),
    "cyl_sweep_dx033": ("the single-precision sweep's form on the cylinder at dx = 0.033 m", SHEET, [
        ("half (the preset's)", "cylinder_penetration_dx033", ["-pd_bond_sweep", "half"]),
        ("full", "cylinder_penetration_dx033", ["-pd_bond_sweep", "full"])]),
    "sub_sweep": ("the single-precision sweep's form on the SUBOFF smoke sheet", SUB, [
        ("single, half", "submarine_surfacing_smoke", ["-pd_bond_precision", "single", "-pd_bond_sweep", "half"]),
        ("single, full", "submarine_surfacing_smoke", ["-pd_bond_precision", "single", "-pd_bond_sweep", "full"])]),
    "cyl_contact": ("the contact stiffness factor on the cylinder at dx = 0.05 m", SHEET, [
        ("0.25 (preset)", "cylinder_penetration_dx050", []),
        ("0.1", "cylinder_penetration_dx050", ["-contact_stiffness_factor", "0.1"]),
        ("0.5", "cylinder_penetration_dx050", ["-contact_stiffness_factor", "0.5"])]),
    "cyl_scatter": ("a strength scatter on the cylinder at dx = 0.05 m (the same mean s0)", SHEET, [
        ("none (the seed's model)", "cylinder_penetration_dx050", []),
        ("-pd_s0_scatter 0.1", "cylinder_penetration_dx050", ["-pd_s0_scatter", "0.1"])]),
    "cyl_compression": ("compressive bond failure on the cylinder at dx = 0.05 m (-pd_s0_compression_ratio)", SHEET, [
        ("none (the seed's model)", "cylinder_penetration_dx050", []),
        ("R = 5", "cylinder_penetration_dx050", ["-pd_s0_compression_ratio", "5"]),
        ("R = 8", "cylinder_penetration_dx050", ["-pd_s0_compression_ratio", "8"])]),
    "cyl_compression_dx033": ("compressive bond failure on the cylinder at dx = 0.033 m", SHEET, [
        ("none (the seed's model)", "cylinder_penetration_dx033", []),
        ("R = 5", "cylinder_penetration_dx033", ["-pd_s0_compression_ratio", "5"])]),
    "sub_compression": ("compressive bond failure on the SUBOFF smoke sheet", SUB, [
        ("none (the seed's model)", "submarine_surfacing_smoke", []),
        ("R = 5", "submarine_surfacing_smoke", ["-pd_s0_compression_ratio", "5"])]),
    "sub_step": ("the step fraction on the SUBOFF smoke sheet (mass scaled 400)", SUB, [
        ("0.6 of the limit (preset)", "submarine_surfacing_smoke", []),
        ("0.75", "submarine_surfacing_smoke", ["-pd_dt_safety", "0.75"]),
        ("0.9", "submarine_surfacing_smoke", ["-pd_dt_safety", "0.9"])]),
    "sub_precision": ("the bond kernel's precision on the SUBOFF smoke sheet", SUB, [
        ("double (preset)", "submarine_surfacing_smoke", []),
        ("single", "submarine_surfacing_smoke", ["-pd_bond_precision", "single"])]),
    "beam_table1": ("the main scene: the beam at dx = 0.04 m with Table 1's s0 = 0.0015", BEAM, [
        ("Table 1 (preset)", "four_point_bending_dx040", [])]),
    "beam_scatter": ("the calibrated beam at dx = 0.04 m, with and without a strength scatter (the same mean s0)", BEAM, [
        ("none (the seed's model)", "four_point_bending_calibrated_dx040", []),
        ("-pd_s0_scatter 0.1", "four_point_bending_calibrated_dx040", ["-pd_s0_scatter", "0.1"])]),
}


def member_metrics(d, keys):
    """A member's metrics: its summary.json's, and the load metrics from its load.csv."""
    s = json.load(open(os.path.join(d, "summary.json")))
    out = {k: s.get(k) for k, _ in keys}
    load = read_csv(os.path.join(d, "load.csv"))
    t = load["time_s"]
    if "peak_10ms_kN" in out and "body0_Fz_N" in load:
        f = running_mean(t, np.abs(load["body0_Fz_N"]), 0.01)
        i = int(np.argmax(f))
        out["peak_10ms_kN"], out["peak_10ms_time_s"] = f[i] / 1e3, t[i]
    if "sail_peak_kN" in out:  # SUBOFF: the sail's stage before 0.5 s, the hull's after
        f = running_mean(t, np.abs(load["body0_Fz_N"]), 0.01)
        early = np.nonzero(t < 0.5)[0]
        i = early[int(np.argmax(f[early]))]
        out["sail_peak_kN"], out["sail_peak_time_s"] = f[i] / 1e3, t[i]
        low = np.nonzero((np.arange(len(t)) > i) & (f < 0.05 * f[i]))[0]
        out["sail_through_time_s"] = t[low[0]] if len(low) else None
        late = np.nonzero(t >= 0.5)[0]
        if len(late):
            j = late[int(np.argmax(f[late]))]
            out["hull_peak_kN"], out["hull_peak_time_s"] = f[j] / 1e3, t[j]
    if "supports_peak_kN" in out:  # the beam's lower supports: bodies 0 and 1 push up
        f = np.abs(load["body0_Fz_N"] + load["body1_Fz_N"])
        i = int(np.argmax(f))
        out["supports_peak_kN"], out["supports_peak_time_s"] = f[i] / 1e3, t[i]
        ff = fpb.first_failure(d)  # the last state with every bond intact (icepd.fpb: one definition everywhere)
        out["first_break_kN"] = ff[0] / 1e3 if ff else None
    return out


def setting_dir(out, scene, opts):
    """A setting's folder, from its scene and options: studies that share a setting share its ensemble."""
    slug = "_".join(o.lstrip("-") for o in opts).replace("/", "_").replace(",", "_") or "preset"
    return os.path.join(out, scene, slug)


def fmt(x):
    return "%.4g" % x


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("studies", nargs="*")
    ap.add_argument("--members", type=int, default=8)
    ap.add_argument("--ranks", type=int, default=2)
    ap.add_argument("--out", default=os.path.join(ROOT, "output", "ensemble_study"))
    ap.add_argument("--fresh", action="store_true", help="run every setting again (by default a setting's finished ensemble of "
                    "the same size is reused: studies share their reference settings)")
    ap.add_argument("--list", action="store_true")
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "bin", "icepd"),
                    help="the icepd binary (a copy keeps a long study safe from a rebuild; default build/bin/icepd)")
    a = ap.parse_args()
    if a.list or not a.studies:
        for k, v in STUDIES.items():
            print("%-14s %s" % (k, v[0]))
        return
    bad = [s for s in a.studies if s not in STUDIES]
    if bad:
        sys.exit("ensemble_study: unknown study %s; --list shows them" % ", ".join(bad))
    if not 2 <= a.members <= 40:
        sys.exit("ensemble_study: --members %d: allowed 2 to 40" % a.members)
    icepd = a.exe
    mpi = mpiexec(a.ranks)
    for study in a.studies:
        title, keys, settings = STUDIES[study][:3]
        against = STUDIES[study][3] if len(STUDIES[study]) > 3 else "first"
        print("== %s: %s (load average %s)" % (study, title, loadavg()), flush=True)
        res = {"study": study, "title": title, "members": a.members, "settings": []}
        for label, scene, opts in settings:
            d = setting_dir(a.out, scene, opts)
            cmd = mpi + [icepd, "-scene", scene, "-ensemble_size", str(a.members), "-output_dir", d, "-write_fields", "0",
                         "-monitor_progress", "0"] + opts
            shown = "mpiexec -n %d build/bin/icepd -scene %s -ensemble_size %d%s" % (a.ranks, scene, a.members,
                                                                                    "".join(" " + o for o in opts))
            t0 = time.time()
            done = os.path.exists(os.path.join(d, "ensemble.json")) and json.load(open(os.path.join(d, "ensemble.json")))["members"] == a.members
            if a.fresh or not done:
                la0 = loadavg()
                p = subprocess.run(cmd, capture_output=True, text=True)
                if p.returncode not in (0, 3):
                    sys.exit("ensemble_study: %s failed (exit %d):\n%s" % (" ".join(cmd), p.returncode, p.stderr[-2000:]))
                print("  %s: %.0f s wall (load average %s then %s)" % (label, time.time() - t0, la0, loadavg()), flush=True)
            ens = json.load(open(os.path.join(d, "ensemble.json")))
            members = [os.path.join(d, m["folder"]) for m in ens["member_runs"] if m["ended_by"] == "end"]
            stopped = [m for m in ens["member_runs"] if m["ended_by"] not in ("end",)]
            vals = [member_metrics(m, keys) for m in members]
            res["settings"].append({"label": label, "command": shown, "folder": d, "wall_s": ens["wall_s"],
                                    "stopped": stopped, "values": {k: [v[k] for v in vals] for k, _ in keys}})
        # the table
        ref = lambda j: res["settings"][j - 1 if against == "previous" else 0]
        have = lambda v: len([x for x in v if x is not None]) >= 2
        tests = sum(1 for k, _ in keys for j, s in enumerate(res["settings"]) if j and have(s["values"][k]) and have(ref(j)["values"][k]))
        lines = ["### %s" % title[0].upper() + title[1:], "",
                 "n = %d members a setting (s0 x (1 + 1e-4 k)); median [min - max] (n where it happened); "
                 "against the %s setting: the median difference's 95 %% interval, p (exact Mann-Whitney) and the verdict "
                 "(beyond the spread: p < 0.05 and the interval excludes 0; with %d comparisons in the table about %.1f of them "
                 "pass p < 0.05 by chance, so a difference is strong only where p < 0.05/%d, Bonferroni)." % (
                     a.members, "previous" if against == "previous" else "first", tests, 0.05 * tests, tests), ""]
        head = "| metric | " + " | ".join(s["label"] for s in res["settings"]) + " |"
        lines += [head, "|" + "---|" * (len(res["settings"]) + 1)]
        res["judged"] = {}
        for k, name in keys:
            row = ["| %s" % name]
            for j, s in enumerate(res["settings"]):
                v = [x for x in s["values"][k] if x is not None]
                cell = "%s [%s - %s] (%d)" % (fmt(np.median(v)), fmt(min(v)), fmt(max(v)), len(v)) if v else "never (0 of %d)" % len(s["values"][k])
                if j > 0 and len(v) >= 2 and have(ref(j)["values"][k]):
                    r = ec.judge_values(k, ref(j)["values"][k], s["values"][k])
                    lo, hi = r["median_difference_ci95"]
                    strong = bool(r["differ_beyond_spread"] and r["p_value"] < 0.05 / max(tests, 1))
                    verdict = ("**beyond the spread, also after Bonferroni**" if strong else "beyond the spread at p < 0.05 only"
                               if r["differ_beyond_spread"] else "within the spread")
                    cell += "; %s to %s, p = %.2g: %s" % (fmt(lo), fmt(hi), r["p_value"], verdict)
                    res["judged"].setdefault(k, []).append({"setting": s["label"], "ci95": [lo, hi], "p": r["p_value"],
                                                            "differ": r["differ_beyond_spread"], "bonferroni": strong})
                row.append(cell)
            lines.append(" | ".join(row) + " |")
        lines += ["", "Commands (each an ensemble; wall time of the whole ensemble, %d rank(s)):" % a.ranks, ""]
        for s in res["settings"]:
            lines.append("- %s: `%s` (%.0f s%s)" % (s["label"], s["command"], s["wall_s"],
                                                   "; stopped by a guard: %s" % ", ".join("member %d (%s)" % (m["member"], m["ended_by"]) for m in s["stopped"])
                                                   if s["stopped"] else ""))
        lines.append("")
        text = "\n".join(lines)
        os.makedirs(os.path.join(a.out, study), exist_ok=True)
        open(os.path.join(a.out, study, "study.md"), "w").write(text)
        json.dump(res, open(os.path.join(a.out, study, "study.json"), "w"), indent=1)
        print(text, flush=True)
        print("(load average %s)" % loadavg())


if __name__ == "__main__":
    main()
