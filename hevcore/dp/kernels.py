"""Compiled dynamic-programming kernels (study Sec. V, eq. 15-16). They see arrays only.

State: SoC on a uniform grid (index i), gear g, engine state m. Control at step k: the next gear (g_prev - 1,
g_prev, g_prev + 1), the next engine state and a motor-torque level j. Stage cost: fuel + alpha |shift| + beta per
start. The SoC moves by the battery model (eq. 17-19) and the cost-to-go is interpolated linearly in SoC.

The backward pass splits each step in two. First, for every landing gear and engine state, the best torque level
per SoC point, W(i, g, m), once without and, landing with the engine on, once with the start energy; then the
cheap minimum over shifts and starts from every previous gear and engine state. Four devices make the first part
fast while keeping it the same problem:

* Cost-to-go rows carry infeasible cells at each end, so interpolation needs no bounds tests, and the hot loops
  index flat arrays with unsigned offsets, which Numba neither wraps nor reference-counts, so LLVM vectorises them.
* For one battery power the SoC displacement, in grid cells, varies slowly and smoothly across the grid. Within
  each stretch where the battery tables are linear it is the quadratic through its exact values at the stretch's
  ends and middle (error below 1e-3 cell), so neighbouring points land in neighbouring cells and the inner loop
  reads the cost-to-go row contiguously.
* Where a cost-to-go row never rises with SoC, a torque level that another level dominates (no more fuel, no
  more battery power) is relaxed only near the top of the window, where its dominator would overshoot it.
* There too, W with a start is at least W without one, so it is computed only at the SoC points where starting
  the engine could beat staying off.

Both passes run single-threaded and release the GIL, so the dashboard may call them from several threads at once.
"""

from __future__ import annotations

import numpy as np
from numba import float32, njit, uintp

from hevcore.components.grid_lookup import interp1

INFEASIBLE = 1e15
"""Cost of an infeasible state; interpolating towards it is never chosen over a feasible control."""
FEASIBLE_LIMIT = 1e12
"""Costs at or above this are infeasible."""
PAD = 2
"""Infeasible cells at each end of a cost-to-go row; grid point i sits at index i + PAD."""
MAX_SEGMENT_SOC = 0.2
"""Longest stretch of SoC over which the displacement is modelled by one quadratic."""

_FAST = dict(cache=True, nogil=True, fastmath=True, error_model="numpy", boundscheck=False)


@njit(cache=True, nogil=True)
def battery_grid(soc_lo, soc_step, n_soc, bat_soc, bat_ocv, bat_r_dis, bat_r_chg, i_dis_max, i_chg_max):
    """Open-circuit voltage, resistances and terminal-power limits at each SoC grid point."""
    uoc = np.empty(n_soc)
    r_dis = np.empty(n_soc)
    r_chg = np.empty(n_soc)
    p_max = np.empty(n_soc)
    p_min = np.empty(n_soc)
    for i in range(n_soc):
        soc = soc_lo + i * soc_step
        uoc[i] = interp1(bat_soc, bat_ocv, soc)
        r_dis[i] = interp1(bat_soc, bat_r_dis, soc)
        r_chg[i] = interp1(bat_soc, bat_r_chg, soc)
        # Beyond the peak of U I the pack cannot deliver at all, whatever the current limit.
        i_top = min(i_dis_max, uoc[i] / (2.0 * r_dis[i]))
        p_max[i] = i_top * (uoc[i] - i_top * r_dis[i])
        p_min[i] = -i_chg_max * (uoc[i] + i_chg_max * r_chg[i])
    return uoc, r_dis, r_chg, p_max, p_min


