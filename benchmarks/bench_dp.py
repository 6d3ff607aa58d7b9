"""Time the dynamic programme on the reference problem of DESIGN.md and check the targets of issue 5.

Usage: python benchmarks/bench_dp.py [--repeats N] [--json]

Reference problem: EPA UDDS (1369 steps), 12 kW hybrid, 401 SoC points over 0.4-0.8, 41 motor-torque levels.
One solve is stage tables + backward pass + forward pass, on one core. The plain NumPy implementation of the same DP
is timed in the same run, and its optimal cost is the oracle for the compiled one. Targets: solve median at most
0.10 s, at least 200x faster than NumPy, optimal costs within 0.1 %, peak memory of one solve at most 200 MB above
the interpreter's baseline. Exits 1 if any target is missed.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from hevcore.dp.benchmark import REFERENCE, run_benchmark  # noqa: E402

TARGETS = {
    "solve_s_median": ("<=", 0.10, "solve median, s"),
    "speedup_vs_numpy": (">=", 200.0, "speed-up vs NumPy"),
    "objective_rel_diff": ("<=", 1e-3, "optimal-cost difference vs NumPy (relative)"),
    "peak_memory_mb": ("<=", 200.0, "peak memory above baseline, MB"),
}


def check(result: dict) -> dict[str, bool]:
    """Whether each target is met."""
    return {key: (result[key] <= limit if sense == "<=" else result[key] >= limit)
            for key, (sense, limit, _) in TARGETS.items()}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7, help="timed solves for the medians (default 7)")
    parser.add_argument("--json", action="store_true", help="print JSON")
    args = parser.parse_args(argv)
    result = run_benchmark(repeats=args.repeats, with_numpy=True)
    met = check(result)
    if args.json:
        print(json.dumps({**result, "targets_met": met}, indent=1))
    else:
        print(f"reference problem {REFERENCE}, {result['repeats']} repeats")
        print(f"solve median {1e3 * result['solve_s_median']:.1f} ms (tables {1e3 * result['tables_s']:.1f}, "
              f"backward {1e3 * result['backward_s']:.1f}, forward {1e3 * result['forward_s']:.1f} ms), "
              f"{result['evals_per_s']:.3g} state-control evaluations/s")
        print(f"NumPy {result['numpy_solve_s']:.2f} s: speed-up {result['speedup_vs_numpy']:.0f}x; optimal cost "
              f"{result['objective_g']:.4f} g vs {result['numpy_objective_g']:.4f} g "
              f"({100 * result['objective_rel_diff']:.4f} %); fuel {result['fuel_g']:.2f} g")
        print(f"first call {result['compile_s']:.1f} s compiling, {result['cached_load_s']:.1f} s from the cache; "
              f"peak memory +{result['peak_memory_mb']:.0f} MB")
        for key, (sense, limit, label) in TARGETS.items():
            print(f"  {'ok  ' if met[key] else 'MISS'} {label}: {result[key]:.4g} (target {sense} {limit:g})")
    return 0 if all(met.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
