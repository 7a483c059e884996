#!/usr/bin/env python3
"""Simulates the scheduler of `fragsim study` under MPI on many ranks (docs/CLUSTER.md).

From the stored per-event wall times of a real study (a results.db, or the events.csv[.gz]
that `fragsim analyze` writes) and rank 0's measured time per result (decoding its JSON and
storing it, `--rank0-ms` per event plus `--rank0-us-per-fragment`), it replays the scheduler
of src/study/parallel.cpp: rank 0 hands out one task at a time to each of N - 1 workers, in
the study's order; a result waits until rank 0 is free, which then hands that worker its next
task and spends its time on the result. It prints the makespan, the efficiency
(sum of event times / (workers x makespan)) and rank 0's utilisation at each rank count.

  scripts/simulate_cluster.py docs/results/sizes/data/events.csv.gz --rank0-ms 1.2 \\
      --ranks 2 3 16 64 256 1024 [--order longest|today] [--replicate K] [--data out.dat]

--order longest (the default) hands out the longest events first, by their measured wall
time; today hands them out as fragsim did before the cost model: by R, then eta, both
descending. --replicate K repeats every event K times (a study with K times the seeds), to
ask what a bigger study of the same events would do.
"""
from __future__ import annotations

import argparse
import csv
import gzip
import heapq
import sqlite3
import sys


def load(path: str) -> list[dict]:
    """Events: R, eta_index, seed, wall (s), fragments."""
    if path.endswith(".db"):
        con = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
        rows = con.execute("SELECT R, eta_index, seed, wall, n_fragments FROM events").fetchall()
        con.close()
        return [dict(R=r[0], eta_index=r[1], seed=r[2], wall=r[3], fragments=r[4]) for r in rows]
    opener = gzip.open if path.endswith(".gz") else open
    with opener(path, "rt") as f:
        events = list(csv.DictReader(f))
    frags = {}
    fpath = path.replace("events.csv", "fragments.csv")
    try:
        with (gzip.open if fpath.endswith(".gz") else open)(fpath, "rt") as f:
            for row in csv.DictReader(f):
                frags[row["event"]] = frags.get(row["event"], 0) + 1
    except OSError:
        pass
    return [dict(R=float(e["R"]), eta_index=int(e["eta_index"]), seed=int(e["seed"]), wall=float(e["wall"]),
                 fragments=frags.get(e["event"], 0)) for e in events]


def simulate(walls: list[float], rank0: list[float], workers: int, latency: float = 0.0) -> tuple[float, float]:
    """(makespan, rank 0 busy time) of list scheduling with a serial rank 0; a task starts
    `latency` after rank 0 handed it out (the round trip of the messages)."""
    running = [(walls[i], i) for i in range(min(workers, len(walls)))]
    heapq.heapify(running)
    nxt = len(running)
    free_at = busy = 0.0
    while running:
        t, i = heapq.heappop(running)
        handled = max(free_at, t)
        if nxt < len(walls):
            heapq.heappush(running, (handled + latency + walls[nxt], nxt))
            nxt += 1
        free_at = handled + rank0[i]
        busy += rank0[i]
    return free_at, busy


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("events", help="a results.db or an events.csv[.gz]")
    ap.add_argument("--rank0-ms", type=float, required=True, help="rank 0's time per result (unit: ms)")
    ap.add_argument("--rank0-us-per-fragment", type=float, default=0.0,
                    help="of which per stored fragment, added to --rank0-ms (unit: us)")
    ap.add_argument("--ranks", type=int, nargs="+", default=[2, 3, 16, 64, 256, 1024])
    ap.add_argument("--order", choices=["longest", "today"], default="longest")
    ap.add_argument("--replicate", type=int, default=1)
    ap.add_argument("--wall-scale", type=float, default=1.0,
                    help="multiply every stored wall time (e.g. CPU time / wall time of a study run on a loaded machine)")
    ap.add_argument("--latency-ms", type=float, default=0.0,
                    help="from rank 0 handing out a task to the worker starting it (unit: ms)")
    ap.add_argument("--data", help="write 'ranks makespan efficiency rank0_utilisation' rows here")
    ap.add_argument("--label", default="", help="a name for the table's first column")
    args = ap.parse_args()
    ev = [dict(e, wall=e["wall"] * args.wall_scale) for e in load(args.events) if e["wall"] and e["wall"] > 0]
    ev = ev * args.replicate
    # The stages run one after the other: calibration (eta_index -1), the grid, the
    # refinement (eta_index >= 100000, kRefineIndexBase).
    def stage(e: dict) -> int:
        return 0 if e["eta_index"] < 0 else (2 if e["eta_index"] >= 100000 else 1)
    if args.order == "longest":
        ev.sort(key=lambda e: (stage(e), -e["wall"]))
    else:
        ev.sort(key=lambda e: (stage(e), -e["R"], -e["eta_index"], e["seed"]))
    stages = [[e for e in ev if stage(e) == s] for s in range(3)]
    stages = [s for s in stages if s]
    walls = [e["wall"] for e in ev]
    rank0 = [1e-3 * args.rank0_ms + 1e-6 * args.rank0_us_per_fragment * e["fragments"] for e in ev]
    total = sum(walls)
    print(f"{len(ev)} events in {len(stages)} stage(s), {total / 3600:.3g} CPU hours, longest {max(walls):.1f} s; "
          f"rank 0 {sum(rank0):.1f} s in all ({1e3 * sum(rank0) / len(ev):.2f} ms per result); order: {args.order}")
    print("| study | ranks | makespan | efficiency | rank 0 busy | bound by |")
    print("|---|---|---|---|---|---|")
    rows = []
    for n in args.ranks:
        workers = max(1, n - 1)
        t = busy = 0.0
        for st in stages:
            ts, bs = simulate([e["wall"] for e in st],
                              [1e-3 * args.rank0_ms + 1e-6 * args.rank0_us_per_fragment * e["fragments"] for e in st],
                              workers, 1e-3 * args.latency_ms)
            t += ts
            busy += bs
        eff = total / (workers * t)
        util = busy / t
        if util > 0.9:
            bound = "rank 0"
        elif t <= 1.05 * sum(max(e["wall"] for e in st) for st in stages):
            bound = "the longest event of each stage"
        else:
            bound = "the workers"
        rows.append((n, t, eff, util))
        print(f"| {args.label} | {n} | {t:.1f} s | {100 * eff:.0f} % | {100 * util:.1f} % | {bound} |")
    if args.data:
        with open(args.data, "w") as f:
            for n, t, eff, util in rows:
                f.write(f"{n} {t:.6g} {eff:.6g} {util:.6g}\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
