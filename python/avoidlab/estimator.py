"""Estimators written in Python: the base class, the declarations of their
options, and their registration beside the built-in ones."""

from __future__ import annotations

import math
from typing import Any, Callable, Mapping, Optional, Sequence

from . import _avoidlab
from ._avoidlab import Bearing, EstimatorBeliefs, UavMotion, UavState

__all__ = ["Estimator", "OptionSpec", "Real", "Integer", "Boolean", "Text",
           "register_estimator", "estimators", "SHARED_BELIEF_GROUPS",
           "UavState", "Bearing", "UavMotion", "EstimatorBeliefs"]

#: The groups of shared beliefs a registration can declare it reads.
SHARED_BELIEF_GROUPS: tuple[str, ...] = tuple(_avoidlab.shared_belief_groups())


def estimators() -> list[tuple[str, str]]:
    """The registered estimators as (name, description) pairs."""
    return [(str(name), str(doc)) for name, doc in _avoidlab.estimators()]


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

    An estimator of a moving object sets ``state = "position_velocity"``
    and also writes
      inertial_velocity(uav) -> (3,)              its velocity in F_I
      inertial_state_covariance(uav) -> (6, 6)    of [position; velocity]
    and optionally reinitialize_state(uav, position, velocity) (Step 5 of
    a moving state; without it the track calls reinitialize), native() with
    six components (by default [position; velocity] and the 6 x 6
    covariance) and native_of_state(uav, position, velocity) -> (6,).

    Raise to report a failure: the run fails (failure code exception) with
    a one-line reason, the traceback goes to tracebacks.txt, and the study
    goes on. A result of the wrong shape, a non-finite value, or a
    covariance that is not symmetric positive definite fails the run too.
    A study of a Python estimator runs on one worker (docs/python.md).
    """

    #: "position" (a still object) or "position_velocity" (a moving one).
    state: str = "position"

    def __init__(self, beliefs: EstimatorBeliefs, options: dict[str, Any]) -> None:
        self.beliefs = beliefs
        self.options = options

    def initialize(self, uav: UavState, bearing: Bearing, range_guess: float) -> None:
        raise NotImplementedError

    def predict(self, motion: UavMotion) -> None:
        raise NotImplementedError

    def update(self, uav: UavState, bearing: Bearing) -> None:
        raise NotImplementedError

    def reinitialize(self, uav: UavState, point: Any) -> None:
        raise NotImplementedError

    def inertial_position(self, uav: UavState) -> Any:
        raise NotImplementedError

    def inertial_covariance(self, uav: UavState) -> Any:
        raise NotImplementedError


class OptionSpec(dict[str, Any]):
    """The declaration of one option (made by :func:`Real`, :func:`Integer`,
    :func:`Boolean`, :func:`Text`)."""


def _search(search: Optional[Sequence[Any]]) -> Optional[tuple[Any, ...]]:
    if search is None:
        return None
    if not isinstance(search, (tuple, list)) or len(search) not in (3, 4):
        raise ValueError(f"search={search!r}: expected (\"log\" | \"linear\", "
                         "lo, hi[, in_default_space])")
    scale, lo, hi, *rest = search
    if scale not in ("log", "linear"):
        raise ValueError(f"search={search!r}: the scale is \"log\" or \"linear\"")
    return (scale, float(lo), float(hi), *(bool(r) for r in rest))


def Real(default: float, lo: float = -math.inf, hi: float = math.inf,
         lo_open: bool = False, hi_open: bool = False, unit: str = "",
         doc: str = "", search: Optional[Sequence[Any]] = None) -> OptionSpec:
    """A real option: allowed range lo..hi (open ends with lo_open,
    hi_open), unit, doc; search = ("log" | "linear", lo, hi) makes it a
    tunable of the default space ((scale, lo, hi, False): on request)."""
    return OptionSpec(kind="real", default=float(default), lo=float(lo),
                      hi=float(hi), lo_open=bool(lo_open) or math.isinf(lo),
                      hi_open=bool(hi_open) or math.isinf(hi), unit=str(unit),
                      doc=str(doc),
                      search=_search(search))


def Integer(default: int, lo: int, hi: int, doc: str = "",
            search: Optional[Sequence[Any]] = None) -> OptionSpec:
    """A whole-number option in [lo, hi] (search: as for Real)."""
    return OptionSpec(kind="integer", default=int(default), lo=int(lo),
                      hi=int(hi), doc=str(doc), search=_search(search))


def Boolean(default: bool, doc: str = "") -> OptionSpec:
    """A true/false option."""
    return OptionSpec(kind="boolean", default=bool(default), doc=str(doc))


def Text(default: str, doc: str = "") -> OptionSpec:
    """A text option, checked by the estimator itself."""
    return OptionSpec(kind="text", default=str(default), doc=str(doc))


def register_estimator(name: str, factory: Callable[..., Any], description: str,
                       options: Optional[Mapping[str, OptionSpec]] = None,
                       reads: Sequence[str] = (),
                       native_components: Optional[Sequence[str]] = None) -> None:
    """Registers an estimator written in Python under ``name``.

    factory: a class (or callable) called as factory(beliefs, options) for
        each track, usually a subclass of :class:`Estimator`.
    description: one line for ``avoidlab estimators``.
    options: {field: Real(...) | Integer(...) | Boolean(...) | Text(...)},
        its section [estimator.<name>]: settable, listed and tunable like
        a C++ estimator's.
    reads: the groups of shared beliefs it reads (SHARED_BELIEF_GROUPS:
        "process_noise", "range_prior", "angle_prior", "measurement_noise",
        "propagator"): their tunables apply when a track flies it, and
        only then.
    native_components: the labels of native()'s components, three (six
        for a factory whose ``state`` is "position_velocity"); by default
        "x [m]", "y [m]", "z [m]" (and "vx [m/s]", "vy [m/s]", "vz [m/s]"):
        without native(), the native state is the inertial position (and
        velocity).

    The factory's ``state`` attribute ("position", the default, or
    "position_velocity") declares what its estimators carry; anything else
    raises ValueError.

    Refused, with the registry's message, before anything is registered:
    a taken name, a section that collides, a field name that is not a TOML
    key, a default outside its range, search bounds outside the range. An
    option that is not a declaration raises TypeError.
    """
    if not callable(factory):
        raise TypeError(f"register_estimator({name!r}): factory must be "
                        f"callable, got {type(factory).__name__}")
    declared = dict(options or {})
    for field, spec in declared.items():
        if not isinstance(spec, dict) or spec.get("kind") not in (
                "real", "integer", "boolean", "text"):
            raise TypeError(
                f"register_estimator({name!r}): options[{field!r}] is a "
                f"{type(spec).__name__} ({spec!r}); declare it with "
                "avoidlab.Real(...), Integer(...), Boolean(...) or Text(...)")
    if isinstance(reads, str):
        reads = (reads,)
    state = getattr(factory, "state", "position")
    if state not in ("position", "position_velocity"):
        raise ValueError(f"register_estimator({name!r}): state is {state!r}; "
                         "expected \"position\" or \"position_velocity\"")
    moving = state == "position_velocity"
    size = 6 if moving else 3
    if native_components is None:
        inertial = ("x [m]", "y [m]", "z [m]", "vx [m/s]", "vy [m/s]",
                    "vz [m/s]")
        native_components = tuple(
            f"native {i}" for i in range(size)) if hasattr(
                factory, "native") else inertial[:size]
    labels = [str(c) for c in native_components]
    if len(labels) != size:
        raise ValueError(f"register_estimator({name!r}): native_components "
                         f"needs {size} labels, got {len(labels)}")
    _avoidlab.register_estimator(name, description, factory, declared,
                                 [str(r) for r in reads], labels, moving)
