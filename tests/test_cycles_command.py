"""``python -m hevcore cycles``: listing, filters, JSON keys, import, and one-line errors."""

import json

import pytest

from hevcore.__main__ import main
from hevcore.cycles import export_csv, get_cycle, list_cycles

DESIGN_KEYS = {"id", "name", "driver", "source", "duration_s", "distance_km", "mean_speed_kmh"}


def _json(capsys, *argv):
    assert main(["cycles", *argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_json_lists_every_cycle_with_the_design_keys(capsys):
    records = _json(capsys)
    assert [r["id"] for r in records] == [c.id for c in list_cycles()]
    assert all(DESIGN_KEYS <= set(r) for r in records)
    udds = records[0]
    assert udds["duration_s"] == get_cycle("udds").duration_s
    assert udds["distance_km"] == pytest.approx(get_cycle("udds").distance_km, abs=1e-3)


def test_driver_and_urban_filters(capsys):
    records = _json(capsys, "--driver", "D2", "--urban")
    assert records and {r["driver"] for r in records} == {"D2"} and all(r["urban"] for r in records)
    assert len(records) == len(list_cycles(driver="D2", urban=True))
    assert all(not r["urban"] for r in _json(capsys, "--no-urban"))


def test_table_ends_with_pooled_statistics(capsys):
    assert main(["cycles", "--source", "epa"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[1].split()[0] == "udds" and lines[-1].startswith("5 cycles, pooled:")


def test_import_prints_statistics_and_warnings(tmp_path, capsys):
    path = tmp_path / "trip.csv"
    path.write_text(export_csv(get_cycle("cmap-4109114_1-t01")))
    assert main(["cycles", "--import", str(path)]) == 0
    out = capsys.readouterr().out
    assert "warning: speed unit not given" in out and "km/h" in out
    report = _json(capsys, "--import", str(path), "--unit", "mps")
    assert report["warnings"] == []
    assert report["statistics"]["distance_km"] == pytest.approx(get_cycle("cmap-4109114_1-t01").distance_km)


@pytest.mark.parametrize("argv, words", [
    (["--driver", "D999"], "unknown driver 'D999'"),
    (["--import", "/no/such/file.csv"], "no such file"),
])
def test_bad_input_exits_2_with_one_line(capsys, argv, words):
    assert main(["cycles", *argv]) == 2
    err = capsys.readouterr().err
    assert words in err and err.count("\n") == 1


def test_bad_unit_exits_2(tmp_path, capsys):
    path = tmp_path / "trip.csv"
    path.write_text(export_csv(get_cycle("udds")))
    assert main(["cycles", "--import", str(path), "--unit", "furlongs"]) == 2
    assert "unknown speed unit" in capsys.readouterr().err
