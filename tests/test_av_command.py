"""``python -m hevcore av``: the JSON contract of DESIGN.md, the text form and bad input."""

import json
import subprocess
import sys

import pytest

from hevcore.__main__ import main
from hevcore.av import get_twin
from hevcore.cycles import get_cycle

DRIVING_KEYS = {"distance_km", "mean_accel_mps2", "mean_decel_mps2"}


def test_json_has_exactly_the_design_keys_and_the_twins_numbers(capsys):
    assert main(["av", "--cycle", "udds", "--json"]) == 0
    record = json.loads(capsys.readouterr().out)
    assert set(record) == {"cycle", "human", "av", "min_gap_m", "max_gap_m", "max_window_violation_m", "solve_s"}
    assert set(record["human"]) == set(record["av"]) == DRIVING_KEYS
    twin = get_twin(get_cycle("udds"))
    assert record["cycle"] == "udds"
    assert record["av"]["mean_decel_mps2"] == pytest.approx(twin.cycle.stats.mean_decel_mps2, abs=1e-4)
    assert record["human"]["distance_km"] == pytest.approx(twin.human.distance_km, abs=1e-4)
    assert record["min_gap_m"] == pytest.approx(twin.gap_m.min(), abs=1e-3) and record["max_gap_m"] > 2
    assert record["max_window_violation_m"] <= 0.01


def test_text_output_names_the_trip_and_both_drivers(capsys):
    assert main(["av", "--cycle", "us06"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("us06:") and "human" in out and "av " in out


def test_an_unknown_cycle_is_one_line_and_exit_status_2():
    done = subprocess.run([sys.executable, "-m", "hevcore", "av", "--cycle", "no-such-trip"],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 2
    assert done.stdout == "" and len(done.stderr.strip().splitlines()) == 1 and "no-such-trip" in done.stderr


def test_the_cycle_option_is_required(capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["av"])
    assert exit_info.value.code == 2 and "--cycle" in capsys.readouterr().err
