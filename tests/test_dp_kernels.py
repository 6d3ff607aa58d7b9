"""The backward pass's helpers against their definitions, on random inputs: the hand-written vector blocks of the
one-cell relaxation round exactly where their definition rounds, to the bit, in whole and in short passes, two
levels at once, and two or four that land in the same cells, as one at a time; the dominators and the runs where a
start can win are those the docstrings define.
"""

from __future__ import annotations

from fractions import Fraction

import llvmlite.binding as llvm
import numpy as np
import pytest
from numba import njit

from hevcore.dp import kernels

PAD = kernels.PAD


@njit
def _pair(w, future, ramp, level, other, a, t0, t1):
    kernels._one_cell_pair(w, PAD, future, ramp, level, other, a, t0, t1)


@njit
def _single(w, future, ramp, level, a, t0, t1):
    kernels._one_cell(w, PAD, future, ramp, level, a, t0, t1)


@njit
def _shared_two(w, future, ramp, levels, a, t0, t1):
    terms = kernels._terms(future, levels[0], t0)[1] + kernels._terms(future, levels[1], t0)[1]
    kernels._one_cell_shared(w, PAD, future, ramp, levels[0], terms, a, t0, t1)


@njit
def _shared_four(w, future, ramp, levels, a, t0, t1):
    terms = (kernels._terms(future, levels[0], t0)[1] + kernels._terms(future, levels[1], t0)[1]
             + kernels._terms(future, levels[2], t0)[1] + kernels._terms(future, levels[3], t0)[1])
    kernels._one_cell_shared(w, PAD, future, ramp, levels[0], terms, a, t0, t1)


def _readable(values):
    """``values`` in float32, with the readable memory past their end that the kernels' arrays have."""
    out = kernels._readable_past_end(len(values), None)
    out[:] = values
    return out


def _row(rng, n):
    value = np.cumsum(rng.uniform(-2.0, 0.5, n + 2 * PAD)) + 400.0
    return _readable(value), _readable(np.append(np.diff(value.astype(np.float32)), 0.0))


FUSED = "+fma" in llvm.get_host_cpu_features().flatten()
"""Whether this processor has fused multiply-adds, which the kernels then use (``fmuladd``)."""


def _float32(q: Fraction) -> Fraction:
    """q rounded to the nearest single-precision number, ties to even (normal numbers only)."""
    if q == 0:
        return q
    sign, q = (-1 if q < 0 else 1), abs(q)
    exponent = q.numerator.bit_length() - q.denominator.bit_length()
    exponent -= 1 if Fraction(2) ** exponent > q else 0
    scaled = q / Fraction(2) ** (exponent - 23)
    mantissa = round(scaled)  # Python rounds halves to even
    return sign * mantissa * Fraction(2) ** (exponent - 23)


def _multiply_add(a: Fraction, b: Fraction, c: Fraction) -> Fraction:
    return _float32(a * b + c) if FUSED else _float32(_float32(a * b) + c)


def _relaxed_by_definition(w, value, diff, ramp, level, a, t0, t1):
    """W after one level at [t0, t1) in exact rational arithmetic, rounded where single precision rounds: the
    fraction frac0 - u (b1 + u b2) and the candidate f + v + frac dv as multiply-adds, f + v as one addition."""
    f, s, c0, c1, c2 = level
    frac0, b1, b2, f32 = (Fraction(float(np.float32(x))) for x in (s - c0, c1, c2, f))
    out = w.copy()
    for t in range(t0, t1):
        u = Fraction(float(ramp[t - a]))
        frac = _multiply_add(-u, _multiply_add(u, b2, b1), frac0)
        here, rise = Fraction(float(value[PAD + t - s])), Fraction(float(diff[PAD + t - s]))
        candidate = _multiply_add(frac, rise, _float32(f32 + here))
        out[PAD + t] = min(out[PAD + t], np.float32(float(candidate)))
    return out


N_POINTS = 260
"""Grid points of the random rows the blocks are tested on."""


