"""avoidlab from Python: configs, Monte Carlo studies and their results.

The words are the command line's: a :class:`Config` is what ``--config``,
``--overlay`` and ``--set`` build; :func:`monte_carlo` is ``avoidlab mc``
and its result holds the files ``avoidlab mc`` writes (``runs.csv``,
``summary.json``, ``manifest.json``), with ``.runs`` as a
``pandas.DataFrame`` (a dict of numpy arrays without pandas), ``.bands``
with the Wilson intervals and ``.summary`` as a dict. ``.write(dir)`` puts
those files into ``dir`` byte for byte.

C++ runs with the GIL released, so ``threads=2`` uses two cores. Ctrl-C
during a study stops it the way the command line does (the runs in flight
finish) and raises ``KeyboardInterrupt``; the finished runs are kept in
``KeyboardInterrupt.args[1]``. See docs/python.md.
"""

import csv
import io
import json
import math
import os
import pathlib
import shutil
import tempfile

from . import _avoidlab

__all__ = ["Config", "MonteCarloResult", "monte_carlo", "estimators",
           "StudyFiles", "reproduce", "compare", "tune", "replay", "run",
           "Episode", "tuning_space", "objective",
           "version", "Estimator", "register_estimator", "Real", "Integer",
           "Boolean", "Text", "UavState", "Bearing", "UavMotion",
           "EstimatorBeliefs"]

UavState = _avoidlab.UavState
Bearing = _avoidlab.Bearing
UavMotion = _avoidlab.UavMotion
EstimatorBeliefs = _avoidlab.EstimatorBeliefs


def version():
    """The build: version, git revision, build type, registered estimators."""
    return _avoidlab.version()


def estimators():
    """The registered estimators as (name, description) pairs."""
    return list(_avoidlab.estimators())


