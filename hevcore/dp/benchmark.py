"""``python -m hevcore bench``: time the dynamic programme on the fixed reference problem of DESIGN.md.

Reference problem: EPA UDDS (1369 steps), 12 kW hybrid, 401 SoC points over 0.4-0.8, 41 motor-torque levels,
six gears x engine on/off, shifts of -1/0/+1. One solve = stage tables + backward pass + forward pass (with the
trace). The process is pinned to one core; medians of repeated solves are reported. Compile and cached-load times
are measured in fresh interpreters, with an empty and with the project's Numba cache.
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

import numpy as np

from hevcore.cycles import get_cycle
from hevcore.dp.settings import default_settings
from hevcore.dp.solver import set_up, solve
from hevcore.powertrain import hybrid

REFERENCE = {"cycle": "udds", "motor_kw": 12.0, "soc_points": 401, "torque_levels": 41}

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
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    done = subprocess.run([sys.executable, "-c", _FIRST_SOLVE], capture_output=True, text=True, env=env, cwd=root,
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
    code = "from hevcore.dp.benchmark import peak_memory_above_baseline_mb as m; print(m())"
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=root, check=True)
    return float(done.stdout.strip().splitlines()[-1])


def run_benchmark(repeats: int = 7, with_numpy: bool = False) -> dict[str, float]:
    """Measure the reference problem; returns the JSON record of ``bench``."""
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    with tempfile.TemporaryDirectory() as empty_cache:
        compile_s = _fresh_interpreter_seconds(empty_cache)
    cached_load_s = _fresh_interpreter_seconds(None)
    speed, car, settings = reference_problem()
    solve(speed, car, settings)
    runs = [solve(speed, car, settings) for _ in range(repeats)]
    tables = float(np.median([r.tables_s for r in runs]))
    backward = float(np.median([r.backward_s for r in runs]))
    forward = float(np.median([r.forward_s for r in runs]))
    total = float(np.median([r.solve_s for r in runs]))
    levels = set_up(speed, car, settings).tables.levels
    result = {
        "problem": REFERENCE, "repeats": repeats, "solve_s_median": total, "tables_s": tables,
        "backward_s": backward, "forward_s": forward,
        "evals_per_s": state_control_evaluations(levels, settings.soc_points) / backward,
        "compile_s": compile_s, "cached_load_s": cached_load_s, "fuel_g": runs[0].totals.fuel_g,
        "objective_g": runs[0].objective_g, "peak_memory_mb": _memory_in_fresh_interpreter(),
    }
    if with_numpy:
        from hevcore.dp.numpy_reference import numpy_solve

        start = time.perf_counter()
        reference = numpy_solve(speed, car, settings)
        result["numpy_solve_s"] = time.perf_counter() - start
        result["speedup_vs_numpy"] = result["numpy_solve_s"] / total
        result["numpy_objective_g"] = reference.objective_g
        result["objective_rel_diff"] = abs(runs[0].objective_g - reference.objective_g) / reference.objective_g
    return result


def configure(parser: argparse.ArgumentParser) -> None:
    """Declare the options of ``bench``."""
    parser.add_argument("--json", action="store_true", help="print the record as JSON")
    parser.add_argument("--numpy", action="store_true", help="also time the plain NumPy implementation (slow)")
    parser.add_argument("--repeats", type=int, default=7, help="timed solves for the medians (default 7)")


def run(args: argparse.Namespace) -> int:
    """Run the benchmark and print it."""
    if args.repeats < 1:
        raise SystemExit("python -m hevcore bench: error: --repeats must be at least 1")
    result = run_benchmark(args.repeats, args.numpy)
    if args.json:
        print(json.dumps(result))
        return 0
    print(f"reference problem {REFERENCE}: solve {result['solve_s_median'] * 1e3:.1f} ms median "
          f"(tables {result['tables_s'] * 1e3:.1f}, backward {result['backward_s'] * 1e3:.1f}, "
          f"forward {result['forward_s'] * 1e3:.1f} ms), {result['evals_per_s']:.3g} state-control evaluations/s, "
          f"fuel {result['fuel_g']:.2f} g; first call {result['compile_s']:.1f} s compiling, "
          f"{result['cached_load_s']:.1f} s from the cache; peak memory +{result['peak_memory_mb']:.0f} MB")
    if args.numpy:
        print(f"NumPy: {result['numpy_solve_s']:.1f} s, {result['speedup_vs_numpy']:.0f}x slower; objectives differ "
              f"by {100 * result['objective_rel_diff']:.4f} %")
    return 0
