"""Compiled dynamic-programming kernels (study Sec. V, eq. 15-16). They see arrays only (``KernelInputs``).

State: SoC on a uniform grid (index i), gear g, engine state m. Control at step k: the next gear (g_prev - 1,
g_prev, g_prev + 1), the next engine state and a motor-torque level j. Stage cost: fuel + alpha |shift| + beta per
start. The SoC moves by the battery model (eq. 17-19) and the cost-to-go is interpolated linearly in SoC.

The backward pass splits each step in two. First, for every landing gear and engine state, the best torque level
per SoC point, W(i, g, m), once without and, landing with the engine on, once with the start energy; then the
cheap minimum over shifts and starts from every previous gear and engine state. Five devices make the first part
fast while keeping it the same problem:

* Cost-to-go rows carry infeasible cells at each end, so interpolation needs no bounds tests, and the hot loops
  index flat arrays with unsigned offsets, which Numba neither wraps nor reference-counts, so LLVM vectorises them;
  the hottest, where every point of a stretch lands in one cell, is written as whole SIMD blocks by hand.
* For one battery power the SoC displacement, in grid cells, varies slowly and smoothly across the grid. Within
  each stretch where the battery tables are linear it is the quadratic through its exact values at the stretch's
  ends and middle (error below 1e-3 cell), so neighbouring points land in neighbouring cells and the inner loop
  reads the cost-to-go row contiguously.
* Each cost-to-go row's differences between neighbouring cells are taken once per step and shared by every level
  and both landings (with and without a start), and grid offsets are read from a table rather than converted: the
  inner loop is then five floating-point operations per point. Levels relaxed over the same points go in pairs,
  which reads and writes W once for two, and levels that also land in the same cells in fours, which read the
  cost-to-go row once for four.
* Where a cost-to-go row never rises with SoC, a torque level that another level dominates (no more fuel, no
  more battery power) is relaxed only near the top of the window, where its dominator would overshoot it.
* There too, W with a start is at least W without one, so it is computed only at the SoC points where starting
  the engine could beat staying off.

Both passes run single-threaded and release the GIL, so the dashboard may call them from several threads at once.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from typing import NamedTuple

import llvmlite.binding as llvm
import numpy as np
from llvmlite import ir
from numba import float32, njit, types, uintp
from numba.core import cgutils
from numba.extending import intrinsic

from hevcore.components.grid_lookup import interp1_once

INFEASIBLE = 1e15
"""Cost of an infeasible state; interpolating towards it is never chosen over a feasible control."""
FEASIBLE_LIMIT = 1e12
"""Costs at or above this are infeasible."""
PAD = 8
"""Infeasible cells at each end of a cost-to-go row; grid point i sits at index i + PAD. Interpolating in them
gives exactly ``INFEASIBLE``, which lowers no W, so with this many a level landing up to PAD - 2 cells beyond the
grid is relaxed over its whole stretch, the same points as every other level: levels then pair up."""
FRACTION_MARGIN = 1e-4
"""Cells are read by the one-cell path only where every landing fraction keeps this far from the cell's ends; single
precision evaluates the fraction to about 1e-6 of a cell."""
_NO_POWER_W = 1e300
"""Above any battery power, W: finite, as the fast-math kernels assume every value is."""
RUN_BLOCK = 16
"""The start landings are relaxed over runs of whole blocks of this many SoC points: a run costs more to start
than relaxing a few points too many (exactly, so harmlessly)."""

_FAST = {"cache": True, "nogil": True, "fastmath": True, "error_model": "numpy", "boundscheck": False,
         "_nrt": False, "no_cpython_wrapper": True, "no_cfunc_wrapper": True}
"""Compiled helpers: unchecked, without reference counting (they allocate nothing) and callable only from the
kernels, which saves compiling a Python entry point for each."""


@intrinsic
def _least(typingctx, a, b):
    """The smaller of two floats of one type, as LLVM's ``minnum`` (exact, as ``min``).

    The relaxation loops store ``W = least(W, candidate)`` rather than ``min(W, candidate)``: from ``min`` LLVM
    makes a store only where the candidate is smaller, vectorised as a masked store (``vmaskmovps``), cheap on
    Intel cores and microcoded on AMD's (measured on an EPYC, Zen 3: the backward pass 99 ms against 62 ms, the same
    cost-to-go bit for bit). ``minnum`` keeps the store whole.
    """
    if a != b or not isinstance(a, types.Float):
        return None

    def codegen(context, builder, signature, args):
        return _float_intrinsic(builder, "minnum", args)
    return a(a, b), codegen


def _float_intrinsic(builder, name, args, fastmath=()):
    """A call of LLVM's intrinsic ``llvm.<name>`` for the arguments' type (float, double or a vector of floats),
    which is also the result's."""
    kind = args[0].type
    lanes = f"v{kind.count}" if isinstance(kind, ir.VectorType) else ""
    element = kind.element if isinstance(kind, ir.VectorType) else kind
    suffix = lanes + ("f32" if element == ir.FloatType() else "f64")
    function = cgutils.get_or_insert_function(builder.module, ir.FunctionType(kind, [kind] * len(args)),
                                              f"llvm.{name}.{suffix}")
    return builder.call(function, list(args), fastmath=fastmath)


LANES = 16
"""SoC points of one hand-written vector block of the one-cell relaxation (``_block``): one AVX-512 register of
single-precision values, two AVX2 registers."""


def _splat(builder, x, vector):
    """A vector of type ``vector`` with x in every lane."""
    undefined = ir.Constant(vector, ir.Undefined)
    first = builder.insert_element(undefined, x, ir.Constant(ir.IntType(32), 0))
    return builder.shuffle_vector(first, undefined, ir.Constant(ir.VectorType(ir.IntType(32), vector.count),
                                                                 [0] * vector.count))


def _vector_at(context, builder, arraytype, array, offset, vector):
    """A pointer to the vector of type ``vector`` at element ``offset`` of a contiguous array."""
    data = context.make_array(arraytype)(context, builder, array).data
    return builder.bitcast(builder.gep(data, [offset]), vector.as_pointer())


def _vector_least(builder, a, b):
    """``_least`` lane by lane. Numba's fast-math flags reach scalar calls only, and without them ``minnum`` is
    not one ``vminps``."""
    return _float_intrinsic(builder, "minnum", [a, b], fastmath=("fast",))


def _vector_multiply_add(builder, a, b, c):
    """a b + c lane by lane, rounded once where the processor has fused multiply-adds (LLVM's ``fmuladd``), as
    fast math contracts a * b + c in compiled Python."""
    return _float_intrinsic(builder, "fmuladd", [a, b, c])


