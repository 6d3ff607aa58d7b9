"""The plain CSV form of a cycle, ``time_s,speed_mps`` with fixed decimals: the files of the built-in library
and the export format. Fixed decimals make rebuilt files byte-identical and re-import exact."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from hevcore.cycles.drive_cycle import DriveCycle
from hevcore.errors import CycleError

HEADER = "time_s,speed_mps"
SPEED_DECIMALS = 4
"""0.1 mm/s: far below what a GPS logger resolves, and small enough to keep the library a few MB."""


def export_csv(cycle: DriveCycle) -> str:
    """The cycle as CSV text: a header line, then one ``time_s,speed_mps`` line per second.

    Parameters
    ----------
    cycle : DriveCycle

    Returns
    -------
    str
        Text with ``\\n`` line ends; ``import_log(text.encode(), unit="mps")`` of a cleaned cycle gives it back.
    """
    speed = np.round(cycle.speed_mps, SPEED_DECIMALS) + 0.0  # + 0.0 turns a rounded -0.0 into 0.0
    lines = [f"{t},{v:.{SPEED_DECIMALS}f}" for t, v in zip(range(speed.size), speed.tolist())]
    return "\n".join([HEADER, *lines]) + "\n"


def read_speed_csv(path: Path) -> np.ndarray:
    """The speeds of a file written by ``export_csv``, checked to be one per second from 0 s.

    Parameters
    ----------
    path : Path

    Returns
    -------
    ndarray
        Speeds, m/s.

    Raises
    ------
    CycleError
        When the file is not in that form.
    """
    with open(path, encoding="ascii") as handle:
        header = handle.readline().strip()
        values = np.loadtxt(handle, delimiter=",", ndmin=2)
    if header != HEADER or values.shape[1] != 2 or not np.array_equal(values[:, 0], np.arange(len(values))):
        raise CycleError(f"{path}: not a '{HEADER}' file with one line per second from 0 s; rebuild the data")
    return values[:, 1]
