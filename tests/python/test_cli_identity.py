"""Python and the command line give bit-identical results for the same configuration."""
import json

import pytest

import fragsim

# Keys whose values are wall-clock measurements, different in every run.
WALL_KEYS = {"wall_s", "polygon_steps_per_s", "profile_s"}


def without_wall_time(x):
    if isinstance(x, dict):
        return {k: without_wall_time(v) for k, v in x.items() if k not in WALL_KEYS}
    if isinstance(x, list):
        return [without_wall_time(v) for v in x]
    return x


CONFIGS = [
    {"collision": {"R_A": 5, "v0": 2000}},
    {"collision": {"R_A": 4, "R_B": 3, "v0": 1800, "b": 1.5, "seed": 7},
     "material": {"mu": 0.3, "gamma_n": 1e3, "break_in_compression": True}, "run": {"relax": "none"}},
]


@pytest.mark.parametrize("settings", CONFIGS, ids=["small", "offset-friction-undamped"])
def test_python_and_cli_write_the_same_files(settings, run_cli, tmp_path):
    py_dir, file_dir, set_dir = tmp_path / "python", tmp_path / "cli-file", tmp_path / "cli-set"
    r = fragsim.run(settings, outputs=py_dir)
    # The CLI reads the configuration as TOML text written from Python...
    toml = tmp_path / "config.toml"
    toml.write_text(fragsim.config(settings).to_toml())
    run_cli("run", toml, "--out", file_dir, "-q")
    # ... and as --set overrides of an empty file: the same mapping of the dict's keys.
    empty = tmp_path / "empty.toml"
    empty.write_text("")
    sets = []
    for section, body in settings.items():
        for key, value in body.items():
            sets += ["--set", f"{section}.{key}={json.dumps(value)}"]
    run_cli("run", empty, *sets, "--out", set_dir, "-q")

    want = without_wall_time(json.loads((py_dir / "summary.json").read_text()))
    assert want == without_wall_time(r.summary)
    for cli_dir in (file_dir, set_dir):
        got = without_wall_time(json.loads((cli_dir / "summary.json").read_text()))
        assert got == want, cli_dir
        for name in ("energy.csv", "breaks.csv"):
            assert (cli_dir / name).read_bytes() == (py_dir / name).read_bytes(), f"{cli_dir.name}/{name}"
    assert r.summary["outcome"]["broken"] > 0
