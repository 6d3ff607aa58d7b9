"""A user's log as read from its file, before cleaning, and the check of its clock."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hevcore.errors import CycleError


@dataclass(frozen=True)
class RawLog:
    """Samples of a log with the file lines they came from, so that every complaint can name a line.

    Attributes
    ----------
    time_s : ndarray
        Sample times on the log's own clock, s (seconds as written, or since 1970 for timestamps).
    speed_mps : ndarray
        Speeds, m/s.
    lines : ndarray of int
        The file line of each sample (1 is the first line).
    unit : str
        What the speeds were read from: ``kmh``, ``mph``, ``mps`` or ``positions``.
    timestamps : bool
        Whether the times were timestamps, so that ``time_s`` counts from 1970-01-01 UTC.
    warnings : tuple of str
        What reading had to guess or skip.
    """

    time_s: np.ndarray
    speed_mps: np.ndarray
    lines: np.ndarray
    unit: str
    timestamps: bool
    warnings: tuple[str, ...]


def require_increasing(time_s: np.ndarray, lines: np.ndarray) -> None:
    """Check that times increase strictly from sample to sample.

    Parameters
    ----------
    time_s : ndarray
        Sample times, s.
    lines : ndarray of int
        The file line of each sample.

    Raises
    ------
    CycleError
        Naming the first line whose time is not after the previous one's.
    """
    step = np.diff(time_s)
    if (step <= 0).any():
        index = int(np.argmax(step <= 0)) + 1
        kind = "repeats" if step[index - 1] == 0 else "goes back from"
        raise CycleError(f"line {lines[index]}: the time {kind} the previous line's ({time_s[index - 1]:g} s "
                         f"-> {time_s[index]:g} s); sort the lines by time and remove repeated ones")
