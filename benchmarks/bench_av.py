"""Time the AV twins: one 20-minute trip, and every twin of the library on two cores.

Usage: python benchmarks/bench_av.py [--repeats N] [--workers N] [--json]

Budgets (issue #4): at most 0.2 s per 20-minute trip (median over the library's trips of 15-25 minutes, each the
median of ``repeats`` runs of ``av_twin``: lead reconstruction, QP solve and assembly), and at most 120 s for all
twins of the library with two worker processes (median of ``repeats`` runs, wall time, nothing written).
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from hevcore.av.twin import av_twin  # noqa: E402
from hevcore.av.twin_cache import solve_library  # noqa: E402
from hevcore.cycles import get_cycle, list_cycles  # noqa: E402

TRIP_BUDGET_S = 0.2
LIBRARY_BUDGET_S = 120.0
TWENTY_MINUTES_S = (15 * 60, 25 * 60)


def _median_run_s(function, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        started = time.perf_counter()
        function()
        times.append(time.perf_counter() - started)
    return statistics.median(times)


def measure(repeats: int, workers: int) -> dict[str, object]:
    """Run the benchmark and return its figures."""
    cycles = list_cycles()
    twenty = [cycle for cycle in cycles if TWENTY_MINUTES_S[0] <= cycle.duration_s <= TWENTY_MINUTES_S[1]]
    trip_s = [_median_run_s(lambda: av_twin(cycle), repeats) for cycle in twenty]
    per_1200_s = [_median_run_s(lambda: av_twin(cycle), 1) * 1200 / cycle.duration_s for cycle in cycles]
    ids = [cycle.id for cycle in cycles]
    library_s = _median_run_s(lambda: solve_library(ids, workers=workers, progress=False), repeats)
    trip_median = statistics.median(trip_s)
    return {"twenty_minute_trips": len(twenty), "trip_s_median": round(trip_median, 4),
            "trip_s_max": round(max(trip_s), 4),
            "udds_s_median": round(_median_run_s(lambda: av_twin(get_cycle("udds")), repeats), 4),
            "per_1200_s_median_all_trips": round(statistics.median(per_1200_s), 4),
            "library_trips": len(ids), "library_hours": round(sum(c.duration_s for c in cycles) / 3600, 1),
            "workers": workers, "library_s_median": round(library_s, 2),
            "trip_within_budget": trip_median <= TRIP_BUDGET_S, "library_within_budget": library_s <= LIBRARY_BUDGET_S}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3, help="runs per measurement (default 3)")
    parser.add_argument("--workers", type=int, default=2, help="worker processes for the library (default 2)")
    parser.add_argument("--json", action="store_true", help="print JSON")
    args = parser.parse_args(argv)
    figures = measure(args.repeats, args.workers)
    if args.json:
        print(json.dumps(figures, indent=1))
    else:
        print(f"20-minute trip: median {figures['trip_s_median']:.3f} s over {figures['twenty_minute_trips']} trips "
              f"(max {figures['trip_s_max']:.3f} s, budget {TRIP_BUDGET_S} s); UDDS {figures['udds_s_median']:.3f} s; "
              f"all trips scaled to 20 minutes: median {figures['per_1200_s_median_all_trips']:.3f} s")
        print(f"library: {figures['library_trips']} twins ({figures['library_hours']} h of driving) in "
              f"{figures['library_s_median']:.1f} s on {figures['workers']} workers (budget {LIBRARY_BUDGET_S:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
