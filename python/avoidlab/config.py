"""The configuration: what ``--config``, ``--overlay`` and ``--set`` build."""

from __future__ import annotations

import json
import math
import os
from typing import Any, Iterable, Mapping, Union

from . import _avoidlab

PathLike = Union[str, "os.PathLike[str]"]


def toml_value(value: Any) -> str:
    """A Python value as the TOML text ``--set key=value`` takes."""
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
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    raise TypeError(f"cannot set a value of type {type(value).__name__}")


def setting(key: str, value: Any) -> str:
    """``key=value`` as ``--set`` takes it."""
    return f"{key}={toml_value(value)}"


class Config:
    """A resolved avoidlab configuration (every key of ``avoidlab config
    --keys``), the paper's setup by default.

    >>> c = avoidlab.Config()
    >>> c.set("monte_carlo.runs", 200).get("estimator.q_range")
    0.2

    A bad key or value raises ``ValueError`` with the message ``--set``
    prints (the key and the allowed range); the config is then unchanged.
    """

    def __init__(self, _core: Any = None) -> None:
        self._core = _core if _core is not None else _avoidlab.Config()

    @classmethod
    def load(cls, path: PathLike, overlays: Iterable[PathLike] = ()) -> "Config":
        """The default, then the TOML file ``path``, then each overlay file
        in order (``--config PATH --overlay O1 --overlay O2``)."""
        config = cls()
        for file in [path, *overlays]:
            config._core.apply_file(os.fspath(file))
        return config

    def copy(self) -> "Config":
        """An independent copy."""
        return Config(self._core.copy())

    def set(self, key: str, value: Any) -> "Config":
        """Sets ``key`` (a key path, "estimator.q_range") to ``value`` with
        the validation of ``--set key=value``; raises ``ValueError``."""
        self._core.apply_setting(setting(key, value))
        return self

    def update(self, settings: Mapping[str, Any]) -> "Config":
        """``set`` for every item of the mapping ``settings``, in order."""
        for key, value in settings.items():
            self.set(key, value)
        return self

    def get(self, key: str) -> Any:
        """The value of ``key``: a float, int, bool, str or list for a key,
        a dict for a section. Raises ``KeyError`` for an unknown key."""
        return self._core.get(key)

    def dump(self) -> str:
        """The config as TOML that reads back to it (``config --dump``)."""
        return str(self._core.dump())

    def keys(self) -> list[dict[str, Any]]:
        """Every key: a list of dicts with key, type, value (TOML text),
        allowed, unit, doc, and for tunables search, applies, condition."""
        return list(self._core.keys())

    def validate(self) -> None:
        """Raises ``ValueError`` when the config is not valid."""
        self._core.validate()

    def __repr__(self) -> str:
        return (f"<avoidlab.Config {self.get('scenario.obstacles')} obstacle(s),"
                f" {self.get('estimator.obstacles')}>")


def resolve(config: Union[Config, PathLike, None]) -> Config:
    """A copy of ``config``: a Config, a config file, or None (the default)."""
    if config is None:
        return Config()
    if isinstance(config, Config):
        return config.copy()
    return Config.load(config)
