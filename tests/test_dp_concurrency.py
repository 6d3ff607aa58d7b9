"""Solves from several threads at once (the dashboard serves several sessions) run and agree with serial ones.

The check runs in a fresh interpreter: the first, concurrent, solves then also load the compiled kernels at the same
time, and a threading-layer abort would end that process, not the test session.
"""

from __future__ import annotations

import subprocess
import sys
import threading
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
JOBS = [("udds", 5), ("hwfet", 12), ("urban", 40), ("udds", 0)]
"""Four different solves: three hybrids on three trips and the baseline car (0 kW)."""


def solve_jobs(trips, concurrently: bool):
    from hevcore.dp import solve
    from hevcore.powertrain import configure

    barrier = threading.Barrier(len(JOBS))

    def run(job):
        trip, motor_kw = job
        car = configure(motor_kw)
        if concurrently:
            barrier.wait(timeout=60)  # all four enter the solver together
        return solve(trips[trip].speed_mps, car)

    if not concurrently:
        return [run(job) for job in JOBS]
    with ThreadPoolExecutor(max_workers=len(JOBS)) as pool:
        return list(pool.map(run, JOBS))


def assert_identical(results, reference):
    for job, got, expected in zip(JOBS, results, reference, strict=True):
        assert got.objective_g == expected.objective_g, job
        assert got.totals == expected.totals, job
        pd.testing.assert_frame_equal(got.trace, expected.trace, check_exact=True)
        assert got.trace.attrs == expected.trace.attrs, job


def main() -> None:
    sys.path.insert(0, str(ROOT))
    from hevcore.cycles import get_cycle, list_cycles

    urban = next(c for c in list_cycles(source="cmap2007", urban=True) if 900 <= c.duration_s <= 1500)
    trips = {"udds": get_cycle("udds"), "hwfet": get_cycle("hwfet"), "urban": urban}
    cold = solve_jobs(trips, concurrently=True)
    serial = solve_jobs(trips, concurrently=False)
    warm = solve_jobs(trips, concurrently=True)
    assert_identical(cold, serial)
    assert_identical(warm, serial)
    print(f"{len(JOBS)} concurrent solves, twice, identical to serial ones")


def test_four_concurrent_solves_equal_serial_ones():
    done = subprocess.run([sys.executable, __file__], capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    assert "identical to serial" in done.stdout


if __name__ == "__main__":
    main()
