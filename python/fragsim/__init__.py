"""fragsim from Python: the Kun-Herrmann 2-d fragmentation model of two colliding discs.

    import fragsim
    r = fragsim.run({"collision": {"R_A": 8, "v0": 2000}})
    r.fragments            # pandas DataFrame, heaviest first (mass_g, polygons, vx_cm_s, ...)
    r.summary["outcome"]   # what summary.json holds, as a dict

Units are CGS throughout (cm, g, s, erg), as in the C++ engine; column names carry
them (mass_g, vx_cm_s, E_R_erg). docs/PYTHON.md describes the whole API.

The engine runs with the GIL released: Python threads can run several collisions at
once. Tables are pandas DataFrames when pandas is importable, else dicts of numpy
arrays (Result.arrays() always gives the numpy form).
"""
from __future__ import annotations

import contextlib
import json
import math
import numbers
import os
import sqlite3
import sys
import urllib.parse
from pathlib import Path
from typing import Any, Callable, Mapping, Optional, Union



def _wrong_interpreter(e: ImportError) -> str:
    """Why this interpreter cannot import the package, and what to do: the extension
    fragsim._core and numpy are those of the interpreter it was built for (cmake/python.cmake
    records it in fragsim/_build.py)."""
    here = f"{sys.executable} (Python {sys.version.split()[0]})"
    try:
        from . import _build
        built, built_version, extension = _build.PYTHON, _build.PYTHON_VERSION, _build.EXTENSION
        built_prefix = _build.PYTHON_PREFIX
    except ImportError:  # a package assembled by hand, without the build's record
        built, built_version, extension, built_prefix = "", "", "_core*.so", ""
    # The same interpreter: the same program and the same prefix (a venv of it has its own).
    same = bool(built) and os.path.realpath(built) == os.path.realpath(sys.executable) and \
        os.path.realpath(built_prefix) == os.path.realpath(sys.prefix)
    if same:
        return (f"fragsim cannot be imported: {e}. This is the interpreter the module was built for, {here}; "
                "it needs numpy (and pandas for DataFrames): apt-get install python3-numpy python3-pandas, "
                "or pip install numpy pandas for this interpreter.")
    for_what = f"{built} (Python {built_version})" if built else "another Python"
    return (f"fragsim cannot be imported by this Python, {here}: {e}. This build of the module ({extension}) is "
            f"for {for_what}: run your script with that interpreter, or build the module for this one:\n"
            f"    cmake --preset release -DPython3_EXECUTABLE={sys.executable} && cmake --build --preset release\n"
            "(this interpreter then needs numpy, pandas for DataFrames, and its C headers; pybind11 must be found; "
            "docs/PYTHON.md, \"Build and import\").")


try:
    import numpy as np

    from . import _core
    from ._core import Config, ConfigError, Progress, SimulationError, StoreError, StudyProgress
except ImportError as _e:
    raise ImportError(_wrong_interpreter(_e)) from _e

try:  # pandas is optional: without it every table is a dict of numpy arrays
    import pandas as _pd
except ImportError:  # pragma: no cover - exercised only where pandas is missing
    _pd = None

# Shown as fragsim.ConfigError (not fragsim._core.ConfigError) in tracebacks and reprs.
for _t in (Config, ConfigError, Progress, SimulationError, StoreError, StudyProgress):
    _t.__module__ = __name__
del _t

__version__ = _core.__version__
__all__ = [
    "Config", "ConfigError", "SimulationError", "StoreError", "Progress", "StudyProgress",
    "config", "parse_config", "defaults", "describe", "run", "Result", "State",
    "open_study", "Study", "run_study", "StudyRun", "study_preset_names", "print_progress",
]

PathLike = Union[str, "os.PathLike[str]"]

# --------------------------------------------------------------------------- configuration


