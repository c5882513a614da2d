"""What the commands give back: the files the command line would write,
byte for byte, and their tables as pandas DataFrames built from the
library's typed results (never parsed back from the files' text)."""

from __future__ import annotations

import io
import json
import os
import pathlib
from typing import TYPE_CHECKING, Any, Optional, Union

from . import _avoidlab
from .config import Config

if TYPE_CHECKING:
    import numpy
    import pandas

PathLike = Union[str, "os.PathLike[str]"]


def frame(columns: dict[str, Any]) -> "pandas.DataFrame":
    """A DataFrame of typed columns (float64 with NaN, int64, object str)."""
    import pandas
    return pandas.DataFrame(columns)


class _Files:
    """The files of a command's output, in memory, and their writing."""

    def __init__(self, core: Any) -> None:
        self._core = core
        self._files: Optional[dict[str, bytes]] = None
        self._runs: dict[str, "pandas.DataFrame"] = {}

    @property
    def files(self) -> dict[str, bytes]:
        """{path below the output directory: bytes}."""
        if self._files is None:
            self._files = dict(self._core.files())
        return self._files

    @property
    def tracebacks(self) -> Optional[str]:
        """tracebacks.txt: the tracebacks of Python estimators that raised,
        or None."""
        data = self.files.get("tracebacks.txt")
        return data.decode() if data is not None else None

    def write(self, directory: PathLike) -> pathlib.Path:
        """Writes the files into ``directory`` (created), each atomically."""
        out = pathlib.Path(directory)
        self._core.write(os.fspath(out))
        return out

    def _run_frame(self, name: str) -> "pandas.DataFrame":
        if name not in self._runs:
            self._runs[name] = frame(self._core.runs(name))
        return self._runs[name]


class Output(_Files):
    """The output of one command, in memory.

    files: {path below the output directory: bytes}, what the command line
        writes there (``write(dir)`` puts them back byte for byte);
    summary, manifest: summary.json and manifest.json as dicts;
    threads, threads_note: the workers the runs flew on, and why only one
        when a track flies a Python estimator;
    interrupted: stopped by Ctrl-C before the end;
    tracebacks: the tracebacks of Python estimators that raised
        (tracebacks.txt), or None.
    """

    def __init__(self, core: Any) -> None:
        super().__init__(core)
        self._summary: Optional[dict[str, Any]] = None

    @property
    def command(self) -> str:
        return str(self._core.command)

    @property
    def summary(self) -> dict[str, Any]:
        if self._summary is None:
            summary = self._core.summary()
            self._summary = summary if isinstance(summary, dict) else {}
        return self._summary

    @property
    def manifest(self) -> dict[str, Any]:
        manifest: dict[str, Any] = json.loads(self.files["manifest.json"])
        return manifest

    @property
    def interrupted(self) -> bool:
        return bool(self._core.interrupted)

    @property
    def threads(self) -> int:
        return int(self._core.threads)

    @property
    def threads_note(self) -> str:
        return str(self._core.threads_note)

    @property
    def wall_seconds(self) -> float:
        return float(self._core.wall_seconds)

    def text(self, name: str) -> str:
        """The file ``name`` as text."""
        return self.files[name].decode()

    def csv(self, name: str) -> "pandas.DataFrame":
        """A CSV file parsed from its text, for the files without a typed
        member (series_*.csv, timing.csv); prefer the typed members."""
        import pandas
        return pandas.read_csv(io.BytesIO(self.files[name]))

    def _run_sets(self) -> list[str]:
        return list(self._core.run_sets())

    def __repr__(self) -> str:
        return (f"<avoidlab.{type(self).__name__} of {self.command}: "
                f"{len(self.files)} files"
                f"{' (interrupted)' if self.interrupted else ''}>")


class MonteCarloResult(Output):
    """``avoidlab mc``: ``runs`` (runs.csv as a DataFrame, typed from the
    run record: float64 with NaN for an empty cell, int64, str), ``bands``
    (one row per object and band with the Wilson interval), and the
    files (runs.csv, or runs.partial.csv when interrupted; summary.json,
    manifest.json; with metrics.enabled the series and timing.csv)."""

    @property
    def runs(self) -> "pandas.DataFrame":
        return self._run_frame("")

    @property
    def timing(self) -> "pandas.DataFrame":
        """timing.csv's columns for every run, metrics or not (the wall and
        CPU time of each run and of its estimator calls per track-step):
        measured, so not reproducible."""
        return frame(self._core.timing(""))

    @property
    def bands(self) -> "pandas.DataFrame":
        """object ("all" or "obstacle 1", ...), band ("S-1".."S-5"),
        successes, runs, percent, wilson95_lo, wilson95_hi."""
        rows = []
        groups = [("all", self.summary.get("all_obstacles", {}))]
        for i, o in enumerate(self.summary.get("obstacles", [])):
            groups.append((f"obstacle {i + 1}", o.get("bands", {})))
        for name, bands in groups:
            for band, b in bands.items():
                rows.append({"object": name, "band": band, **b})
        import pandas
        return pandas.DataFrame(rows)


class ReproduceResult(Output):
    """``avoidlab reproduce``: ``tables`` (tables.txt: measured beside the
    paper), ``studies`` (study id -> its runs: "table2_dgg", ...)."""

    @property
    def tables(self) -> str:
        return str(self._core.report)

    @property
    def studies(self) -> dict[str, "pandas.DataFrame"]:
        return {name: self._run_frame(name) for name in self._run_sets()}


