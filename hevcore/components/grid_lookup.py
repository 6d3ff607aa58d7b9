"""Linear interpolation on tabulated curves and maps, compiled so the optimiser's kernels can call it too.

Outside the table the value of the nearest edge is held; component loaders extend their tables so that every
point a model visits lies inside. The scalar functions are inlined into their callers: a call between compiled
functions that passes arrays costs several times the lookup itself.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, nogil=True, inline="always")
def segment(axis: np.ndarray, x: float) -> tuple[int, float]:
    """Index i and weight w with x = (1 - w) axis[i] + w axis[i + 1], clamped to the table."""
    n = axis.size
    if x <= axis[0]:
        return 0, 0.0
    if x >= axis[n - 1]:
        return n - 2, 1.0
    lo, hi = 0, n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if axis[mid] <= x:
            lo = mid
        else:
            hi = mid
    return lo, (x - axis[lo]) / (axis[lo + 1] - axis[lo])


@njit(cache=True, nogil=True, inline="always")
def interp1(axis: np.ndarray, values: np.ndarray, x: float) -> float:
    """Piecewise-linear value of the curve ``values(axis)`` at ``x``."""
    i, w = segment(axis, x)
    return (1.0 - w) * values[i] + w * values[i + 1]


@njit(cache=True, nogil=True, inline="always")
def bilinear(table: np.ndarray, i: int, wx: float, j: int, wy: float) -> float:
    """Bilinear blend of the cell (i, j) of ``table`` with weights from ``segment``."""
    return ((1.0 - wx) * ((1.0 - wy) * table[i, j] + wy * table[i, j + 1])
            + wx * ((1.0 - wy) * table[i + 1, j] + wy * table[i + 1, j + 1]))


@njit(cache=True, nogil=True, inline="always")
def interp2(x_axis: np.ndarray, y_axis: np.ndarray, table: np.ndarray, x: float, y: float) -> float:
    """Bilinear value of ``table[i, j] = f(x_axis[i], y_axis[j])`` at ``(x, y)``."""
    i, wx = segment(x_axis, x)
    j, wy = segment(y_axis, y)
    return bilinear(table, i, wx, j, wy)


@njit(cache=True, nogil=True)
def _interp1_flat(axis, values, x):
    out = np.empty(x.size)
    for k in range(x.size):
        out[k] = interp1(axis, values, x[k])
    return out


@njit(cache=True, nogil=True)
def _interp2_flat(x_axis, y_axis, table, x, y):
    out = np.empty(x.size)
    for k in range(x.size):
        out[k] = interp2(x_axis, y_axis, table, x[k], y[k])
    return out


def curve(axis: np.ndarray, values: np.ndarray, x) -> np.ndarray:
    """``interp1`` over an array of any shape; returns an array of that shape."""
    x = np.asarray(x, dtype=float)
    flat = _interp1_flat(np.ascontiguousarray(axis, float), np.ascontiguousarray(values, float), x.ravel())
    return flat.reshape(x.shape)


def surface(x_axis: np.ndarray, y_axis: np.ndarray, table: np.ndarray, x, y) -> np.ndarray:
    """``interp2`` over broadcast arrays ``x`` and ``y``; returns an array of their common shape."""
    x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
    flat = _interp2_flat(np.ascontiguousarray(x_axis, float), np.ascontiguousarray(y_axis, float),
                         np.ascontiguousarray(table, float), x.ravel(), y.ravel())
    return flat.reshape(x.shape)

