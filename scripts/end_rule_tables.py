#!/usr/bin/env python3
"""Tables of the end-of-run and time-step measurement (scripts/measure_end_rule.sh).

Usage: scripts/end_rule_tables.py OUT

Per event: eps_R = E_R / E_0, M_max / M_tot, the number of fragments, M_2 / M_1 (the
single-event moments without the largest fragment of each disc, as the study computes
them), the run length in wave crossings 2R/c, the largest ledger error, the steps.
Per grid point (R, eta): the mean over the seeds and its standard error. A variant agrees
with the reference when |mean - mean_ref| <= 2 x the combined standard error (the
statistical error of a grid point of that size), written as the difference over that error.
"""
import glob
import json
import math
import os
import statistics
import sys


def event(folder):
    s = json.load(open(os.path.join(folder, "summary.json")))
    d, r, o, l = s["derived"], s["run"], s["outcome"], s["ledger"]
    masses = {0: [], 1: []}
    for f in s["fragments"]:
        # body 0 = disc A, 1 = disc B; summary.json files written before issue 22 say "A" and "B".
        masses[{"A": 0, "B": 1}.get(f["body"], f["body"])].append(f["mass_g"])
    rest = []
    for body in masses.values():
        body.sort(reverse=True)
        rest += body[1:]
    M1 = sum(rest)
    M2 = sum(m * m for m in rest)
    all_m = masses[0] + masses[1]
    return {
        "eps_R": o["E_R_erg"] / d["E_0_erg"],
        "Mmax": max(all_m) / d["M_tot_g"],
        "nfrag": len(all_m),
        "M2M1": M2 / M1 if M1 > 0 else 0.0,
        "cross": r["t_sim_s"] / d["wave_time_s"],
        "p1cross": r["phase1"]["time_s"] / d["wave_time_s"],
        "end": r["end"],
        "maxerr": l["max_rel_error"],
        "steps": r["steps"],
        "wall": r.get("wall_s", 0.0),
        "breaks2": r["breaks_phase2"],
        "broken": o["broken"],
        "folder": folder,
        "wave": d["wave_time_s"],
        "first": r["first_contact_s"],
    }


def load(out):
    ev = {}
    for f in glob.glob(os.path.join(out, "R*_eta*_s*_*_c*")):
        if not os.path.exists(os.path.join(f, "summary.json")):
            continue
        name = os.path.basename(f)
        R, eta, seed, rule, c = name.split("_")
        key = (float(R[1:]), float(eta[3:]), rule, float(c[1:]))
        ev.setdefault(key, []).append(event(f))
    return ev


def mean_se(v):
    m = statistics.fmean(v)
    se = statistics.stdev(v) / math.sqrt(len(v)) if len(v) > 1 else float("nan")
    return m, se


QUANT = [("eps_R", "eps_R", "{:.4f}"), ("Mmax", "M_max/M_tot", "{:.3f}"), ("nfrag", "fragments", "{:.1f}"),
         ("M2M1", "M_2/M_1", "{:.2f}")]


def compare(ev, ref_key, var_key):
    """Cells 'mean (z)' of the variant, z = (mean - mean_ref) / combined SE."""
    a, b = ev.get(ref_key), ev.get(var_key)
    if not a or not b:
        return None
    cells, worst = [], 0.0
    for q, _, fmt in QUANT:
        ma, sa = mean_se([e[q] for e in a])
        mb, sb = mean_se([e[q] for e in b])
        se = math.sqrt(sa * sa + sb * sb)
        z = (mb - ma) / se if se > 0 else (0.0 if mb == ma else float("inf"))
        worst = max(worst, abs(z))
        cells.append(fmt.format(mb) + f" ({z:+.1f})")
    return cells, worst, len(b)


