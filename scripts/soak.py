#!/usr/bin/env python3
"""Soak: many collisions at small R with random but valid parameters (docs/RELIABILITY.md).

Each event is one `fragsim run` with, drawn at random:
  R_A 3-6 cm, R_B / R_A 0.2-1, impact parameter b up to 0.9 (R_A + R_B), lattice xi
  0.05-1, speed 0.002-0.1 of the wave speed c = sqrt(Y_b / rho), both contact laws
  (potential, kh) and both end rules (damped, none), and a seed.

Checks per event: the run exits 0, or exits 2 with a message (a refused set-up, such as
discs that do not meet); nothing else (no crash, no blow-up exit 3). Its summary has no
NaN or infinity; the fragments' masses add up to M_A + M_B; the largest ledger error
stays within 2e-3 of E_0 for the conservative contact law (docs/MATERIAL.md) and within
run.ledger_tol for kh, which is not conservative.

  scripts/soak.py [N] [--seed S] [--jobs J] [--binary build/release/fragsim]

Prints the counts and exits 0 when no event failed.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import random
import shutil
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
WAVE_SPEED = math.sqrt(6.0e9 / 1.0)  # the default Y_b and rho
LEDGER_POTENTIAL = 2e-3


def draw(rng: random.Random) -> list[str]:
    RA = rng.uniform(3.0, 6.0)
    RB = RA * rng.uniform(0.2, 1.0)
    sets = {
        "collision.R_A": RA,
        "collision.R_B": RB,
        "collision.b": rng.uniform(-0.9, 0.9) * (RA + RB),
        "collision.v0": WAVE_SPEED * rng.uniform(0.002, 0.1),
        "collision.seed": rng.randrange(1, 10**6),
        "lattice.xi": rng.uniform(0.05, 1.0),
        "material.contact": f'"{rng.choice(["potential", "kh"])}"',
        "run.relax": f'"{rng.choice(["damped", "none"])}"',
    }
    return [f"{k}={v}" for k, v in sets.items()]


def non_finite(x, where="summary") -> list[str]:
    """Where x holds NaN, infinity or null (how JSON writes a NaN). A null beside a "reason" is a
    quantity the run states it does not know, and why (summary.json's eta of a run that is not
    from a study, whose E_s is not calibrated): not a blow-up."""
    if isinstance(x, dict):
        stated = isinstance(x.get("reason"), str) and x["reason"] != ""
        return [w for k, v in x.items() if not (stated and v is None) for w in non_finite(v, f"{where}.{k}")]
    if isinstance(x, list):
        return [w for k, v in enumerate(x) for w in non_finite(v, f"{where}[{k}]")]
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return [where]
    return []


def one(binary: str, work: Path, k: int, sets: list[str]) -> tuple[str, str]:
    """('ok' | 'refused' | 'failed', why)."""
    out = work / f"e{k}"
    cmd = [binary, "run", str(ROOT / "examples/reference.toml"), "-q", "--out", str(out)]
    for s in sets:
        cmd += ["--set", s]
    p = subprocess.run(cmd, capture_output=True, text=True)
    try:
        if p.returncode == 2 and p.stderr.strip():
            return "refused", p.stderr.strip().splitlines()[-1]
        if p.returncode != 0:
            return "failed", f"exit {p.returncode}: {p.stderr.strip()[-300:]}"
        s = json.loads((out / "summary.json").read_text())
        if bad := non_finite(s):
            return "failed", "NaN, infinity or null at " + ", ".join(bad[:5])
        masses = sum(f["mass_g"] if "mass_g" in f else f["mass"] for f in s["fragments"])
        M = s["derived"]["M_tot_g"]
        if abs(masses - M) > 1e-9 * M:
            return "failed", f"fragments add up to {masses} g of {M} g"
        err = s["ledger"]["max_rel_error"]
        contact = next(x.split("=")[1] for x in sets if x.startswith("material.contact"))
        limit = LEDGER_POTENTIAL if "potential" in contact else s["inputs"]["run"]["ledger_tol"]
        if not err <= limit:
            return "failed", f"largest ledger error {err:.3g} over {limit}"
        return "ok", f"{err:.3g}"
    finally:
        shutil.rmtree(out, ignore_errors=True)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("n", nargs="?", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    ap.add_argument("--binary", default=str(ROOT / "build/release/fragsim"))
    args = ap.parse_args()
    rng = random.Random(args.seed)
    draws = [draw(rng) for _ in range(args.n)]
    work = Path(tempfile.mkdtemp(prefix="fragsim_soak_"))
    t0 = time.monotonic()
    counts = {"ok": 0, "refused": 0, "failed": 0}
    worst = 0.0
    try:
        with ThreadPoolExecutor(args.jobs) as ex:
            results = list(ex.map(lambda kd: one(args.binary, work, kd[0], kd[1]), enumerate(draws)))
        for k, (outcome, why) in enumerate(results):
            counts[outcome] += 1
            if outcome == "ok" and "potential" in " ".join(draws[k]):
                worst = max(worst, float(why))
            if outcome != "ok":
                print(f"event {k} {outcome}: {why}\n  --set " + " --set ".join(draws[k]))
    finally:
        shutil.rmtree(work, ignore_errors=True)
    dt = time.monotonic() - t0
    print(f"soak: {args.n} events in {dt:.0f} s: {counts['ok']} ran, {counts['refused']} refused with a reason, "
          f"{counts['failed']} failed; largest ledger error of the potential law {worst:.3g}")
    return 0 if counts["failed"] == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