_EXACT = ("nnan", "ninf")
"""Flags for the block's additions: any flag keeps Numba from adding its fast-math ones, with which LLVM may
reassociate f + v + frac dv, and does so differently in different callers (found: a paired and a single
relaxation of the same level one unit in the last place apart at one point in 450)."""


@intrinsic
def _block(typingctx, w, v, dv, ramp, start, where, terms, kept):
    """The one-cell relaxation of n levels at ``LANES`` points, i in [start, start + LANES):
    w[out + i] = min(w[out + i], min over levels l of f_l + v[src_l + i] + frac_l dv[dif_l + i]), with
    frac_l = frac0_l - u (b1_l + u b2_l) and u = ramp[r + i]; only at the first ``kept`` of them unless ``kept``
    is None (the others are read, so every array needs ``LANES`` readable elements past the last point used).

    ``where`` is (out, r, src_1, dif_1, ..., src_n, dif_n), uintp, or (out, r, src, dif) for levels that all land
    in the same cells, whose row is then loaded once for all; ``terms`` is (frac0_1, b1_1, b2_1, f_1, ...),
    float32. The arithmetic is spelled out (``fmuladd``, additions without fast-math flags): with them LLVM would
    be free to reassociate, which it does differently in different callers, so that one relaxation could differ
    from another in the last bit. Written by hand, too, because LLVM's vectoriser leaves the last points of every pass
    to a scalar loop and tests at run time that W overlaps none of the arrays read (it never does).
    """
    n = len(terms) // 4
    if n == 0 or len(terms) != 4 * n or len(where) not in (4, 2 + 2 * n):
        return None
    shared = len(where) == 4

    def codegen(context, builder, signature, args):
        w_type, v_type, dv_type, ramp_type = signature.args[:4]
        w_, v_, dv_, ramp_, first, offsets, coefficients, kept_ = args
        lanes = ir.VectorType(ir.FloatType(), LANES)
        at = [builder.add(builder.extract_value(offsets, x), first) for x in range(len(where))]
        term = [_splat(builder, builder.extract_value(coefficients, x), lanes) for x in range(4 * n)]
        u = builder.load(_vector_at(context, builder, ramp_type, ramp_, at[1], lanes), align=4)
        best = None
        minus_u = builder.fneg(u)
        rows = [(builder.load(_vector_at(context, builder, v_type, v_, at[2 + 2 * row], lanes), align=4),
                 builder.load(_vector_at(context, builder, dv_type, dv_, at[3 + 2 * row], lanes), align=4))
                for row in range(1 if shared else n)]
        for level in range(n):
            frac0, b1, b2, f = term[4 * level:4 * level + 4]
            frac = _vector_multiply_add(builder, minus_u, _vector_multiply_add(builder, u, b2, b1), frac0)
            here, rise = rows[0 if shared else level]
            candidate = _vector_multiply_add(builder, frac, rise, builder.fadd(f, here, flags=_EXACT))
            best = candidate if best is None else _vector_least(builder, best, candidate)
        out = _vector_at(context, builder, w_type, w_, at[0], lanes)
        old = builder.load(out, align=4)
        new = _vector_least(builder, old, best)
        if not isinstance(signature.args[7], types.NoneType):
            index = ir.VectorType(ir.IntType(64), LANES)
            keep = builder.icmp_unsigned("<", ir.Constant(index, list(range(LANES))), _splat(builder, kept_, index))
            new = builder.select(keep, new, old)
        builder.store(new, out, align=4)
        return context.get_dummy_value()
    return types.void(w, v, dv, ramp, start, where, terms, kept), codegen


@intrinsic
def _prefetch(typingctx, array, offset):
    """Ask the processor for the cache line of element ``offset`` of a contiguous array, to be read soon (LLVM's
    ``prefetch`` into every cache level): it cannot guess the backward pass's steps through the stage tables, which
    descend a page at a time."""
    if not isinstance(array, types.Array) or not isinstance(offset, types.Integer):
        return None

    def codegen(context, builder, signature, args):
        data = context.make_array(signature.args[0])(context, builder, args[0]).data
        address = builder.bitcast(builder.gep(data, [args[1]]), ir.IntType(8).as_pointer())
        flag = ir.IntType(32)
        prefetch = cgutils.get_or_insert_function(
            builder.module, ir.FunctionType(ir.VoidType(), [address.type, flag, flag, flag]), "llvm.prefetch.p0i8")
        builder.call(prefetch, [address, ir.Constant(flag, 0), ir.Constant(flag, 3), ir.Constant(flag, 1)])
        return context.get_dummy_value()
    return types.void(array, offset), codegen


@contextmanager
def one_vector_per_iteration() -> Iterator[None]:
    """Compile, within the block, loops that LLVM vectorises to one SIMD vector per iteration rather than two or
    four interleaved: the relaxation loops run over one to two hundred points, and an interleaved loop leaves up
    to four times as many points to its scalar remainder (measured: the backward pass about 15 % faster). The
    option is LLVM's and process-wide, so it is set only while the kernels compile and reset after."""
    llvm.set_option("hevcore", "-force-vector-interleave=1")
    try:
        yield
    finally:
        llvm.set_option("hevcore", "-force-vector-interleave=0")


class _Future(NamedTuple):
    """One cost-to-go row at the next step: ``value[base + PAD + i]`` is V at grid point i, and
    ``diff[diff_base + PAD + i]`` is V at point i + 1 minus V at point i (single precision, as the row)."""

    value: np.ndarray
    base: int
    diff: np.ndarray
    diff_base: int


class _Landing(NamedTuple):
    """The landing state of a relaxation: step, gear, engine state, its levels and any extra battery power, W."""

    k: int
    g: int
    m: int
    levels: int
    extra_power_w: float


class _Scratch(NamedTuple):
    """Work arrays of ``relax``: the battery power of every level (J), displacements at the segments' points (3 S,
    J), quadratic fits (S, 6, J), dominating levels (J), the first grid point each level is relaxed at (J), the runs
    of grid points to relax (n_soc, 2) and where starting wins (n_soc)."""

    power: np.ndarray
    disp: np.ndarray
    fit: np.ndarray
    dominator: np.ndarray
    first: np.ndarray
    runs: np.ndarray
    wins: np.ndarray


