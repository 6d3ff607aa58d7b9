"""Scenario sweeps: bad scenarios are refused with one line and write nothing; the rows are the same, bit for bit,
in this process, on a LocalCluster and on a real ``dask scheduler`` with ``dask worker`` processes, also when a
worker is killed mid-run; an interrupted sweep resumes with only the missing tasks."""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from hevcore.__main__ import main
from hevcore.errors import ScenarioError
from hevcore.sweep import parse_scenario, run_sweep, scenario_tasks

ROOT = Path(__file__).resolve().parents[1]
SHORT_TRIPS = ["cmap-4107032_1-t10", "cmap-4116880_1-t03", "cmap-4107032_1-t12", "cmap-4107032_1-t09",
               "cmap-4107032_1-t42", "cmap-4105836_2-t01"]
"""Six real urban trips of three to four minutes, so that a sweep of them takes seconds."""

SCENARIO = f"""
name = "small"
cycles = {SHORT_TRIPS!r}
driving = ["hd", "av"]
motors_kw = [0, 12, 40]
battery_kwh = [1.2, 2.4]

[[variant]]
name = "base"

[[variant]]
name = "iron-high"
set = {{ "motor.loss_shares.iron" = 1.0 }}
parameter = "motor.loss_shares.iron"
level = "high"

[[variant]]
name = "more-accessories"
set = {{ "accessories.power_w" = 600.0 }}

[[variant]]
name = "gentle-av"
set = {{ "automated_driving.following.max_accel_mps2" = 1.0 }}
"""


@pytest.fixture(scope="module")
def scenario():
    return parse_scenario(SCENARIO)


@pytest.fixture(scope="module")
def serial(scenario, tmp_path_factory):
    rows, report = run_sweep(scenario, workers=0, out=tmp_path_factory.mktemp("serial"), progress=False)
    return rows, report


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _dask(*args: str) -> subprocess.Popen:
    env = {**os.environ, "PYTHONPATH": str(ROOT), "DASK_DISTRIBUTED__WORKER__DAEMON": "False"}
    return subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_" + args[0], *args[1:]], cwd=ROOT, env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


@pytest.fixture
def cluster():
    """A real scheduler and two single-threaded workers on 127.0.0.1, without nannies (a killed worker stays dead)."""
    from dask.distributed import Client

    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    scheduler = _dask("scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard")
    workers = [_dask("worker", address, "--nthreads", "1", "--no-nanny", "--no-dashboard", "--host", "127.0.0.1",
                     "--name", f"w{i}") for i in range(2)]
    processes = [scheduler, *workers]
    try:
        deadline = time.monotonic() + 120
        while True:
            try:
                with Client(address, timeout="2s") as client:
                    if len(client.scheduler_info()["workers"]) == 2:
                        break
            except OSError:
                pass
            if time.monotonic() > deadline:
                pytest.fail("the dask scheduler and workers did not come up within 120 s")
            time.sleep(0.5)
        yield address, workers
    finally:
        for process in processes:
            process.kill()
            process.wait(timeout=30)


def test_serial_sweep_has_every_row_with_the_study_columns(scenario, serial):
    rows, report = serial
    # Per variant and trip: 2 drivings x (the baseline car + 2 motors x 2 batteries).
    assert len(rows) == 4 * len(SHORT_TRIPS) * 2 * 5 == report.rows == report.computed
    assert {"variant", "battery_kwh", "controller", "dfc_h_pct", "regen_pct"} <= set(rows.columns)
    assert (rows["status"] == "ok").all()
    icev = rows[rows["powertrain"] == "icev"]
    assert (icev["battery_kwh"] == 0).all() and len(icev) == 4 * len(SHORT_TRIPS) * 2