def _toml_value(value: Any, key: str) -> str:
    """A Python value as a TOML value (what apply_overrides and the CLI's --set read)."""
    if value is None:
        raise ConfigError(f"{key} = None: give a value, or leave the key out for its default.")
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        v = float(value)
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)  # shortest text that reads back to the same double: 2000.0, 1e-05
    if isinstance(value, str):
        return json.dumps(value)  # a TOML basic string: JSON's escapes are TOML's
    if isinstance(value, (list, tuple, np.ndarray)):
        return "[" + ", ".join(_toml_value(v, f"{key}[{i}]") for i, v in enumerate(value)) + "]"
    if isinstance(value, Mapping):
        return "{ " + ", ".join(f"{_toml_key(str(k))} = {_toml_value(v, f'{key}.{k}')}"
                                for k, v in value.items()) + " }"
    raise ConfigError(f"{key} = {value!r}: a value of Python type {type(value).__name__} has no TOML form; "
                      "give a number, a bool, a string or a list of them.")


def _toml_key(key: str) -> str:
    bare = key and all(c.isalnum() and c.isascii() or c in "_-" for c in key)
    return key if bare else json.dumps(key)


def _overrides(settings: Mapping[str, Any]) -> list:
    """{"collision": {"R_A": 8}} or {"collision.R_A": 8} as ["collision.R_A=8"]."""
    out = []
    for section, body in settings.items():
        if isinstance(body, Mapping):
            for key, value in body.items():
                name = f"{section}.{key}"
                out.append(f"{name}={_toml_value(value, name)}")
        else:
            # "collision.R_A": 8, or a key without its section, which apply_overrides
            # refuses with a "Did you mean collision.R_A?".
            out.append(f"{section}={_toml_value(body, str(section))}")
    return out


def defaults() -> Config:
    """Every key at its default (what `fragsim defaults` prints)."""
    return _core.default_config()


def parse_config(text: str, origin: str = "<string>") -> Config:
    """A configuration from TOML text, checked as `fragsim run` checks a file."""
    return _core.parse_config(text, origin)


def config(source: Union[None, Config, Mapping[str, Any], PathLike] = None, /, **sections: Any) -> Config:
    """A checked configuration.

    source: None (the defaults), a Config, a TOML file path, or a nested dict
    {"collision": {"R_A": 8, "v0": 2000}} (dotted keys {"collision.R_A": 8} work too);
    keyword arguments are sections applied on top: config("run.toml", collision={"v0": 800}).
    A dict's keys are applied to the defaults (or the file) as the CLI's --set overrides,
    with the same checks and messages: an unknown key, a wrong type or a value out of range
    raises ConfigError (a ValueError) naming the key.
    """
    if source is None:
        cfg = _core.default_config()
        settings: dict = {}
    elif isinstance(source, Config):
        cfg = source
        settings = {}
    elif isinstance(source, Mapping):
        cfg = _core.default_config()
        settings = dict(source)
    elif isinstance(source, (str, os.PathLike)):
        cfg = _core.load_config(os.fspath(source))
        settings = {}
    else:
        raise TypeError(f"fragsim.config: source must be None, a Config, a dict or a path, not {type(source).__name__}")
    for name, body in sections.items():
        if not isinstance(body, Mapping):
            raise ConfigError(f"fragsim.config({name}=...): give the section as a dict, e.g. "
                              f"config({name}={{'key': value}}).")
        merged = dict(settings.get(name, {}))
        merged.update(body)
        settings[name] = merged
    overrides = _overrides(settings)
    return cfg.with_overrides(overrides) if overrides else cfg


def _as_config(cfg: Union[None, Config, Mapping[str, Any], PathLike]) -> Config:
    return cfg if isinstance(cfg, Config) else config(cfg)


# --------------------------------------------------------------------------- tables


def _table(columns: dict, index: Optional[str] = None):
    if _pd is None:
        return columns
    df = _pd.DataFrame(columns)
    return df.set_index(index) if index else df


