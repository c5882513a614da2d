"""The commands of ``avoidlab`` as functions: each runs the library in this
process with the GIL released and returns its output in memory."""

from __future__ import annotations

import math
import os
from typing import Any, Callable, Iterable, Mapping, Optional, TypeVar, Union

from . import _avoidlab
from .config import Config, PathLike, resolve, setting
from .results import (CompareResult, Episode, MonteCarloResult, Output,
                      ReplayResult, ReproduceResult, TuneResult)

ConfigLike = Union[Config, PathLike, None]
Progress = Union[None, bool, Callable[[int, int], Any]]
Result = TypeVar("Result", bound=Output)


def _settings(settings: Optional[Mapping[str, Any]], estimator: Optional[str],
              runs: Optional[int], seed: Optional[int],
              threads: Optional[int]) -> list[str]:
    """--set ..., --estimator, --runs, --seed, --threads as settings, in the
    command line's order."""
    out = [setting(k, v) for k, v in (settings or {}).items()]
    if estimator is not None:
        out += [setting("estimator.obstacles", estimator),
                setting("estimator.destination", estimator)]
    for key, value in (("monte_carlo.runs", runs), ("monte_carlo.seed", seed),
                       ("monte_carlo.threads", threads)):
        if value is not None:
            out.append(setting(key, value))
    return out


def _configured(config: ConfigLike, settings: Iterable[str]) -> Config:
    resolved = resolve(config)
    for s in settings:
        resolved._core.apply_setting(s)
    return resolved


def _progress(progress: Progress, total: int) -> tuple[Any, Any]:
    """(callback or None, tqdm bar or None) for the progress argument."""
    if progress is None or progress is False:
        return None, None
    if progress is True:
        from tqdm import tqdm
        bar = tqdm(total=total, unit="run")

        def update(done: int, _total: int) -> None:
            bar.update(done - bar.n)
        return update, bar
    if not callable(progress):
        raise TypeError(f"progress: expected None, True or a callable "
                        f"progress(done, total), got {type(progress).__name__}")
    return progress, None


def _finish(core: Any, result: Result, name: str) -> Result:
    """The result, or the exception a progress callback raised (itself,
    with the result attached), or KeyboardInterrupt after Ctrl-C."""
    error = core.callback_error
    if error is not None:
        error.avoidlab_result = result
        if hasattr(error, "add_note"):
            error.add_note(f"avoidlab.{name} stopped: the progress callback "
                           "raised; the finished runs are in this "
                           "exception's avoidlab_result")
        raise error
    if core.interrupted:
        raise KeyboardInterrupt(f"avoidlab.{name} interrupted", result)
    return result


def monte_carlo(config: ConfigLike = None, runs: Optional[int] = None,
                seed: Optional[int] = None, threads: Optional[int] = None,
                progress: Progress = None, quiet: bool = True) -> MonteCarloResult:
    """``avoidlab mc``: a Monte Carlo study of ``config``.

    config: a :class:`Config`, a config file, or None (the built-in one).
    runs, seed, threads: as ``--runs``, ``--seed``, ``--threads`` (default:
        the config's monte_carlo.runs, .seed, .threads; threads 0 = all
        cores; a study of a Python estimator runs on one worker).
    progress: None, True (a tqdm bar), or a callable progress(done, total)
        called as runs finish (from a worker thread, with the GIL held).
        An exception it raises stops the study and propagates as itself,
        with the finished runs in its ``avoidlab_result``.
    quiet: no progress line on stderr (default True).

    Returns a :class:`MonteCarloResult`. Ctrl-C stops the study cleanly and
    raises ``KeyboardInterrupt("...", result)`` with the finished runs.
    """
    resolved = _configured(config, _settings(None, None, runs, seed, threads))
    callback, bar = _progress(progress, resolved.get("monte_carlo.runs"))
    try:
        core = _avoidlab.monte_carlo(resolved._core, bool(quiet), callback)
    finally:
        if bar is not None:
            bar.close()
    return _finish(core, MonteCarloResult(core), "monte_carlo")