class BackwardWork(NamedTuple):
    """Every array the backward pass writes, allocated in NumPy by ``backward_work`` (the compiled code allocates
    nothing, which also spares compiling NumPy's allocators)."""

    value: np.ndarray
    """float32 ((N + 1) G M (n_soc + 2 PAD)): the cost-to-go, flat; its last layer holds the terminal cost."""
    w_run: np.ndarray
    """float32 (G M (n_soc + 2 PAD)): W without a start, one padded row per landing gear and engine state."""
    w_start: np.ndarray
    """float32, as ``w_run``: W with the start energy drawn."""
    diff: np.ndarray
    """float32, as ``w_run``: differences of the next step's cost-to-go rows."""
    nowhere: np.ndarray
    """float32 (n_soc + 2 PAD): an infeasible row."""
    falls: np.ndarray
    """bool (G, M): whether each next-step row never rises with SoC."""
    best_off: np.ndarray
    """float32 (G, n_soc): the best W staying off, per previous gear."""
    scratch: _Scratch


def backward_work(inputs, cells) -> BackwardWork:
    """The arrays of ``backward_pass`` for ``inputs`` (``KernelInputs``) and ``cells`` (``GridBattery``), with the
    terminal cost set: zero at and above the target SoC, infeasible below (charge sustaining)."""
    grid = inputs.grid
    n_steps, n_gears, n_modes, n_levels = inputs.stages.fuel_g.shape
    n_soc, n_seg = grid.points, cells.segments.shape[0]
    width = n_soc + 2 * PAD
    layer = n_gears * n_modes * width
    value = _readable_past_end((n_steps + 1) * layer, None)
    terminal = value[n_steps * layer:].reshape(n_gears * n_modes, width)
    terminal[:] = INFEASIBLE
    terminal[:, PAD + grid.target_index:PAD + n_soc] = 0.0
    scratch = _Scratch(np.empty(n_levels), np.empty((3 * n_seg, n_levels)), np.empty((n_seg, 6, n_levels)),
                       np.empty(n_levels, np.int64), np.empty(n_levels, np.int64), np.empty((n_soc, 2), np.int64),
                       np.empty(n_soc, np.uint8))
    return BackwardWork(value, _readable_past_end(layer, INFEASIBLE), _readable_past_end(layer, INFEASIBLE),
                        _readable_past_end(layer, 0.0), np.full(width, INFEASIBLE, np.float32),
                        np.zeros((n_gears, n_modes), np.bool_), np.empty((n_gears, n_soc), np.float32), scratch)


def _readable_past_end(size: int, fill: float | None) -> np.ndarray:
    """A float32 array of ``size`` elements, ``fill`` in each (left unset if None), that ``LANES`` zeros follow in
    memory: the last block of a short relaxation reads them, and keeps none of what it computes from them."""
    memory = np.empty(size + LANES, np.float32)
    if fill is not None:
        memory[:size] = fill
    memory[size:] = 0.0
    return memory[:size]


class ForwardWork(NamedTuple):
    """The arrays the forward pass writes: the path (gear and engine-state indices, torque levels per step, SoC
    per sample) and, per candidate (3 gears, M, J), its total cost, cost-to-go and landing SoC."""

    gears: np.ndarray
    modes: np.ndarray
    levels: np.ndarray
    soc: np.ndarray
    cost: np.ndarray
    future: np.ndarray
    landing: np.ndarray


def forward_work(inputs) -> ForwardWork:
    """The arrays of ``forward_pass`` for ``inputs`` (``KernelInputs``)."""
    n_steps, _, n_modes, n_levels = inputs.stages.fuel_g.shape
    return ForwardWork(np.zeros(n_steps, np.int64), np.zeros(n_steps, np.int64), np.zeros(n_steps, np.int64),
                       np.zeros(n_steps + 1), *(np.empty((3, n_modes, n_levels)) for _ in range(3)))


@njit(inline="always", **_FAST)
def _terms(future, level, t0):
    """Level (f, s, c0, c1, c2) over the points from t0 on, as ``_block`` takes it: where it reads V and its
    differences, and its terms (frac0, b1, b2, f) in single precision, which doubles the SIMD width (cell fractions
    keep about 1e-6 of a cell)."""
    f, s, c0, c1, c2 = level
    return ((uintp(future.base + PAD + t0 - s), uintp(future.diff_base + PAD + t0 - s)),
            (float32(s - c0), float32(c1), float32(c2), float32(f)))


@njit(inline="always", **_FAST)
def _blocks(w, v, dv, ramp, where, terms, count):
    """``_block`` over ``count`` points: fewer than ``LANES`` as part of one block; else in whole blocks, the
    last first and overlapping the one before it (the minimum is idempotent, so the points of both are relaxed
    exactly), so that no block reads W that the block just before it is still storing (a load that overlaps a
    pending store only in part waits for it)."""
    if count < LANES:
        _block(w, v, dv, ramp, uintp(0), where, terms, uintp(count))
        return
    _block(w, v, dv, ramp, uintp(count - LANES), where, terms, None)
    for n in range(0, count - LANES, LANES):
        _block(w, v, dv, ramp, uintp(n), where, terms, None)


@njit(inline="always", **_FAST)
def _one_cell(w, w0, future, ramp, level, a, t0, t1):
    """For grid points t in [t0, t1) landing in cell t - s: w[w0 + t] = min(w[w0 + t], f + V interpolated).

    ``w0`` is the position of grid point 0 in the flat array ``w``; ``level`` is (f, s, c0, c1, c2): the
    displacement at t is c0 + u (c1 + u c2) cells with u = t - a.
    """
    (src, dif), terms = _terms(future, level, t0)
    _blocks(w, future.value, future.diff, ramp, (uintp(w0 + t0), uintp(t0 - a), src, dif), terms, t1 - t0)


@njit(inline="always", **_FAST)
def _one_cell_pair(w, w0, future, ramp, level, other, a, t0, t1):
    """``_one_cell`` for two levels over the same points: W is read and written once for both (the arithmetic of
    each level is the same, and the minimum is exact, so the result is too)."""
    (src, dif), terms = _terms(future, level, t0)
    (src2, dif2), terms2 = _terms(future, other, t0)
    _blocks(w, future.value, future.diff, ramp, (uintp(w0 + t0), uintp(t0 - a), src, dif, src2, dif2),
            terms + terms2, t1 - t0)


@njit(inline="always", **_FAST)
def _one_cell_shared(w, w0, future, ramp, level, terms, a, t0, t1):
    """``_one_cell`` for levels that land in the same cells as ``level`` (the same offset s) over the same points,
    ``terms`` their terms (``_terms``) one after the other: the cost-to-go row is read once for all of them."""
    (src, dif), _ = _terms(future, level, t0)
    _blocks(w, future.value, future.diff, ramp, (uintp(w0 + t0), uintp(t0 - a), src, dif), terms, t1 - t0)


