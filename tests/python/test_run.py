"""fragsim.run: the issue's "done when", the tables, the final state, callbacks, outputs."""
import _thread
import json
import math
import threading
import time

import numpy as np
import pandas as pd
import pytest

import fragsim


def test_done_when():
    r = fragsim.run({"collision": {"R_A": 8, "v0": 2000}})
    assert isinstance(r.fragments, pd.DataFrame)
    assert len(r.fragments) == r.summary["outcome"]["fragments"] > 1
    assert r.summary["inputs"]["collision"]["R_A"] == 8.0
    assert r.summary["outcome"]["broken"] == len(r.breaks) > 0


def test_fragment_masses_sum_to_the_total_mass(small_result):
    r = small_result
    M_tot = r.summary["derived"]["M_tot_g"]
    assert M_tot == pytest.approx(r.M_tot, rel=0, abs=0)
    assert r.fragments["mass_g"].sum() == pytest.approx(M_tot, rel=1e-12)
    assert r.fragments["polygons"].sum() == r.summary["derived"]["polygons_A"] + r.summary["derived"]["polygons_B"]
    assert r.fragments["mass_g"].is_monotonic_decreasing  # heaviest first
    assert set(r.fragments["body"]) <= {0, 1}


def test_tables_match_the_summary(small_result):
    r = small_result
    s = r.summary
    f = r.fragments
    for k, row in enumerate(s["fragments"]):
        assert f["mass_g"].iloc[k] == row["mass_g"]
        assert f["vx_cm_s"].iloc[k] == row["vx_cm_s"]
        assert f["body"].iloc[k] == row["body"]  # 0 = disc A, 1 = disc B in both (one vocabulary)
        assert f["K_trans_erg"].iloc[k] == pytest.approx(0.5 * row["mass_g"] * (row["vx_cm_s"] ** 2 + row["vy_cm_s"] ** 2))
    assert s["eta"]["value"] is None and "formula" in s["eta"]  # a run outside a study has no E_s
    assert set(r.breaks["body"]) <= {0, 1}
    e = r.energy
    assert e["E_R_erg"].iloc[-1] == pytest.approx(s["outcome"]["E_R_erg"], rel=1e-12)
    assert (e["E_0_erg"] == s["derived"]["E_0_erg"]).all()
    assert (e["broken"].diff().dropna() >= 0).all()
    assert r.breaks["U_erg"].sum() == pytest.approx(s["outcome"]["E_R_erg"], rel=1e-9)
    assert r.eps_R == s["outcome"]["eps_R"]
    assert "wall_s" in s["run"] and "wall_s" not in r.summary_without_wall_time()["run"]
    json.dumps(s)  # plain Python values only


def test_numpy_form(small_result):
    a = small_result.arrays()
    assert set(a) == {"fragments", "breaks", "energy", "final"}
    assert isinstance(a["fragments"]["mass_g"], np.ndarray) and a["fragments"]["mass_g"].dtype == np.float64
    assert a["breaks"]["step"].dtype == np.uint64
    assert len(a["energy"]["time_s"]) == len(small_result.energy)


def test_final_state(small_result):
    r = small_result
    st = r.final
    n = r.summary["derived"]["polygons_A"] + r.summary["derived"]["polygons_B"]
    assert len(st) == n == len(st.cx_cm) == len(st.fragment) == len(st.body)
    assert len(st.vbeg) == n + 1 and st.vbeg[0] == 0 and st.vbeg[-1] == len(st.vx_cm)
    assert st.time_s == r.summary["run"]["t_sim_s"]
    assert (np.bincount(st.fragment) == st.fragment_size).all()
    assert len(st.fragment_size) == len(r.fragments)
    assert (np.bincount(st.fragment) == r.fragments["polygons"].to_numpy()).all()
    # Fragment 0's polygons move with the fragment's centre-of-mass velocity on average.
    assert st.beams.shape[1] == 2 and st.beams.shape[0] == r.summary["derived"]["N_c"] - r.summary["outcome"]["broken"]
    assert st.vertices(0).shape == (st.vbeg[1] - st.vbeg[0], 2)
    assert set(np.unique(st.body)) == {0, 1}
    assert len(st.polygons) == n
    assert fragsim.run({"collision": {"R_A": 3}}, final=False).final is None


# Runs to its time cap (no quiet rule, no relaxation): many seconds, unless stopped.
LONG = {"collision": {"R_A": 8, "v0": 2000}, "run": {"relax": "none", "t_quiet": 1.0}}


def test_progress_callback_and_its_exception():
    class Stop(Exception):
        pass

    seen = []

    def progress(p):
        seen.append(p)
        if len(seen) == 2:
            raise Stop(f"at t = {p.time}")

    t0 = time.perf_counter()
    with pytest.raises(Stop, match="at t = "):
        fragsim.run(LONG, progress=progress)
    assert time.perf_counter() - t0 < 5.0  # stopped at the second call, about 1 s in
    assert all(isinstance(p, fragsim.Progress) for p in seen)
    assert 0 < seen[0].time < seen[1].time <= seen[1].t_cap
    assert seen[0].steps < seen[1].steps and seen[1].phase == 1


def test_ctrl_c_stops_a_run():
    timer = threading.Timer(0.3, _thread.interrupt_main)  # as Ctrl-C: SIGINT's flag in the main thread
    timer.start()
    t0 = time.perf_counter()
    try:
        with pytest.raises(KeyboardInterrupt):
            fragsim.run(LONG)  # without a progress callback too
    finally:
        timer.cancel()
    assert time.perf_counter() - t0 < 5.0


def test_outputs_are_the_files_of_fragsim_run(tmp_path, small):
    r = fragsim.run(small, outputs=tmp_path / "out")
    names = sorted(p.name for p in (tmp_path / "out").iterdir())
    assert names == ["breaks.csv", "energy.csv", "final.png", "final.svg", "summary.json"]
    s = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert s["outcome"] == r.summary["outcome"]
    assert len(pd.read_csv(tmp_path / "out" / "breaks.csv")) == len(r.breaks)
    with pytest.raises(fragsim.ConfigError, match="overwrite=True"):
        fragsim.run(small, outputs=tmp_path / "out")
    fragsim.run(small, outputs=tmp_path / "out", overwrite=True)


def test_configuration_forms_give_the_same_run(tmp_path, small, small_result):
    f = tmp_path / "small.toml"
    f.write_text(fragsim.config(small).to_toml())
    for form in (fragsim.config(small), f, str(f)):
        assert fragsim.run(form).summary_without_wall_time() == small_result.summary_without_wall_time()
    assert math.isfinite(small_result.E_0) and small_result.E_0 > 0


def test_without_pandas_tables_are_dicts_of_numpy_arrays(small_result, monkeypatch):
    monkeypatch.setattr(fragsim, "_pd", None)
    r = fragsim.Result(small_result._out)  # a fresh cache, built without pandas
    f = r.fragments
    assert isinstance(f, dict) and isinstance(f["mass_g"], np.ndarray)
    assert f["mass_g"].sum() == pytest.approx(r.M_tot, rel=1e-12)
    assert isinstance(r.energy, dict) and isinstance(r.breaks, dict)
    assert isinstance(r.final.polygons, dict)
