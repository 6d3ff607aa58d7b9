"""The built-in drive-cycle library: look up, list and filter the cycles shipped in ``data/cycles``.

The files are read once per process, on first use, and kept (the dashboard lists them on every page).
"""

from __future__ import annotations

import difflib
import functools
from dataclasses import dataclass
from pathlib import Path

from hevcore.cycles.drive_cycle import DriveCycle
from hevcore.cycles.store import DriverRecord, read_drivers, read_library
from hevcore.cycles.urban import is_urban
from hevcore.errors import CycleError
from hevcore.paths import CYCLES_DIR

LIBRARY_DIR = CYCLES_DIR


@dataclass(frozen=True)
class Library:
    """The loaded library.

    Attributes
    ----------
    cycles : tuple of DriveCycle
        In library order: reference cycles, then real-world trips by driver and trip number.
    by_id : dict
        The same cycles by id.
    drivers : tuple of DriverRecord
        D1 first.
    """

    cycles: tuple[DriveCycle, ...]
    by_id: dict[str, DriveCycle]
    drivers: tuple[DriverRecord, ...]


@functools.cache
def load_library(directory: Path = LIBRARY_DIR) -> Library:
    """Read a library directory (cached per directory for the life of the process).

    Parameters
    ----------
    directory : Path
        Defaults to the repository's ``data/cycles``.

    Returns
    -------
    Library

    Raises
    ------
    CycleError
        When the directory has not been built.
    """
    try:
        cycles = tuple(read_library(directory))
    except FileNotFoundError as exc:
        raise _incomplete(exc) from exc
    return Library(cycles=cycles, by_id={cycle.id: cycle for cycle in cycles}, drivers=_driver_table(directory))


@functools.cache
def _driver_table(directory: Path) -> tuple[DriverRecord, ...]:
    """The driver table alone: the results pages list the drivers without reading every trip."""
    try:
        return tuple(read_drivers(directory))
    except FileNotFoundError as exc:
        raise _incomplete(exc) from exc


def _incomplete(exc: FileNotFoundError) -> CycleError:
    return CycleError(f"the cycle library is incomplete ({exc.filename} is missing); "
                      "run python scripts/build_cycles.py")


def _choices(kind: str, value: str, known: list[str]) -> CycleError:
    lowered = {name.lower(): name for name in known}
    close = [lowered[match] for match in difflib.get_close_matches(value.lower(), list(lowered), n=3, cutoff=0.5)]
    hint = f"did you mean {', '.join(close)}?" if close else f"there are {len(known)}, e.g. {', '.join(known[:5])}"
    return CycleError(f"unknown {kind} {value!r}; {hint}")


def get_cycle(cycle_id: str) -> DriveCycle:
    """The built-in cycle with this id.

    Parameters
    ----------
    cycle_id : str
        E.g. ``udds``, ``ftp75``, ``cmap-4107032_1-t03``.

    Returns
    -------
    DriveCycle

    Raises
    ------
    CycleError
        For an unknown id, naming the closest ones.
    """
    library = load_library()
    if cycle_id not in library.by_id:
        raise _choices("cycle", cycle_id, list(library.by_id))
    return library.by_id[cycle_id]


def drivers() -> list[str]:
    """The drivers' labels, ``D1`` (most urban trips) first."""
    return [record.driver for record in _driver_table(LIBRARY_DIR)]


def driver_records() -> list[DriverRecord]:
    """Each driver's vehicle, household and trip counts, D1 first."""
    return list(_driver_table(LIBRARY_DIR))


def list_cycles(*, driver: str | None = None, urban: bool | None = None,
                source: str | None = None) -> list[DriveCycle]:
    """The built-in cycles, in library order, optionally filtered.

    Parameters
    ----------
    driver : str, optional
        Keep this driver's trips (``D1``, ...).
    urban : bool, optional
        Keep urban (True) or non-urban (False) cycles, by ``is_urban``.
    source : str, optional
        Keep cycles from this source (``epa``, ``cmap2007``).

    Returns
    -------
    list of DriveCycle

    Raises
    ------
    CycleError
        For a driver or source the library does not have.
    """
    library = load_library()
    if driver is not None and driver not in {record.driver for record in library.drivers}:
        raise _choices("driver", driver, [record.driver for record in library.drivers])
    sources = list(dict.fromkeys(cycle.source for cycle in library.cycles))
    if source is not None and source not in sources:
        raise _choices("source", source, sources)
    return [cycle for cycle in library.cycles
            if (driver is None or cycle.driver == driver)
            and (source is None or cycle.source == source)
            and (urban is None or is_urban(cycle) == urban)]
