"""The window the AV's gap to its lead must stay in (study eq. 13e): safe below, no room for cut-ins above.

Each edge is made of lines ``offset_m + time_gap_s * v`` in the AV's own speed v; the lower edge is one line, the
upper edge the smaller of two. The QP uses the same lines as linear constraints, so one definition serves both.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from hevcore.av.settings import AVSettings


@dataclass(frozen=True)
class GapLine:
    """A gap bound growing linearly with the AV's speed: ``offset_m + time_gap_s * v``, m."""

    offset_m: float
    time_gap_s: float

    def at(self, speed_mps: np.ndarray) -> np.ndarray:
        """The bound at these AV speeds, m."""
        return self.offset_m + self.time_gap_s * np.asarray(speed_mps, dtype=float)


class GapWindow(NamedTuple):
    """The gap window at each sample, m."""

    d_min_m: np.ndarray
    d_max_m: np.ndarray


class WindowSlack(NamedTuple):
    """How far each edge of the window was relaxed at each sample because it could not be met, m (>= 0)."""

    lower_m: np.ndarray
    upper_m: np.ndarray

    @property
    def max_m(self) -> float:
        """The largest relaxation, m."""
        return float(max(np.max(self.lower_m, initial=0.0), np.max(self.upper_m, initial=0.0)))


def lower_line(settings: AVSettings) -> GapLine:
    """d_min: the safety gap."""
    return GapLine(settings.min_gap_m, settings.min_time_gap_s)


def upper_lines(settings: AVSettings) -> tuple[GapLine, GapLine]:
    """d_max is the smaller of these: a time gap beyond which others cut in, and an absolute cap."""
    return GapLine(settings.standstill_max_gap_m, settings.max_time_gap_s), GapLine(settings.max_gap_m, 0.0)


def gap_window(speed_mps: np.ndarray, settings: AVSettings) -> GapWindow:
    """The window for an AV driving at these speeds.

    Parameters
    ----------
    speed_mps : array_like
        AV speed at each sample, m/s.
    settings : AVSettings

    Returns
    -------
    GapWindow
    """
    speed = np.asarray(speed_mps, dtype=float)
    d_max = np.minimum.reduce([line.at(speed) for line in upper_lines(settings)])
    return GapWindow(d_min_m=lower_line(settings).at(speed), d_max_m=d_max)


def window_violation(gap_m: np.ndarray, window: GapWindow) -> WindowSlack:
    """By how much a gap trace leaves the window on either side, m (>= 0).

    Parameters
    ----------
    gap_m : ndarray
        Gap at each sample, m.
    window : GapWindow

    Returns
    -------
    WindowSlack
        The relaxation each edge would need for the trace to fit.
    """
    gap = np.asarray(gap_m, dtype=float)
    return WindowSlack(lower_m=np.maximum(window.d_min_m - gap, 0.0), upper_m=np.maximum(gap - window.d_max_m, 0.0))