def _relaxation(seed):
    """A random generator, a random cost-to-go row (``_Future``) and the grid ramp."""
    rng = np.random.default_rng(seed)
    value, diff = _row(rng, N_POINTS)
    return rng, kernels._Future(value, 0, diff, 0), _readable(np.arange(N_POINTS))


def _stretch(rng, future, count):
    """A random stretch of ``count`` points from t0, its segment's start a, and a random W over the grid near the
    cost-to-go (both the grid points and the padded row)."""
    t0 = int(rng.integers(0, N_POINTS - count + 1))
    a = int(rng.integers(0, t0 + 1))
    start = (future.value[PAD:PAD + N_POINTS] + rng.uniform(-5.0, 5.0, N_POINTS)).astype(np.float32)
    return t0, a, start, np.concatenate([np.full(PAD, kernels.INFEASIBLE), start, np.full(PAD, kernels.INFEASIBLE)])


@pytest.mark.parametrize("count", [1, 15, 16, 17, 31, 32, 33, 157, 200])
def test_the_blocks_relax_by_their_definition_to_the_bit_and_pairs_as_two_singles(count):
    rng, future, ramp = _relaxation(count)
    value, diff, n = future.value, future.diff, N_POINTS
    lowered_points = 0
    for _ in range(20):
        t0, a, start, initial = _stretch(rng, future, count)
        level = (float(rng.uniform(0, 2)), int(rng.integers(-3, 4)), float(rng.uniform(0.2, 0.8)), 1e-4, 1e-7)
        other = (float(rng.uniform(0, 2)), int(rng.integers(-3, 4)), float(rng.uniform(0.2, 0.8)), -1e-4, 0.0)
        w_pair, w_each = _readable(initial), _readable(initial)
        _pair(w_pair, future, ramp, level, other, a, t0, t0 + count)
        _single(w_each, future, ramp, level, a, t0, t0 + count)
        _single(w_each, future, ramp, other, a, t0, t0 + count)
        np.testing.assert_array_equal(w_pair, w_each)
        by_definition = initial.astype(np.float32)
        for one in (level, other):
            by_definition = _relaxed_by_definition(by_definition, value, diff, ramp, one, a, t0, t0 + count)
        np.testing.assert_array_equal(w_pair, by_definition)
        lowered = np.flatnonzero(w_pair[PAD:PAD + n] != start)
        assert lowered.size == 0 or (lowered.min() >= t0 and lowered.max() < t0 + count)
        lowered_points += lowered.size
    assert lowered_points > 0


@pytest.mark.parametrize("count", [1, 15, 16, 17, 33, 200])
def test_levels_landing_in_the_same_cells_relax_together_as_one_at_a_time(count):
    """Two and four levels of one landing offset, the cost-to-go row read once for all, change W exactly as each
    level on its own does, and as the definition does."""
    rng, future, ramp = _relaxation(100 + count)
    value, diff, n = future.value, future.diff, N_POINTS
    lowered_points = 0
    for _ in range(10):
        t0, a, start, initial = _stretch(rng, future, count)
        s = int(rng.integers(-3, 4))
        levels = tuple((float(rng.uniform(0, 2)), s, float(rng.uniform(0.2, 0.8)), float(rng.uniform(-1e-4, 1e-4)),
                        float(rng.uniform(-1e-7, 1e-7))) for _ in range(4))
        w_two, w_four, w_each = _readable(initial), _readable(initial), _readable(initial)
        _shared_two(w_two, future, ramp, levels[:2], a, t0, t0 + count)
        _shared_four(w_four, future, ramp, levels, a, t0, t0 + count)
        by_definition = initial.astype(np.float32)
        for x, level in enumerate(levels):
            _single(w_each, future, ramp, level, a, t0, t0 + count)
            by_definition = _relaxed_by_definition(by_definition, value, diff, ramp, level, a, t0, t0 + count)
            if x == 1:
                np.testing.assert_array_equal(w_two, w_each)
        np.testing.assert_array_equal(w_four, w_each)
        np.testing.assert_array_equal(w_four, by_definition)
        lowered_points += np.count_nonzero(w_four[PAD:PAD + n] != start)
    assert lowered_points > 0


