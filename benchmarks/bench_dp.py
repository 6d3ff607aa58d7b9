"""Time the dynamic programme on the fixed reference problem and check its targets; ``python -m hevcore bench``.

Reference problem: EPA UDDS (1369 steps), 12 kW hybrid, 401 SoC points over 0.4-0.8, 41 motor-torque levels,
six gears x engine on/off, shifts of -1/0/+1. One solve = stage tables + backward pass + forward pass (with the
trace). The process is pinned to one core; medians of repeated solves are reported. Compile and cached-load times
are measured in fresh interpreters, with an empty and with the project's Numba cache. The batch of the reference
trip's seven powertrains (the baseline car and the study's six motors) is timed on this one core and on every core
the process may use. With ``--numpy`` the plain NumPy implementation of the same DP (tests/oracles/numpy_dp.py) is
timed in the same run, and its optimal cost is the oracle for the compiled one.

Usage: ``python benchmarks/bench_dp.py [--repeats N] [--numpy] [--json] [--check]``; with ``--check`` it exits 1 if a
target is missed.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from benchmarks.machine import machine
from hevcore.analysis.trip_sweep import STUDY_MOTORS_KW
from hevcore.cycles import get_cycle
from hevcore.dp.settings import default_settings
from hevcore.dp.solver import set_up, solve, solve_batch
from hevcore.powertrain import configure, hybrid

REFERENCE = {"cycle": "udds", "motor_kw": 12.0, "soc_points": 401, "torque_levels": 41}
TARGETS = {
    "solve_s_median": ("<=", 0.045, "solve median, s"),
    "speedup_vs_numpy": (">=", 800.0, "speed-up vs NumPy"),
    "objective_rel_diff": ("<=", 1e-3, "optimal-cost difference vs NumPy (relative)"),
    "peak_memory_mb": ("<=", 60.0, "peak memory above baseline, MB"),
    "compile_s": ("<=", 10.0, "first solve in a fresh interpreter, empty Numba cache, s"),
    "batch_over_one_solve": ("<=", 4.0, "seven powertrains over one solve (all cores)"),
}

_FIRST_SOLVE = """
import time
start = time.perf_counter()
from hevcore.cycles import get_cycle
from hevcore.dp import solve
from hevcore.powertrain import hybrid
solve(get_cycle("udds").speed_mps[:60], hybrid(12))
print(time.perf_counter() - start)
"""


def reference_problem():
    """The speed trace, powertrain and settings of the reference problem."""
    settings = dataclasses.replace(default_settings(), soc_points=REFERENCE["soc_points"],
                                   torque_levels=REFERENCE["torque_levels"])
    return get_cycle(REFERENCE["cycle"]).speed_mps, hybrid(REFERENCE["motor_kw"]), settings


def state_control_evaluations(levels: np.ndarray, n_soc: int) -> int:
    """State-control pairs one backward pass covers: every SoC point, previous gear and engine state, times every
    reachable next gear, engine state and feasible torque level."""
    per_landing = levels.sum(axis=2)
    n_gears = per_landing.shape[1]
    reachable = sum(per_landing[:, max(g - 1, 0):g + 2].sum(axis=1) for g in range(n_gears))
    return int(reachable.sum()) * levels.shape[2] * n_soc


def _fresh_interpreter_seconds(cache_dir: str | None) -> float:
    env = dict(os.environ)
    if cache_dir is not None:
        env["NUMBA_CACHE_DIR"] = cache_dir
    done = subprocess.run([sys.executable, "-c", _FIRST_SOLVE], capture_output=True, text=True, env=env, cwd=ROOT,
                          check=True)
    return float(done.stdout.strip().splitlines()[-1])


def peak_memory_above_baseline_mb() -> float:
    """Peak resident memory of one reference solve above the interpreter's resident memory just before it, MB.

    Linux only: the high-water mark is reset through /proc/self/clear_refs and read from /proc/self/status.
    """
    speed, car, settings = reference_problem()
    solve(speed[:60], car, settings)
    with open("/proc/self/clear_refs", "w") as refs:
        refs.write("5")
    before = _status_kb("VmRSS")
    solve(speed, car, settings)
    return (_status_kb("VmHWM") - before) / 1024.0


def _status_kb(field: str) -> int:
    with open("/proc/self/status") as status:
        for line in status:
            if line.startswith(field + ":"):
                return int(line.split()[1])
    raise RuntimeError(f"/proc/self/status has no {field}")


def _memory_in_fresh_interpreter() -> float:
    code = "import bench_dp; print(bench_dp.peak_memory_above_baseline_mb())"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT / "benchmarks",
                          check=True)
    return float(done.stdout.strip().splitlines()[-1])


def _batch_seconds(speed, settings, threads: int, repeats: int) -> float:
    cars = [configure(kw or None) for kw in (0.0, *STUDY_MOTORS_KW)]
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        solve_batch(speed, cars, settings, threads=threads)
        times.append(time.perf_counter() - start)
    return float(np.median(times))


def run_benchmark(repeats: int = 7, with_numpy: bool = False) -> dict[str, object]:
    """Measure the reference problem; returns the JSON record of ``python -m hevcore bench``."""
    cores = sorted(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else [0]
    host = machine()  # before the process is pinned to one core
    with tempfile.TemporaryDirectory() as empty_cache:
        compile_s = _fresh_interpreter_seconds(empty_cache)
    cached_load_s = _fresh_interpreter_seconds(None)
    speed, car, settings = reference_problem()
    solve(speed, car, settings)
    if len(cores) > 1:
        batch_all_s = _batch_seconds(speed, settings, len(cores), max(3, repeats // 2))
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {cores[0]})
    runs = [solve(speed, car, settings) for _ in range(repeats)]
    tables = float(np.median([r.tables_s for r in runs]))
    backward = float(np.median([r.backward_s for r in runs]))
    forward = float(np.median([r.forward_s for r in runs]))
    total = float(np.median([r.solve_s for r in runs]))
    batch_one_s = _batch_seconds(speed, settings, 1, max(3, repeats // 2))
    if len(cores) == 1:
        batch_all_s = batch_one_s
    levels = set_up(speed, car, settings).tables.levels
    result: dict[str, object] = {
        "problem": REFERENCE, "machine": host, "repeats": repeats, "solve_s_median": total, "tables_s": tables,
        "backward_s": backward, "forward_s": forward,
        "evals_per_s": state_control_evaluations(levels, settings.soc_points) / backward,
        "compile_s": compile_s, "cached_load_s": cached_load_s, "fuel_g": runs[0].totals.fuel_g,
        "objective_g": runs[0].objective_g, "peak_memory_mb": _memory_in_fresh_interpreter(),
        "batch_7_one_core_s": batch_one_s, "batch_7_all_cores_s": batch_all_s, "cores": len(cores),
        "batch_over_one_solve": batch_all_s / total,
        "batch_solves_per_s_per_core": 7.0 / batch_one_s, "single_solves_per_s": 1.0 / total,
    }
    if with_numpy:
        from tests.oracles.numpy_dp import numpy_solve

        start = time.perf_counter()
        reference = numpy_solve(speed, car, settings)
        result["numpy_solve_s"] = time.perf_counter() - start
        result["speedup_vs_numpy"] = result["numpy_solve_s"] / total
        result["numpy_objective_g"] = reference.objective_g
        result["objective_rel_diff"] = abs(runs[0].objective_g - reference.objective_g) / reference.objective_g
    return result


def check(result: dict) -> dict[str, bool]:
    """Whether each target present in ``result`` is met."""
    return {key: (result[key] <= limit if sense == "<=" else result[key] >= limit)
            for key, (sense, limit, _) in TARGETS.items() if key in result}


def describe(result: dict) -> str:
    """The record as a few lines of text."""
    cpu = result["machine"]
    lines = [
        f"on {cpu['cpu']} ({cpu['llvm_cpu']}, {cpu['cores']} cores)",
        (f"reference problem {REFERENCE}: solve {result['solve_s_median'] * 1e3:.1f} ms median "
         f"(tables {result['tables_s'] * 1e3:.1f}, backward {result['backward_s'] * 1e3:.1f}, "
         f"forward {result['forward_s'] * 1e3:.1f} ms), {result['evals_per_s']:.3g} state-control evaluations/s, "
         f"fuel {result['fuel_g']:.2f} g"),
        (f"first call {result['compile_s']:.1f} s compiling, {result['cached_load_s']:.1f} s from the cache; "
         f"peak memory +{result['peak_memory_mb']:.0f} MB"),
        (f"seven powertrains: {result['batch_7_one_core_s']:.3f} s on one core "
         f"({result['batch_solves_per_s_per_core']:.1f} solves/s/core against {result['single_solves_per_s']:.1f} "
         f"one at a time), {result['batch_7_all_cores_s']:.3f} s on {result['cores']} cores "
         f"({result['batch_over_one_solve']:.2f}x one solve)"),
    ]
    if "numpy_solve_s" in result:
        lines.append(f"NumPy: {result['numpy_solve_s']:.1f} s, {result['speedup_vs_numpy']:.0f}x slower; objectives "
                     f"differ by {100 * result['objective_rel_diff']:.4f} %")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7, help="timed solves for the medians (default 7)")
    parser.add_argument("--numpy", action="store_true", help="also time the plain NumPy implementation (slow)")
    parser.add_argument("--json", action="store_true", help="print JSON")
    parser.add_argument("--check", action="store_true", help="exit 1 if a target is missed")
    args = parser.parse_args(argv)
    if args.repeats < 1:
        parser.error("--repeats must be at least 1")
    result = run_benchmark(args.repeats, args.numpy)
    met = check(result)
    if args.json:
        print(json.dumps({**result, "targets_met": met} if args.check else result))
    else:
        print(describe(result))
        if args.check:
            for key, ok in met.items():
                sense, limit, label = TARGETS[key]
                print(f"  {'ok  ' if ok else 'MISS'} {label}: {result[key]:.4g} (target {sense} {limit:g})")
    return 0 if not args.check or all(met.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