def _toml_value(value):
    """A Python value as the TOML text ``--set`` takes."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)  # a TOML basic string
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    raise TypeError(f"cannot set a value of type {type(value).__name__}")


class Config:
    """A resolved avoidlab configuration (every key of ``avoidlab config
    --keys``), the paper's setup by default.

    >>> c = avoidlab.Config()
    >>> c.set("monte_carlo.runs", 200)
    >>> c.get("estimator.q_range")
    0.2

    A bad key or value raises ``ValueError`` with the message ``--set``
    prints (the key and the allowed range); the config is then unchanged.
    """

    def __init__(self, _core=None):
        self._core = _core if _core is not None else _avoidlab.Config()

    @classmethod
    def load(cls, path, overlays=()):
        """The default, then the TOML file ``path``, then each overlay file
        in order (``--config PATH --overlay O1 --overlay O2``)."""
        config = cls()
        for file in [path, *overlays]:
            config._core.apply_file(os.fspath(file))
        return config

    def copy(self):
        """An independent copy."""
        return Config(self._core.copy())

    def set(self, key, value):
        """Sets ``key`` (a key path, "estimator.q_range") to ``value`` with
        the validation of ``--set key=value``; raises ``ValueError``."""
        self._core.apply_setting(f"{key}={_toml_value(value)}")
        return self

    def update(self, settings):
        """``set`` for every item of the mapping ``settings``, in order."""
        for key, value in settings.items():
            self.set(key, value)
        return self

    def get(self, key):
        """The value of ``key`` (a number, string, bool, list or dict)."""
        node = json.loads(self._core.to_json())
        for part in key.split("."):
            if not isinstance(node, dict) or part not in node:
                raise KeyError(f"{key}: no such key (avoidlab.Config().keys() "
                               "lists them)")
            node = node[part]
        return node

    def dump(self):
        """The config as TOML that reads back to it (``config --dump``)."""
        return self._core.dump()

    def keys(self):
        """Every key: a list of dicts with key, type, value (TOML text),
        allowed, unit, doc, and for tunables search, applies, condition."""
        return list(self._core.keys())

    def validate(self):
        """Raises ``ValueError`` when the config is not valid."""
        self._core.validate()

    def __repr__(self):
        return f"<avoidlab.Config {self.get('scenario.obstacles')} obstacle(s)>"


def _read_runs(text):
    """runs.csv as a DataFrame, or a dict of numpy arrays without pandas."""
    try:
        import pandas
        return pandas.read_csv(io.StringIO(text), keep_default_na=False,
                               na_values=["nan"])
    except ImportError:
        import numpy
        rows = list(csv.reader(io.StringIO(text)))
        header, body = rows[0], rows[1:]
        columns = {}
        for i, name in enumerate(header):
            cells = [r[i] for r in body]
            try:
                columns[name] = numpy.array([float(c) for c in cells])
            except ValueError:
                columns[name] = numpy.array(cells, dtype=object)
        return columns


class MonteCarloResult:
    """What ``avoidlab mc`` writes, in memory.

    files: dict file name -> bytes (runs.csv, summary.json, manifest.json);
    runs: runs.csv as a DataFrame (dict of numpy arrays without pandas);
    summary: summary.json as a dict; bands: the success bands with their
    95 % Wilson intervals; interrupted: stopped by Ctrl-C before every run.
    """

    def __init__(self, files, info):
        self.files = files
        self.interrupted = bool(info["interrupted"])
        self.threads = int(info["threads"])
        self.wall_seconds = float(info["wall_seconds"])
        self.summary = json.loads(files["summary.json"])
        name = "runs.partial.csv" if self.interrupted else "runs.csv"
        self.runs = _read_runs(files.get(name, b"").decode())

    @property
    def bands(self):
        """The success bands, one row per object and band: object ("all"
        or "obstacle 1", ...), band ("S-1".."S-5"), successes, runs,
        percent, wilson95_lo, wilson95_hi (a DataFrame; a list of dicts
        without pandas)."""
        rows = []
        groups = [("all", self.summary.get("all_obstacles", {}))]
        for i, o in enumerate(self.summary.get("obstacles", [])):
            groups.append((f"obstacle {i + 1}", o.get("bands", {})))
        for name, bands in groups:
            for band, b in bands.items():
                rows.append({"object": name, "band": band, **b})
        try:
            import pandas
            return pandas.DataFrame(rows)
        except ImportError:
            return rows

    def write(self, directory):
        """Writes the files into ``directory`` (created), byte for byte as
        ``avoidlab mc --out DIRECTORY`` would."""
        out = pathlib.Path(directory)
        out.mkdir(parents=True, exist_ok=True)
        for name, data in self.files.items():
            (out / name).write_bytes(data)
        return out

    def __repr__(self):
        return (f"<avoidlab.MonteCarloResult {self.summary.get('runs')} runs"
                f"{' (interrupted)' if self.interrupted else ''}>")


def monte_carlo(config=None, runs=None, seed=None, threads=None,
                progress=None, quiet=True):
    """``avoidlab mc``: a Monte Carlo study of ``config``.

    config: a :class:`Config` (default: the built-in one).
    runs, seed, threads: as ``--runs``, ``--seed``, ``--threads`` (default:
        the config's monte_carlo.runs, .seed, .threads; threads 0 = all
        cores).
    progress: None, True (a tqdm bar), or a callable progress(done, total)
        called as runs finish (from a worker thread, with the GIL held;
        raising in it stops the study).
    quiet: no progress line on stderr (default True).

    Returns a :class:`MonteCarloResult`. Ctrl-C stops the study cleanly and
    raises ``KeyboardInterrupt("...", result)`` with the finished runs.
    """
    config = (config or Config()).copy()
    for key, value in (("monte_carlo.runs", runs), ("monte_carlo.seed", seed),
                       ("monte_carlo.threads", threads)):
        if value is not None:
            config.set(key, value)
    callback, bar = _progress(progress, config.get("monte_carlo.runs"))
    with tempfile.TemporaryDirectory(prefix="avoidlab-") as tmp:
        out = pathlib.Path(tmp) / "mc"
        try:
            info = _avoidlab.run_study(config._core, str(out), "mc", quiet,
                                       callback)
        finally:
            if bar is not None:
                bar.close()
        files = {p.name: p.read_bytes() for p in sorted(out.iterdir())
                 if p.is_file()}
    result = MonteCarloResult(files, info)
    if result.interrupted:
        raise KeyboardInterrupt("avoidlab.monte_carlo interrupted", result)
    return result


def _progress(progress, total):
    """(callback, bar) for the progress argument."""
    if progress is None or progress is False:
        return None, None
    if progress is True:
        from tqdm import tqdm
        bar = tqdm(total=total, unit="run")

        def update(done, _total):
            bar.update(done - bar.n)
        return update, bar
    return progress, None


class Estimator:
    """Base of an estimator written in Python (the C++ seam,
    estimators/estimator.h, in numpy): one object per track, made by
    ``cls(beliefs, options)`` with the shared :class:`EstimatorBeliefs`
    and a dict of its own options section.

    Methods to write (angles in radians, vectors as numpy arrays):
      initialize(uav, bearing, range_guess)  Steps 1-2: state and P0
      predict(motion)                        time update over motion.dt
      update(uav, bearing)                   measurement update
      reinitialize(uav, point)               Steps 5-6: restart at point
      inertial_position(uav) -> (3,)         the estimate in F_I
      inertial_covariance(uav) -> (3, 3)     its covariance
    and optionally native() -> (x, P[, angle flags]), native_of(uav, obj)
    -> (3,), last_innovation() -> (nu (2,), S (2, 2)[, applied]) or None.

    Raise to report a failure: the run fails with the message and the
    study goes on; so does a wrong shape or a non-finite estimate. A
    Python estimator holds the GIL while it runs, so its runs go one at a
    time whatever ``threads`` says (docs/python.md).
    """

    def __init__(self, beliefs, options):
        self.beliefs = beliefs
        self.options = options

    def initialize(self, uav, bearing, range_guess):
        raise NotImplementedError

    def predict(self, motion):
        raise NotImplementedError

    def update(self, uav, bearing):
        raise NotImplementedError

    def reinitialize(self, uav, point):
        raise NotImplementedError

    def inertial_position(self, uav):
        raise NotImplementedError

    def inertial_covariance(self, uav):
        raise NotImplementedError


def Real(default, lo=-math.inf, hi=math.inf, lo_open=False, hi_open=False,
         unit="", doc="", search=None):
    """A real option: allowed range lo..hi (open ends with lo_open,
    hi_open), unit, doc; search = ("log" | "linear", lo, hi) makes it a
    tunable of the default space ((scale, lo, hi, False): on request)."""
    return {"kind": "real", "default": float(default), "lo": float(lo),
            "hi": float(hi), "lo_open": bool(lo_open),
            "hi_open": bool(hi_open), "unit": unit, "doc": doc,
            "search": search}


def Integer(default, lo, hi, doc="", search=None):
    """A whole-number option in [lo, hi] (search: as for Real)."""
    return {"kind": "integer", "default": int(default), "lo": int(lo),
            "hi": int(hi), "doc": doc, "search": search}


def Boolean(default, doc=""):
    """A true/false option."""
    return {"kind": "boolean", "default": bool(default), "doc": doc}


def Text(default, doc=""):
    """A text option, checked by the estimator itself."""
    return {"kind": "text", "default": str(default), "doc": doc}


def register_estimator(name, factory, description, options=None, reads=(),
                       native_components=None):
    """Registers an estimator written in Python under ``name``.

    factory: a class (or callable) called as factory(beliefs, options) for
        each track, usually a subclass of :class:`Estimator`.
    description: one line for ``avoidlab estimators``.
    options: {field: Real(...) | Integer(...) | Boolean(...) | Text(...)},
        its section [estimator.<name>]: settable, listed and tunable like
        a C++ estimator's.
    reads: the groups of shared beliefs it reads ("process_noise",
        "range_prior", "angle_prior", "measurement_noise", "propagator"):
        their tunables apply when a track flies it, and only then.
    native_components: the labels of native()'s three components.

    Raises ValueError when the registry refuses it (a taken name, a
    colliding section), naming both.
    """
    if native_components is None:
        native_components = (("x [m]", "y [m]", "z [m]")
                             if not hasattr(factory, "native") else
                             ("native 0", "native 1", "native 2"))
    _avoidlab.register_estimator(name, description, factory,
                                 dict(options or {}), list(reads),
                                 list(native_components))


class StudyFiles:
    """The files a command wrote (`reproduce`, `compare`, `tune`,
    `replay`), in memory: files maps each path below the output directory
    ("summary.json", "variants/x/runs.csv") to its bytes; `write(dir)`
    puts them back byte for byte. `summary` is summary.json as a dict;
    `csv(name)` reads a CSV as a DataFrame (a dict of numpy arrays
    without pandas); `text(name)` a text file. `stdout` is what the
    command printed (its report)."""

    def __init__(self, command, files, stdout):
        self.command = command
        self.files = files
        self.stdout = stdout
        self.summary = (json.loads(files["summary.json"])
                        if "summary.json" in files else {})

    def text(self, name):
        return self.files[name].decode()

    def csv(self, name):
        return _read_runs(self.text(name))

    @property
    def manifest(self):
        return json.loads(self.files["manifest.json"])

    def _runs_by_folder(self, prefix=""):
        """{folder: DataFrame} of every PREFIXfolder/runs.csv."""
        return {name[len(prefix):].split("/")[0]: self.csv(name)
                for name in self.files
                if name.startswith(prefix) and name.endswith("/runs.csv")
                and name[len(prefix):].count("/") == 1}

    def write(self, directory):
        out = pathlib.Path(directory)
        for name, data in self.files.items():
            (out / name).parent.mkdir(parents=True, exist_ok=True)
            (out / name).write_bytes(data)
        return out

    def __repr__(self):
        return f"<avoidlab.StudyFiles of {self.command}: {len(self.files)} files>"


class CompareResult(StudyFiles):
    """`avoidlab compare`: `report` (report.md), `bands` (bands.csv),
    `paired` (paired.csv), `estimation` (estimation.csv), `runs` (variant
    -> its runs.csv), besides the StudyFiles members."""

    @property
    def report(self):
        return self.text("report.md")

    @property
    def bands(self):
        return self.csv("bands.csv")

    @property
    def paired(self):
        return self.csv("paired.csv")

    @property
    def estimation(self):
        return self.csv("estimation.csv")

    @property
    def runs(self):
        return self._runs_by_folder("variants/")


class TuneResult(StudyFiles):
    """`avoidlab tune`: `journal` (journal.jsonl, a list of dicts), `tuned`
    (tuned.toml, the overlay), `tuned_config` (the config with it),
    `report` (report.md), `validation` (untuned / tuned runs.csv)."""

    def __init__(self, command, files, stdout, config):
        super().__init__(command, files, stdout)
        self._config = config

    @property
    def journal(self):
        return [json.loads(line) for line in
                self.text("journal.jsonl").splitlines() if line.strip()]

    @property
    def tuned(self):
        return self.text("tuned.toml")

    @property
    def report(self):
        return self.text("report.md")

    def tuned_config(self):
        config = self._config.copy()
        config._core.apply_text(self.tuned, "tuned.toml")
        return config

    @property
    def validation(self):
        return self._runs_by_folder("validation/")


class ReproduceResult(StudyFiles):
    """`avoidlab reproduce`: `tables` (tables.txt, measured beside the
    paper), `studies` (study -> its runs.csv: "table2_dgg", ...)."""

    @property
    def tables(self):
        return self.text("tables.txt")

    @property
    def studies(self):
        return self._runs_by_folder()


class ReplayResult(StudyFiles):
    """`avoidlab replay`: `runs` (runs.csv with the track metrics) and
    `trace` (trace.csv, every step)."""

    @property
    def runs(self):
        return self.csv("runs.csv")

    @property
    def trace(self):
        return self.csv("trace.csv")


def _config_arguments(config, tmp):
    """--config for a Config (dumped to a file) or a path (used as is)."""
    if config is None:
        return []
    if isinstance(config, Config):
        path = pathlib.Path(tmp) / "config.toml"
        path.write_text(config.dump())
        return ["--config", str(path)]
    return ["--config", os.fspath(config)]


def _common_arguments(runs, seed, threads, settings, estimator):
    args = []
    for flag, value in (("--runs", runs), ("--seed", seed),
                        ("--threads", threads), ("--estimator", estimator)):
        if value is not None:
            args += [flag, str(value)]
    for key, value in (settings or {}).items():
        args += ["--set", f"{key}={_toml_value(value)}"]
    return args


def _run_cli(command, arguments, quiet, result_class, *extra):
    """Runs `avoidlab COMMAND ARGUMENTS --out TMP` in this process and
    returns result_class(command, files, stdout, *extra). Bad input raises
    ValueError with the command's message; Ctrl-C raises KeyboardInterrupt
    with the files written so far in args[1]."""
    with tempfile.TemporaryDirectory(prefix="avoidlab-") as tmp:
        out = pathlib.Path(tmp) / "out"
        args = [command, *arguments(tmp), "--out", str(out)]
        if quiet:
            args.append("--quiet")
        status, stdout, stderr = _avoidlab.run_command(args, quiet)
        files = {}
        if out.is_dir():
            files = {str(p.relative_to(out)): p.read_bytes()
                     for p in sorted(out.rglob("*")) if p.is_file()}
    message = stderr.strip().replace("avoidlab: error: ", "")
    if status == 2:
        raise ValueError(message or f"avoidlab {command}: bad input")
    result = result_class(command, files, stdout, *extra)
    if status in (130, 143):
        raise KeyboardInterrupt(f"avoidlab.{command} interrupted", result)
    if status != 0:
        raise RuntimeError(message or f"avoidlab {command} failed ({status})")
    return result


def reproduce(config=None, tables=(2, 3, 4), runs=None, seed=None,
              threads=None, estimator=None, settings=None, quiet=True):
    """``avoidlab reproduce``: the paper's Tables 2-4 (DGG and NGG) measured
    beside the published values.

    config: a Config or a config file (default: the built-in one).
    tables: which of 2, 3, 4. runs, seed, threads, estimator: as the flags.
    settings: {key: value}, each a --set. Returns a ReproduceResult.
    """
    def arguments(tmp):
        return (_config_arguments(config, tmp)
                + ["--tables", ",".join(str(t) for t in tables)]
                + _common_arguments(runs, seed, threads, settings, estimator))
    return _run_cli("reproduce", arguments, quiet, ReproduceResult)


def compare(config, runs=None, seed=None, threads=None, settings=None,
            plots=False, quiet=True):
    """``avoidlab compare``: the [compare] variants of ``config`` on the
    same runs (bands, paired tests, NEES/NIS, the Cramér-Rao bound).

    config: a comparison config file (its variants' overlays are relative
    to it) or a Config with a [compare] section and no relative overlays.
    plots: also the figures (plots/*.png among the files). Returns a
    CompareResult.
    """
    def arguments(tmp):
        return (_config_arguments(config, tmp)
                + _common_arguments(runs, seed, threads, settings, None)
                + (["--plots"] if plots else []))
    return _run_cli("compare", arguments, quiet, CompareResult)


def tune(config, runs=None, seed=None, threads=None, settings=None,
         quiet=True):
    """``avoidlab tune``: NLopt search of the [tuning] section's parameters
    against closed-loop Monte Carlo success, validated on held-out runs.

    config: a Config or a config file with a [tuning] section. Returns a
    TuneResult (journal, tuned overlay, report, validation runs).
    """
    base = config if isinstance(config, Config) else (
        Config.load(config) if config is not None else Config())

    def arguments(tmp):
        return (_config_arguments(config, tmp)
                + _common_arguments(runs, seed, threads, settings, None))
    return _run_cli("tune", arguments, quiet, TuneResult, base)


def replay(log, config=None, range_guess=None, estimator=None, settings=None,
           quiet=True):
    """``avoidlab replay``: the configured estimators open loop over the
    bearing log ``log`` (docs/replay.md). Returns a ReplayResult."""
    def arguments(tmp):
        return ([os.fspath(log)] + _config_arguments(config, tmp)
                + (["--range-guess", str(range_guess)]
                   if range_guess is not None else [])
                + _common_arguments(None, None, None, settings, estimator))
    return _run_cli("replay", arguments, quiet, ReplayResult)


class Episode:
    """One episode (``avoidlab run``).

    trace: column name -> numpy array, one value per step, for every
        numeric column of trace.csv (docs/outputs.md); the arrays are
        views of one C++ buffer (``values``, steps x columns), not copies;
        a cell trace.csv leaves empty is NaN. Text columns (phase, side,
        ...) are lists in ``text``.
    record: the run's runs.csv row as a DataFrame (one row); status,
        reason: how it ended.
    write(dir): trace.csv and runs.csv as ``avoidlab run`` writes them.
    """

    def __init__(self, d):
        self.values = d["values"]
        self.columns = list(d["columns"])
        self.trace = {name: self.values[:, j]
                      for j, name in enumerate(self.columns)}
        self.text = dict(d["text"])
        self.status = d["status"]
        self.reason = d["reason"]
        self.files = {"trace.csv": bytes(d["trace_csv"]),
                      "runs.csv": bytes(d["runs_csv"])}
        self.record = _read_runs(self.files["runs.csv"].decode())

    def frame(self):
        """The whole trace as a pandas.DataFrame (a copy)."""
        import pandas
        frame = pandas.DataFrame(self.trace)
        for name, column in self.text.items():
            frame[name] = column
        return frame

    def write(self, directory):
        out = pathlib.Path(directory)
        out.mkdir(parents=True, exist_ok=True)
        for name, data in self.files.items():
            (out / name).write_bytes(data)
        return out

    def __repr__(self):
        return (f"<avoidlab.Episode {self.status}, {len(self.values)} steps,"
                f" {len(self.columns)} numeric columns>")


def run(config=None, run_index=0, seed=None):
    """``avoidlab run``: episode ``run_index`` of the config's seed (or
    ``seed``), the same flight as run ``run_index`` of ``monte_carlo``.
    Returns an :class:`Episode` with its per-step trace as numpy arrays."""
    config = (config or Config()).copy()
    if seed is not None:
        config.set("monte_carlo.seed", seed)
    return Episode(_avoidlab.run_episode(config._core, int(run_index)))


def tuning_space(config):
    """The parameters `avoidlab tune` searches for ``config`` ([tuning]
    parameters, bounds): [(key, lo, hi, scale, integer)], scale "log" or
    "linear" (``avoidlab tune --list``)."""
    return [tuple(p) for p in _avoidlab.tuning_space(config._core)]


def objective(config, runs=None, seed=None, threads=0, search=False):
    """Each run's loss under ``config``'s tuning objective
    (tuning.objective; the objective of a batch is their mean), as a numpy
    array, for runs 0..runs-1 of ``seed`` (default: the config's
    monte_carlo.runs and .seed). search=True flies the config with
    tuning.search_settings applied, as `avoidlab tune`'s search does.
    Ctrl-C raises KeyboardInterrupt."""
    runs = config.get("monte_carlo.runs") if runs is None else runs
    seed = config.get("monte_carlo.seed") if seed is None else seed
    return _avoidlab.objective_per_run(config._core, int(runs), int(seed),
                                       int(threads), bool(search))

