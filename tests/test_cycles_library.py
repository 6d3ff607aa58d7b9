"""The built-in library as shipped in data/cycles: what the library must hold, and the lookup API."""

import re
import time
from collections import Counter

import pytest

from hevcore.cycles import (cycle_statistics, driver_records, drivers, get_cycle, is_urban, list_cycles,
                            pooled_statistics)
from hevcore.cycles.library import LIBRARY_DIR, load_library
from hevcore.cycles.store import DriverRecord, read_drivers, read_library, write_library
from hevcore.errors import CycleError

# 40 CFR 86 App. I and 40 CFR 600 App. I: duration, s, and distance, km.
EPA_FACTS = {"udds": (1369, 11.99), "ftp75": (1874, 17.77), "hwfet": (765, 16.51), "us06": (600, 12.89)}


def test_loading_the_whole_library_is_fast():
    started = time.perf_counter()
    library = load_library.__wrapped__(LIBRARY_DIR)
    assert time.perf_counter() - started < 1.0
    assert len(library.cycles) == len(list_cycles())


@pytest.mark.parametrize("cycle_id", sorted(EPA_FACTS))
def test_epa_cycle_duration_and_distance_match_the_regulation(cycle_id):
    duration_s, distance_km = EPA_FACTS[cycle_id]
    cycle = get_cycle(cycle_id)
    assert cycle.duration_s == pytest.approx(duration_s, rel=0.005)
    assert cycle.distance_km == pytest.approx(distance_km, rel=0.005)
    assert cycle.source == "epa" and cycle.driver is None and cycle.info["reference"]


def test_ftp75_is_the_udds_then_its_first_bag_again():
    udds, ftp75 = get_cycle("udds").speed_mps, get_cycle("ftp75").speed_mps
    assert (ftp75[:udds.size] == udds).all()
    assert (ftp75[udds.size - 1:] == udds[:506]).all()


def test_wltc_class_3b_is_there():
    wltc = get_cycle("wltc3b")
    assert wltc.duration_s == 1800 and wltc.source == "epa"


def test_about_226_real_world_trips_with_provenance():
    trips = list_cycles(source="cmap2007")
    assert 215 <= len(trips) <= 241
    for trip in trips:
        assert re.fullmatch(r"cmap-\d+_\d+-t\d\d", trip.id)
        assert trip.info["vehicle"].startswith(trip.info["household"] + "_")
        assert re.fullmatch(r"2007-\d\d-\d\d", trip.info["date"])
        assert re.fullmatch(r"\d\d:\d\d:\d\d", trip.info["start_time"])
        assert trip.info["urban"] == is_urban(trip)
        assert trip.speed_mps[0] == 0 and trip.speed_mps[-1] == 0


def test_at_least_150_urban_trips_and_5_drivers_with_8_or_more():
    urban = list_cycles(source="cmap2007", urban=True)
    assert len(urban) >= 150
    per_driver = Counter(trip.driver for trip in urban)
    assert sum(count >= 8 for count in per_driver.values()) >= 5


def test_drivers_are_numbered_by_urban_trip_count():
    records = driver_records()
    assert [r.driver for r in records] == drivers() == [f"D{i}" for i in range(1, len(records) + 1)]
    counts = [len(list_cycles(driver=r.driver, urban=True)) for r in records]
    assert counts == [r.urban_trips for r in records]
    assert counts == sorted(counts, reverse=True)
    assert len({r.vehicle for r in records}) == len(records)


def test_pooled_urban_statistics_match_the_reference():
    stats = pooled_statistics(trip.speed_mps for trip in list_cycles(source="cmap2007", urban=True))
    assert stats.mean_speed_kmh == pytest.approx(34.9, abs=1.0)
    assert stats.mean_accel_mps2 == pytest.approx(0.58, abs=0.02)
    assert stats.mean_decel_mps2 == pytest.approx(0.62, abs=0.02)


def test_udds_statistics_match_the_reference():
    stats = cycle_statistics(get_cycle("udds").speed_mps)
    assert (round(stats.mean_speed_kmh, 1), round(stats.mean_accel_mps2, 2), round(stats.mean_decel_mps2, 2),
            round(stats.stops_per_km, 2), round(100 * stats.idle_share)) == (31.5, 0.60, 0.70, 1.42, 19)


def test_pooling_one_trace_is_its_own_statistics():
    speed = get_cycle("us06").speed_mps
    assert pooled_statistics([speed]) == cycle_statistics(speed)


def test_filters_combine():
    d1 = list_cycles(driver="D1")
    d1_urban = list_cycles(driver="D1", urban=True)
    assert d1 and all(c.driver == "D1" for c in d1)
    assert {c.id for c in d1_urban} == {c.id for c in d1 if is_urban(c)}
    assert [c.id for c in list_cycles(source="epa")] == ["udds", "ftp75", "hwfet", "us06", "wltc3b"]
    assert len(list_cycles(urban=True)) + len(list_cycles(urban=False)) == len(list_cycles())


def test_ids_are_unique_lower_case_and_url_safe():
    ids = [c.id for c in list_cycles()]
    assert len(set(ids)) == len(ids)
    assert all(re.fullmatch(r"[a-z0-9_-]+", i) for i in ids)


@pytest.mark.parametrize("call, hint", [
    (lambda: get_cycle("udd"), "udds"),
    (lambda: get_cycle("FTP75"), "ftp75"),
    (lambda: list_cycles(driver="d1"), "D1"),
    (lambda: list_cycles(source="cmap"), "cmap2007"),
])
def test_unknown_names_suggest_close_ones(call, hint):
    with pytest.raises(CycleError, match=hint):
        call()


def test_writing_the_loaded_library_reproduces_its_files(tmp_path):
    cycles = read_library(LIBRARY_DIR)
    written = write_library(tmp_path, cycles, read_drivers(LIBRARY_DIR), [], {})
    compared = [path for path in written if path.name != "dropped.csv"]
    assert len(compared) == len(cycles) + 2
    for path in compared:
        assert path.read_bytes() == (LIBRARY_DIR / path.relative_to(tmp_path)).read_bytes(), path


def test_driver_records_round_trip(tmp_path):
    record = DriverRecord(driver="D1", vehicle="1_2", household="1", trips=3, urban_trips=2)
    write_library(tmp_path, list_cycles(source="epa")[:1], [record], [], {})
    assert read_drivers(tmp_path) == [record]


@pytest.mark.parametrize("lost", ["index.csv", "drivers.csv"])
def test_a_library_missing_a_table_names_it_and_how_to_rebuild(tmp_path, lost):
    record = DriverRecord(driver="D1", vehicle="1_2", household="1", trips=3, urban_trips=2)
    write_library(tmp_path, list_cycles(source="epa")[:1], [record], [], {})
    (tmp_path / lost).unlink()
    with pytest.raises(CycleError, match=rf"incomplete \(.*{lost} is missing\); run python scripts/build_cycles.py"):
        load_library(tmp_path)


def test_the_drivers_are_listed_without_reading_every_trip(monkeypatch):
    import hevcore.cycles.library as library

    library.load_library.cache_clear()
    library._driver_table.cache_clear()
    monkeypatch.setattr(library, "read_library", lambda directory: pytest.fail("read every trip"))
    assert drivers()[0] == "D1" and driver_records()[0].driver == "D1"