@njit(**_FAST)
def _three_cells(w, w0, future, ramp, level, a, t0, t1):
    """As ``_one_cell``, for a stretch whose landing cell moves by one either way within it."""
    f, s, c0, c1, c2 = level
    out = uintp(w0 + t0)
    src = uintp(future.base + PAD + t0 - s - 1)
    dif = uintp(future.diff_base + PAD + t0 - s - 1)
    r0 = uintp(t0 - a)
    v, dv = future.value, future.diff
    one, two = uintp(1), uintp(2)
    frac0, b1, b2, f32 = float32(s - c0), float32(c1), float32(c2), float32(f)
    unit, naught = float32(1.0), float32(0.0)
    for n in range(t1 - t0):
        i = uintp(n)
        u = ramp[r0 + i]
        frac = frac0 - u * (b1 + u * b2)
        # Every load unconditional, only values chosen: loads under the conditions become per-lane gathers.
        mid, top = v[src + i + one], v[src + i + two]
        below, here, above = dv[dif + i], dv[dif + i + one], dv[dif + i + two]
        c = mid + frac * here
        # From the cell's top end, not v_below + (frac + 1) dv: next to an infeasible cell frac + 1 rounds to 1 in
        # single precision and the cost-to-go would cancel to nothing.
        c = mid + frac * below if frac < naught else c
        c = top + (frac - unit) * above if frac >= unit else c
        w[out + i] = _least(w[out + i], f32 + c)


@njit(**_FAST)
def _any_cell(w, w0, future, level, a, t0, t1, n_soc):
    """The general case: find the landing cell of every point."""
    f, _, c0, c1, c2 = level
    v = future.value
    for t in range(t0, t1):
        u = t - a
        x = t - (c0 + u * (c1 + u * c2))
        if x < -1.0 or x >= n_soc:
            continue
        lo = int(np.floor(x))
        i = future.base + PAD + lo
        w[w0 + t] = min(w[w0 + t], float32(f + v[i] + (x - lo) * (v[i + 1] - v[i])))


@njit(**_FAST)
def _point_by_point(w, w0, future, f, p, cells, scale, t_first, t_stop):
    """The exact relaxation of one level at the grid points in [t_first, t_stop) that can take power p (used near
    current limits)."""
    v = future.value
    n_soc = cells.ocv_v.size
    r = cells.discharge_resistance_ohm if p >= 0.0 else cells.charge_resistance_ohm
    for t in range(t_first, t_stop):
        if p <= cells.max_power_w[t] and p >= cells.min_power_w[t]:
            u = cells.ocv_v[t]
            x = t - scale * 2.0 * p / (u + np.sqrt(max(u * u - 4.0 * p * r[t], 0.0)))
            if -1.0 <= x < n_soc:
                lo = int(np.floor(x))
                i = future.base + PAD + lo
                w[w0 + t] = min(w[w0 + t], float32(f + v[i] + (x - lo) * (v[i + 1] - v[i])))