def reproduce(config: ConfigLike = None, tables: Iterable[int] = (2, 3, 4),
              runs: Optional[int] = None, seed: Optional[int] = None,
              threads: Optional[int] = None, estimator: Optional[str] = None,
              settings: Optional[Mapping[str, Any]] = None,
              quiet: bool = True) -> ReproduceResult:
    """``avoidlab reproduce``: the paper's Tables 2-4 (DGG and NGG) measured
    beside the published values.

    tables: which of 2, 3, 4. runs, seed, threads, estimator: as the flags;
    settings: {key: value}, each a --set. Returns a ReproduceResult.
    """
    resolved = _configured(config,
                           _settings(settings, estimator, runs, seed, threads))
    core = _avoidlab.reproduce(resolved._core, [int(t) for t in tables],
                               bool(quiet))
    return _finish(core, ReproduceResult(core), "reproduce")


def compare(config: Union[Config, PathLike], runs: Optional[int] = None,
            seed: Optional[int] = None, threads: Optional[int] = None,
            settings: Optional[Mapping[str, Any]] = None,
            quiet: bool = True) -> CompareResult:
    """``avoidlab compare``: the [compare] variants of ``config`` on the
    same runs (bands, paired tests, NEES/NIS, the Cramér-Rao bound).

    config: a comparison config file (its variants' overlays are relative
        to it) or a Config with a [compare] section (overlays relative to
        the working directory). Returns a CompareResult; its
        ``write(dir, plots=True)`` also makes the figures.
    """
    sets = _settings(settings, None, runs, seed, threads)
    if isinstance(config, Config):
        core = _avoidlab.compare_config(_configured(config, sets)._core,
                                        bool(quiet))
    else:
        core = _avoidlab.compare_file(os.fspath(config), sets, bool(quiet))
    return _finish(core, CompareResult(core), "compare")


def tune(config: ConfigLike, runs: Optional[int] = None,
         seed: Optional[int] = None, threads: Optional[int] = None,
         settings: Optional[Mapping[str, Any]] = None,
         quiet: bool = True) -> TuneResult:
    """``avoidlab tune``: the search (NLopt or TPE) of the [tuning]
    section's parameters against closed-loop Monte Carlo success, validated
    on held-out runs.

    config: a Config or a config file with a [tuning] section. Returns a
    TuneResult (journal, tuned overlay, report, validation runs).
    """
    resolved = _configured(config, _settings(settings, None, runs, seed, threads))
    core = _avoidlab.tune(resolved._core, bool(quiet))
    return _finish(core, TuneResult(core, resolved), "tune")


def replay(log: PathLike, config: ConfigLike = None,
           range_guess: Optional[float] = None, estimator: Optional[str] = None,
           settings: Optional[Mapping[str, Any]] = None,
           quiet: bool = True) -> ReplayResult:
    """``avoidlab replay``: the configured estimators open loop over the
    bearing log ``log`` (docs/replay.md). Without ``config`` the log's
    header gives the object count and time step; a config that says
    otherwise raises ValueError. A replay prints nothing (``quiet`` is
    accepted for symmetry with the other commands). Returns a
    ReplayResult."""
    base = None if config is None else resolve(config)
    core = _avoidlab.replay(
        os.fspath(log), None if base is None else base._core,
        _settings(settings, estimator, None, None, None),
        math.nan if range_guess is None else float(range_guess))
    return _finish(core, ReplayResult(core), "replay")


def run(config: ConfigLike = None, run_index: int = 0,
        seed: Optional[int] = None) -> Episode:
    """``avoidlab run``: episode ``run_index`` of the config's seed (or
    ``seed``), the same flight as run ``run_index`` of ``monte_carlo``.
    Returns an :class:`Episode` with its per-step trace as numpy arrays."""
    resolved = _configured(config, _settings(None, None, None, seed, None))
    return Episode(_avoidlab.run_episode(resolved._core, int(run_index)))


def tuning_space(config: Config) -> list[tuple[str, float, float, str, bool]]:
    """The parameters `avoidlab tune` searches for ``config`` ([tuning]
    parameters, bounds): [(key, lo, hi, scale, integer)], scale "log" or
    "linear" (``avoidlab tune --list``)."""
    return [(str(key), float(lo), float(hi), str(scale), bool(integer))
            for key, lo, hi, scale, integer in
            _avoidlab.tuning_space(config._core)]


def objective(config: Config, runs: Optional[int] = None,
              seed: Optional[int] = None, threads: int = 0,
              search: bool = False) -> Any:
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