@njit(cache=True, nogil=True)
def soc_segments(soc_lo, soc_step, n_soc, bat_soc):
    """First and last grid index of each stretch where the battery tables are linear in SoC (at most
    ``MAX_SEGMENT_SOC`` long), and a point in its middle."""
    edges = [0]
    for b in bat_soc:
        x = (b - soc_lo) / soc_step
        if 0.0 < x < n_soc - 1:
            edges.append(int(np.floor(x + 1e-9)))
    edges.append(n_soc - 1)
    starts, ends = [0], [0]
    starts.pop()
    ends.pop()
    max_len = max(2, int(MAX_SEGMENT_SOC / soc_step))
    for e in range(len(edges) - 1):
        a, b = edges[e], edges[e + 1]
        if e > 0:
            a += 1
        while a <= b:
            stop = min(b, a + max_len)
            starts.append(a)
            ends.append(stop)
            a = stop + 1
    n = len(starts)
    seg = np.empty((n, 3), np.int64)
    for q in range(n):
        seg[q, 0] = starts[q]
        seg[q, 1] = (starts[q] + ends[q]) // 2
        seg[q, 2] = ends[q]
    return seg


@njit(**_FAST)
def _one_cell(w, w0, v, v0, f, s, c0, c1, c2, a, t0, t1):
    """For grid points t in [t0, t1) landing in cell t - s: w[w0 + t] = min(w[w0 + t], f + V interpolated).

    ``w0`` and ``v0`` are the positions of grid point 0 in the flat arrays ``w`` and ``v``; the displacement at
    t is c0 + u (c1 + u c2) cells with u = t - a.
    """
    if t1 <= t0:
        return
    out = uintp(w0 + t0)
    src = uintp(v0 + t0 - s)
    # Single precision throughout doubles the SIMD width; cell fractions keep about 1e-6 of a cell.
    u0, frac0, b1, b2, f32 = float32(t0 - a), float32(s - c0), float32(c1), float32(c2), float32(f)
    for n in range(t1 - t0):
        i = uintp(n)
        u = u0 + float32(n)
        frac = frac0 - u * (b1 + u * b2)
        lo = v[src + i]
        hi = v[src + i + uintp(1)]
        w[out + i] = min(w[out + i], f32 + lo + frac * (hi - lo))


@njit(**_FAST)
def _three_cells(w, w0, v, v0, f, s, c0, c1, c2, a, t0, t1):
    """As ``_one_cell``, for a stretch whose landing cell moves by one either way within it."""
    if t1 <= t0:
        return
    out = uintp(w0 + t0)
    src = uintp(v0 + t0 - s - 1)
    one, two, three = uintp(1), uintp(2), uintp(3)
    u0, frac0, b1, b2, f32 = float32(t0 - a), float32(s - c0), float32(c1), float32(c2), float32(f)
    unit, naught = float32(1.0), float32(0.0)
    for n in range(t1 - t0):
        i = uintp(n)
        u = u0 + float32(n)
        frac = frac0 - u * (b1 + u * b2)
        below, lo, hi, above = v[src + i], v[src + i + one], v[src + i + two], v[src + i + three]
        c = lo + frac * (hi - lo)
        c = below + (frac + unit) * (lo - below) if frac < naught else c
        c = hi + (frac - unit) * (above - hi) if frac >= unit else c
        w[out + i] = min(w[out + i], f32 + c)


@njit(**_FAST)
def _any_cell(w, w0, v, v0, f, c0, c1, c2, a, t0, t1, n_soc):
    """The general case: find the landing cell of every point."""
    for t in range(t0, t1):
        u = t - a
        x = t - (c0 + u * (c1 + u * c2))
        if x < -1.0 or x >= n_soc:
            continue
        lo = int(np.floor(x))
        i = v0 + lo
        w[w0 + t] = min(w[w0 + t], f + v[i] + (x - lo) * (v[i + 1] - v[i]))


@njit(**_FAST)
def _displacement(p, u, r, scale):
    """SoC change over one step in grid cells (positive = discharge) at terminal power p (eq. 17-19)."""
    disc = u * u - 4.0 * p * r
    return scale * 2.0 * p / (u + np.sqrt(max(disc, 0.0)))


@njit(**_FAST)
def _point_by_point(w, w0, v, v0, f, p, n_soc, uoc, r, scale, p_max, p_min, t_first, t_stop):
    """The exact relaxation of one level at the grid points in [t_first, t_stop) that can take power p (used near
    current limits)."""
    for t in range(t_first, t_stop):
        if p <= p_max[t] and p >= p_min[t]:
            x = t - _displacement(p, uoc[t], r[t], scale)
            if -1.0 <= x < n_soc:
                lo = int(np.floor(x))
                i = v0 + lo
                w[w0 + t] = min(w[w0 + t], f + v[i] + (x - lo) * (v[i + 1] - v[i]))


