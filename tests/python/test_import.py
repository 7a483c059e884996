"""Under an interpreter it was not built for (pyenv, conda, a venv) `import fragsim` says which
interpreter the module was built for and how to build it for this one, instead of a bare
numpy or extension ImportError (issue 22); the build records its interpreter in fragsim/_build.py."""
import os
import subprocess
import sys
from pathlib import Path

import fragsim


def package_dir():
    return Path(fragsim.__file__).resolve().parent


def import_with(python, *flags):
    env = dict(os.environ, PYTHONPATH=str(package_dir().parent))
    return subprocess.run([str(python), *flags, "-c", "import fragsim"], capture_output=True, text=True, env=env)


def test_the_build_records_its_interpreter():
    from fragsim import _build
    assert os.path.realpath(_build.PYTHON) == os.path.realpath(sys.executable)  # ctest runs the suite with it
    assert _build.PYTHON_VERSION.split(".")[:2] == [str(sys.version_info.major), str(sys.version_info.minor)]
    assert (package_dir() / _build.EXTENSION).is_file()


def test_another_interpreter_is_told_what_to_do(tmp_path):
    # A venv of this Python without its site packages: another interpreter, without numpy.
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(tmp_path / "venv")], check=True)
    other = tmp_path / "venv" / "bin" / "python3"
    p = import_with(other)
    assert p.returncode != 0
    from fragsim import _build
    assert f"fragsim cannot be imported by this Python, {other}" in p.stderr, p.stderr
    assert f"is for {_build.PYTHON} (Python {_build.PYTHON_VERSION})" in p.stderr, p.stderr
    assert f"cmake --preset release -DPython3_EXECUTABLE={other} && cmake --build --preset release" in p.stderr
    assert "No module named 'numpy'" in p.stderr  # the cause is kept


def test_the_right_interpreter_without_numpy_is_told_to_install_it():
    p = import_with(sys.executable, "-S")  # no site packages: no numpy
    assert p.returncode != 0
    assert "This is the interpreter the module was built for" in p.stderr, p.stderr
    assert "python3-numpy" in p.stderr


def test_the_build_takes_another_interpreter(tmp_path):
    """-DPython3_EXECUTABLE=... picks the interpreter of the module (configured, not built here:
    a whole build takes minutes; docs/PYTHON.md says how it was built and imported under pyenv),
    and given to an existing build tree it replaces the previous one."""
    import shutil
    cmake = shutil.which("cmake")
    if not cmake or not shutil.which("ninja"):
        import pytest
        pytest.skip("cmake or ninja not on PATH")
    root = Path(__file__).resolve().parents[2]
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", "--system-site-packages", str(tmp_path / "venv")],
                   check=True)
    other = tmp_path / "venv" / "bin" / "python3"
    build = tmp_path / "build"

    def configure(python):
        p = subprocess.run([cmake, "-S", str(root), "-B", str(build), "-G", "Ninja", f"-DPython3_EXECUTABLE={python}",
                            "-DFRAGSIM_BUILD_TESTS=OFF", "-DFRAGSIM_BUILD_BENCH=OFF"], capture_output=True, text=True)
        assert p.returncode == 0, p.stdout + p.stderr
        record = (build / "python" / "fragsim" / "_build.py").read_text()
        return p.stdout, record

    out, record = configure(other)
    assert f"fragsim: Python module for {other} " in out, out
    assert f'PYTHON = "{other}"' in record and f'PYTHON_PREFIX = "{tmp_path / "venv"}"' in record
    out, record = configure(sys.executable)
    assert f"the Python interpreter changed from {other}" in out, out
    assert f"fragsim: Python module for {sys.executable} " in out, out
    assert f'PYTHON = "{sys.executable}"' in record
