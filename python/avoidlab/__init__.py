"""avoidlab from Python: configs, the commands of ``avoidlab`` as functions,
their results as DataFrames, and estimators written in Python.

The words are the command line's: a :class:`Config` is what ``--config``,
``--overlay`` and ``--set`` build; :func:`monte_carlo` is ``avoidlab mc``,
:func:`reproduce`, :func:`compare`, :func:`tune`, :func:`replay` and
:func:`run` the other commands. Each runs the C++ library in this process
with the GIL released and returns its output in memory: the files the
command line writes (``.files``, ``.write(dir)`` byte for byte) and their
tables as pandas DataFrames made from the library's typed results.

Ctrl-C during a study stops it the way the command line does (the runs in
flight finish) and raises ``KeyboardInterrupt``; the finished runs are kept
in ``KeyboardInterrupt.args[1]``. See docs/python.md.
"""

import pathlib as _pathlib

from . import _avoidlab
from .config import Config
from .estimator import (SHARED_BELIEF_GROUPS, Bearing, Boolean, Estimator,
                        EstimatorBeliefs, Integer, Real, Text, UavMotion,
                        UavState, estimators, register_estimator)
from .results import (CompareResult, Episode, MonteCarloResult, Output,
                      ReplayResult, ReproduceResult, Trace, TuneResult)
from .studies import (compare, monte_carlo, objective, replay, reproduce, run,
                      tune, tuning_space)
from . import database, optuna_storage

__all__ = ["Config", "monte_carlo", "reproduce", "compare", "tune", "replay",
           "run", "tuning_space", "objective", "Output", "MonteCarloResult",
           "ReproduceResult", "CompareResult", "TuneResult", "ReplayResult",
           "Episode", "Trace", "Estimator", "register_estimator", "Real",
           "Integer", "Boolean", "Text", "UavState", "Bearing", "UavMotion",
           "EstimatorBeliefs", "SHARED_BELIEF_GROUPS", "estimators", "version",
           "testing", "database", "optuna_storage"]


def version() -> str:
    """The build: version, git revision, build type, registered estimators."""
    return str(_avoidlab.version())


def _package_data_directory() -> None:
    """The plot scripts beside the package: share/avoidlab of the build tree
    (build/<preset>/python/avoidlab) or of the install prefix
    (P/lib/python3/dist-packages/avoidlab)."""
    here = _pathlib.Path(_avoidlab.__file__).parent
    for up in (1, 3):
        candidate = here.parents[up] / "share" / "avoidlab"
        if (candidate / "plots").is_dir():
            _avoidlab.set_package_data_directory(str(candidate))
            return


_package_data_directory()

from . import testing  # noqa: E402  (it imports the names above)
