"""Every log of the corpus (tests/log_corpus.py): accepted with the base trip's duration and distance and read
from the right columns, or refused with its message; every accepted one gets an automated twin that holds its
window; a file on disk reads as its bytes do."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from log_corpus import base_trip, corpus

from hevcore.av import av_twin
from hevcore.cycles import import_log
from hevcore.errors import CycleError

CORPUS = {log.name: log for log in corpus()}
ACCEPTED = sorted(name for name, log in CORPUS.items() if log.refused is None)
REFUSED = sorted(name for name, log in CORPUS.items() if log.refused is not None)
DURATION_TOLERANCE_S = 3.0
WINDOW_TOLERANCE_M = 1e-5


def test_the_corpus_is_large_and_mixed():
    formats = {name.rsplit(".", 1)[-1] for name in CORPUS}
    assert len(CORPUS) >= 25 and len(ACCEPTED) >= 20 and len(REFUSED) >= 10
    assert {"csv", "tsv", "xlsx", "gpx", "tcx"} <= formats


@pytest.fixture(scope="module")
def imported():
    return {name: import_log(CORPUS[name].data, unit=CORPUS[name].unit, name=name) for name in ACCEPTED}


@pytest.mark.parametrize("name", ACCEPTED)
def test_an_accepted_log_gives_the_trip_back(name, imported):
    log, result, trip = CORPUS[name], imported[name], base_trip()
    assert abs(result.cycle.duration_s - trip.duration_s) <= DURATION_TOLERANCE_S
    assert result.cycle.distance_km == pytest.approx(trip.distance_km, rel=log.distance_rel)
    reading = result.reading
    assert (reading.time, reading.speed, reading.unit) == (log.time_column, log.speed_column, log.speed_unit)
    assert result.cycle.info["speed_column"] == log.speed_column
    assert log.time_column in reading.summary() and log.speed_column in reading.summary()


def test_the_vehicle_speed_is_preferred_to_the_gps_speed_and_the_others_are_named(imported):
    for name in ("torque_pro.csv", "obd_fusion.csv", "car_scanner.csv"):
        reading = imported[name].reading
        assert reading.unused_speeds and all("gps" in column.lower() for column in reading.unused_speeds), name
        assert "not used" in reading.summary()


def test_what_was_guessed_is_said(imported):
    notes = {name: " ".join(result.warnings) for name, result in imported.items()}
    assert "3 lines above the header (line 5) skipped" in notes["obd_fusion.csv"]
    assert "units row" in notes["units_row.csv"] and "units row" in notes["units_row.xlsx"]
    assert "'GPS Time' was not used" in notes["torque_pro.csv"] and "repeated header" in notes["torque_pro.csv"]
    assert "read sheet 'Log' of 2" in notes["workbook.xlsx"]
    assert imported["clock_midnight.csv"].reading.time_kind == "clock times, past midnight 1 time"
    assert imported["epoch_ms.csv"].reading.time_kind == "milliseconds since 1970"
    assert imported["epoch_s.csv"].reading.time_kind == "seconds since 1970"
    assert imported["relative_ms.csv"].reading.time_kind == "milliseconds"
    for name in ("epoch_ms.csv", "epoch_s.csv", "workbook.xlsx", "phone.gpx", "garmin_speed.tcx"):
        assert imported[name].cycle.info["start"].startswith("2024-06-1"), name


@pytest.mark.parametrize("name", REFUSED)
def test_a_refused_log_gets_its_message(name):
    log = CORPUS[name]
    with pytest.raises(CycleError, match=log.refused) as caught:
        import_log(log.data, unit=log.unit, name=name)
    message = str(caught.value)
    assert "\n" not in message and "Traceback" not in message


def test_a_file_on_disk_reads_as_its_bytes(tmp_path, imported):
    for name in ("workbook.xlsx", "garmin_distance.tcx", "german.csv"):
        path = tmp_path / name
        path.write_bytes(CORPUS[name].data)
        np.testing.assert_array_equal(import_log(path).cycle.speed_mps, imported[name].cycle.speed_mps)


@pytest.mark.parametrize("name", ACCEPTED)
def test_every_accepted_log_gets_a_twin_that_holds_its_window(name, imported):
    twin = av_twin(imported[name].cycle)
    outside = np.maximum(twin.window.d_min_m - twin.gap_m, twin.gap_m - twin.window.d_max_m)
    assert np.all(outside <= np.maximum(twin.slack.lower_m, twin.slack.upper_m) + WINDOW_TOLERANCE_M)
    assert np.all(twin.gap_m > 0)
    assert abs(twin.cycle.distance_km / twin.human.distance_km - 1) < 0.03


def _mutations(data: bytes, seed: int) -> list[bytes]:
    """Damaged copies of a file: cut short, bytes overwritten, lines dropped or repeated, a line of junk."""
    rng = np.random.default_rng(seed)
    lines = data.split(b"\n")
    flipped = bytearray(data)
    for position in rng.integers(0, len(data), 20):
        flipped[position] = int(rng.integers(32, 127))
    kept = [line for line in lines if rng.random() > 0.05]
    repeated = [line for line in lines for _ in range(2 if rng.random() < 0.02 else 1)]
    junk = list(lines)
    junk.insert(int(rng.integers(1, len(lines))), b"\"unclosed;,\t;;;" + bytes(rng.integers(33, 127, 40).tolist()))
    return [data[:int(rng.integers(1, len(data)))], bytes(flipped), b"\n".join(kept), b"\n".join(repeated),
            b"\n".join(junk)]


@pytest.mark.parametrize("name", ACCEPTED)
def test_a_damaged_log_is_read_or_refused_with_a_message_never_a_crash(name):
    log = CORPUS[name]
    for damaged in _mutations(log.data, seed=len(name)):
        try:
            import_log(damaged, unit=log.unit, name=name)
        except CycleError as exc:
            assert "\n" not in str(exc) and str(exc)


def test_the_excel_reader_is_imported_only_for_an_excel_log():
    # openpyxl takes a few tenths of a second to import: every page imports the log reader, few read a workbook.
    code = ("import sys; from hevcore.cycles import import_log; before = 'openpyxl' in sys.modules; "
            "from log_corpus import corpus; "
            "log = next(c for c in corpus() if c.name.endswith('.xlsx')); "
            "import_log(log.data, unit=log.unit, name=log.name); print(before, 'openpyxl' in sys.modules)")
    here = Path(__file__).parent
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, cwd=here,
                          env={**os.environ, "PYTHONPATH": f"{here}{os.pathsep}{here.parent}"})
    assert done.stdout.split() == ["False", "True"], done.stderr
