#!/usr/bin/env python3
"""Tables of the shorter-collision-phase measurement (scripts/measure_t1.sh; issue 20, item 3).

Usage: scripts/t1_tables.py OUT

For each rule (damped = the default, t1x10 = t_1 of 10 wave crossings, gammaq = gamma of
c / (4 R)) and grid point (R, eta): the mean over the seeds of eps_R, M_max / M_tot, the
fragment count and M_2 / M_1, each with its difference from the undamped run to 40
crossings over the combined standard error (as scripts/end_rule_tables.py), and from the
default rule; then per rule the steps it took against the default's, its ends and the
largest ledger error. A rule may replace the default when every grid quantity stays within
2 combined standard errors of the default's (the statistical error of a grid point).
"""
import math
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from end_rule_tables import QUANT, compare, load, mean_se  # noqa: E402

RULES = [("damped", "default rule"), ("t1x10", "t_1 = 10 x 2R/c"), ("gammaq", "gamma = c / (4R)")]


def main():
    ev = load(sys.argv[1])
    cdts = sorted({k[3] for k in ev})
    if not cdts:
        sys.exit("t1_tables: no finished runs in " + sys.argv[1])
    c = cdts[0]
    radii = sorted({k[0] for k in ev})
    etas = sorted({k[1] for k in ev})
    print(f"Cells: mean over the seeds; in brackets its difference from the undamped run to 40 crossings,")
    print(f"then from the default rule, over the combined standard error (c_dt = {c:g}).\n")
    print("| R (cm) | eta | rule | events | " + " | ".join(q[1] for q in QUANT) + " | crossings | steps |")
    print("|" + "---|" * (6 + len(QUANT)))
    worst = {r: [0.0, 0.0] for r, _ in RULES}
    for R in radii:
        for eta in etas:
            ref = (R, eta, "none", c)
            if ref in ev:
                cells = [fmt.format(mean_se([e[q] for e in ev[ref]])[0]) for q, _, fmt in QUANT]
                cr = [e["cross"] for e in ev[ref]]
                print(f"| {R:g} | {eta:g} | undamped | {len(ev[ref])} | " + " | ".join(cells) +
                      f" | {min(cr):.1f}-{max(cr):.1f} | {statistics.fmean(e['steps'] for e in ev[ref]):.0f} |")
            for rule, _ in RULES:
                key = (R, eta, rule, c)
                if key not in ev:
                    continue
                vs_ref = compare(ev, ref, key)
                vs_def = compare(ev, (R, eta, "damped", c), key) if rule != "damped" else None
                cells = []
                for i, (q, _, fmt) in enumerate(QUANT):
                    m = fmt.format(mean_se([e[q] for e in ev[key]])[0])
                    a = vs_ref[0][i].split(" ")[1] if vs_ref else "(-)"
                    b = (" " + vs_def[0][i].split(" ")[1]) if vs_def else ""
                    cells.append(f"{m} {a}{b}")
                if vs_ref:
                    worst[rule][0] = max(worst[rule][0], vs_ref[1])
                if vs_def:
                    worst[rule][1] = max(worst[rule][1], vs_def[1])
                cr = [e["cross"] for e in ev[key]]
                print(f"| {R:g} | {eta:g} | {rule} | {len(ev[key])} | " + " | ".join(cells) +
                      f" | {min(cr):.1f}-{max(cr):.1f} | {statistics.fmean(e['steps'] for e in ev[key]):.0f} |")
    print()
    base_steps = {(k[0], k[1]): sum(e["steps"] for e in v) for k, v in ev.items() if k[2] == "damped"}
    for rule, label in RULES:
        runs = {(k[0], k[1]): v for k, v in ev.items() if k[2] == rule}
        if not runs:
            continue
        common = [p for p in runs if p in base_steps]
        steps = sum(e["steps"] for p in common for e in runs[p])
        base = sum(base_steps[p] for p in common)
        allr = [e for v in runs.values() for e in v]
        ends = {}
        for e in allr:
            ends[e["end"]] = ends.get(e["end"], 0) + 1
        share = f"{steps / base:.3f} of the default's steps" if base else "no default runs to compare"
        print(f"- {rule} ({label}): {len(allr)} events, {share}; ends {ends}; "
              f"largest |z| against the undamped {worst[rule][0]:.2f}" +
              (f", against the default {worst[rule][1]:.2f}" if rule != "damped" else "") +
              f"; largest ledger error {max(e['maxerr'] for e in allr):.1e}; "
              f"breaks in phase 2: {sum(e['breaks2'] for e in allr)} of {sum(e['broken'] for e in allr)}")


if __name__ == "__main__":
    main()
