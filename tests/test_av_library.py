"""Every built-in trip's twin, as shipped: window held or slack reported, never past the lead, same distance,
smoother on at least 95 % of trips, and smoother pooled per driver."""

import numpy as np
import pytest

from hevcore.av import acceleration_by_driver, library_twins
from hevcore.av.twin_cache import read_twin_cache, solve_library, stale_twins
from hevcore.cycles import list_cycles

WINDOW_TOLERANCE_M = 0.01
DISTANCE_TOLERANCE = 0.03
SMOOTHER_SHARE = 0.95
REBUILT_EXACT_SHARE = 0.9
"""Twins solved afresh identical to the cache, quantum for quantum, at least: the rest may differ by one quantum."""


@pytest.fixture(scope="module")
def twins():
    return library_twins()


def test_the_shipped_cache_is_current():
    assert stale_twins() == [], "run python scripts/build_av_twins.py"


def test_every_twin_holds_its_window_or_reports_slack(twins):
    for cycle_id, twin in twins.items():
        outside = np.maximum(twin.window.d_min_m - twin.gap_m, twin.gap_m - twin.window.d_max_m)
        allowed = np.maximum(twin.slack.lower_m, twin.slack.upper_m) + WINDOW_TOLERANCE_M
        assert np.all(outside <= allowed), cycle_id


def test_no_twin_passes_its_lead(twins):
    for cycle_id, twin in twins.items():
        assert np.all(twin.gap_m > 0), cycle_id


def test_every_twin_drives_the_same_distance_in_the_same_time(twins):
    for cycle_id, twin in twins.items():
        assert twin.cycle.duration_s == twin.human.duration_s, cycle_id
        assert twin.cycle.speed_mps[0] == twin.cycle.speed_mps[-1] == 0.0, cycle_id
        assert abs(twin.cycle.distance_km / twin.human.distance_km - 1) <= DISTANCE_TOLERANCE, cycle_id


def test_twins_accelerate_and_brake_more_gently_on_most_trips(twins):
    smoother = [twin.cycle.stats.mean_accel_mps2 < twin.human.stats.mean_accel_mps2
                and twin.cycle.stats.mean_decel_mps2 < twin.human.stats.mean_decel_mps2 for twin in twins.values()]
    assert np.mean(smoother) >= SMOOTHER_SHARE


def test_every_driver_is_smoother_pooled(twins):
    summaries = acceleration_by_driver(twins.values())
    assert summaries[-1].group == "all" and summaries[-1].trips == len(twins)
    assert sum(summary.trips for summary in summaries[:-1]) == len(twins)
    for summary in summaries:
        assert summary.accel_reduction_pct > 0 and summary.decel_reduction_pct > 0, summary.group


@pytest.mark.slow
def test_solving_the_library_afresh_reproduces_the_shipped_twins():
    shipped = read_twin_cache()
    ids = [cycle.id for cycle in list_cycles()]
    entries, _ = solve_library(ids, workers=2, progress=False)
    exact = 0
    for entry in entries:
        assert entry.key == shipped[entry.cycle_id].key
        # The solver's arithmetic differs in its last bits between processors (the cache was built on an Intel core;
        # on an AMD EPYC 3 of 231 twins differ, 14 speeds of them by one quantum, 1 um/s), and the rounding to quanta
        # can fall either side; any change to the model or its settings moves far more, by far more.
        difference = np.abs(entry.speed_quanta.astype(np.int64) - shipped[entry.cycle_id].speed_quanta)
        assert difference.max() <= 1, entry.cycle_id
        exact += not difference.any()
    assert exact >= REBUILT_EXACT_SHARE * len(entries)