class State:
    """A state of the discs (the final state of a run): per polygon its centroid cx_cm,
    cy_cm (cm), velocity ux_cm_s, uy_cm_s (cm/s), angular velocity omega_rad_s (1/s), body
    (0 = A, 1 = B) and fragment id (0 = heaviest); its vertices are vx_cm[vbeg[k]:vbeg[k+1]],
    vy_cm[...] (counter-clockwise, cm); beams is an (n, 2) array of the intact beams'
    polygon pairs; fragment_size the polygon count of each fragment id."""

    def __init__(self, arrays: dict):
        self._arrays = arrays
        for k, v in arrays.items():
            setattr(self, k, v)

    def __len__(self) -> int:
        return len(self.cx_cm)

    def vertices(self, k: int) -> np.ndarray:
        """The vertices of polygon k as an (m, 2) array (cm)."""
        a, b = int(self.vbeg[k]), int(self.vbeg[k + 1])
        return np.column_stack([self.vx_cm[a:b], self.vy_cm[a:b]])

    @property
    def polygons(self):
        """One row per polygon: centroid, velocity, body, fragment, vertex count."""
        cols = {k: self._arrays[k] for k in ("cx_cm", "cy_cm", "ux_cm_s", "uy_cm_s", "omega_rad_s", "body",
                                              "fragment")}
        cols["vertices"] = np.diff(self.vbeg)
        return _table(cols)

    def arrays(self) -> dict:
        return dict(self._arrays)

    def __repr__(self) -> str:
        return f"<fragsim.State t = {self.time_s:.4g} s, {len(self)} polygons, {len(self.fragment_size)} fragments>"


class Result:
    """The outcome of one collision (fragsim.run).

    summary: what summary.json holds, as a dict (inputs, derived, run, ledger, outcome,
    fragments, profile_s); fragments (heaviest first), breaks, energy: DataFrames (or dicts
    of numpy arrays without pandas); final: the final State (None with final=False).
    """

    def __init__(self, out: "_core.RunOutput"):
        self._out = out
        self._cache: dict = {}

    def _get(self, name: str):
        if name not in self._cache:
            self._cache[name] = getattr(self._out, name)()
        return self._cache[name]

    @property
    def config(self) -> Config:
        return self._out.config

    @property
    def summary(self) -> dict:
        if "summary_dict" not in self._cache:
            self._cache["summary_dict"] = self._out.summary(True)
        return self._cache["summary_dict"]

    def summary_without_wall_time(self) -> dict:
        """The summary without any wall-clock figure (equal for equal inputs)."""
        return self._out.summary(False)

    @property
    def fragments(self):
        """One row per fragment, heaviest first: rank, body (0 = A, 1 = B), mass_g, polygons,
        vx_cm_s, vy_cm_s, cx_cm, cy_cm, kinetic_erg, spin_rad_s, K_rot_erg, K_trans_erg,
        K_internal_erg."""
        return _table(self._get("fragments"), "rank")

    @property
    def breaks(self):
        """One row per broken beam, in order: time_s, step, beam, i, j, body, eps,
        theta_i_rad, theta_j_rad, U_erg, x_cm, y_cm (where: the midpoint of its polygons)."""
        return _table(self._get("breaks"))

    @property
    def energy(self):
        """The energy ledger's samples: time_s, K_erg, U_beams_erg, U_contacts_erg, E_R_erg,
        E_diss_erg (= E_diss_contact_erg + E_diss_relax_erg), total_erg, error_erg,
        rel_error, E_0_erg, broken."""
        return _table(self._get("energy"))

    @property
    def final(self) -> Optional[State]:
        if "final_state" not in self._cache:
            a = self._out.final()
            self._cache["final_state"] = None if a is None else State(a)
        return self._cache["final_state"]

    def arrays(self) -> dict:
        """Every table as dicts of numpy arrays: {"fragments": ..., "breaks": ..., "energy": ...,
        "final": ... or None}."""
        return {"fragments": dict(self._get("fragments")), "breaks": dict(self._get("breaks")),
                "energy": dict(self._get("energy")), "final": self._out.final()}

    # Shortcuts to the summary's most used numbers.
    @property
    def eps_R(self) -> float:
        """E_R / E_0: the share of the impact energy released by breaking (unit: -)."""
        return self.summary["outcome"]["eps_R"]

    @property
    def E_0(self) -> float:
        """The impact energy (unit: erg)."""
        return self._out.E_0_erg

    @property
    def M_tot(self) -> float:
        """The mass of both discs (unit: g)."""
        return self._out.total_mass_g

    def write(self, outputs: PathLike, pictures: bool = True) -> Path:
        """Writes energy.csv, breaks.csv, summary.json (and final.svg, final.png when the
        final state was kept) into `outputs`, as `fragsim run --out` does."""
        d = Path(outputs)
        self._out.write(d, pictures)
        return d

    def __repr__(self) -> str:
        o = self.summary["outcome"]
        return (f"<fragsim.Result eps_R = {o['eps_R']:.4f}, {o['broken']} beams broken, {o['fragments']} fragments, "
                f"ended by {self.summary['run']['end']!r}>")


