#!/usr/bin/env python3
"""The insert rate of a results store (docs/CLUSTER.md): events and fragments per second
into a copy of a real store's schema, with fragsim's pragmas (journal_mode=WAL,
synchronous=NORMAL), one transaction per event (what rank 0 does when it is idle) and
BATCH events per transaction (what it does while results wait), with the fragments per event
of that store. Python's sqlite3 binds the same SQLite library; its own cost per row is in the
figures, so they are a floor on the rate rank 0 reaches.

  scripts/measure_store_rate.py STORE.db [--events 2000] [--batch 32]
"""
from __future__ import annotations

import argparse
import os
import sqlite3
import sys
import tempfile
import time


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("store")
    ap.add_argument("--events", type=int, default=2000)
    ap.add_argument("--batch", type=int, default=32)
    args = ap.parse_args()
    src = sqlite3.connect(f"file:{args.store}?mode=ro", uri=True)
    schema = [r[0] for r in src.execute("SELECT sql FROM sqlite_master WHERE type IN ('table', 'index') AND sql IS NOT NULL")]
    ev_cols = [r[1] for r in src.execute("PRAGMA table_info(events)") if r[1] != "id"]
    fr_cols = [r[1] for r in src.execute("PRAGMA table_info(fragments)")]
    events = src.execute(f"SELECT id, {', '.join(ev_cols)} FROM events").fetchall()
    frags: dict[int, list[tuple]] = {}
    for row in src.execute(f"SELECT {', '.join(fr_cols)} FROM fragments"):
        frags.setdefault(row[0], []).append(row[1:])
    others = {}
    for (name,) in src.execute("SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT IN ('events', 'fragments')"):
        if not name.startswith("sqlite_"):
            others[name] = src.execute(f"SELECT * FROM {name}").fetchall()
    src.close()
    per_event = sum(len(v) for v in frags.values()) / max(1, len(events))
    seed_at = ev_cols.index("seed")
    print(f"{args.store}: {len(events)} events, {per_event:.1f} fragments per event")
    for batch in (1, args.batch):
        with tempfile.TemporaryDirectory() as tmp:
            db = sqlite3.connect(os.path.join(tmp, "rate.db"), isolation_level=None)
            db.execute("PRAGMA journal_mode = WAL")
            db.execute("PRAGMA synchronous = NORMAL")
            db.execute("PRAGMA foreign_keys = ON")
            for sql in schema:
                if not sql.startswith("CREATE TABLE sqlite_"):
                    db.execute(sql)
            for name, rows in others.items():
                if rows:
                    db.executemany(f"INSERT INTO {name} VALUES ({', '.join('?' * len(rows[0]))})", rows)
            ins_ev = f"INSERT INTO events ({', '.join(ev_cols)}) VALUES ({', '.join('?' * len(ev_cols))})"
            ins_fr = f"INSERT INTO fragments ({', '.join(fr_cols)}) VALUES ({', '.join('?' * len(fr_cols))})"
            n_frag = 0
            t0 = time.perf_counter()
            for k in range(args.events):
                if k % batch == 0:
                    db.execute("BEGIN IMMEDIATE")
                e = list(events[k % len(events)])
                eid = e[0]
                e = e[1:]
                e[seed_at] = 10_000_000 + k  # a new key
                cur = db.execute(ins_ev, e)
                new_id = cur.lastrowid
                rows = [(new_id,) + f for f in frags.get(eid, [])]
                db.executemany(ins_fr, rows)
                n_frag += len(rows)
                if k % batch == batch - 1 or k == args.events - 1:
                    db.execute("COMMIT")
            dt = time.perf_counter() - t0
            db.close()
        print(f"  {batch:3d} event(s) per transaction: {args.events / dt:8.0f} events/s, {n_frag / dt:9.0f} fragments/s, "
              f"{1e3 * dt / args.events:.3f} ms per event")
    return 0


if __name__ == "__main__":
    sys.exit(main())
