#!/usr/bin/env python3
"""Kill campaign: a study SIGKILLed at random moments and resumed each time ends with the
same store as an uninterrupted run (docs/RELIABILITY.md).

  1. Runs a small study (two radii, 60 grid events, calibration and threshold) once,
     uninterrupted: the reference store.
  2. Runs the same study in another folder, SIGKILLs it at KILLS random moments (each
     resumed from what the store holds), then lets it finish.
  3. Compares the two stores: the same events (key and every stored field except the
     wall-clock time and the storage time), the same fragments, the same study results
     (meta values), none lost, none duplicated.
  4. Kills `fragsim analyze`, then `fragsim report`, on the finished store at random
     moments, then runs each to the end, and compares its data/ folder with one made
     without a kill.

  scripts/kill_campaign.py [--kills 20] [--binary build/release/fragsim] [--seed 1]

Prints the figures and exits 0 when nothing was lost, duplicated or changed.
"""
from __future__ import annotations

import argparse
import filecmp
import os
import random
import shutil
import signal
import sqlite3
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

STUDY = """[study]
name = "kill"
radii = [3.0, 4.0]
eta = [0.3, 0.5, 0.7, 1.0, 1.5]
n_events = 6
calibration_events = 2
threshold_events = 1
picture_eta = []
"""

# Columns that record when or how fast, not what: they differ between any two runs.
TIMING = {"id", "wall", "stored_utc"}


def events(db: Path) -> tuple[dict, int]:
    """{key: (fields, fragments)} and the number of rows (duplicates show as rows > keys)."""
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    con.row_factory = sqlite3.Row
    rows = con.execute("SELECT * FROM events").fetchall()
    out = {}
    for r in rows:
        key = (r["config_hash"], r["variant"], r["R"], r["eta_index"], r["seed"])
        fields = tuple((k, r[k]) for k in r.keys() if k not in TIMING)
        frags = tuple(tuple(f) for f in con.execute(
            "SELECT rank, body, mass, polygons, vx, vy FROM fragments WHERE event_id = ? ORDER BY rank", (r["id"],)))
        out[key] = (fields, frags)
    meta = dict(con.execute("SELECT key, value FROM meta").fetchall())
    con.close()
    return {"events": out, "meta": meta}, len(rows)


def study(binary: str, file: Path, out: Path) -> subprocess.Popen:
    return subprocess.Popen([binary, "study", str(file), "-q", "-j", "2", "--out", str(out)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--kills", type=int, default=20)
    ap.add_argument("--report-kills", type=int, default=5)
    ap.add_argument("--binary", default=str(ROOT / "build/release/fragsim"))
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    rng = random.Random(args.seed)
    work = Path(tempfile.mkdtemp(prefix="fragsim_kill_"))
    try:
        file = work / "kill.toml"
        file.write_text(STUDY)
        t0 = time.monotonic()
        if study(args.binary, file, work / "ref").wait() != 0:
            sys.exit("kill_campaign: the reference study failed")
        t_ref = time.monotonic() - t0
        ref, ref_rows = events(work / "ref" / "results.db")

        killed = 0
        stored = []  # events in the store after each kill: the kills fall at every stage
        for k in range(args.kills):
            p = study(args.binary, file, work / "cut")
            # On average the kills together leave the study about its uninterrupted run
            # time, so they fall all along it: calibration, threshold and grid.
            time.sleep(rng.uniform(0.05, max(0.1, 2.0 * t_ref / args.kills)))
            if p.poll() is None:
                p.send_signal(signal.SIGKILL)
                killed += 1
            p.wait()
            db = work / "cut" / "results.db"
            stored.append(events(db)[1] if db.exists() else 0)
        if study(args.binary, file, work / "cut").wait() != 0:
            sys.exit("kill_campaign: the study did not finish after the kills")
        cut, cut_rows = events(work / "cut" / "results.db")

        lost = sorted(set(ref["events"]) - set(cut["events"]))
        extra = sorted(set(cut["events"]) - set(ref["events"]))
        changed = [k for k in ref["events"] if k in cut["events"] and cut["events"][k] != ref["events"][k]]
        duplicated = cut_rows - len(cut["events"])
        meta_diff = sorted(k for k in set(ref["meta"]) | set(cut["meta"]) if ref["meta"].get(k) != cut["meta"].get(k))
        print(f"study: {len(ref['events'])} events in {t_ref:.1f} s uninterrupted; {killed} of {args.kills} "
              f"starts SIGKILLed before they finished; events stored after each kill: {stored}")
        print(f"  lost {len(lost)}, duplicated {duplicated}, extra {len(extra)}, changed {len(changed)}, "
              f"study results differing {len(meta_diff)} {meta_diff if meta_diff else ''}")

        # `fragsim analyze` and `fragsim report`: each killed at random moments, then run to
        # the end, and its data/ folder compared with one made without a kill.
        def later_stage(command: str) -> tuple[list[str], list[str]]:
            def start(out: Path) -> subprocess.Popen:
                return subprocess.Popen([args.binary, command, str(work / "cut" / "results.db"), "-q", "--out", str(out)],
                                        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            ref_dir, cut_dir = work / f"{command}_ref", work / f"{command}_cut"
            t0 = time.monotonic()
            if start(ref_dir).wait() != 0:
                sys.exit(f"kill_campaign: the reference {command} failed")
            t_run = time.monotonic() - t0
            n_killed = 0
            for _ in range(args.report_kills):
                p = start(cut_dir)
                time.sleep(rng.uniform(0.0, t_run))
                if p.poll() is None:
                    p.send_signal(signal.SIGKILL)
                    n_killed += 1
                p.wait()
            if start(cut_dir).wait() != 0:
                sys.exit(f"kill_campaign: {command} did not finish after the kills")
            a, b = ref_dir / "data", cut_dir / "data"
            names = sorted(f for f in os.listdir(a) if f != "analysis.json")  # analysis.json has the run's time
            _, differ, missing = filecmp.cmpfiles(a, b, names, shallow=False)
            temps = [f for f in os.listdir(cut_dir) if ".tmp-" in f] + [f for f in os.listdir(b) if ".tmp-" in f]
            print(f"{command}: {n_killed} of {args.report_kills} runs SIGKILLed; then {len(names)} data files "
                  f"compared: {len(differ)} differ, {len(missing)} missing; {len(temps)} temporaries left by the kills")
            return differ, missing

        mismatch, errors = [], []
        for command in ("analyze", "report"):
            differ, missing = later_stage(command)
            mismatch += differ
            errors += missing
        ok = not (lost or extra or changed or duplicated or meta_diff or mismatch or errors)
        print("kill campaign:", "PASSED" if ok else "FAILED")
        return 0 if ok else 1
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
