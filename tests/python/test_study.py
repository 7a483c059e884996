"""open_study reads a study's store read-only, also while the study writes it; run_study
resumes it from Python."""
import json
import math
import shutil
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import fragsim

# The golden test's tiny study (tests/run/test_golden.cpp): 2 radii x 3 eta x 2 events,
# a calibration and a threshold search, at R = 3-4 cm. About 10 s on two cores.
TINY = """[study]
name = "tiny"
radii = [3.0, 4.0]
eta = [0.2, 0.5, 1.0]
n_events = 2
calibration_events = 2
threshold_events = 1
picture_eta = []
"""


def counts(db):
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    try:
        return {t: con.execute(f"SELECT count(*) FROM {t}").fetchone()[0] for t in ("events", "fragments", "meta")}
    finally:
        con.close()


@pytest.fixture(scope="module")
def tiny_study(fragsim_binary, tmp_path_factory):
    """The tiny study made by `fragsim study`, read with open_study while it runs."""
    d = tmp_path_factory.mktemp("study")
    (d / "tiny.toml").write_text(TINY)
    out = d / "s"
    proc = subprocess.Popen([str(fragsim_binary), "study", str(d / "tiny.toml"), "-q", "-j", "2", "--out", str(out)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    snapshots = []
    while proc.poll() is None:
        if (out / "results.db").exists():
            try:
                s = fragsim.open_study(out)
            except fragsim.StoreError as e:  # the store is created in one transaction: never half there
                pytest.fail(f"open_study failed while the study was writing: {e}")
            snapshots.append((len(s.events), len(s.fragments), int(s.events["n_fragments"].sum()) if len(s) else 0))
        time.sleep(0.1)
    assert proc.wait() == 0, proc.stderr.read()
    return out, snapshots


def test_open_study_matches_the_store(tiny_study):
    out, _ = tiny_study
    s = fragsim.open_study(out)
    c = counts(out / "results.db")
    assert len(s.events) == c["events"] >= 2 * 3 * 2  # the grid, and the calibration's events
    assert len(s.fragments) == c["fragments"] == s.events["n_fragments"].sum()
    assert len(s.meta) == c["meta"] > 0
    assert isinstance(s.events, pd.DataFrame) and isinstance(s.fragments, pd.DataFrame)
    assert sorted(s.events["R"].unique()) == [3.0, 4.0]
    assert set(s.fragments["event_id"]) <= set(s.events["id"])
    # Each event's fragment masses add up to its total mass.
    m = s.fragments.groupby("event_id")["mass"].sum()
    ev = s.events.set_index("id")
    assert np.allclose(m.to_numpy(), ev.loc[m.index, "M_tot"].to_numpy(), rtol=1e-12)
    assert s.config["study"]["radii"] == [3.0, 4.0]
    assert s.config["study"]["n_events"] == 2
    assert s.info["schema_version"] >= 1
    # The path of results.db works as well as the folder.
    assert len(fragsim.open_study(out / "results.db").events) == len(s.events)


def test_open_study_while_the_study_writes(tiny_study):
    _, snapshots = tiny_study
    assert snapshots, "the study ended before its store could be read"
    for events, fragments, n_fragments in snapshots:
        assert fragments == n_fragments  # every snapshot consistent: an event with all its fragments
    assert [e for e, _, _ in snapshots] == sorted(e for e, _, _ in snapshots)


def beside(db):
    """The files in the store's folder whose names start with results.db."""
    return sorted(p.name for p in db.parent.iterdir() if p.name.startswith("results.db"))


def test_open_study_of_a_finished_study_creates_nothing(tiny_study, tmp_path):
    """No writer holds the store and no log is left: open_study reads it immutable, and the
    folder (writable) holds afterwards exactly what it held before: no results.db-wal or -shm."""
    out, _ = tiny_study
    d = tmp_path / "copy"
    d.mkdir()
    shutil.copy(out / "results.db", d / "results.db")
    shutil.copy(out / "results.db.lock", d / "results.db.lock")  # the lock file stays; no one holds it
    before = beside(d / "results.db")
    assert before == ["results.db", "results.db.lock"]
    data = (d / "results.db").read_bytes()
    s = fragsim.open_study(d)
    s.refresh()
    assert len(s.events) == counts(out / "results.db")["events"]
    assert beside(d / "results.db") == before
    assert (d / "results.db").read_bytes() == data


def test_open_study_beside_a_writer_reads_its_log(tiny_study, tmp_path):
    """While a study holds the lock, or after one was killed with its last events in
    results.db-wal, open_study reads the log too (mode=ro): the events there are seen. SQLite
    needs results.db-shm for that; results.db is not changed."""
    import fcntl
    out, _ = tiny_study
    d = tmp_path / "live"
    d.mkdir()
    shutil.copy(out / "results.db", d / "results.db")
    # A writer's connection with an event's worth of data in its log, not checkpointed: a copy of
    # the folder then is what a study killed at that moment leaves.
    w = sqlite3.connect(d / "results.db", isolation_level=None)
    w.execute("PRAGMA journal_mode=WAL")
    w.execute("PRAGMA wal_autocheckpoint=0")
    w.execute("INSERT INTO meta(key, value, updated_utc) VALUES ('test_key_in_the_log', '42', '2024-01-01T00:00:00Z')")
    killed = tmp_path / "killed"
    killed.mkdir()
    for name in ("results.db", "results.db-wal"):
        shutil.copy(d / name, killed / name)
    data = (killed / "results.db").read_bytes()
    s = fragsim.open_study(killed)
    assert s.meta["test_key_in_the_log"] == 42  # read from the log: not immutable
    assert (killed / "results.db").read_bytes() == data
    assert "results.db-shm" in beside(killed / "results.db")  # SQLite's index of the log, as documented
    # A running study: the lock held (flock, as fragsim study does) and its log there.
    with open(d / "results.db.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        assert fragsim._writer_holds(d / "results.db")
        assert fragsim.open_study(d).meta["test_key_in_the_log"] == 42
    assert not fragsim._writer_holds(d / "results.db")
    w.close()


def test_open_study_refuses_what_is_not_a_store(tmp_path):
    with pytest.raises(fragsim.ConfigError, match="results.db"):
        fragsim.open_study(tmp_path)
    (tmp_path / "results.db").write_text("not sqlite")
    with pytest.raises(fragsim.StoreError):
        fragsim.open_study(tmp_path)


def test_run_study_resumes_from_python(tiny_study):
    out, _ = tiny_study
    before = counts(out / "results.db")
    seen, notes = [], []
    r = fragsim.run_study(out.parent / "tiny.toml", out=out, jobs=2, report=False, progress=seen.append,
                          note=notes.append)
    assert r.events_run == 0 and r.events_failed == 0
    assert r.events_skipped == 2 * 3 * 2  # every grid event is stored already
    assert r.E_s_calibration_erg > 0
    assert r.db == out / "results.db"
    assert "E_s" in str(r.analysis) or isinstance(r.analysis, dict)
    assert any("tiny" in n for n in notes), notes
    assert counts(out / "results.db") == before
    assert len(r.study.events) == before["events"]


def test_analysis_says_what_is_not_measured(tiny_study):
    """An estimate that is not a measurement (include/fragsim/base/measurement.hpp) reaches Python as
    {"value": None, "error": None, "reason": "..."}: the tiny study's three eta leave beta and gamma
    too few grid points on either side of eta_c. The script that quotes analysis.json in write-ups
    copes with the nulls and prints the reasons."""
    out, _ = tiny_study
    a = fragsim.run_study(out.parent / "tiny.toml", out=out, jobs=2, report=False).analysis
    not_measured = []
    for k in ("eta_c_epsR", "eta_c_M2M1", "beta", "gamma", "tau"):
        v = a[k]
        if v["value"] is None:
            assert v["error"] is None and isinstance(v["reason"], str) and v["reason"], (k, v)
            not_measured.append(k)
        else:
            assert "reason" not in v and math.isfinite(v["value"]), (k, v)
    assert {"beta", "gamma"} <= set(not_measured), a
    for row in a["scaling"]:
        for k in ("sigma", "tau", "beta", "gamma", "alpha"):
            assert (row[k]["value"] is None) == ("reason" in row[k]), row
    script = Path(__file__).resolve().parents[2] / "scripts" / "study_summary.py"
    p = subprocess.run([sys.executable, str(script), str(out / "report" / "data" / "analysis.json")],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert f"beta = not measured ({a['beta']['reason']})" in p.stdout, p.stdout
    # The run checks and the critical point across sizes, with no NaN printed as a number.
    assert "Run checks:" in p.stdout and "largest ledger error" in p.stdout, p.stdout
    assert "The critical point across sizes" in p.stdout, p.stdout
    assert "nan" not in p.stdout.lower().replace("nano", ""), p.stdout


def test_study_summary_applies_the_rule_to_a_file_without_reasons(tmp_path):
    """An analysis.json written before the reasons: the summary judges each estimate by the rule of
    include/fragsim/base/measurement.hpp, and shows no non-measurement as a number."""
    a = {"study": "old", "code_version": "0.1.0+old", "events": 3, "grid_events": 2, "cpu_seconds": 36.0,
         "E_s_calibration": 1.0e6, "calibration_eta": 1.0, "threshold": [], "eta_c_by_R": [],
         "tau": {"value": 3.3, "error": 0.18, "n": 4},                 # outside 1 < tau < 3
         "beta": [0.1, 0.5],                                           # consistent with zero
         "gamma": {"value": 1.2, "error": 1e-16, "n": 5},              # round-off: no error
         "tau_windows": [{"lo_polygons": 4.0, "hi_cutoff": 0.1, "tau": 2.1, "error": 0.1, "n": 2,
                          "window": [4.0, 30.0]}]}                     # too few bins
    f = tmp_path / "analysis.json"
    f.write_text(json.dumps(a))
    script = Path(__file__).resolve().parents[2] / "scripts" / "study_summary.py"
    p = subprocess.run([sys.executable, str(script), str(f)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    out = p.stdout
    assert "tau = not measured (3.3 is outside its physical range 1 < x < 3)" in out, out
    assert "beta = not measured (its error 0.5 is not smaller than the magnitude of its value 0.1" in out, out
    assert "gamma = 1.2 (" not in out and "gamma = 1.2," in out, out
    assert "| 4 | 0.1 | not measured (its fit has 2 points, fewer than the 3 it needs) | 2 |" in out, out
    for shown in ("3.3 ±", "0.1 ± 0.5", "2.1 ±"):
        assert shown not in out, out


def test_run_study_from_a_dict_with_progress(tmp_path):
    study = {"study": {"name": "mini", "radii": [3.0], "eta": [0.5, 1.0], "n_events": 1, "calibration_events": 1,
                       "threshold_events": 0, "picture_eta": []},
             "material": {"t_theta_deg": 5.0}}
    seen = []
    r = fragsim.run_study(study, out=tmp_path / "mini", jobs=2, report=False, progress=seen.append)
    assert r.events_run >= 2 and r.events_failed == 0 and r.events_skipped == 0
    assert seen and all(isinstance(p, fragsim.StudyProgress) for p in seen), seen
    assert {p.stage for p in seen} >= {"calibration", "events"}, seen
    s = r.study
    assert len(s.events) == counts(r.db)["events"] >= 2
    assert s.config["study"]["eta"] == [0.5, 1.0]
    assert s.config["material"]["t_theta_deg"] == 5.0
    assert (tmp_path / "mini" / "study.toml").is_file()
    assert "t_theta_deg = 5.0" in (tmp_path / "mini" / "study.toml").read_text()


def test_run_study_bad_input(tmp_path):
    with pytest.raises(fragsim.ConfigError, match="unknown preset"):
        fragsim.run_study(preset="nope", out="/nonexistent/never")
    with pytest.raises(fragsim.ConfigError, match="study.radii"):
        fragsim.run_study({"study": {"radii": [], "eta": [0.5]}}, out=tmp_path / "bad")


# The fragments table as schema 3 wrote it (tests/study/test_store.cpp: kSchema3Fragments).
SCHEMA3_FRAGMENTS = """CREATE TABLE fragments (
  event_id INTEGER NOT NULL REFERENCES events(id) ON DELETE CASCADE,
  rank INTEGER NOT NULL CHECK (rank >= 0),
  body INTEGER NOT NULL,
  mass CHECK (typeof(mass) IN ('real', 'null')),
  polygons INTEGER NOT NULL CHECK (polygons BETWEEN 0 AND 4294967295),
  vx CHECK (typeof(vx) IN ('real', 'null')),
  vy CHECK (typeof(vy) IN ('real', 'null')),
  PRIMARY KEY (event_id, rank)
) WITHOUT ROWID;"""
# The columns of the events table of schema 3; schema 4 appended the others.
SCHEMA3_EVENT_COLUMNS = set("""id config_hash variant R eta_index seed eta_nominal v0 code_version N_c M_A M_B M_tot
E_0 E_R broken K U_beams U_contacts E_diss E_diss_relax ledger_error max_rel_error t_sim wave_time steps wall relaxed
end_rule phase1_time phase1_rule phase1_E_R phase1_broken phase1_fragments breaks_phase2 contained_contacts K_trans
K_rot K_internal jet_fragments jet_mass jet_K breaks_bending breaks_compression n_fragments stored_utc""".split())


def test_a_schema_3_store_is_read_as_it_is_and_resumed_after_migrating(tiny_study, tmp_path):
    out, _ = tiny_study
    new = fragsim.open_study(out)
    assert new.info["schema_version"] == 4
    assert np.isfinite(new.fragments[["cx", "cy", "kinetic", "spin", "K_rot"]].to_numpy()).all()
    # The same store as schema 3 wrote it: five fields per fragment.
    old_dir = tmp_path / "s"
    old_dir.mkdir()
    db = old_dir / "results.db"
    src = sqlite3.connect(f"file:{out / 'results.db'}?mode=ro", uri=True)
    dst = sqlite3.connect(db)
    src.backup(dst)
    src.close()
    added = [r[1] for r in dst.execute("PRAGMA table_info(events)") if r[1] not in SCHEMA3_EVENT_COLUMNS]
    dst.executescript("BEGIN; CREATE TEMP TABLE keep AS SELECT event_id, rank, body, mass, polygons, vx, vy FROM "
                      "fragments; DROP TABLE fragments; " + SCHEMA3_FRAGMENTS + " INSERT INTO fragments SELECT * "
                      "FROM keep; DROP TABLE keep; " + "".join(f"ALTER TABLE events DROP COLUMN {c}; " for c in added) +
                      "UPDATE study SET schema_version = 3; PRAGMA user_version = 3; COMMIT;")
    assert {r[1] for r in dst.execute("PRAGMA table_info(events)")} == SCHEMA3_EVENT_COLUMNS
    dst.close()
    before = db.read_bytes()
    # open_study (read-only) reads it: the five new fields NaN, the others as stored; the file unchanged.
    old = fragsim.open_study(db)
    assert old.info["schema_version"] == 3
    assert len(old.events) == len(new.events) and len(old.fragments) == len(new.fragments)
    assert list(old.fragments.columns) == list(new.fragments.columns)
    assert old.fragments[["cx", "cy", "kinetic", "spin", "K_rot"]].isna().all().all()
    cols = ["event_id", "rank", "body", "mass", "polygons", "vx", "vy"]
    pd.testing.assert_frame_equal(old.fragments[cols], new.fragments[cols])
    assert db.read_bytes() == before
    # The study resumes it: migrated (said once, through note), nothing re-run, new fields NaN.
    notes = []
    r = fragsim.run_study(out.parent / "tiny.toml", out=old_dir, jobs=2, report=False, note=notes.append)
    assert r.events_run == 0 and r.events_failed == 0
    migrated = [n for n in notes if "migrated to schema version 4" in n]
    assert len(migrated) == 1, notes
    assert f"{len(new.fragments)} fragments stored before" in migrated[0]
    after = fragsim.open_study(old_dir)
    assert after.info["schema_version"] == 4
    assert after.fragments["spin"].isna().all()
    with sqlite3.connect(f"file:{db}?mode=ro", uri=True) as con:
        assert con.execute("PRAGMA user_version").fetchone()[0] == 4
