"""Linear interpolation over whole arrays in NumPy: ``grid_lookup``'s compiled ``segment``, ``interp1`` and ``interp2``
with the same arithmetic, bit for bit, for the components' Python methods. Apart from the compiled ones so that a
reader of a component (the battery's capacity, say) does not load Numba.

Outside the table the value of the nearest edge is held, as in ``grid_lookup``.
"""

from __future__ import annotations

from typing import overload

import numpy as np


def _segments(axis: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``grid_lookup.segment`` over an array: the same indices and weights, bit for bit (the weight's arithmetic is
    the same; the cell is the last breakpoint at or below x, as its bisection finds)."""
    i = np.clip(np.searchsorted(axis, x, side="right") - 1, 0, axis.size - 2)
    # Off the table the edge cell's weight falls outside [0, 1] and is clamped to 0 or 1, as the compiled
    # segment returns there; inside it is already within (and NaN stays NaN).
    with np.errstate(invalid="ignore"):
        return i, np.clip((x - axis[i]) / (axis[i + 1] - axis[i]), 0.0, 1.0)


@overload
def curve(axis: np.ndarray, values: np.ndarray, x: float) -> np.float64: ...


@overload
def curve(axis: np.ndarray, values: np.ndarray, x: np.ndarray) -> np.ndarray: ...


def curve(axis, values, x):
    """``grid_lookup.interp1`` over an array of any shape, in NumPy with the same arithmetic (bit for bit); returns
    an array of that shape (a NumPy float for a single x)."""
    axis, values = np.asarray(axis, dtype=float), np.asarray(values, dtype=float)
    if np.ndim(x) == 0:
        return _point(axis, values, float(x))
    i, w = _segments(axis, np.asarray(x, dtype=float))
    return (1.0 - w) * values[i] + w * values[i + 1]


def _point(axis: np.ndarray, values: np.ndarray, x: float) -> np.float64:
    """``curve`` at one x, the same arithmetic on scalars in an eighth of the array path's time, which a controller
    deciding second by second pays at every step."""
    i = min(max(int(axis.searchsorted(x, side="right")) - 1, 0), axis.size - 2)
    w = 0.0 if x <= axis[0] else 1.0 if x >= axis[-1] else (x - axis[i]) / (axis[i + 1] - axis[i])
    return (1.0 - w) * values[i] + w * values[i + 1]


def surface(x_axis: np.ndarray, y_axis: np.ndarray, table: np.ndarray, x, y) -> np.ndarray:
    """``grid_lookup.interp2`` over broadcast arrays ``x`` and ``y``, in NumPy with the same arithmetic (bit for
    bit); returns an array of their common shape."""
    x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
    table = np.asarray(table, dtype=float)
    i, wx = _segments(np.asarray(x_axis, dtype=float), x)
    j, wy = _segments(np.asarray(y_axis, dtype=float), y)
    return ((1.0 - wx) * ((1.0 - wy) * table[i, j] + wy * table[i, j + 1])
            + wx * ((1.0 - wy) * table[i + 1, j] + wy * table[i + 1, j + 1]))