def test_variants_change_what_they_should(serial):
    rows, _ = serial
    key = ["cycle", "driving", "motor_kw", "battery_kwh"]
    base, iron, accessories, gentle = (rows[rows["variant"] == v].set_index(key)["fuel_g"]
                                       for v in ("base", "iron-high", "more-accessories", "gentle-av"))
    hybrid = base.index.get_level_values("motor_kw") > 0
    # Another split of the motor's losses moves every hybrid's fuel; the baseline car has no motor.
    assert (iron[hybrid] != base[hybrid]).all() and (iron[~hybrid] == base[~hybrid]).all()
    # Twice the accessory load costs every car fuel.
    assert (accessories > base).all()
    # A gentler automated car gets its own twins: its automated rows move, its human rows do not.
    av = base.index.get_level_values("driving") == "av"
    assert (gentle[~av] == base[~av]).all() and (gentle[av] != base[av]).any()
    # Each battery of the grid is its own car.
    for kw in (12.0, 40.0):
        small = base.xs((kw, 1.2), level=("motor_kw", "battery_kwh"))
        large = base.xs((kw, 2.4), level=("motor_kw", "battery_kwh"))
        assert (large != small).all()


def test_local_cluster_gives_the_same_rows_bit_for_bit(serial, tmp_path):
    # From the command line, as a user runs it: a fresh process whose workers start clean (inside pytest, other
    # tests leave streamlit pages as __main__, which spawned workers would try to import).
    scenario_file = tmp_path / "small.toml"
    scenario_file.write_text(SCENARIO)
    out = tmp_path / "out"
    done = subprocess.run([sys.executable, "-m", "hevcore", "sweep", str(scenario_file), "--workers", "2", "--out",
                           str(out), "--json"], cwd=ROOT, capture_output=True, text=True, timeout=900,
                          env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert done.returncode == 0, done.stderr
    report = json.loads(done.stdout)
    assert report["workers"] == 2 and report["computed"] == report["rows"] == len(serial[0])
    # The folder is a Parquet dataset of the same rows.
    pd.testing.assert_frame_equal(pd.read_parquet(out), serial[0], check_exact=True)


def test_external_scheduler_survives_a_killed_worker_with_the_same_rows(scenario, serial, cluster, tmp_path):
    address, workers = cluster
    killed = []

    def kill_one(task):
        if not killed:
            workers[0].send_signal(signal.SIGKILL)
            killed.append(task)

    rows, report = run_sweep(scenario, scheduler=address, out=tmp_path, progress=False, on_task=kill_one)
    assert killed and workers[0].wait(timeout=30) is not None
    assert report.computed == report.rows == len(serial[0])
    pd.testing.assert_frame_equal(rows, serial[0], check_exact=True)
    assert len(list((tmp_path / ".tasks").glob("*.parquet"))) == len(scenario_tasks(scenario))


def test_interrupted_sweep_resumes_with_only_the_missing_tasks(scenario, serial, tmp_path):
    done = []

    def interrupt(task):
        done.append(task.key)
        if len(done) == 4:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_sweep(scenario, workers=0, out=tmp_path, progress=False, on_task=interrupt)
    assert not list(tmp_path.glob("*.parquet"))  # nothing assembled from half a sweep
    again = []
    rows, report = run_sweep(scenario, workers=0, out=tmp_path, progress=False, on_task=lambda t: again.append(t.key))
    total = len(scenario_tasks(scenario))
    assert len(again) == total - 4 and not set(again) & set(done)
    assert report.reused == 4 * 10 and report.computed == (total - 4) * 10
    pd.testing.assert_frame_equal(rows, serial[0], check_exact=True)


def test_sweep_command_prints_its_json(tmp_path, capsys):
    path = tmp_path / "one.toml"
    path.write_text('name = "one"\ncycles = ["cmap-4107032_1-t10"]\ndriving = ["hd"]\nmotors_kw = [0, 12]\n')
    assert main(["sweep", str(path), "--workers", "0", "--out", str(tmp_path / "out"), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert set(report) == {"name", "rows", "solves", "computed", "reused", "seconds", "workers", "out"}
    assert report["rows"] == report["solves"] == report["computed"] == 2 and report["reused"] == 0


BAD = [
    ('cycles = "urban"', "needs a 'name'"),
    ('name = "x"\nmotor_kw = [12]', "unknown key 'motor_kw' (did you mean 'motors_kw'?)"),
    ('name = "x"\ncycles = ["udds", "nope"]', "unknown cycle"),
    ('name = "x"\nmotors_kw = [12, -5]', "'motors_kw' values must be zero or positive"),
    ('name = "x"\nmotors_kw = "big"', "'motors_kw' must be a number or a list of numbers"),
    ('name = "x"\ndriving = ["robot"]', "'driving' must be one or more of hd, av"),
    ('name = "x"\nbattery_kwh = [0]', "'battery_kwh' values must be positive"),
    ('name = "x"\n[[variant]]\nname = "v"\nset = { "motor.loss_share.iron" = 1.0 }',
     "variant 'v': override 'motor.loss_share.iron' names no parameter; did you mean 'motor.loss_shares.iron'?"),
    ('name = "x"\n[[variant]]\nname = "v"\nset = { "motr.iron" = 1.0 }', "override 'motr.iron' names no parameter"),
    ('name = "x"\n[[variant]]\nname = "v"\nset = { "motor.loss_shares.iron" = "lots" }',
     "must be a number, like the shipped value, not text"),
    ('name = "x"\n[[variant]]\nname = "v"\nset = { "motor.loss_shares.iron" = -1.0 }',
     "override 'motor.loss_shares.iron' = -1.0 lies outside [0, inf]"),
    ('name = "x"\n[[variant]]\nname = "v"\nset = { "controller.soc_min" = 0.9 }', "variant 'v': SoC window"),
    ('name = "x"\n[[variant]]\nname = "v"\nsett = {}', "unknown key 'sett' (did you mean 'set'?)"),
    ('name = "x"\n[[variant]]\nname = "v"\n[[variant]]\nname = "v"', "the name is used twice"),
    ('name = "a/b"', "'name' must be letters"),
    ('name = "x"\nmotors_kw = [12', "is not valid TOML"),
]


@pytest.mark.parametrize("text, message", BAD)
def test_bad_scenarios_get_one_line_exit_2_and_nothing_written(text, message, tmp_path, capsys):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    out = tmp_path / "out"
    assert main(["sweep", str(path), "--workers", "0", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1, err
    assert not out.exists()
    with pytest.raises(ScenarioError):
        parse_scenario(text)


@pytest.mark.parametrize("command", ["sweep", "study"])
def test_an_out_folder_that_cannot_be_made_is_one_line_before_any_solve(command, tmp_path, capsys):
    path = tmp_path / "one.toml"
    path.write_text('name = "one"\ncycles = ["cmap-4107032_1-t10"]\ndriving = ["hd"]\nmotors_kw = [0]\n')
    (tmp_path / "a file").write_text("mine")
    out = tmp_path / "a file" / "out"
    first = [str(path)] if command == "sweep" else ["--cycles", "cmap-4107032_1-t10", "--motors", "5"]
    assert main([command, *first, "--workers", "0", "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert f"--out {out}: cannot make the results folder" in err and err.count("\n") == 1, err
    assert (tmp_path / "a file").read_text() == "mine"


def test_out_folder_with_other_files_is_refused(tmp_path, capsys):
    path = tmp_path / "one.toml"
    path.write_text('name = "one"\ncycles = ["cmap-4107032_1-t10"]\ndriving = ["hd"]\nmotors_kw = [0]\n')
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "notes.txt").write_text("mine")
    assert main(["sweep", str(path), "--workers", "0", "--out", str(tmp_path / "out")]) == 2
    assert "holds other files" in capsys.readouterr().err
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["notes.txt"]
