"""The hot loops compile to plain vector code: the relaxation's whole stores and contiguous loads, the forward
pass's square roots many levels at once.

The first two were found by profiling the backward pass on an AMD EPYC (Zen 3), where masked stores are
microcoded: ``W = min(W, candidate)`` compiled to a store only where the candidate is smaller (a masked store),
and the three-cell loop's loads under conditions to per-lane gathers (the backward pass 99 ms, then 62 and 54 ms
with each mended, the same cost-to-go bit for bit). The kernels are compiled afresh here, uncached, so that their
machine code can be read.
"""

import re

import numpy as np
import pytest
from numba import njit

from hevcore.dp import kernels

MASKED_STORE = re.compile(r"v(p)?maskmov\w*\s+%[xyz]mm\d+,\s*%[xyz]mm\d+,\s*[-\w]*\(")
"""A masked store in AT&T syntax: two vector registers, then memory."""


def _machine_code(function, *args) -> str:
    options = dict(kernels._FAST, cache=False, no_cpython_wrapper=False)
    fresh = njit(**options)(function.py_func)
    with kernels.one_vector_per_iteration():
        fresh(*args)
    return "\n".join(fresh.inspect_asm().values())


def _arguments(n: int = 64):
    w = np.full(n + 2 * kernels.PAD, kernels.INFEASIBLE, np.float32)
    value = np.linspace(1.0, 2.0, n + 2 * kernels.PAD).astype(np.float32)
    future = kernels._Future(value, 0, np.diff(value, append=value[-1]).astype(np.float32), 0)
    ramp = np.arange(n, dtype=np.float32)
    level = (1.0, 0, 0.25, 1e-3, 1e-6)
    return w, kernels.PAD, future, ramp, level


def test_the_paired_loop_stores_whole_vectors():
    w, w0, future, ramp, level = _arguments()
    asm = _machine_code(kernels._one_cell_pair, w, w0, future, ramp, level, (2.0, 1, 0.5, 2e-3, 0.0), 0, 0, 48)
    assert "ymm" in asm or "zmm" in asm, "no vector code at all"
    assert not MASKED_STORE.search(asm)
    assert np.all(w[w0:w0 + 48] < kernels.INFEASIBLE)


@pytest.mark.parametrize("kernel", ["_one_cell", "_three_cells"])
def test_the_single_loops_store_whole_vectors_and_load_contiguously(kernel):
    w, w0, future, ramp, level = _arguments()
    asm = _machine_code(getattr(kernels, kernel), w, w0, future, ramp, level, 0, 2, 48)
    assert "ymm" in asm or "zmm" in asm, "no vector code at all"
    assert not MASKED_STORE.search(asm)
    # A gather, or one built lane by lane from scalar loads.
    assert "gather" not in asm and "vinsertps" not in asm


def test_least_is_the_exact_minimum_of_one_float_type():
    @njit
    def least(a, b):
        return kernels._least(a, b)

    for a, b in [(1.5, 2.5), (2.5, 1.5), (-0.0, 3.0), (kernels.INFEASIBLE, 7.0)]:
        assert least(a, b) == min(a, b)
        assert least(np.float32(a), np.float32(b)) == np.float32(min(a, b))
    with pytest.raises(Exception, match="_least"):
        least(np.float32(1.0), 2.0)


def test_the_forward_pass_takes_the_square_roots_of_many_levels_at_once():
    from hevcore.cycles import get_cycle
    from hevcore.dp.settings import default_settings
    from hevcore.dp.solver import cost_to_go, set_up
    from hevcore.powertrain import hybrid

    problem = set_up(get_cycle("udds").speed_mps[:80], hybrid(12), default_settings())
    inputs = problem.inputs
    value = cost_to_go(inputs).reshape(-1)
    n_levels = inputs.stages.fuel_g.shape[3]
    cost, future, landing = (np.empty((3, 2, n_levels)) for _ in range(3))
    pack = (340.0, 0.1, 0.1, 1.0 / inputs.battery.capacity_as)
    asm = _machine_code(kernels._level_candidates, value, inputs, 40, 2, 1, 1, 0.6, 0.0, 0.0, pack, cost, future,
                        landing)
    assert re.search(r"vsqrtpd\s+%[yz]mm", asm), "the square roots are taken one level at a time"
    assert np.isfinite(landing[1, 1, :inputs.stages.levels[40, 2, 1]]).all()
