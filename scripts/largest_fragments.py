#!/usr/bin/python3
"""The largest fragment of each variant at a few values of eta, as a markdown table, from a
study's data/largest_fragments.csv and data/analysis.json (for the variants' names).
Usage: python3 scripts/largest_fragments.py docs/results/experiments/offcentre/data [eta ...]"""
import csv
import json
import os
import sys

data = sys.argv[1]
etas = [float(e) for e in sys.argv[2:]] or [0.6, 1.0, 1.5]
names = {}
a = json.load(open(os.path.join(data, "analysis.json")))
for k, v in enumerate(a.get("variants", [])):
    names[str(k)] = v.get("name") or v.get("label") or str(k)
rows = list(csv.DictReader(open(os.path.join(data, "largest_fragments.csv"))))


def f(x, d=3):
    return "n/a" if x in ("", None) else f"{float(x):.{d}g}"


print("| variant | eta | events | M_max/M_tot | speed (cm/s) | abs(spin) (rad/s) | direction (deg) |")
print("|---|---|---|---|---|---|---|")
for r in rows:
    if r["rank"] != "0" or not any(abs(float(r["eta"]) - e) < 1e-9 for e in etas):
        continue
    print(f"| {names.get(r['variant'], r['variant'])} | {f(r['eta'])} | {r['events']} | "
          f"{f(r['mass_fraction'])} ± {f(r['mass_fraction_se'], 2)} | {f(r['speed'])} ± {f(r['speed_se'], 2)} | "
          f"{f(r['spin'])} ± {f(r['spin_se'], 2)} | {f(r['angle_deg'])} ± {f(r['angle_deg_se'], 2)} |")