def _prepare_output_dir(path: PathLike, overwrite: bool) -> Path:
    """As fragsim run: the folder must not hold files (unless overwrite) and be writable,
    checked before the run starts."""
    d = Path(path)
    if d.exists():
        if not d.is_dir():
            raise ConfigError(f"outputs={str(d)!r} exists and is not a folder. Choose another path.")
        if not overwrite and any(d.iterdir()):
            raise ConfigError(f"outputs={str(d)!r} already holds files; fragsim does not overwrite results. Choose "
                              "another folder, or pass overwrite=True to overwrite the files of a run there.")
    else:
        try:
            d.mkdir(parents=True)
        except OSError as e:
            raise ConfigError(f"outputs={str(d)!r} cannot be created: {e.strerror}. Choose a folder you can "
                              "write to.") from None
    if not os.access(d, os.W_OK):
        raise ConfigError(f"outputs={str(d)!r} is not writable. Choose a folder you can write to.")
    return d


def describe(config: Union[None, Config, Mapping[str, Any], PathLike] = None) -> dict:
    """Sets a collision up (the lattice, the discs) without running it and returns its
    derived quantities: polygons_A, polygons_B, N_c (beams), M_tot_g, E_0_erg, dt_s,
    dt_estimate_s, wave_time_s, t_quiet_s, t_1_s, t_cap_s, gamma_per_s."""
    return _core.describe(_as_config(config))


def print_progress(p: Progress) -> None:
    """A progress callback for run(): one line on stderr."""
    phase = "collision" if p.phase == 1 else "relaxation"
    sys.stderr.write(f"\rt = {p.time:.3e} s (cap {p.t_cap:.3e} s) | {phase} | step {p.steps} | broken {p.broken}")
    sys.stderr.flush()


# The engine's refusals name the command line's options; from Python the same limit is a keyword.
_OPTION_KEYWORDS = (("--max-polygons", "max_polygons="), ("--max-cpu-hours", "max_cpu_hours="))


@contextlib.contextmanager
def _python_keywords():
    """Re-raise a ConfigError whose message names a command-line option with the keyword instead."""
    try:
        yield
    except ConfigError as e:
        msg = str(e)
        if not any(opt in msg for opt, _ in _OPTION_KEYWORDS):
            raise
        for opt, kw in _OPTION_KEYWORDS:
            msg = msg.replace(opt + " ", kw).replace(opt, "the keyword " + kw.rstrip("="))
        raise ConfigError(msg) from None


def run(config: Union[None, Config, Mapping[str, Any], PathLike] = None,
        progress: Union[None, bool, Callable[[Progress], Any]] = None,
        outputs: Optional[PathLike] = None, *, overwrite: bool = False, final: bool = True,
        max_polygons: Optional[float] = None, max_cpu_hours: Optional[float] = None) -> Result:
    """Runs one collision and returns its Result.

    config: a Config, a nested dict ({"collision": {"R_A": 8, "v0": 2000}}), a TOML path
    or None (the defaults). progress: a callable receiving a Progress about twice a second
    (True: print_progress); an exception it raises stops the run and propagates, as does
    Ctrl-C. outputs: a folder to write summary.json, energy.csv, breaks.csv (and final.svg,
    final.png) into, as `fragsim run --out`; it must not hold files unless overwrite=True.
    final=False drops the final state. max_polygons, max_cpu_hours: the limits of
    `fragsim run --max-polygons/--max-cpu-hours` (default: what fits this machine).

    The engine runs with the GIL released, so threads can run collisions at once.
    """
    cfg = _as_config(config)
    limits = (float(max_polygons or 0.0), float(max_cpu_hours or 0.0))
    # As fragsim run: the resource check before the folder is made, the folder before the run.
    with _python_keywords():
        _core.check_resources(cfg, *limits, os.fspath(outputs) if outputs is not None else "")
    out_dir = _prepare_output_dir(outputs, overwrite) if outputs is not None else None
    if progress is True:
        progress = print_progress
    elif progress is False:
        progress = None
    out = _core.run(cfg, progress, final, *limits, str(out_dir) if out_dir is not None else "")
    if progress is print_progress:
        sys.stderr.write("\n")
    result = Result(out)
    if out_dir is not None:
        result.write(out_dir)
    return result


