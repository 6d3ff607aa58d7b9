"""Linear interpolation on tabulated curves and maps, compiled so the optimiser's kernels can call it too.

Outside the table the value of the nearest edge is held; component loaders extend their tables so that every
point a model visits lies inside. The scalar functions are inlined into their callers: a call between compiled
functions that passes arrays costs several times the lookup itself. Over whole arrays the same arithmetic runs
in NumPy (``hevcore.components.array_lookup``), which needs neither compiling nor Numba.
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


interp1_once = njit(cache=True, nogil=True, no_cpython_wrapper=True, no_cfunc_wrapper=True, _nrt=False)(
    interp1.py_func)
"""``interp1`` compiled once as a function of its own, for compiled code that calls it from several places: called
rather than inlined at each (a shorter compile), the same arithmetic; without reference counting, which would
make every call update the arrays' counts atomically (it allocates nothing)."""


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