@njit
def _dominators(fuel, power, limits, falls):
    dominator = np.empty(fuel.size, np.int64)
    kernels._dominators(dominator, fuel, power, fuel.size, limits, falls)
    return dominator


def _dominators_by_definition(fuel, power, limits):
    """The docstring's two sweeps, plainly: the least power above (first met from the top, within the limits) if
    it is no more than the level's own; failing that, the least power earlier in the level's run of equal fuel, if
    less than its own."""
    p_max, p_min = limits
    usable = (power <= p_max) & (power >= p_min)
    dominator = np.full(fuel.size, -1)
    for j in range(fuel.size):
        above = [i for i in range(fuel.size - 1, j, -1) if usable[i]]
        if above:
            best = min(above, key=lambda i: (power[i], -i))
            if power[best] <= power[j]:
                dominator[j] = best
        if dominator[j] < 0:
            run = [i for i in range(j) if usable[i] and fuel[i] == fuel[j] and all(fuel[j:i:-1] == fuel[j])]
            if run:
                best = min(run, key=lambda i: (power[i], i))
                if power[best] < power[j]:
                    dominator[j] = best
    return dominator


@pytest.mark.parametrize("seed", range(40))
def test_dominators_are_the_documented_ones_and_really_dominate(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 42))
    # Fuel never rises with the level, with runs of equal fuel (the engine's floor, a closed throttle); powers
    # mostly rise, with ties and reversals.
    fuel = np.sort(np.round(rng.uniform(0.0, 1.0, n), 1))[::-1].copy()
    power = np.round(np.sort(rng.uniform(-8e3, 8e3, n)) + rng.normal(0.0, 3e3, n), -3)
    limits = (float(np.quantile(power, 0.9)), float(np.quantile(power, 0.05)))
    dominator = _dominators(fuel, power, limits, True)
    np.testing.assert_array_equal(dominator, _dominators_by_definition(fuel, power, limits))
    for j, d in enumerate(dominator):
        if d >= 0:
            assert fuel[d] <= fuel[j] and power[d] <= power[j]
            assert limits[1] <= power[d] <= limits[0]
    assert (_dominators(fuel, power, limits, False) == -1).all()


@njit
def _runs(w_run, best_off, g, alpha, beta):
    n_soc = best_off.shape[1]
    runs = np.zeros((n_soc, 2), np.int64)
    count = kernels._winning_runs(runs, w_run, PAD, best_off, g, best_off.shape[0], n_soc, alpha, beta,
                                  np.zeros(n_soc, np.uint8))
    return runs[:count]


@pytest.mark.parametrize("seed", range(20))
def test_winning_runs_cover_exactly_the_blocks_where_a_start_can_win(seed):
    rng = np.random.default_rng(seed)
    n_gears, n_soc, g = 6, int(rng.integers(20, 120)), int(rng.integers(0, 6))
    alpha, beta = 0.5, 2.0
    w_row = rng.uniform(0.0, 10.0, n_soc).astype(np.float32)
    w_run = np.concatenate([np.full(PAD, kernels.INFEASIBLE), w_row, np.full(PAD, kernels.INFEASIBLE)]).astype(
        np.float32)
    best_off = rng.uniform(0.0, 14.0, (n_gears, n_soc)).astype(np.float32)
    wins = np.zeros(n_soc, bool)
    for gp in range(max(g - 1, 0), min(g + 2, n_gears)):
        wins |= w_row + np.float32(beta + alpha * abs(g - gp)) < best_off[gp]
    block = kernels.RUN_BLOCK
    expected = np.zeros(n_soc, bool)
    for first in range(0, n_soc, block):
        expected[first:first + block] = wins[first:first + block].any()
    covered = np.zeros(n_soc, bool)
    runs = _runs(w_run, best_off, g, alpha, beta)
    for first, stop in runs:
        assert not covered[first:stop].any()
        covered[first:stop] = True
    np.testing.assert_array_equal(covered, expected)
    # Runs are ascending and never touch: touching ones are merged.
    assert all(runs[i, 1] < runs[i + 1, 0] for i in range(len(runs) - 1))