# --------------------------------------------------------------------------- studies


def _find_db(path: PathLike) -> Path:
    p = Path(path)
    if p.is_dir():
        p = p / "results.db"
    if not p.is_file():
        raise ConfigError(f"{str(p)!r}: no study results store there. Give a study folder (which holds "
                          "results.db) or the path of its results.db, e.g. studies/quick/results.db.")
    return p


def _not_a_store(db: Path, e: Exception) -> StoreError:
    return StoreError(f"{db}: cannot be read as a fragsim results store ({e}). Give the results.db of a study "
                      "(fragsim study --out DIR writes DIR/results.db).")


def _writer_holds(db: Path) -> bool:
    """Whether a study is writing the store: `fragsim study` holds an exclusive flock on
    DIR/results.db.lock while it runs (src/study/folder.cpp; the kernel drops it when the
    process ends). Looked up in /proc/locks, so that the look itself takes no lock (a study
    starting at that moment would be refused); without /proc/locks, a shared lock tried and
    dropped at once. When it cannot tell, it says yes (the reader that follows is the safe one)."""
    lock = Path(str(db) + ".lock")
    try:
        st = lock.stat()
    except FileNotFoundError:
        return False
    except OSError:
        return True
    try:
        with open("/proc/locks") as f:
            lines = f.read().splitlines()
        wanted = "%02x:%02x:%d" % (os.major(st.st_dev), os.minor(st.st_dev), st.st_ino)
        return any(len(p) > 5 and p[1] == "FLOCK" and p[5] == wanted for p in (ln.split() for ln in lines))
    except OSError:
        pass
    import fcntl
    try:
        fd = os.open(lock, os.O_RDONLY)
    except OSError:
        return True
    try:
        fcntl.flock(fd, fcntl.LOCK_SH | fcntl.LOCK_NB)
        fcntl.flock(fd, fcntl.LOCK_UN)
        return False
    except OSError:
        return True
    finally:
        os.close(fd)


def _connect_read_only(db: Path) -> sqlite3.Connection:
    """A read-only connection that changes nothing of the store's folder when it can:
    - no study writes the store (_writer_holds) and no write-ahead log is left beside it
      (results.db-wal absent or empty): opened immutable (`?mode=ro&immutable=1`), which
      reads the file alone and creates nothing;
    - a study is writing it, or a log is left (a study killed by SIGKILL leaves its last
      events there): opened `?mode=ro`, which reads the log too, so it sees every committed
      event. SQLite then needs the shared-memory index results.db-shm and creates it, and an
      empty results.db-wal, when they are not there and the folder is writable; a running
      study has both already. In a read-only folder that cannot be, and the store is read
      immutable (the log's events are then not seen) if no writer holds it."""
    wal = Path(str(db) + "-wal")
    try:
        wal_size = wal.stat().st_size
    except FileNotFoundError:
        wal_size = 0
    base = "file:" + urllib.parse.quote(str(db.resolve())) + "?mode=ro"

    def connect(uri):
        con = sqlite3.connect(uri, uri=True, isolation_level=None)
        con.execute("SELECT 1 FROM sqlite_master LIMIT 1").fetchall()
        return con

    writer = _writer_holds(db)
    try:
        if not writer and wal_size == 0:
            return connect(base + "&immutable=1")
        try:
            return connect(base)
        except sqlite3.OperationalError:
            # A WAL database in a read-only folder, whose -shm cannot be created: readable as
            # immutable when no writer has it open.
            if writer:
                raise
            return connect(base + "&immutable=1")
    except sqlite3.DatabaseError as e:
        raise _not_a_store(db, e) from None


