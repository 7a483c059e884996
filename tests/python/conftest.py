"""Shared fixtures of the Python tests: the package under test and the command line.

Run by ctest (Python.pytest), which sets PYTHONPATH to the build tree's python/ folder
and FRAGSIM_BINARY to the fragsim command of the same build; by hand:

    PYTHONPATH=build/release/python FRAGSIM_BINARY=build/release/fragsim \
        /usr/bin/python3 -m pytest tests/python
"""
import os
import subprocess
from pathlib import Path

import pytest

import fragsim


def _binary() -> Path:
    env = os.environ.get("FRAGSIM_BINARY")
    if env:
        return Path(env)
    # The build tree: <build>/python/fragsim/__init__.py beside <build>/fragsim.
    return Path(fragsim.__file__).resolve().parents[2] / "fragsim"


@pytest.fixture(scope="session")
def fragsim_binary() -> Path:
    b = _binary()
    if not (b.is_file() and os.access(b, os.X_OK)):
        if os.environ.get("FRAGSIM_BINARY"):
            pytest.fail(f"FRAGSIM_BINARY={b} is not an executable file")
        pytest.skip(f"the fragsim command is not at {b}; set FRAGSIM_BINARY")
    return b


@pytest.fixture(scope="session")
def run_cli(fragsim_binary):
    """Runs `fragsim ARGS...`, returns the CompletedProcess (text)."""
    def run(*args, check=True):
        p = subprocess.run([str(fragsim_binary), *map(str, args)], capture_output=True, text=True)
        if check and p.returncode != 0:
            raise AssertionError(f"fragsim {' '.join(map(str, args))} exited {p.returncode}:\n{p.stderr}")
        return p
    return run


@pytest.fixture(scope="session")
def small():
    """A small collision (R = 5 cm, about 160 polygons) that breaks beams and makes
    fragments in well under a second."""
    return {"collision": {"R_A": 5, "v0": 2000}}


@pytest.fixture(scope="session")
def small_result(small):
    return fragsim.run(small)