def main():
    out = sys.argv[1]
    ev = load(out)
    radii = sorted({k[0] for k in ev})
    etas = sorted({k[1] for k in ev})
    print("## The end of a run: default rule against undamped runs to 40 wave crossings\n")
    print("Cells: mean over the seeds of the default rule (relax = \"damped\", c_dt = 0.1) and, in brackets,")
    print("its difference from the undamped run to 40 crossings over the combined standard error.\n")
    print("| R (cm) | eta | events | " + " | ".join(q[1] for q in QUANT) + " | undamped: " +
          " | ".join(q[1] for q in QUANT) + " | crossings (damped) |")
    print("|" + "---|" * (4 + 2 * len(QUANT)))
    worst_all = 0.0
    for R in radii:
        for eta in etas:
            ref, var = (R, eta, "none", 0.1), (R, eta, "damped", 0.1)
            c = compare(ev, ref, var)
            if not c:
                continue
            cells, worst, n = c
            worst_all = max(worst_all, worst)
            refc = [fmt.format(mean_se([e[q] for e in ev[ref]])[0]) for q, _, fmt in QUANT]
            cr = [e["cross"] for e in ev[var]]
            print(f"| {R:g} | {eta:g} | {n} | " + " | ".join(cells) + " | " + " | ".join(refc) +
                  f" | {min(cr):.1f}-{max(cr):.1f} |")
    print(f"\nLargest |difference| / standard error over the table: {worst_all:.2f}.\n")
    for R in radii:
        d = [e for k, v in ev.items() if k[0] == R and k[2] == "damped" and k[3] == 0.1 for e in v]
        if not d:
            continue
        cr = sorted(e["cross"] for e in d)
        p1 = sorted(e["p1cross"] for e in d)
        ends = {}
        for e in d:
            ends[e["end"]] = ends.get(e["end"], 0) + 1
        print(f"- R = {R:g} cm, default rule: {len(d)} events, run length median {statistics.median(cr):.1f} "
              f"wave crossings (range {cr[0]:.1f}-{cr[-1]:.1f}), collision phase median {statistics.median(p1):.1f}; "
              f"ends: {ends}; breaks in phase 2: {sum(e['breaks2'] for e in d)} of {sum(e['broken'] for e in d)}; "
              f"largest ledger error {max(e['maxerr'] for e in d):.1e}")
    allc = sorted(e["cross"] for k, v in ev.items() if k[2] == "damped" and k[3] == 0.1 for e in v)
    if allc:
        print(f"- All radii: median run length {statistics.median(allc):.1f} wave crossings.\n")

    # When the undamped runs broke their beams: share of breaks and of E_R by 5, 10, 20 crossings after first contact.
    print("### When the beams break (undamped runs, counted from first contact)\n")
    print("| R (cm) | eta | breaks within 5 / 10 / 20 crossings | E_R within 5 / 10 / 20 crossings |")
    print("|---|---|---|---|")
    for R in radii:
        for eta in etas:
            runs = ev.get((R, eta, "none", 0.1))
            if not runs:
                continue
            nb = [0, 0, 0, 0]
            er = [0.0, 0.0, 0.0, 0.0]
            for e in runs:
                for line in open(os.path.join(e["folder"], "breaks.csv")).readlines()[1:]:
                    t, U = float(line.split(",")[0]), float(line.split(",")[-1])
                    x = (t - e["first"]) / e["wave"]
                    for i, lim in enumerate((5, 10, 20, 1e9)):
                        if x <= lim:
                            nb[i] += 1
                            er[i] += U
            if nb[3] == 0:
                continue
            print(f"| {R:g} | {eta:g} | " + " / ".join(f"{100 * n / nb[3]:.0f} %" for n in nb[:3]) + " | " +
                  " / ".join(f"{100 * x / er[3]:.0f} %" for x in er[:3]) + " |")

    print("\n## The time step: the default rule at several c_dt\n")
    print("Cells: mean over the seeds and, in brackets, the difference from the smallest c_dt measured at that R")
    print("over the combined standard error; then the largest ledger error and the mean steps per event.\n")
    for R in radii:
        cdts = sorted({k[3] for k in ev if k[0] == R and k[2] == "damped"})
        if len(cdts) < 2:
            continue
        ref_c = cdts[0]
        print(f"R = {R:g} cm, reference c_dt = {ref_c:g}:\n")
        print("| c_dt | eta | events | " + " | ".join(q[1] for q in QUANT) + " | largest ledger error | steps |")
        print("|" + "---|" * (5 + len(QUANT)))
        for c in cdts:
            worst_c = 0.0
            for eta in etas:
                r = compare(ev, (R, eta, "damped", ref_c), (R, eta, "damped", c))
                if not r:
                    continue
                cells, worst, n = r
                worst_c = max(worst_c, worst)
                runs = ev[(R, eta, "damped", c)]
                print(f"| {c:g} | {eta:g} | {n} | " + " | ".join(cells) +
                      f" | {max(e['maxerr'] for e in runs):.1e} | {statistics.fmean(e['steps'] for e in runs):.0f} |")
            print(f"| {c:g} | all | | largest \\|z\\| = {worst_c:.2f} | | | | | |")
        print()


if __name__ == "__main__":
    main()