class CompareResult(Output):
    """``avoidlab compare``: ``report`` (report.md), ``bands``,
    ``paired``, ``gap``, ``estimation``, ``daa`` (bands.csv, paired.csv,
    gap.csv, estimation.csv, daa.csv as typed DataFrames), ``runs``
    (variant -> its runs)."""

    @property
    def report(self) -> str:
        return str(self._core.report)

    @property
    def bands(self) -> "pandas.DataFrame":
        return frame(self._core.table("bands"))

    @property
    def paired(self) -> "pandas.DataFrame":
        return frame(self._core.table("paired"))

    @property
    def gap(self) -> "pandas.DataFrame":
        """Every variant against the perfect-information reference."""
        return frame(self._core.table("gap"))

    @property
    def estimation(self) -> "pandas.DataFrame":
        return frame(self._core.table("estimation"))

    @property
    def daa(self) -> "pandas.DataFrame":
        """The detect-and-avoid measures, paired against the baseline."""
        return frame(self._core.table("daa"))

    @property
    def runs(self) -> dict[str, "pandas.DataFrame"]:
        return {name: self._run_frame(name) for name in self._run_sets()}

    def write(self, directory: PathLike, plots: bool = False) -> pathlib.Path:
        """Writes the files into ``directory``; ``plots`` also makes the
        figures into directory/plots (experiments/plots/make_all.py,
        python3-matplotlib)."""
        out = super().write(directory)
        if plots:
            _avoidlab.run_plot_script("make_all.py", [os.fspath(out)])
        return out


class TuneResult(Output):
    """``avoidlab tune``: ``journal`` (journal.jsonl, a list of dicts),
    ``tuned`` (tuned.toml, the overlay), ``tuned_config()`` (the config
    with it), ``report`` (report.md), ``validation`` (its folder below
    validation/ -> the runs: "untuned", "tuned"; "<scenario>/tuned" in a
    family)."""

    def __init__(self, core: Any, config: Config) -> None:
        super().__init__(core)
        self._config = config

    @property
    def journal(self) -> list[dict[str, Any]]:
        return list(self._core.journal())

    @property
    def tuned(self) -> str:
        return str(self._core.tuned_overlay)

    @property
    def report(self) -> str:
        return str(self._core.report)

    def tuned_config(self) -> Config:
        config = self._config.copy()
        config._core.apply_text(self.tuned, "tuned.toml")
        return config

    @property
    def validation(self) -> dict[str, "pandas.DataFrame"]:
        return {name: self._run_frame(name) for name in self._run_sets()}


class Trace:
    """An episode's trace.csv in memory: ``columns`` (the numeric ones),
    ``values`` (one float64 buffer, steps x columns, NaN where trace.csv
    has an empty cell), ``arrays`` (column -> a view of ``values``, not a
    copy), ``text`` (the text columns: phase)."""

    def __init__(self, core: Any) -> None:
        numeric, text = core.trace_columns()
        self.values: "numpy.ndarray[Any, Any]" = core.trace_values()
        self.columns: list[str] = list(numeric)
        self.arrays: dict[str, "numpy.ndarray[Any, Any]"] = {
            name: self.values[:, j] for j, name in enumerate(self.columns)}
        self.text: dict[str, list[str]] = dict(zip(text, core.trace_texts()))

    def frame(self) -> "pandas.DataFrame":
        """The whole trace as a DataFrame (a copy), in trace.csv's order
        but for the text columns, which come last."""
        result = frame(dict(self.arrays))
        for name, column in self.text.items():
            result[name] = column
        return result


class ReplayResult(Output):
    """``avoidlab replay``: ``runs`` (runs.csv with the track metrics),
    ``trace`` (trace.csv as a DataFrame; ``trace_arrays`` as numpy views),
    ``status`` and ``reason``."""

    @property
    def runs(self) -> "pandas.DataFrame":
        return self._run_frame("")

    @property
    def trace(self) -> "pandas.DataFrame":
        return Trace(self._core).frame()

    @property
    def trace_arrays(self) -> Trace:
        return Trace(self._core)

    @property
    def status(self) -> str:
        return str(self._core.status)

    @property
    def reason(self) -> str:
        return str(self._core.reason)


class Episode(_Files):
    """One episode (``avoidlab run``).

    trace: column name -> numpy array, one value per step, for every
        numeric column of trace.csv (docs/outputs.md); the arrays are
        views of one C++ buffer (``values``, steps x columns), not copies;
        a cell trace.csv leaves empty is NaN. Text columns (phase) are
        lists in ``text``.
    record: the run's runs.csv row as a DataFrame (one row); status,
        reason: how it ended.
    write(dir): trace.csv and runs.csv as ``avoidlab run`` writes them.
    """

    def __init__(self, core: Any) -> None:
        super().__init__(core)
        trace = Trace(core)
        self.values = trace.values
        self.columns = trace.columns
        self.trace = trace.arrays
        self.text = trace.text
        self._trace = trace

    @property
    def record(self) -> "pandas.DataFrame":
        return self._run_frame("")

    @property
    def status(self) -> str:
        return str(self._core.status)

    @property
    def reason(self) -> str:
        return str(self._core.reason)

    def frame(self) -> "pandas.DataFrame":
        """The whole trace as a pandas.DataFrame (a copy)."""
        return self._trace.frame()

    def __repr__(self) -> str:
        return (f"<avoidlab.Episode {self.status}, {len(self.values)} steps, "
                f"{len(self.columns)} numeric columns>")