@njit(**_FAST)
def _displacements(out, power, k, g, m, n_lev, extra_power, seg, uoc, r_dis, r_chg, scale, q_lo, q_hi):
    """out[3 q + c, j]: displacement of level j at the start, middle and end (c = 0, 1, 2) of segments
    q_lo <= q < q_hi, and at the window's top (the last segment's end) in any case.

    One loop over levels per point, so that the square roots and divisions vectorise.
    """
    n_seg = seg.shape[0]
    for row in range(3 * q_lo, 3 * n_seg):
        if row < 3 * q_hi or row == 3 * n_seg - 1:
            t = seg[row // 3, row % 3]
            u, rd, rc = uoc[t], r_dis[t], r_chg[t]
            for j in range(n_lev):
                p = power[k, g, m, j] + extra_power
                r = rd if p >= 0.0 else rc
                out[row, j] = scale * 2.0 * p / (u + np.sqrt(max(u * u - 4.0 * p * r, 0.0)))


@njit(**_FAST)
def relax(w, w0, fuel, power, k, g, m, n_lev, extra_power, v, v0, n_soc, seg, uoc, r_dis, r_chg, scale,
          p_max, p_min, p_max_all, p_min_all, disp, seg_inverse, fit, dominator, v_falls, t_first, t_stop):
    """Relax one landing row at grid points [t_first, t_stop):
    W(t) = min(W(t), min_j fuel[k, g, m, j] + V(SoC_t after drawing power[k, g, m, j] + extra_power)).

    ``w0`` and ``v0`` locate grid point 0 of the row in the flat arrays ``w`` and ``v`` (both padded with ``PAD``
    infeasible cells each side). ``scale`` converts a current into SoC grid cells over one step. Within each
    segment of ``seg`` the displacement is the quadratic through its exact values at the segment's ends and middle.

    Where the cost-to-go row never rises with SoC (``v_falls``), a level j that another level j' dominates (no more
    fuel and no more battery power, so it lands at least as high) cannot win wherever j' lands on the grid; it is
    then relaxed only in the band at the top of the window where j' would overshoot it, and not at all if j'
    discharges (it then never overshoots). This changes no value. ``seg_inverse`` holds
    ``segment_inverses(seg)``; ``disp`` (3 x segments, J), ``fit`` (segments, 6, J) and ``dominator`` (J) are
    scratch.
    """
    n_seg = seg.shape[0]
    # Only the segments that overlap the points asked for.
    q_lo, q_hi = 0, n_seg
    while seg[q_lo, 2] < t_first:
        q_lo += 1
    while seg[q_hi - 1, 0] >= t_stop:
        q_hi -= 1
    _displacements(disp, power, k, g, m, n_lev, extra_power, seg, uoc, r_dis, r_chg, scale, q_lo, q_hi)
    _dominators(dominator, fuel, power, k, g, m, n_lev, extra_power, p_max_all, p_min_all, v_falls)
    _fits(fit, disp, seg, seg_inverse, n_lev, n_soc, q_lo, q_hi)
    for j in range(n_lev):
        p = power[k, g, m, j] + extra_power
        f = fuel[k, g, m, j]
        if (p > p_max_all) | (p < p_min_all):
            # Near the current limits some grid points cannot take p at all; rare, so done exactly.
            _point_by_point(w, w0, v, v0, f, p, n_soc, uoc, r_dis if p >= 0.0 else r_chg, scale, p_max, p_min,
                            t_first, t_stop)
            continue
        first = t_first
        if dominator[j] >= 0:
            if power[k, g, m, dominator[j]] + extra_power >= 0.0:
                continue
            # The dominator overshoots the top where t - d(t) > n_soc - 1; two cells of margin cover the slow
            # change of d across the band and the padded top cell.
            first = max(first, int(np.floor(n_soc - 1 + disp[3 * n_seg - 1, dominator[j]])) - 2)
        for q in range(q_lo, q_hi):
            a, b = seg[q, 0], seg[q, 2]
            if b < first:
                continue
            d0, c1, c2, case = disp[3 * q, j], fit[q, 0, j], fit[q, 1, j], fit[q, 2, j]
            s = int(fit[q, 3, j])
            t0, t1 = max(int(fit[q, 4, j]), first), min(int(fit[q, 5, j]), t_stop)
            if case == 2.0:
                _any_cell(w, w0, v, v0, f, d0, c1, c2, a, max(a, first), min(b + 1, t_stop), n_soc)
            elif t1 > t0:
                # Empty ranges are skipped here rather than in the callee: passing arrays costs.
                if case == 0.0:
                    _one_cell(w, w0, v, v0, f, s, d0, c1, c2, a, t0, t1)
                else:
                    _three_cells(w, w0, v, v0, f, s, d0, c1, c2, a, t0, t1)


@njit(**_FAST)
def _dominators(dominator, fuel, power, k, g, m, n_lev, extra_power, p_max_all, p_min_all, v_falls):
    """dominator[j]: a level with no more fuel and no more power than level j (and less of one), or -1.

    Fuel never rises with the level (more motor torque, less engine torque), so the levels above j burn no more:
    one downward sweep keeps the least power above. Levels of equal fuel (the engine at its fuel floor or closed
    throttle) dominate each other by power, found by an upward sweep. Only levels within the current limits at
    every SoC may dominate, and nothing is dominated unless the cost-to-go row never rises (``v_falls``).
    """
    for j in range(n_lev):
        dominator[j] = -1
    if not v_falls or n_lev < 2:
        return
    best = -1
    for j in range(n_lev - 1, -1, -1):
        p = power[k, g, m, j] + extra_power
        if best >= 0 and power[k, g, m, best] + extra_power <= p:
            dominator[j] = best
        if (p <= p_max_all) & (p >= p_min_all) & (best < 0 or p < power[k, g, m, best] + extra_power):
            best = j
    run_start, run_best = 0, -1
    for j in range(n_lev):
        if fuel[k, g, m, j] != fuel[k, g, m, run_start]:
            run_start, run_best = j, -1
        p = power[k, g, m, j] + extra_power
        if dominator[j] < 0 and run_best >= 0 and power[k, g, m, run_best] + extra_power < p:
            dominator[j] = run_best
        if (p <= p_max_all) & (p >= p_min_all) & (run_best < 0 or p < power[k, g, m, run_best] + extra_power):
            run_best = j


@njit(**_FAST)
def _never_rises(v, start, n):
    """Whether v[start:start + n] is non-increasing (one branch-free pass, which vectorises)."""
    rises = 0
    for i in range(start, start + n - 1):
        rises += v[i + 1] > v[i]
    return rises == 0


@njit(**_FAST)
def segment_inverses(seg):
    """Per segment: 1 / (end - start), 1 / (middle - start), 1 / (end - middle) (zero where undefined)."""
    out = np.zeros((seg.shape[0], 3))
    for q in range(seg.shape[0]):
        a, mid, b = seg[q, 0], seg[q, 1], seg[q, 2]
        if b > a:
            out[q, 0] = 1.0 / (b - a)
        if mid > a:
            out[q, 1] = 1.0 / (mid - a)
            out[q, 2] = 1.0 / (b - mid)
    return out


@njit(**_FAST)
def _fits(fit, disp, seg, seg_inverse, n_lev, n_soc, q_lo, q_hi):
    """Per segment q and level j, fit[q, :, j] = (c1, c2, case, s, t0, t1): the quadratic displacement
    d0 + c1 u + c2 u^2 (u = t - a, d0 = disp[3 q, j]) through its values at the segment's start, middle and end;
    the landing offset s at the start; whether every point lands in cell t - s (case 0), within one cell of it
    (1) or further (2); and the points [t0, t1) whose interpolation stays within the padding; for segments
    q_lo <= q < q_hi. One branch-free loop over levels per segment, which vectorises."""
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
            one = (frac_lo >= 0.0) & (frac_hi < 1.0)
            three = (frac_lo >= -1.0) & (frac_hi < 2.0)
            fit[q, 0, j], fit[q, 1, j] = c1, c2
            fit[q, 2, j] = 0.0 if one else (1.0 if three else 2.0)
            # Interpolating in cell t - s may read the padding: t - s runs over [-1, n_soc - 1].
            fit[q, 3, j] = shift
            fit[q, 4, j] = max(float(a), shift - 1.0)
            fit[q, 5, j] = min(float(b + 1), n_soc + shift)


@njit(cache=True, nogil=True, fastmath=True, error_model="numpy")
def backward_pass(fuel, power, levels, mode_on, soc_lo, soc_step, n_soc, soc_target_index,
                  bat_soc, bat_ocv, bat_r_dis, bat_r_chg, i_dis_max, i_chg_max, capacity_as, dt,
                  alpha, beta, start_power):
    """Cost-to-go for every step; row [k, g, m] holds V at SoC grid point i in cell i + PAD, padding infeasible.

    Parameters
    ----------
    fuel, power : float64 (N, G, M, J)
        Stage fuel, g, and battery power before start energy, W (stage tables).
    levels : int64 (N, G, M)
        Distinct levels per step, gear and engine state; 0 = infeasible.
    mode_on : bool (M,)
    soc_lo, soc_step, n_soc : SoC grid; a single point means no battery (the baseline car).
    soc_target_index : int
        Terminal constraint: SoC_N at or above grid point ``soc_target_index`` (charge sustaining).
    bat_soc, bat_ocv, bat_r_dis, bat_r_chg : battery tables over SoC (pack OCV, V; resistances, ohm).
    i_dis_max, i_chg_max : current limits, A (both positive).
    capacity_as : capacity, A s.
    dt : step, s.
    alpha, beta : shift and start penalties, g.
    start_power : battery power of a start over one step, W.

    Returns
    -------
    value : float32 (N + 1, G, M, n_soc + 2 PAD)
    """
    n_steps, n_gears, n_modes, n_levels_max = fuel.shape
    width = n_soc + 2 * PAD
    layer = n_gears * n_modes * width
    # Single precision halves the memory of the table the forward pass reads; V is a few hundred grams, so its
    # resolution stays below 0.1 mg.
    value = np.empty((n_steps + 1) * layer, np.float32)
    terminal = n_steps * layer
    value[terminal:] = INFEASIBLE
    for row in range(n_gears * n_modes):
        for i in range(soc_target_index, n_soc):
            value[terminal + row * width + PAD + i] = 0.0
    uoc, r_dis, r_chg, p_max, p_min = battery_grid(soc_lo, soc_step, n_soc, bat_soc, bat_ocv, bat_r_dis,
                                                   bat_r_chg, i_dis_max, i_chg_max)
    seg = soc_segments(soc_lo, soc_step, n_soc, bat_soc)
    scale = dt / (capacity_as * soc_step) if n_soc > 1 else 0.0
    p_max_all, p_min_all = p_max.min(), p_min.max()
    has_off = False
    for m in range(n_modes):
        has_off = has_off or not mode_on[m]
    w_run = np.full(layer, INFEASIBLE, np.float32)
    w_start = np.full(layer, INFEASIBLE, np.float32)
    disp = np.empty((3 * seg.shape[0], n_levels_max))
    seg_inverse = segment_inverses(seg)
    fit = np.empty((seg.shape[0], 6, n_levels_max))
    dominator = np.empty(n_levels_max, np.int64)
    falls = np.zeros((n_gears, n_modes), np.bool_)
    best_off = np.empty((n_gears, n_soc), np.float32)
    for k in range(n_steps - 1, -1, -1):
        next_layer = (k + 1) * layer
        for g in range(n_gears):
            for m in range(n_modes):
                row = (g * n_modes + m) * width + PAD
                w_run[row:row + n_soc] = INFEASIBLE
                w_start[row:row + n_soc] = INFEASIBLE
                n_lev = levels[k, g, m]
                if n_soc == 1:
                    for j in range(n_lev):
                        w_run[row] = min(w_run[row], fuel[k, g, m, j] + value[next_layer + row])
                    continue
                falls[g, m] = n_lev > 1 and _never_rises(value, next_layer + row, n_soc)
                relax(w_run, row, fuel, power, k, g, m, n_lev, 0.0, value, next_layer + row, n_soc, seg, uoc,
                      r_dis, r_chg, scale, p_max, p_min, p_max_all, p_min_all, disp, seg_inverse, fit, dominator,
                      falls[g, m], 0, n_soc)
        if has_off:
            _start_landings(w_run, w_start, value, next_layer, fuel, power, levels, k, mode_on, falls, n_soc, width,
                            alpha, beta, start_power, seg, uoc, r_dis, r_chg, scale, p_max, p_min, p_max_all,
                            p_min_all, disp, seg_inverse, fit, dominator, best_off)
        here = k * layer
        for prev in range(n_gears * n_modes):
            out = here + prev * width
            value[out:out + PAD] = INFEASIBLE
            value[out + PAD + n_soc:out + width] = INFEASIBLE
            _combine(value, uintp(out + PAD), w_run, w_start, prev // n_modes, prev % n_modes, n_gears, n_modes,
                     mode_on, n_soc, width, alpha, beta)
    return value.reshape((n_steps + 1, n_gears, n_modes, width))


@njit(**_FAST)
def _start_landings(w_run, w_start, value, next_layer, fuel, power, levels, k, mode_on, falls, n_soc, width, alpha,
                    beta, start_power, seg, uoc, r_dis, r_chg, scale, p_max, p_min, p_max_all, p_min_all, disp,
                    seg_inverse, fit, dominator, best_off):
    """W for landing with the engine on after it was off, the start energy drawn in the step (eq. 17a).

    Drawing more energy lands lower, so where the landing row's cost-to-go never rises with SoC, W with a start is
    at least W without one. A previous state with the engine off then prefers staying off wherever that is
    cheaper than W without a start plus the start and shift penalties; only the grid points where starting could
    win are relaxed (all of them where the cost-to-go rises somewhere). ``best_off`` (G, n_soc) is scratch.
    """
    n_gears, n_modes = falls.shape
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
                        best_off[gp, i] = min(best_off[gp, i], w_run[base + i] + pen)
    for g in range(n_gears):
        for m in range(n_modes):
            n_lev = levels[k, g, m]
            if not mode_on[m] or n_lev == 0:
                continue
            row = (g * n_modes + m) * width + PAD
            first, stop = 0, n_soc
            if falls[g, m]:
                first, stop = n_soc, 0
                base = uintp(row)
                for gp in range(max(g - 1, 0), min(g + 2, n_gears)):
                    pen = float32(beta + alpha * abs(g - gp))
                    for i in range(n_soc):
                        wins = w_run[base + uintp(i)] + pen < best_off[gp, i]
                        first = min(first, i if wins else n_soc)
                        stop = max(stop, i + 1 if wins else 0)
            if stop > first:
                relax(w_start, row, fuel, power, k, g, m, n_lev, start_power, value, next_layer + row, n_soc, seg,
                      uoc, r_dis, r_chg, scale, p_max, p_min, p_max_all, p_min_all, disp, seg_inverse, fit, dominator,
                      falls[g, m], first, stop)


@njit(**_FAST)
def _combine(value, out, w_run, w_start, gp, mp, n_gears, n_modes, mode_on, n_soc, width, alpha, beta):
    """V(i, gp, mp) = min over next gear and engine state of W + shift and start penalties (eq. 15)."""
    n = uintp(n_soc)
    for i in range(n_soc):
        value[out + uintp(i)] = INFEASIBLE
    for g in range(max(gp - 1, 0), min(gp + 2, n_gears)):
        pen_g = alpha * abs(g - gp)
        for m in range(n_modes):
            start = mode_on[m] and not mode_on[mp]
            src = w_start if start else w_run
            pen = float32(pen_g + beta if start else pen_g)
            base = uintp((g * n_modes + m) * width + PAD)
            for i in range(n):
                value[out + i] = min(value[out + i], src[base + i] + pen)


@njit(**_FAST)
def _candidates(cost, landing, fuel, power, k, g, m, n_lev, extra, pen, value, soc, u, rd, rc, soc_lo, soc_step,
                n_soc, i_dis_max, i_chg_max, soc_per_amp):
    """Total cost (stage + interpolated cost-to-go) and landing SoC of every level of one gear and engine state at
    a continuous SoC, the battery model exact (eq. 17-19); infeasible levels cost ``INFEASIBLE``. One loop without
    branches, which vectorises."""
    base = uintp(((k + 1) * value.shape[1] + g) * value.shape[2] + m) * uintp(value.shape[3])
    flat = value.reshape(-1)
    for j in range(n_lev):
        new_soc = soc
        ok = True
        if n_soc > 1:
            p = power[k, g, m, j] + extra
            r = rd if p >= 0.0 else rc
            disc = u * u - 4.0 * p * r
            current = 2.0 * p / (u + np.sqrt(max(disc, 0.0)))
            new_soc = soc - current * soc_per_amp
            x = (new_soc - soc_lo) / soc_step
            ok = (disc >= 0.0) & (current <= i_dis_max) & (current >= -i_chg_max) & (x >= -1.0) & (x < n_soc)
            x = x if ok else 0.0
            lo = int(np.floor(x))
            i = base + uintp(lo + PAD)
            future = flat[i] + (x - lo) * (flat[i + uintp(1)] - flat[i])
        else:
            future = flat[base + uintp(PAD)]
        cost[j] = fuel[k, g, m, j] + pen + future if ok else INFEASIBLE
        landing[j] = new_soc


@njit(cache=True, nogil=True)
def forward_pass(value, fuel, power, levels, mode_on, soc_lo, soc_step, soc0, gear0, mode0,
                 bat_soc, bat_ocv, bat_r_dis, bat_r_chg, i_dis_max, i_chg_max, capacity_as, dt,
                 alpha, beta, start_power):
    """Re-optimise each step at the true, continuous SoC against the cost-to-go, simulating the battery exactly.

    Returns gear, engine state and torque level per step, SoC per sample (N + 1), the objective (fuel and
    penalties) and the index of the first step with no feasible control (-1 if none).
    """
    n_steps, n_gears, n_modes, _ = fuel.shape
    n_soc = value.shape[3] - 2 * PAD
    gears = np.zeros(n_steps, np.int64)
    modes = np.zeros(n_steps, np.int64)
    lev = np.zeros(n_steps, np.int64)
    soc = np.full(n_steps + 1, soc0)
    g_prev, m_prev = gear0, mode0
    candidates = np.empty(3, np.int64)
    cost = np.empty(fuel.shape[3])
    landing = np.empty(fuel.shape[3])
    objective = 0.0
    for k in range(n_steps):
        best = INFEASIBLE
        best_g, best_m, best_j, best_soc, best_stage = -1, -1, -1, soc[k], 0.0
        candidates[0], candidates[1], candidates[2] = g_prev, g_prev - 1, g_prev + 1
        u = interp1(bat_soc, bat_ocv, soc[k])
        rd = interp1(bat_soc, bat_r_dis, soc[k])
        rc = interp1(bat_soc, bat_r_chg, soc[k])
        for gi in range(3):
            g = candidates[gi]
            if g < 0 or g >= n_gears:
                continue
            for mi in range(n_modes):
                m = (m_prev + mi) % n_modes
                start = mode_on[m] and not mode_on[m_prev]
                pen = alpha * abs(g - g_prev) + (beta if start else 0.0)
                extra = start_power if start else 0.0
                n_lev = levels[k, g, m]
                if n_lev == 0:
                    continue
                _candidates(cost, landing, fuel, power, k, g, m, n_lev, extra, pen, value, soc[k], u, rd, rc,
                            soc_lo, soc_step, n_soc, i_dis_max, i_chg_max, dt / capacity_as)
                for j in range(n_lev):
                    if cost[j] < best:
                        best, best_g, best_m, best_j = cost[j], g, m, j
                        best_soc, best_stage = landing[j], fuel[k, g, m, j] + pen
        if best >= FEASIBLE_LIMIT:
            return gears, modes, lev, soc, objective, k
        gears[k], modes[k], lev[k], soc[k + 1] = best_g, best_m, best_j, best_soc
        objective += best_stage
        g_prev, m_prev = best_g, best_m
    return gears, modes, lev, soc, objective, -1
