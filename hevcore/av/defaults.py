"""The shipped defaults of the automated-vehicle twin, read from ``data/components/automated_driving.toml``."""

from __future__ import annotations

from dataclasses import field
from functools import lru_cache, partial

from hevcore.components.parameter_file import ParameterFile


@lru_cache(maxsize=None)
def _file() -> ParameterFile:
    return ParameterFile("automated_driving")


def _value(section: str, name: str) -> float:
    return _file().number(f"{section}.{name}")


def default(section: str, name: str):
    """A dataclass field whose default is the shipped value of ``section.name``."""
    return field(default_factory=partial(_value, section, name))