def _query(con: sqlite3.Connection, sql: str) -> dict:
    cur = con.execute(sql)
    names = [d[0] for d in cur.description]
    rows = cur.fetchall()
    cols = {}
    for k, name in enumerate(names):
        values = [r[k] for r in rows]
        if values and all(isinstance(v, int) for v in values):
            cols[name] = np.array(values, dtype=np.int64)
        elif values and all(v is None or isinstance(v, (int, float)) for v in values):
            cols[name] = np.array([np.nan if v is None else v for v in values], dtype=np.float64)  # NULL is NaN
        else:
            cols[name] = np.array(values, dtype=object)
    if not rows:
        cols = {name: np.array([], dtype=np.float64) for name in names}
    return cols


# The fragment columns that schema 4 of the store added. A store of schema 3 (read as it is:
# a read-only reader never migrates it) has none; they read as NaN, as they do in a migrated
# store for the fragments stored before the migration.
_FRAGMENT_COLUMNS_OF_SCHEMA_4 = ("cx", "cy", "kinetic", "spin", "K_rot")


class Study:
    """A study's results store (results.db), read once, read-only.

    events: one row per stored event (variant, R, eta_index, seed and every measured
    quantity, CGS); fragments: one row per fragment of every event (event_id, rank, body,
    mass, polygons, vx, vy, cx, cy, kinetic, spin, K_rot; the last five NaN for fragments
    stored before schema 4); meta: the study's calibration and thresholds (key -> value,
    JSON-decoded); config: the study file as a dict (config_text: its TOML); info: the
    study row (config_hash, code_version, created_utc, schema_version).
    """

    def __init__(self, db: Path):
        self.path = db
        self.refresh()

    def refresh(self) -> "Study":
        """Reads the store again (a running study adds events)."""
        con = _connect_read_only(self.path)
        try:
            con.execute("BEGIN")  # one snapshot for every table
            study = _query(con, "SELECT config_hash, config_text, code_version, created_utc, schema_version FROM study")
            events = _query(con, "SELECT * FROM events ORDER BY id")
            fragments = _query(con, "SELECT * FROM fragments ORDER BY event_id, rank")
            meta_rows = con.execute("SELECT key, value FROM meta ORDER BY key").fetchall()
            con.execute("COMMIT")
        except sqlite3.DatabaseError as e:
            raise _not_a_store(self.path, e) from None
        finally:
            con.close()
        if len(study["config_hash"]) != 1:
            raise StoreError(f"{self.path}: the store holds no study row; it was not written by fragsim study.")
        self.info = {k: (v[0].item() if hasattr(v[0], "item") else v[0]) for k, v in study.items() if k != "config_text"}
        self.config_text = str(study["config_text"][0])
        # uint64 values are stored as the int64 with the same bits (a seed >= 2^63 reads negative).
        for name in ("seed", "steps", "contained_contacts"):
            if name in events and events[name].dtype == np.int64:
                events[name] = events[name].astype(np.uint64)
        n_fragments = len(fragments.get("rank", []))
        for name in _FRAGMENT_COLUMNS_OF_SCHEMA_4:
            if name not in fragments:  # a store of schema 3
                fragments[name] = np.full(n_fragments, np.nan)
        self._events, self._fragments = events, fragments
        self.meta = {}
        for key, value in meta_rows:
            try:
                self.meta[key] = json.loads(value)
            except ValueError:
                self.meta[key] = value
        return self

    @property
    def config(self) -> dict:
        """The study file (after defaults) as a dict: {"study": {...}, "material": {...}, ...}."""
        import tomllib
        return tomllib.loads(self.config_text)

    @property
    def events(self):
        return _table(self._events)

    @property
    def fragments(self):
        return _table(self._fragments)

    def arrays(self) -> dict:
        return {"events": dict(self._events), "fragments": dict(self._fragments)}

    def __len__(self) -> int:
        return len(self._events.get("id", []))

    def __repr__(self) -> str:
        return f"<fragsim.Study {str(self.path)!r}: {len(self)} events, {len(self._fragments.get('rank', []))} fragments>"


