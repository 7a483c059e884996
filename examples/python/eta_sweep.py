#!/usr/bin/env python3
"""A small sweep of the control value eta from Python, as a study does it (docs/STUDY.md
section 1) but in a few lines: calibrate E_s at eta = 1, run a few events at each eta,
plot <eps_R> against eta and the fragment mass distribution F(m) at three values.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/eta_sweep.py [OUT.png]

Under half a minute on two cores (R = 6 cm discs, 4 events per value). The collisions
run in threads: fragsim releases the GIL while the engine runs.
"""
import sys
import time
from concurrent.futures import ThreadPoolExecutor
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import fragsim  # noqa: E402

R = 6.0                        # disc radius (unit: cm)
SEEDS = [1, 2, 3, 4]           # events per value of eta
ETAS = [0.2, 0.3, 0.4, 0.45, 0.5, 0.55, 0.6, 0.7, 0.8, 0.9, 1.0, 1.2, 1.5]
F_ETAS = [0.5, 0.8, 1.5]       # values of eta whose F(m) is drawn
BASE = fragsim.config({"collision": {"R_A": R}})


def speed(eta, setup, E_s):
    """v0 = eta sqrt(2 N_c E_s / M_tot) (unit: cm/s), with the event's own N_c and mass."""
    return eta * np.sqrt(2.0 * setup["N_c"] * E_s / setup["M_tot_g"])


def event(eta, seed, E_s):
    cfg = fragsim.config(BASE, collision={"seed": seed})
    v0 = speed(eta, fragsim.describe(cfg), E_s)
    return fragsim.run(fragsim.config(cfg, collision={"v0": float(v0)}), final=False)


def main(out="python_sweep.png"):
    t0 = time.perf_counter()
    m = BASE.to_dict()["material"]
    a = BASE.to_dict()["lattice"]["a"]
    prior = 1.4e6 * (m["Y_b"] / 6.0e9) * m["h"] * a**2  # erg: the study's prior E_s
    with ThreadPoolExecutor(max_workers=os.cpu_count()) as pool:
        # E_s, the energy per broken beam at eta = 1 (the study's calibration point).
        cal = list(pool.map(lambda s: event(1.0, s, prior), SEEDS))
        E_s = sum(r.summary["outcome"]["E_R_erg"] for r in cal) / sum(r.summary["outcome"]["broken"] for r in cal)
        runs = {eta: list(pool.map(lambda s, eta=eta: event(eta, s, E_s), SEEDS)) for eta in ETAS}
    print(f"E_s = {E_s:.4g} erg (prior {prior:.4g} erg); {len(ETAS) * len(SEEDS) + len(SEEDS)} collisions "
          f"in {time.perf_counter() - t0:.1f} s")

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4.2))
    eps = np.array([[r.eps_R for r in runs[eta]] for eta in ETAS])
    ax1.errorbar(ETAS, eps.mean(axis=1), yerr=eps.std(axis=1, ddof=1) / np.sqrt(len(SEEDS)), marker="o", capsize=3)
    ax1.set_xlabel(r"$\eta$")
    ax1.set_ylabel(r"$\langle \varepsilon_R \rangle = \langle E_R / E_0 \rangle$")
    ax1.set_title(f"R = {R:g} cm, {len(SEEDS)} events per value")
    ax1.grid(alpha=0.3)

    # F(m): fragment masses of all events at one eta, 5 bins per decade of m, divided by
    # bin width and fragment count (docs/STUDY.md section 3).
    for eta in F_ETAS:
        masses = np.concatenate([r.fragments["mass_g"].to_numpy() for r in runs[eta]])
        edges = 10.0 ** np.arange(np.floor(np.log10(masses.min()) * 5) / 5, np.log10(masses.max()) + 0.2, 0.2)
        counts, _ = np.histogram(masses, edges)
        F = counts / np.diff(edges) / len(masses)
        mid = np.sqrt(edges[1:] * edges[:-1])
        # Empty bins as gaps in the curve (NaN), not bridged: the gap between the small and
        # the large fragments is what a damaged state looks like.
        ax2.loglog(mid, np.where(F > 0, F, np.nan), marker="o", label=rf"$\eta$ = {eta:g}")
    ax2.set_xlabel("m (g)")
    ax2.set_ylabel(r"F(m) (1/g)")
    ax2.set_title("fragment mass distribution")
    ax2.legend()
    ax2.grid(alpha=0.3, which="both")
    fig.suptitle("an eta sweep from Python (examples/python/eta_sweep.py)", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    print(f"wrote {out}")


if __name__ == "__main__":
    main(*sys.argv[1:2])