@njit(**_FAST)
def _displacements(out, power, n_lev, cells, scale, q_lo, q_hi):
    """out[3 q + c, j]: displacement of level j, drawing ``power[j]`` (W), at the start, middle and end (c = 0, 1, 2)
    of segments q_lo <= q < q_hi, and at the window's top (the last segment's end) in any case.

    One loop over levels per point, so that the square roots and divisions vectorise.
    """
    seg = cells.segments
    n_seg = seg.shape[0]
    for row in range(3 * q_lo, 3 * n_seg):
        if row < 3 * q_hi or row == 3 * n_seg - 1:
            t = seg[row // 3, row % 3]
            u, rd, rc = cells.ocv_v[t], cells.discharge_resistance_ohm[t], cells.charge_resistance_ohm[t]
            for j in range(n_lev):
                p = power[j]
                r = rd if p >= 0.0 else rc
                out[row, j] = scale * 2.0 * p / (u + np.sqrt(max(u * u - 4.0 * p * r, 0.0)))


@njit(**_FAST)
def relax(w, w0, future, stages, landing, cells, scale, power_limits, scratch, v_falls, n_runs):
    """Relax one landing row at the grid points of ``scratch.runs[:n_runs]`` (ascending [first, stop) pairs):
    W(t) = min(W(t), min_j fuel[k, g, m, j] + V(SoC_t after drawing power[k, g, m, j] + extra power)).

    ``w0`` locates grid point 0 of the row in the flat array ``w`` (padded with ``PAD`` infeasible cells each
    side), ``future`` the landing row's cost-to-go. ``scale`` converts a current into SoC grid cells over one step;
    ``power_limits`` are the highest discharge and charge powers (max, min) the pack takes at every grid point.
    Within each segment of ``cells.segments`` the displacement is the quadratic through its exact values at the
    segment's ends and middle.

    Where the cost-to-go row never rises with SoC (``v_falls``), a level j that another level j' dominates (no more
    fuel and no more battery power, so it lands at least as high) cannot win wherever j' lands on the grid; it is
    then relaxed only in the band at the top of the window where j' would overshoot it, and not at all if j'
    discharges (it then never overshoots). This changes no value.
    """
    fuel, power = stages.fuel_g, stages.battery_power_w
    k, g, m, n_lev, extra = landing
    seg, runs = cells.segments, scratch.runs
    disp, fit, dominator = scratch.disp, scratch.fit, scratch.dominator
    n_seg = seg.shape[0]
    n_soc = cells.ocv_v.size
    t_first, t_stop = runs[0, 0], runs[n_runs - 1, 1]
    p_max_all, p_min_all = power_limits
    # Only the segments that overlap the points asked for.
    q_lo, q_hi = 0, n_seg
    while seg[q_lo, 2] < t_first:
        q_lo += 1
    while seg[q_hi - 1, 0] >= t_stop:
        q_hi -= 1
    drawn = scratch.power
    for j in range(n_lev):
        drawn[j] = power[k, g, m, j] + extra
    _displacements(disp, drawn, n_lev, cells, scale, q_lo, q_hi)
    _dominators(dominator, fuel[k, g, m], drawn, n_lev, power_limits, v_falls)
    _fits(fit, disp, cells, n_lev, q_lo, q_hi)
    first = scratch.first
    for j in range(n_lev):
        p = drawn[j]
        first[j] = t_first
        if (p > p_max_all) | (p < p_min_all):
            # Near the current limits some grid points cannot take p at all; rare, so done exactly.
            for r in range(n_runs):
                _point_by_point(w, w0, future, fuel[k, g, m, j], p, cells, scale, runs[r, 0], runs[r, 1])
            first[j] = n_soc
        elif dominator[j] >= 0:
            if drawn[dominator[j]] >= 0.0:
                first[j] = n_soc
            else:
                # The dominator overshoots the top where t - d(t) > n_soc - 1; two cells of margin cover the slow
                # change of d across the band and the padded top cell.
                first[j] = max(t_first, int(np.floor(n_soc - 1 + disp[3 * n_seg - 1, dominator[j]])) - 2)
    for q in range(q_lo, q_hi):
        a, b = seg[q, 0], seg[q, 2]
        for r in range(n_runs):
            # A one-cell level waits for the next one over the same points, and the two are relaxed together. Two
            # that land in the same cells (nine pairs in ten) wait, as a twin, for a second such twin: four levels
            # then read the cost-to-go row once. Typed, not literal, from the start: Numba would otherwise compile
            # the callees once more for the literal values it meets first (as for every literal argument below).
            held, held_t0, held_t1 = np.int64(-1), np.int64(0), np.int64(0)
            twin, twin_other, twin_t0, twin_t1, twin_s = np.int64(-1), np.int64(0), np.int64(0), np.int64(0), 0
            for j in range(n_lev):
                start, stop = max(max(runs[r, 0], first[j]), a), min(runs[r, 1], b + 1)
                if stop <= start:
                    continue
                level = (fuel[k, g, m, j], int(fit[q, 3, j]), disp[3 * q, j], fit[q, 0, j], fit[q, 1, j])
                case = fit[q, 2, j]
                if case == 2.0:
                    _any_cell(w, w0, future, level, a, start, stop, n_soc)
                    continue
                t0, t1 = max(int(fit[q, 4, j]), start), min(int(fit[q, 5, j]), stop)
                # Empty ranges are skipped here rather than in the callee: passing arrays costs.
                if t1 <= t0:
                    continue
                if case == 1.0:
                    _three_cells(w, w0, future, cells.ramp, level, a, t0, t1)
                elif held >= 0 and held_t0 == t0 and held_t1 == t1:
                    s = level[1]
                    if int(fit[q, 3, held]) != s:
                        _one_cell_pair(w, w0, future, cells.ramp, _level(fuel, disp, fit, landing, q, held), level,
                                       a, t0, t1)
                    elif twin >= 0 and twin_t0 == t0 and twin_t1 == t1 and twin_s == s:
                        terms = (_level_terms(future, fuel, disp, fit, landing, q, twin, t0)
                                 + _level_terms(future, fuel, disp, fit, landing, q, twin_other, t0)
                                 + _level_terms(future, fuel, disp, fit, landing, q, held, t0)
                                 + _terms(future, level, t0)[1])
                        _one_cell_shared(w, w0, future, cells.ramp, level, terms, a, t0, t1)
                        twin = -1
                    else:
                        if twin >= 0:
                            _one_cell_twin(w, w0, future, cells.ramp, fuel, disp, fit, landing, q, twin, twin_other,
                                           a, twin_t0, twin_t1)
                        twin, twin_other, twin_t0, twin_t1, twin_s = held, j, t0, t1, s
                    held = -1
                else:
                    if held >= 0:
                        _one_cell(w, w0, future, cells.ramp, _level(fuel, disp, fit, landing, q, held), a, held_t0,
                                  held_t1)
                    held, held_t0, held_t1 = j, t0, t1
            if held >= 0:
                _one_cell(w, w0, future, cells.ramp, _level(fuel, disp, fit, landing, q, held), a, held_t0, held_t1)
            if twin >= 0:
                _one_cell_twin(w, w0, future, cells.ramp, fuel, disp, fit, landing, q, twin, twin_other, a, twin_t0,
                               twin_t1)


@njit(**_FAST)
def _level(fuel, disp, fit, landing, q, j):
    """Level j over segment q as the relaxation kernels take it: (fuel, landing offset, the displacement's
    quadratic coefficients)."""
    k, g, m = landing.k, landing.g, landing.m
    return fuel[k, g, m, j], int(fit[q, 3, j]), disp[3 * q, j], fit[q, 0, j], fit[q, 1, j]


@njit(inline="always", **_FAST)
def _level_terms(future, fuel, disp, fit, landing, q, j, t0):
    """The terms (``_terms``) of level j over segment q from point t0."""
    return _terms(future, _level(fuel, disp, fit, landing, q, j), t0)[1]


@njit(inline="always", **_FAST)
def _one_cell_twin(w, w0, future, ramp, fuel, disp, fit, landing, q, j, other, a, t0, t1):
    """Levels j and ``other`` of segment q, which land in the same cells over [t0, t1), relaxed together."""
    level = _level(fuel, disp, fit, landing, q, j)
    terms = _terms(future, level, t0)[1] + _level_terms(future, fuel, disp, fit, landing, q, other, t0)
    _one_cell_shared(w, w0, future, ramp, level, terms, a, t0, t1)


@njit(**_FAST)
def _dominators(dominator, fuel, power, n_lev, power_limits, v_falls):
    """dominator[j]: a level with no more fuel and no more power than level j (and less of one), or -1; ``fuel``
    and ``power`` are the landing's levels (g, and W with any extra power).

    Fuel never rises with the level (more motor torque, less engine torque), so the levels above j burn no more:
    one downward sweep keeps the least power above. Levels of equal fuel (the engine at its fuel floor or closed
    throttle) dominate each other by power, found by an upward sweep. Only levels within the current limits at
    every SoC may dominate, and nothing is dominated unless the cost-to-go row never rises (``v_falls``).
    """
    p_max_all, p_min_all = power_limits
    if not v_falls or n_lev < 2:
        for j in range(n_lev):
            dominator[j] = -1
        return
    # The power of the best level so far, above any while there is none: no comparison needs to test for it (and a
    # level of equal power would only be given the dominator -1 it has). Every choice is a select between values
    # in registers: a branch on the powers is mispredicted often.
    none = np.int64(-1)
    best, best_p = none, _NO_POWER_W
    for j in range(n_lev - 1, -1, -1):
        p = power[j]
        # Powers that may not dominate count as none at all; the least so far is then a plain minimum.
        q = p if (p <= p_max_all) & (p >= p_min_all) else _NO_POWER_W
        dominator[j] = best if best_p <= p else none
        best = j if q < best_p else best
        best_p = _least(best_p, q)
    run_fuel, run_best, run_p = fuel[0], none, _NO_POWER_W
    for j in range(n_lev):
        f, p, d = fuel[j], power[j], dominator[j]
        q = p if (p <= p_max_all) & (p >= p_min_all) else _NO_POWER_W
        fresh = f != run_fuel
        run_fuel = f
        run_best = none if fresh else run_best
        run_p = _NO_POWER_W if fresh else run_p
        dominator[j] = run_best if (d < 0) & (run_p < p) else d
        run_best = j if q < run_p else run_best
        run_p = _least(run_p, q)


@njit(**_FAST)
def _fits(fit, disp, cells, n_lev, q_lo, q_hi):
    """Per segment q and level j, fit[q, :, j] = (c1, c2, case, s, t0, t1): the quadratic displacement
    d0 + c1 u + c2 u^2 (u = t - a, d0 = disp[3 q, j]) through its values at the segment's start, middle and end;
    the landing offset s at the start; whether every point lands in cell t - s (case 0), within one cell of it
    (1) or further (2); and the points [t0, t1) whose interpolation stays within the padding; for segments
    q_lo <= q < q_hi. One branch-free loop over levels per segment, which vectorises."""
    seg, seg_inverse = cells.segments, cells.segment_inverses
    n_soc = cells.ocv_v.size
    for q in range(q_lo, q_hi):
        a, mid, b = seg[q, 0], seg[q, 1], seg[q, 2]
        inv_end, inv_mid, inv_rest = seg_inverse[q, 0], seg_inverse[q, 1], seg_inverse[q, 2]
        length = float(b - a)
        quadratic = mid > a
        for j in range(n_lev):
            d0, dm, de = disp[3 * q, j], disp[3 * q + 1, j], disp[3 * q + 2, j]
            slope_end, slope_mid = (de - d0) * inv_end, (dm - d0) * inv_mid
            c2 = (slope_end - slope_mid) * inv_rest if quadratic else 0.0
            c1 = slope_mid - c2 * (mid - a) if quadratic else slope_end
            # Range of the displacement over the segment: its ends and, if inside, the vertex of the quadratic.
            inside = c1 * (c1 + 2.0 * c2 * length) < 0.0
            d_v = d0 - c1 * c1 / (4.0 * (c2 if c2 != 0.0 else 1.0))
            d_hi = max(max(d0, de), d_v if inside else d0)
            d_lo = min(min(d0, de), d_v if inside else d0)
            shift = a - np.floor(a - d0)
            frac_lo, frac_hi = shift - d_hi, shift - d_lo
            # A margin keeps single-precision fractions inside the cell: at 0 or 1 next to an infeasible cell
            # v + frac dv cancels (the infeasible cost has no precision left for V); the three-cell path copes.
            one = (frac_lo >= FRACTION_MARGIN) & (frac_hi < 1.0 - FRACTION_MARGIN)
            three = (frac_lo >= -1.0) & (frac_hi < 2.0)
            fit[q, 0, j], fit[q, 1, j] = c1, c2
            fit[q, 2, j] = 0.0 if one else (1.0 if three else 2.0)
            # The points [t0, t1) relaxed: all whose landing cell, t - s, lies on the grid or next to it, and in
            # the one-cell case also those landing further out in the padding (where V interpolates to exactly
            # INFEASIBLE, which changes no W), up to its ends.
            fit[q, 3, j] = shift
            fit[q, 4, j] = max(float(a), shift - ((PAD - 1.0) if one else 1.0))
            fit[q, 5, j] = min(float(b + 1), n_soc + shift + ((PAD - 2.0) if one else 0.0))


@njit(cache=True, nogil=True, fastmath=True, error_model="numpy", boundscheck=False, _nrt=False)
def backward_pass(inputs, cells, work):
    """Cost-to-go for every step into ``work.value``: row [k, g, m] holds V at SoC grid point i in cell i + PAD,
    padding infeasible (reshape it to (N + 1, G, M, n_soc + 2 PAD)).

    Parameters
    ----------
    inputs : KernelInputs
        Stage tables, battery, SoC grid (a single point means no battery: the baseline car) and penalties.
    cells : GridBattery
        ``kernel_inputs.grid_battery(inputs.battery, inputs.grid)``.
    work : BackwardWork
        ``backward_work(inputs, cells)``, its terminal cost set.
    """
    stages, grid, penalties = inputs.stages, inputs.grid, inputs.penalties
    fuel, levels, mode_on = stages.fuel_g, stages.levels, stages.mode_on
    n_soc = grid.points
    n_steps, n_gears, n_modes, _ = fuel.shape
    width = n_soc + 2 * PAD
    layer = n_gears * n_modes * width
    # Single precision halves the memory of the table the forward pass reads; V is a few hundred grams, so its
    # resolution stays below 0.1 mg.
    value, w_run, w_start, diff, nowhere, falls, best_off, scratch = work
    scale = penalties.step_s / (inputs.battery.capacity_as * grid.step) if n_soc > 1 else 0.0
    power_limits = (cells.max_power_all_w, cells.min_power_all_w)
    has_off = False
    for m in range(n_modes):
        has_off = has_off or not mode_on[m]
    starts = has_off and n_soc > 1
    pad = np.int64(PAD)
    for k in range(n_steps - 1, -1, -1):
        next_layer = (k + 1) * layer
        if k > 0:
            _prefetch_step(fuel, k - 1)
            _prefetch_step(stages.battery_power_w, k - 1)
        # First every landing without a start, then (the engine on after it was off) those with one: one call of
        # ``relax`` in the code, so that it is compiled into this kernel once.
        for landing_kind in range(2 if starts else 1):
            if landing_kind == 1:
                _best_off(best_off, w_run, penalties.shift_g, mode_on, width, n_soc)
            for g in range(n_gears):
                for m in range(n_modes):
                    row = (g * n_modes + m) * width
                    n_lev = levels[k, g, m]
                    if landing_kind == 0:
                        _fill(w_run, row + PAD, n_soc, INFEASIBLE)
                        if starts and mode_on[m]:
                            _fill(w_start, row + PAD, n_soc, INFEASIBLE)
                        if n_soc == 1:
                            for j in range(n_lev):
                                w_run[row + PAD] = min(w_run[row + PAD],
                                                       float32(fuel[k, g, m, j] + value[next_layer + row + PAD]))
                            continue
                        if n_lev == 0:
                            continue
                        rises = _differences(diff, value, next_layer + row, row, width)
                        falls[g, m] = n_lev > 1 and rises == 0
                        n_runs = _whole_grid(scratch.runs, n_soc)
                    else:
                        if not mode_on[m] or n_lev == 0:
                            continue
                        n_runs = _start_runs(scratch, w_run, row, best_off, g, falls[g, m], n_soc, penalties)
                        if n_runs == 0:
                            continue
                    relax(w_start if landing_kind == 1 else w_run, row + PAD,
                          _Future(value, next_layer + row, diff, row), stages,
                          _Landing(k, g, m, n_lev, penalties.start_power_w if landing_kind == 1 else 0.0), cells,
                          scale, power_limits, scratch, falls[g, m], n_runs)
        here = k * layer
        for prev in range(n_gears * n_modes):
            out = here + prev * width
            _fill(value, out, pad, INFEASIBLE)
            _fill(value, out + PAD + n_soc, pad, INFEASIBLE)
            _combine(value, uintp(out + PAD), w_run, w_start, nowhere, prev // n_modes, prev % n_modes, mode_on,
                     n_soc, width, penalties)


@njit(**_FAST)
def _prefetch_step(table, k):
    """Ask for the cache lines of step k of a stage table (N, G, M, J), float64."""
    flat = table.reshape(-1)
    slab = table.shape[1] * table.shape[2] * table.shape[3]
    for n in range(0, slab, 8):
        _prefetch(flat, uintp(k * slab + n))


@njit(**_FAST)
def _whole_grid(runs, n_soc):
    """One run over every grid point; returns the number of runs (1, typed as a run-time count so that ``relax``
    is compiled once)."""
    runs[0, 0], runs[0, 1] = 0, n_soc
    return min(n_soc, 1)


@njit(**_FAST)
def _fill(a, start, count, x):
    """a[start:start + count] = x, without making a view of ``a``."""
    first = uintp(start)
    for n in range(count):
        a[first + uintp(n)] = x


@njit(**_FAST)
def _differences(diff, value, v0, d0, width):
    """diff[d0 + i] = value[v0 + i + 1] - value[v0 + i] over one padded row (single precision); returns how often
    the row rises between neighbouring grid points (zero: it never rises with SoC)."""
    src, dst = uintp(v0), uintp(d0)
    for n in range(width - 1):
        i = uintp(n)
        diff[dst + i] = value[src + i + uintp(1)] - value[src + i]
    rises = 0
    for n in range(PAD, width - PAD - 1):
        rises += diff[dst + uintp(n)] > float32(0.0)
    return rises


@njit(**_FAST)
def _best_off(best_off, w_run, alpha, mode_on, width, n_soc):
    """best_off[gp, i]: the least W with the engine staying off from previous gear gp, shift penalty included."""
    n_gears, n_modes = best_off.shape[0], mode_on.size
    n = uintp(n_soc)
    for gp in range(n_gears):
        for i in range(n):
            best_off[gp, i] = INFEASIBLE
        for g in range(max(gp - 1, 0), min(gp + 2, n_gears)):
            pen = float32(alpha * abs(g - gp))
            for m in range(n_modes):
                if not mode_on[m]:
                    base = uintp((g * n_modes + m) * width + PAD)
                    for i in range(n):
                        best_off[gp, i] = _least(best_off[gp, i], w_run[base + i] + pen)


@njit(**_FAST)
def _start_runs(scratch, w_run, row, best_off, g, falls, n_soc, penalties):
    """The runs of grid points (into ``scratch.runs``) at which to relax W for landing in gear g with the engine on
    after it was off, the start energy drawn in the step (eq. 17a); returns how many.

    Drawing more energy lands lower, so where the landing row's cost-to-go never rises with SoC (``falls``), W with
    a start is at least W without one. A previous state with the engine off then prefers staying off wherever that
    is cheaper than W without a start plus the start and shift penalties (``best_off``, from ``_best_off``); only
    the grid points where starting could win are relaxed, in runs (all of them where the cost-to-go rises
    somewhere).
    """
    if not falls:
        return _whole_grid(scratch.runs, n_soc)
    return _winning_runs(scratch.runs, w_run, uintp(row + PAD), best_off, g, best_off.shape[0], n_soc,
                         penalties.shift_g, penalties.start_g, scratch.wins)


@njit(**_FAST)
def _winning_runs(runs, w_run, base, best_off, g, n_gears, n_soc, alpha, beta, wins):
    """The runs of grid points where landing in gear g with a start, at no more than W without one, beats staying
    off from some previous gear, to the resolution of ``RUN_BLOCK`` points (so runs closer than that merge).
    Returns how many runs it wrote; ``wins`` (n_soc) is scratch."""
    n = uintp(n_soc)
    for i in range(n):
        wins[i] = 0
    for gp in range(max(g - 1, 0), min(g + 2, n_gears)):
        pen = float32(beta + alpha * abs(g - gp))
        for i in range(n):
            wins[i] |= w_run[base + i] + pen < best_off[gp, i]
    n_runs = 0
    for first in range(0, n_soc, RUN_BLOCK):
        stop = min(first + RUN_BLOCK, n_soc)
        hit = 0
        at = uintp(first)
        for n in range(stop - first):
            hit |= wins[at + uintp(n)]
        if hit:
            if n_runs > 0 and runs[n_runs - 1, 1] == first:
                runs[n_runs - 1, 1] = stop
            else:
                runs[n_runs, 0], runs[n_runs, 1] = first, stop
                n_runs += 1
    return n_runs


@njit(**_FAST)
def _source(w_run, w_start, nowhere, g, m, gp, mp, mode_on, width, penalties):
    """The W row, its grid point 0 and the penalty of the transition (gp, mp) -> (g, m); an infeasible row for a
    gear or engine state that does not exist."""
    n_modes = mode_on.size
    n_gears = w_run.size // (n_modes * width)
    if g < 0 or g >= n_gears or m >= n_modes:
        return nowhere, uintp(PAD), float32(0.0)
    start = mode_on[m] and not mode_on[mp]
    pen = penalties.shift_g * abs(g - gp) + (penalties.start_g if start else 0.0)
    return w_start if start else w_run, uintp((g * n_modes + m) * width + PAD), float32(pen)


@njit(**_FAST)
def _combine(value, out, w_run, w_start, nowhere, gp, mp, mode_on, n_soc, width, penalties):
    """V(i, gp, mp) = min over next gear and engine state of W + shift and start penalties (eq. 15), in one pass
    over the (at most two) engine states of the three reachable gears."""
    off, on = np.int64(0), np.int64(1)  # typed: one compile of _source, not one per literal
    a0, i0, p0 = _source(w_run, w_start, nowhere, gp - 1, off, gp, mp, mode_on, width, penalties)
    a1, i1, p1 = _source(w_run, w_start, nowhere, gp - 1, on, gp, mp, mode_on, width, penalties)
    a2, i2, p2 = _source(w_run, w_start, nowhere, gp, off, gp, mp, mode_on, width, penalties)
    a3, i3, p3 = _source(w_run, w_start, nowhere, gp, on, gp, mp, mode_on, width, penalties)
    a4, i4, p4 = _source(w_run, w_start, nowhere, gp + 1, off, gp, mp, mode_on, width, penalties)
    a5, i5, p5 = _source(w_run, w_start, nowhere, gp + 1, on, gp, mp, mode_on, width, penalties)
    never = float32(INFEASIBLE)
    for n in range(n_soc):
        i = uintp(n)
        c = min(min(a0[i0 + i] + p0, a1[i1 + i] + p1), min(a2[i2 + i] + p2, a3[i3 + i] + p3))
        value[out + i] = min(min(c, min(a4[i4 + i] + p4, a5[i5 + i] + p5)), never)


@njit(cache=True, nogil=True, boundscheck=False, _nrt=False)
def step_candidates(value, inputs, k, soc, g_prev, m_prev, cost, future, landing):
    """Every control of step k from gear ``g_prev``, engine state ``m_prev`` at the continuous SoC ``soc``, against
    the cost-to-go ``value`` (flat, as ``backward_pass`` writes it): for next gear g_prev - 1 + a (a = 0, 1, 2),
    engine state m and level j, ``cost[a, m, j]`` is the stage cost (fuel, alpha per gear step, beta per start)
    plus the cost-to-go interpolated at the landing SoC ``landing[a, m, j]``, ``future[a, m, j]`` that cost-to-go
    alone; the battery model exact (eq. 17-19). Controls that do not exist or break a limit cost ``INFEASIBLE``.

    The pack's state and the penalties are computed here in strict floating point, the levels' costs by
    ``_level_candidates``.
    """
    stages, battery, _, penalties = inputs
    levels, mode_on = stages.levels, stages.mode_on
    n_gears, n_modes = levels.shape[1], levels.shape[2]
    pack = (interp1_once(battery.soc, battery.ocv_v, soc),
            interp1_once(battery.soc, battery.discharge_resistance_ohm, soc),
            interp1_once(battery.soc, battery.charge_resistance_ohm, soc), penalties.step_s / battery.capacity_as)
    for a in range(3):
        g = g_prev - 1 + a
        for m in range(n_modes):
            for j in range(cost.shape[2]):
                cost[a, m, j], future[a, m, j], landing[a, m, j] = INFEASIBLE, INFEASIBLE, soc
            if g < 0 or g >= n_gears:
                continue
            start = mode_on[m] and not mode_on[m_prev]
            pen = penalties.shift_g * abs(g - g_prev) + (penalties.start_g if start else 0.0)
            extra = penalties.start_power_w if start else 0.0
            _level_candidates(value, inputs, k, g, m, a, soc, pen, extra, pack, cost, future, landing)


@njit(**_FAST)
def _level_candidates(value, inputs, k, g, m, a, soc, pen, extra, pack, cost, future, landing):
    """The levels of next gear g and engine state m into row (a, m) of ``cost``, ``future`` and ``landing``; ``pen``
    and ``extra`` are the transition's penalties (g) and start power (W), ``pack`` the open-circuit voltage and
    resistances at ``soc`` and the SoC change per ampere over the step."""
    stages, battery, grid, _ = inputs
    fuel, power, levels = stages.fuel_g, stages.battery_power_w, stages.levels
    n_gears, n_modes = levels.shape[1], levels.shape[2]
    n_soc = grid.points
    u, rd, rc, soc_per_amp = pack
    flat = value
    base = uintp(((k + 1) * n_gears + g) * n_modes + m) * uintp(n_soc + 2 * PAD)
    n_lev = levels[k, g, m]
    if n_soc == 1:
        ahead = flat[base + uintp(PAD)]
        for j in range(n_lev):
            cost[a, m, j], future[a, m, j], landing[a, m, j] = fuel[k, g, m, j] + pen + ahead, ahead, soc
        return
    # First the landing SoC of every level, in grid cells (in ``future``), and whether it is feasible (``cost``
    # zero): a loop without loads from the cost-to-go, so its square roots and divisions vectorise (the forward pass
    # 2.0 -> 1.3 ms on the reference problem). Then the cost-to-go there, read cell by cell.
    for j in range(n_lev):
        p = power[k, g, m, j] + extra
        r = rd if p >= 0.0 else rc
        disc = u * u - 4.0 * p * r
        current = 2.0 * p / (u + np.sqrt(max(disc, 0.0)))
        new_soc = soc - current * soc_per_amp
        x = (new_soc - grid.lowest) / grid.step
        ok = ((disc >= 0.0) & (current <= battery.max_discharge_a) & (current >= -battery.max_charge_a)
              & (x >= -1.0) & (x < n_soc))
        landing[a, m, j] = new_soc
        future[a, m, j] = x if ok else 0.0
        cost[a, m, j] = 0.0 if ok else INFEASIBLE
    for j in range(n_lev):
        ok = cost[a, m, j] == 0.0
        x = future[a, m, j]
        lo = int(np.floor(x))
        i = base + uintp(lo + PAD)
        ahead = flat[i] + (x - lo) * (flat[i + uintp(1)] - flat[i])
        cost[a, m, j] = fuel[k, g, m, j] + pen + ahead if ok else INFEASIBLE
        future[a, m, j] = ahead if ok else INFEASIBLE


@njit(cache=True, nogil=True, boundscheck=False, _nrt=False)
def forward_pass(value, inputs, soc0, gear0, mode0, work):
    """Re-optimise each step at the true, continuous SoC against the cost-to-go (flat, as ``backward_pass``
    writes it), simulating the battery exactly.

    Starting from SoC ``soc0`` in gear index ``gear0`` and engine state ``mode0``, writes gear, engine state and
    torque level per step and SoC per sample (N + 1) into ``work`` (``forward_work(inputs)``) and returns the
    objective (fuel and penalties) and the index of the first step with no feasible control (-1 if none).
    """
    stages, penalties = inputs.stages, inputs.penalties
    fuel, mode_on = stages.fuel_g, stages.mode_on
    n_steps, _, n_modes, n_levels = fuel.shape
    gears, modes, lev, soc, cost, future, landing = work
    for k in range(n_steps + 1):
        soc[k] = soc0
    g_prev, m_prev = gear0, mode0
    objective = 0.0
    for k in range(n_steps):
        step_candidates(value, inputs, k, soc[k], g_prev, m_prev, cost, future, landing)
        best = INFEASIBLE
        best_a, best_m, best_j = -1, -1, -1
        # Same gear first, then down, then up; the engine state kept first: the order ties are broken in.
        for a in (1, 0, 2):
            for mi in range(n_modes):
                m = (m_prev + mi) % n_modes
                for j in range(n_levels):
                    if cost[a, m, j] < best:
                        best, best_a, best_m, best_j = cost[a, m, j], a, m, j
        if best >= FEASIBLE_LIMIT:
            return objective, k
        g = g_prev - 1 + best_a
        gears[k], modes[k], lev[k], soc[k + 1] = g, best_m, best_j, landing[best_a, best_m, best_j]
        start = mode_on[best_m] and not mode_on[m_prev]
        objective += fuel[k, g, best_m, best_j] + (penalties.shift_g * abs(g - g_prev)
                                                   + (penalties.start_g if start else 0.0))
        g_prev, m_prev = g, best_m
    return objective, -1