def open_study(path: PathLike) -> Study:
    """Reads a study's results store (a study folder or its results.db) read-only; safe
    while the study is still writing it (the store uses SQLite's WAL mode). It never changes
    results.db; of a finished study it creates nothing beside it, while a study runs (or after
    one was killed) SQLite's results.db-shm and -wal (see _connect_read_only, docs/PYTHON.md)."""
    return Study(_find_db(path))


def _toml_document(doc: Mapping[str, Any]) -> str:
    """A nested dict as a TOML document: top-level dicts are tables, dicts inside them sub-tables."""
    lines: list = []

    def table(prefix: str, body: Mapping[str, Any]) -> None:
        subtables = [(k, v) for k, v in body.items() if isinstance(v, Mapping)]
        if prefix:
            lines.append(f"[{prefix}]")
        for k, v in body.items():
            if not isinstance(v, Mapping):
                lines.append(f"{_toml_key(str(k))} = {_toml_value(v, f'{prefix}.{k}' if prefix else str(k))}")
        lines.append("")
        for k, v in subtables:
            table(f"{prefix}.{_toml_key(str(k))}" if prefix else _toml_key(str(k)), v)

    table("", doc)
    return "\n".join(lines).lstrip("\n") + "\n"


class StudyRun:
    """What run_study did: dir, db, report_dir (paths), E_s_calibration_erg, events_run,
    events_skipped (already stored), events_failed, first_failure, analysis (the content
    of report/data/analysis.json: an estimate that is not a measurement has value None, error
    None and a "reason" string, e.g. analysis["gamma"]["reason"]). study: the store, read with
    open_study."""

    def __init__(self, d: dict):
        self.__dict__.update(d)
        for k in ("dir", "db", "report_dir"):
            setattr(self, k, Path(getattr(self, k)))

    @property
    def study(self) -> Study:
        return open_study(self.db)

    def __repr__(self) -> str:
        return (f"<fragsim.StudyRun {str(self.dir)!r}: {self.events_run} events run, {self.events_skipped} already "
                f"stored, {self.events_failed} failed, E_s = {self.E_s_calibration_erg:.4g} erg>")


def study_preset_names() -> list:
    """The built-in studies (fragsim study --preset NAME)."""
    return list(_core.study_preset_names())


def run_study(study: Union[None, PathLike, Mapping[str, Any]] = None, *, preset: Optional[str] = None,
              out: Optional[PathLike] = None, jobs: int = 0, new_study: bool = False, report: bool = True,
              progress: Optional[Callable[[StudyProgress], Any]] = None,
              note: Optional[Callable[[str], Any]] = None,
              max_polygons: Optional[float] = None, max_cpu_hours: Optional[float] = None) -> StudyRun:
    """Runs or resumes a study (as `fragsim study`), with the GIL released.

    study: a study file (TOML path), or a dict of its sections ({"study": {"radii": [3.0],
    "eta": [0.5, 1.0], ...}, "material": {...}}), which is written to OUT/study.toml; or
    preset="quick" (study_preset_names()). out: the study folder (default
    studies/<name>); run again on the same folder, it runs only what the store lacks.
    jobs: events at once (0: every core). report: draw the report with gnuplot.
    progress(StudyProgress) and note(str) are called from this thread; an exception
    either raises (or Ctrl-C) stops the study after the events in flight.
    """
    study_file = ""
    if isinstance(study, Mapping):
        if out is None:
            raise ConfigError("run_study(study={...}) needs out=DIR: the study file is written to DIR/study.toml.")
        Path(out).mkdir(parents=True, exist_ok=True)
        path = Path(out) / "study.toml"
        path.write_text(_toml_document(study))
        study_file = str(path)
    elif study is not None:
        study_file = os.fspath(study)
    with _python_keywords():
        res = _core.run_study(study_file, preset or "", os.fspath(out) if out is not None else "", int(jobs),
                              bool(new_study), bool(report), float(max_polygons or 0.0),
                              float(max_cpu_hours or 0.0), progress, note)
    return StudyRun(res)
