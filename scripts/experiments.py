#!/usr/bin/python3
"""Pictures and single-run measurements of the set-ups (docs/EXPERIMENTS.md).

For each set-up at R_A = 15 cm and three energies eta = sqrt(E_0 / E_b), with E_b = N_c E_s and
E_s the prior 1.4e6 a^2 erg of docs/MATERIAL.md (the studies calibrate their own):
  - runs it (fragsim Python module) into a temporary folder, and keeps its summary.json and
    breaks.csv.gz in docs/results/experiments/runs/<name>/;
  - draws them as one grid, docs/images/setups.png (the README's picture);
  - where the first breaks happen: for the explosion the distance r / R_A of the first 10 %
    of breaks from the centre, for the projectile their depth below the top face and their
    distance across from the impact point, both over R_B; written to
    docs/results/experiments/data/first_breaks.csv and printed.

Run from the repository root after a release build:
    PYTHONPATH=build/release/python /usr/bin/python3 scripts/experiments.py [--jobs 2]
"""
import argparse
import csv
import gzip
import math
import os
import shutil
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor

import numpy as np

import fragsim

E_S = 1.4e6  # erg, the prior E_s at a = 1 cm (docs/MATERIAL.md)
R_A = 15.0
ETAS = [0.3, 0.8, 2.0]
SETUPS = {
    "collision": {},
    "offcentre": {"collision": {"b_rel": 0.5}},
    "unequal": {"collision": {"R_B_rel": 0.5}},
    "wall": {"setup": {"kind": "wall"}, "wall": {"alpha_deg": 30.0}},
    "explosion": {"setup": {"kind": "explosion"}, "explosion": {"r0_rel": 0.25}},
    "projectile": {"setup": {"kind": "projectile"}, "collision": {"R_B_rel": 0.25}},
}
OUT = "docs/results/experiments"


def config_at(name, eta):
    base = {"collision": {"R_A": R_A, "v0": 1000.0}}
    for sec, keys in SETUPS[name].items():
        base.setdefault(sec, {}).update(keys)
    probe = fragsim.run(fragsim.config(dict(base, run={"t_cap": 1e-9})), final=False).summary["derived"]
    v0 = eta * math.sqrt(2.0 * probe["N_c_breakable"] * E_S / probe["M_eff_g"])
    base["collision"]["v0"] = v0
    return fragsim.config(base)


TMP = tempfile.mkdtemp(prefix="fragsim-experiments-")


def run_one(name_eta):
    name, eta = name_eta
    tmp = os.path.join(TMP, f"{name}_eta{eta}")
    r = fragsim.run(config_at(name, eta), outputs=tmp, overwrite=True)
    keep = os.path.join(OUT, "runs", f"{name}_eta{eta}")
    os.makedirs(keep, exist_ok=True)
    shutil.copy(os.path.join(tmp, "summary.json"), keep)
    with open(os.path.join(tmp, "breaks.csv"), "rb") as src, gzip.open(os.path.join(keep, "breaks.csv.gz"), "wb", 9) as dst:
        shutil.copyfileobj(src, dst)
    return name, eta, r


def first_breaks(name, r):
    b = r.breaks
    n = len(b["time_s"])
    if n == 0:
        return None
    k = max(1, n // 10)
    x = np.asarray(b["x_cm"])[:k]
    y = np.asarray(b["y_cm"])[:k]
    s = r.summary
    row = {"setup": name, "eta": None, "breaks": n, "first": k}
    if name == "explosion":
        rr = np.hypot(x, y) / R_A
        r0 = s["inputs"]["explosion"]["r0_rel"]
        row.update(what="r / R_A", median=float(np.median(rr)), q10=float(np.quantile(rr, 0.1)),
                   q90=float(np.quantile(rr, 0.9)), reference=f"r_0 / R_A = {r0}")
    elif name == "projectile":
        H = 2.0 * R_A if s["inputs"]["projectile"]["height"] == 0 else s["inputs"]["projectile"]["height"]
        R_B = s["inputs"]["collision"]["R_B_rel"] * R_A
        depth = (0.5 * H - y) / R_B
        row.update(what="depth below the top face / R_B", median=float(np.median(depth)),
                   q10=float(np.quantile(depth, 0.1)), q90=float(np.quantile(depth, 0.9)),
                   reference=f"across: median |x - x_hit| / R_B = {float(np.median(np.abs(x - s['inputs']['projectile']['x_hit']) / R_B)):.3g}")
    else:
        return None
    return row


def grid_picture(results, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.image as mpimg
    import matplotlib.pyplot as plt

    names = list(SETUPS)
    fig, axes = plt.subplots(len(names), len(ETAS), figsize=(3.2 * len(ETAS), 2.7 * len(names)))
    for i, name in enumerate(names):
        for j, eta in enumerate(ETAS):
            ax = axes[i][j]
            ax.imshow(mpimg.imread(os.path.join(TMP, f"{name}_eta{eta}", "final.png")))
            ax.set_xticks([])
            ax.set_yticks([])
            r = results[(name, eta)]
            ax.set_title(f"{name}, eta = {eta}: {len(r.fragments['mass_g'])} fragments", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=80)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    args = ap.parse_args()
    os.makedirs(os.path.join(OUT, "data"), exist_ok=True)
    tasks = [(n, e) for n in SETUPS for e in ETAS]
    results = {}
    with ThreadPoolExecutor(args.jobs) as ex:
        for name, eta, r in ex.map(run_one, tasks):
            results[(name, eta)] = r
            s = r.summary
            print(f"{name:10s} eta {eta:4}: v0 = {s['inputs']['collision']['v0']:8.0f} cm/s, "
                  f"{len(r.fragments['mass_g']):4d} fragments, M_max/M_tot = {max(r.fragments['mass_g']) / r.M_tot:.3f}, "
                  f"eps_R = {r.eps_R:.3f}, ledger max error {s['ledger']['max_rel_error']:.1e}, "
                  f"ended by {s['run']['end']}, wall impulse {s['outcome']['wall_impulse_g_cm_s']}", flush=True)
    grid_picture(results, "docs/images/setups.png")
    shutil.rmtree(TMP)
    rows = []
    for (name, eta), r in results.items():
        row = first_breaks(name, r)
        if row:
            row["eta"] = eta
            rows.append(row)
    with open(os.path.join(OUT, "data", "first_breaks.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["setup", "eta", "breaks", "first", "what", "median", "q10", "q90", "reference"])
        w.writeheader()
        for row in rows:
            w.writerow(row)
            print(row)
    return 0


if __name__ == "__main__":
    sys.exit(main())
