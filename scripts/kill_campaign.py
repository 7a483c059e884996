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
  scripts/kill_campaign.py --mpirun 3 --small --kills 4 --report-kills 0

With --mpirun NP every study runs as `mpirun -np NP fragsim study ...` (OpenMPI; as root
and on fewer cores than ranks, with --allow-run-as-root --oversubscribe), and each kill is a
SIGKILL of one of the job's ranks, rank 0 or a worker, at random: MPI then ends the whole job
(mpirun's exit status is not 0), and the relaunched job resumes from the store (docs/CLUSTER.md).
--small runs a smaller study (14 events), for CI.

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

SMALL = """[study]
name = "kill"
radii = [3.0, 4.0]
eta = [0.5, 1.0]
n_events = 3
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


MPIRUN = 0  # ranks of `mpirun -np`; 0: the study runs on threads (-j 2)


def study(binary: str, file: Path, out: Path) -> subprocess.Popen:
    cmd = [binary, "study", str(file), "-q", "--out", str(out)]
    env = None
    if MPIRUN:
        cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(MPIRUN)] + cmd
        # Under AddressSanitizer, LeakSanitizer finds Open MPI's own allocations (strdup in its
        # components) at exit and fails the rank: not fragsim's, and not what this checks.
        env = dict(os.environ)
        env["ASAN_OPTIONS"] = (env["ASAN_OPTIONS"] + ":" if env.get("ASAN_OPTIONS") else "") + "detect_leaks=0"
    else:
        cmd += ["-j", "2"]
    # Its own session: whatever is left of a job after a kill can be ended by its group.
    return subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True, env=env)


def ranks_of(p: subprocess.Popen, binary: str) -> list[int]:
    """The pids of the job's fragsim processes: descendants of `p` running `binary`."""
    children: dict[int, list[int]] = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            stat = Path(f"/proc/{entry}/stat").read_text()
            ppid = int(stat.rsplit(")", 1)[1].split()[1])
        except (OSError, ValueError, IndexError):
            continue
        children.setdefault(ppid, []).append(int(entry))
    found, todo = [], [p.pid]
    while todo:
        pid = todo.pop()
        for c in children.get(pid, []):
            todo.append(c)
            try:
                if os.path.realpath(f"/proc/{c}/exe") == os.path.realpath(binary):
                    found.append(c)
            except OSError:
                pass
    return sorted(found)


def kill_one(p: subprocess.Popen, binary: str, rng: random.Random) -> str:
    """SIGKILLs the study: the process itself, or under MPI one of its ranks at random.
    Returns what was killed ("" when the study had already ended)."""
    if p.poll() is not None:
        return ""
    if not MPIRUN:
        p.send_signal(signal.SIGKILL)
        return "study"
    ranks = ranks_of(p, binary)
    if not ranks:  # mpirun has not started them yet, or they have ended
        p.send_signal(signal.SIGKILL)
        return "mpirun"
    victim = rng.choice(ranks)
    try:
        os.kill(victim, signal.SIGKILL)
    except ProcessLookupError:
        return ""
    return "rank 0" if victim == ranks[0] else "a worker rank"


def end_job(p: subprocess.Popen) -> None:
    """Waits for the job to end after a kill (MPI ends every rank when one dies); what is left
    after 60 s is SIGKILLed by its process group (the group of this job only)."""
    try:
        p.wait(timeout=60)
    except subprocess.TimeoutExpired:
        print("kill_campaign: the job outlived its killed rank by 60 s; ending its process group")
        os.killpg(p.pid, signal.SIGKILL)
        p.wait()
    try:  # nothing of the job may outlive it: ranks left behind would write the store
        os.killpg(p.pid, 0)
        time.sleep(1.0)
        os.killpg(p.pid, signal.SIGKILL)
        print("kill_campaign: processes of a finished job were still running; ended them")
    except ProcessLookupError:
        pass


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--kills", type=int, default=20)
    ap.add_argument("--report-kills", type=int, default=5)
    ap.add_argument("--binary", default=str(ROOT / "build/release/fragsim"))
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--mpirun", type=int, default=0, metavar="NP",
                    help="run every study under mpirun -np NP and kill one of its ranks")
    ap.add_argument("--small", action="store_true", help="a smaller study (14 events), for CI")
    args = ap.parse_args()
    global MPIRUN
    MPIRUN = args.mpirun
    rng = random.Random(args.seed)
    work = Path(tempfile.mkdtemp(prefix="fragsim_kill_"))
    try:
        file = work / "kill.toml"
        file.write_text(SMALL if args.small else STUDY)
        t0 = time.monotonic()
        if study(args.binary, file, work / "ref").wait() != 0:
            sys.exit("kill_campaign: the reference study failed")
        t_ref = time.monotonic() - t0
        ref, ref_rows = events(work / "ref" / "results.db")

        killed = 0
        stored = []  # events in the store after each kill: the kills fall at every stage
        victims = []
        job_status = []
        for k in range(args.kills):
            p = study(args.binary, file, work / "cut")
            # On average the kills together leave the study about its uninterrupted run
            # time, so they fall all along it: calibration, threshold and grid.
            time.sleep(rng.uniform(0.05, max(0.1, 2.0 * t_ref / args.kills)))
            what = kill_one(p, args.binary, rng)
            if what:
                killed += 1
                victims.append(what)
            end_job(p)
            if what:
                job_status.append(p.returncode)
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
        print(f"study{f' under mpirun -np {MPIRUN}' if MPIRUN else ''}: {len(ref['events'])} events in {t_ref:.1f} s "
              f"uninterrupted; {killed} of {args.kills} starts SIGKILLed before they finished; events stored after "
              f"each kill: {stored}")
        survived = sum(1 for st in job_status if st == 0)
        if MPIRUN:
            print(f"  killed: {', '.join(victims) or 'nothing'}; exit status of each killed job: {job_status}")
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
        for command in ("analyze", "report") if args.report_kills > 0 else ():
            differ, missing = later_stage(command)
            mismatch += differ
            errors += missing
        if survived:
            print(f"  {survived} killed job(s) exited 0: a dead rank must end the job")
        if killed == 0 and args.kills > 0:
            print("  no kill landed before its study finished: nothing was tested")
        ok = not (lost or extra or changed or duplicated or meta_diff or mismatch or errors or survived
                  or (killed == 0 and args.kills > 0))
        print("kill campaign:", "PASSED" if ok else "FAILED")
        return 0 if ok else 1
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
