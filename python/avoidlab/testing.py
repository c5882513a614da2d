"""The conformance checks on an estimator written in Python (or any
registered one): avoidlab.testing.check_estimator(MyFilter, options=...).

They are the run-time part of avoidlab's conformance suite
(testing/runtime_conformance.h), run through the registry, so they fly the
estimator through the same C++ seam a study does: the covariance stays
symmetric positive definite after every step of noisy weaving flights,
noise-free bearings with parallax converge to 1 % of the range, the
re-initialisation keeps the inertial point, NativeOf, NativeError and the
innovation report are consistent, and a non-finite bearing is refused.
"""

from __future__ import annotations

from typing import Any, Mapping, Optional, Union

from . import _avoidlab
from .config import Config
from .estimator import OptionSpec, register_estimator

__all__ = ["check_estimator"]


def check_estimator(estimator: Union[str, type], options: Optional[Mapping[str, OptionSpec]] = None,
                    config: Optional[Config] = None, spd_runs: int = 5,
                    name: Optional[str] = None,
                    raise_on_failure: bool = True,
                    **registration: Any) -> list[tuple[str, bool, str]]:
    """Runs the checks; returns [(check, passed, detail)].

    estimator: a registered name, or a class (registered here under
        ``name``, default "check_<classname>", with its ``options``
        declaration and any other register_estimator arguments, e.g.
        reads=...).
    config: the Config whose [estimator] section it flies with (default:
        the built-in one).
    spd_runs: noisy flights of the covariance check (1000 steps each).
    raise_on_failure: raise AssertionError listing the failed checks.
    """
    if not isinstance(estimator, str):
        name = name or f"check_{estimator.__name__.lower()}"
        if name not in [n for n, _ in _avoidlab.estimators()]:
            register_estimator(name, estimator, "checked by "
                               "avoidlab.testing.check_estimator", options,
                               **registration)
        estimator = name
    config = config or Config()
    results = [(str(check), bool(passed), str(detail))
               for check, passed, detail in _avoidlab.conformance_checks(
                   estimator, config._core, int(spd_runs))]
    failed = [r for r in results if not r[1]]
    if failed and raise_on_failure:
        raise AssertionError(f"{estimator}: " + "; ".join(
            f"{check}: {detail}" for check, _, detail in failed))
    return results
