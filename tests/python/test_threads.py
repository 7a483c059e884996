"""The engine runs with the GIL released: Python threads run collisions at once, Python
code keeps running beside them, and the results are those of running them one after
the other."""
import threading
import time

import fragsim

# About 1-3 s each on one core.
CONFIGS = [{"collision": {"R_A": 9, "v0": 2000, "seed": s}, "run": {"relax": "none"}} for s in (1, 2)]


def test_threads_run_collisions_beside_python_code_and_agree_with_sequential_runs():
    results = [None, None]
    errors = []

    def work(k):
        try:
            results[k] = fragsim.run(CONFIGS[k])
        except BaseException as e:  # noqa: BLE001 - reported by the main thread
            errors.append(e)

    threads = [threading.Thread(target=work, args=(k,)) for k in (0, 1)]
    beats = []
    t0 = time.perf_counter()
    for t in threads:
        t.start()
    # A heartbeat in this thread while both collisions run. Were the GIL held by the
    # engine, it would stop for a whole run (the engine takes the GIL back only twice a
    # second, for its progress call); released, it beats every few milliseconds.
    while any(t.is_alive() for t in threads):
        beats.append(time.perf_counter())
        time.sleep(0.005)
    for t in threads:
        t.join()
    wall = time.perf_counter() - t0
    assert not errors, errors
    assert len(beats) > 10, f"Python ran {len(beats)} times in {wall:.2f} s while the engine ran"
    gaps = [b - a for a, b in zip(beats, beats[1:])]
    assert wall > 0.8, f"the collisions took {wall:.2f} s: too short to show anything"
    assert max(gaps) < 0.3, f"Python stood still for {max(gaps):.2f} s of {wall:.2f} s while the engine ran"
    # The two runs overlapped in time: their engine wall times (set-up excluded) add up to
    # more than the time both took. One after the other, they could not exceed it.
    engine = sum(r.summary["run"]["wall_s"] for r in results)
    assert engine > 1.2 * wall, f"the runs took {engine:.2f} s of engine time in {wall:.2f} s: they did not overlap"

    for k in (0, 1):
        alone = fragsim.run(CONFIGS[k])
        assert results[k].summary_without_wall_time() == alone.summary_without_wall_time()
        assert results[k].breaks.equals(alone.breaks)
        assert results[k].fragments.equals(alone.fragments)
