#!/usr/bin/python3
"""tau of F(m) ~ m^-tau of one body's fragments, from a published study's data (events.csv.gz,
fragments.csv.gz): the fragments of `--body` (0: disc A or the block; 1: disc B or the
projectile) of every event with eta in [--eta-lo, --eta-hi], in log bins of --per-decade per
decade, fitted by least squares in log-log between --lo and --hi polygons (by mass, with the
mean polygon mass). Prints tau and its standard error for a few windows: a window-stable value
is a power law, a drifting one is not.
Usage: python3 scripts/fragment_exponent.py docs/results/experiments/projectile/data --body 0"""
import argparse
import csv
import gzip
import math
import os

import numpy as np

ap = argparse.ArgumentParser()
ap.add_argument("data")
ap.add_argument("--body", type=int, default=0)
ap.add_argument("--eta-lo", type=float, default=0.7)
ap.add_argument("--eta-hi", type=float, default=1.0)
ap.add_argument("--per-decade", type=int, default=5)
a = ap.parse_args()

events = {}
with gzip.open(os.path.join(a.data, "events.csv.gz"), "rt") as f:
    for r in csv.DictReader(f):
        eta = float(r["eta_nominal"])
        if a.eta_lo - 1e-9 <= eta <= a.eta_hi + 1e-9:
            events[r["event"]] = r
masses, polys = [], []
with gzip.open(os.path.join(a.data, "fragments.csv.gz"), "rt") as f:
    for r in csv.DictReader(f):
        if r["event"] in events and int(r["body"]) == a.body:
            masses.append(float(r["mass"]))
            polys.append(int(r["polygons"]))
m = np.array(masses)
u = m.sum() / max(1, sum(polys))  # mean polygon mass (g)
n_ev = len(events)
print(f"{n_ev} events with {a.eta_lo} <= eta <= {a.eta_hi}, {len(m)} fragments of body {a.body}, polygon mass u = {u:.3g} g")
edges = np.logspace(math.log10(m.min()) - 1e-9, math.log10(m.max()) + 1e-9,
                    int(math.ceil(a.per_decade * math.log10(m.max() / m.min()))) + 1)
counts, _ = np.histogram(m, edges)
centres = np.sqrt(edges[1:] * edges[:-1])
F = counts / (n_ev * np.diff(edges))
print("| lower (polygons) | upper (polygons) | tau | bins |\n|---|---|---|---|")
for lo in (2, 4, 8):
    for hi in (50, 100, 200):
        sel = (centres >= lo * u) & (centres <= hi * u) & (counts > 0)
        if sel.sum() < 3:
            print(f"| {lo} | {hi} | n/a | {sel.sum()} |")
            continue
        x, y = np.log(centres[sel]), np.log(F[sel])
        w = counts[sel]  # Poisson weights: var(log F) ~ 1 / count
        A = np.vstack([np.ones_like(x), x]).T * np.sqrt(w)[:, None]
        coef, res, *_ = np.linalg.lstsq(A, y * np.sqrt(w), rcond=None)
        cov = np.linalg.inv(A.T @ A)
        dof = max(1, sel.sum() - 2)
        s2 = float(res[0]) / dof if len(res) else 0.0
        print(f"| {lo} | {hi} | {-coef[1]:.3g} ± {math.sqrt(cov[1, 1] * max(s2, 1.0)):.2g} | {sel.sum()} |")
