"""fragsim.config: the same keys, checks and messages as the command line."""
import pickle

import pytest

import fragsim


def message(excinfo) -> str:
    return str(excinfo.value)


def test_defaults_and_dict():
    d = fragsim.config().to_dict()
    assert set(d) == {"lattice", "material", "setup", "collision", "wall", "explosion", "projectile", "run"}
    c = fragsim.config({"collision": {"R_A": 8, "v0": 2000}})
    assert c.to_dict()["collision"]["R_A"] == 8.0
    assert c.to_dict()["collision"]["v0"] == 2000.0
    assert c.to_dict()["material"] == d["material"]  # the rest stays at the defaults


def test_dotted_keys_kwargs_and_files(tmp_path):
    a = fragsim.config({"collision.R_A": 8, "run.relax": "none", "material.break_in_compression": True})
    b = fragsim.config(collision={"R_A": 8}, run={"relax": "none"}, material={"break_in_compression": True})
    assert a == b
    assert a.to_dict()["run"]["relax"] == "none"
    f = tmp_path / "c.toml"
    f.write_text(a.to_toml())
    assert fragsim.config(f) == a
    assert fragsim.config(str(f), collision={"v0": 800}).to_dict()["collision"]["v0"] == 800.0
    assert fragsim.config(f, collision={"v0": 800}).to_dict()["collision"]["R_A"] == 8.0
    assert fragsim.parse_config(a.to_toml()) == a
    assert pickle.loads(pickle.dumps(a)) == a
    assert a != fragsim.config()


@pytest.mark.parametrize("settings, names", [
    ({"collision": {"R_AA": 8}}, ["collision.R_AA", "collision.R_A"]),   # unknown key: did you mean
    ({"colision": {"R_A": 8}}, ["colision"]),                             # unknown section
    ({"R_A": 8}, ["R_A", "collision.R_A"]),                               # no section
    ({"collision": {"R_A": -1}}, ["collision.R_A", "-1"]),                # out of range
    ({"material": {"nu_b": 0.5}}, ["material.nu_b"]),                     # out of range
    ({"collision": {"R_A": "big"}}, ["collision.R_A", "big"]),            # wrong type
    ({"collision": {"seed": 1.5}}, ["collision.seed"]),                   # wrong type
    ({"run": {"relax": "sometimes"}}, ["run.relax", "sometimes"]),        # not a choice
    ({"collision": {"R_A": None}}, ["collision.R_A"]),                    # no value
    ({"collision": {"R_A": object()}}, ["collision.R_A"]),                # no TOML form
    ({"collision": {"b": 45}}, ["collision.b"]),                          # across keys: |b| < R_A + R_B
])
def test_bad_input_names_the_key(settings, names):
    with pytest.raises(fragsim.ConfigError) as e:
        fragsim.config(settings)
    for n in names:
        assert n in message(e), message(e)
    assert isinstance(e.value, ValueError)


def test_same_message_as_the_cli(run_cli, tmp_path):
    empty = tmp_path / "empty.toml"
    empty.write_text("")
    p = run_cli("run", empty, "--set", "collision.R_A=-1", "--out", tmp_path / "o", check=False)
    assert p.returncode == 2
    with pytest.raises(fragsim.ConfigError) as e:
        fragsim.config({"collision": {"R_A": -1}})
    assert message(e) in p.stderr, (message(e), p.stderr)


def test_bad_files():
    with pytest.raises(fragsim.ConfigError, match="does-not-exist.toml"):
        fragsim.config("does-not-exist.toml")
    with pytest.raises(fragsim.ConfigError, match="collision.R_A"):
        fragsim.parse_config("[collision]\nR_A = -2\n")
    with pytest.raises(TypeError):
        fragsim.config(42)


def test_run_refuses_bad_input_before_running(tmp_path):
    with pytest.raises(fragsim.ConfigError, match="collision.v0"):
        fragsim.run({"collision": {"v0": -5}})
    with pytest.raises(fragsim.ConfigError, match="polygons"):
        fragsim.run({"collision": {"R_A": 1e5}})  # the resource check: far more polygons than memory
    # From Python the refusal names the keyword, not the command line's option.
    with pytest.raises(fragsim.ConfigError, match="more than max_polygons=100") as refused:
        fragsim.run({"collision": {"R_A": 10}}, max_polygons=100)
    assert "--max-polygons" not in str(refused.value)
    assert "raise the keyword max_polygons" in str(refused.value)
    (tmp_path / "x").write_text("a file")
    with pytest.raises(fragsim.ConfigError, match="overwrite"):
        fragsim.run({"collision": {"R_A": 3}}, outputs=tmp_path)


def test_a_setup_runs_from_a_dict_and_its_bad_keys_are_named():
    r = fragsim.run({"setup": {"kind": "wall"}, "collision": {"R_A": 4, "v0": 800}})
    assert r.summary["derived"]["setup"] == "wall"
    assert r.summary["outcome"]["wall_impulse_g_cm_s"][0] > 0
    assert abs(r.fragments["mass_g"].sum() - r.summary["derived"]["M_tot_g"]) < 1e-9 * r.summary["derived"]["M_tot_g"]
    with pytest.raises(fragsim.ConfigError) as e:
        fragsim.config({"setup": {"kind": "explosion"}, "explosion": {"r0_rel": 1.5}})
    assert "explosion.r0_rel = 1.5" in message(e)
