#!/usr/bin/env python3
"""A run killed at random moments and resumed with `fragsim run --resume DIR` until it ends
writes the same outputs, bit for bit, as the same run never stopped.

Each case runs once uninterrupted (the reference), then again under SIGKILL at random moments
(uniform over the reference's wall time, so kills land before the first checkpoint, between
checkpoints, while a snapshot or a checkpoint is written, and in the final writes), resumed
after each kill. Every file of the two folders is compared byte for byte, except
summary.json, which is compared as JSON without its wall-clock fields (run.wall_s,
run.polygon_steps_per_s, profile_s). A folder that a kill left without config.toml (killed
before the run wrote it) is started again with the original command and --force, as a user
would.

Two more checks: a checkpoint of another configuration (config.toml edited) and a damaged
checkpoint are refused with exit 2 and a message that says what to do.

Usage: resume_after_kill.py FRAGSIM_BINARY WORK_DIR [KILLS_PER_CASE] [SEED]
"""
import filecmp
import json
import os
import random
import shutil
import subprocess
import sys
import time


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def strip_wall(s):
    s = json.loads(json.dumps(s))
    s.get("run", {}).pop("wall_s", None)
    s.get("run", {}).pop("polygon_steps_per_s", None)
    s.pop("profile_s", None)
    return s


def compare(ref, got):
    for root, _, files in os.walk(ref):
        for f in files:
            a = os.path.join(root, f)
            b = os.path.join(got, os.path.relpath(a, ref))
            if not os.path.exists(b):
                fail(f"{b} is missing after the resumed run")
            if f == "summary.json":
                if strip_wall(json.load(open(a))) != strip_wall(json.load(open(b))):
                    fail(f"{b} differs from the uninterrupted run's")
            elif not filecmp.cmp(a, b, shallow=False):
                fail(f"{b} differs from the uninterrupted run's")
    for root, _, files in os.walk(got):
        for f in files:
            b = os.path.join(root, f)
            if not os.path.exists(os.path.join(ref, os.path.relpath(b, got))):
                fail(f"{b} is left over (the uninterrupted run has no such file)")


def main():
    binary, work = sys.argv[1], sys.argv[2]
    kills = int(sys.argv[3]) if len(sys.argv) > 3 else 4
    rng = random.Random(int(sys.argv[4]) if len(sys.argv) > 4 else 1)
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    cfg = os.path.join(work, "c.toml")
    with open(cfg, "w") as f:
        f.write("[collision]\nseed = 3\n")
    common = ["--set", "run.snapshots=3", "--set", "run.checkpoint_every=60", "--set", "run.threads=1", "-q"]
    cases = {
        "pair": ["--set", "collision.R_A=7", "--set", "collision.R_B_rel=0.7", "--set", "collision.b_rel=0.2",
                 "--set", "collision.v0=2600"],
        "wall": ["--set", "setup.kind=wall", "--set", "collision.R_A=6", "--set", "collision.v0=3500"],
    }
    for name, args in cases.items():
        ref = os.path.join(work, name + "_ref")
        t0 = time.monotonic()
        p = subprocess.run([binary, "run", cfg, "--out", ref] + args + common, capture_output=True, text=True)
        wall = time.monotonic() - t0
        if p.returncode != 0:
            fail(f"the reference run failed: {p.stdout}{p.stderr}")
        got = os.path.join(work, name)
        first = [binary, "run", cfg, "--out", got, "--force"] + args + common
        for attempt in range(20):
            # A case counts when at least one resume started from a checkpoint; on a loaded
            # machine all kills may land before the first one, and the case begins again.
            shutil.rmtree(got, ignore_errors=True)
            killed = resumes = from_checkpoint = 0
            while True:
                started = os.path.isfile(os.path.join(got, "config.toml"))
                cmd = [binary, "run", "--resume", got, "-q"] if started else first
                resumes += started
                from_checkpoint += started and os.path.isfile(os.path.join(got, "checkpoint.bin"))
                proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
                if killed < kills:
                    try:
                        out, _ = proc.communicate(timeout=rng.uniform(0.0, wall))
                    except subprocess.TimeoutExpired:
                        proc.kill()
                        proc.communicate()
                        killed += 1
                        continue
                else:
                    out, _ = proc.communicate()
                if proc.returncode != 0:
                    fail(f"{' '.join(cmd)} exited {proc.returncode}: {out}")
                break
            if from_checkpoint > 0:
                break
        else:
            fail(f"{name}: in 20 attempts no kill came after the first checkpoint")
        compare(ref, got)
        print(f"{name}: killed {killed} times, resumed {resumes} times ({from_checkpoint} from a checkpoint): "
              "every file as the uninterrupted run's")

    # A checkpoint that belongs to another configuration, or is damaged, is refused (exit 2).
    d = os.path.join(work, "refused")
    proc = subprocess.Popen([binary, "run", cfg, "--out", d] + cases["pair"] + common + ["--set", "run.checkpoint_every=20"])
    deadline = time.monotonic() + 60
    while not os.path.exists(os.path.join(d, "checkpoint.bin")) and time.monotonic() < deadline:
        time.sleep(0.01)
    proc.kill()
    proc.wait()
    if not os.path.exists(os.path.join(d, "checkpoint.bin")):
        fail("no checkpoint appeared")
    text = open(os.path.join(d, "config.toml")).read()
    with open(os.path.join(d, "config.toml"), "w") as f:
        f.write(text.replace("v0 = 2600", "v0 = 2601"))
    p = subprocess.run([binary, "run", "--resume", d], capture_output=True, text=True)
    if p.returncode != 2 or "config.toml has changed" not in p.stderr:
        fail(f"an edited configuration must be refused with exit 2: {p.returncode} {p.stderr}")
    with open(os.path.join(d, "config.toml"), "w") as f:
        f.write(text)
    with open(os.path.join(d, "checkpoint.bin"), "r+b") as f:
        f.truncate(100)
    p = subprocess.run([binary, "run", "--resume", d], capture_output=True, text=True)
    if p.returncode != 2 or "cannot be used" not in p.stderr or "Delete" not in p.stderr:
        fail(f"a damaged checkpoint must be refused with exit 2: {p.returncode} {p.stderr}")
    print("a checkpoint of another configuration and a damaged one are refused")
    shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
