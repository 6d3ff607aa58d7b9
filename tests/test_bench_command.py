"""``python -m hevcore bench`` runs benchmarks/bench_dp.py of a source checkout and says so where there is none."""

from __future__ import annotations

from pathlib import Path

from hevcore.__main__ import main
from hevcore.dp import bench_command


def test_bench_finds_the_checkouts_benchmark():
    assert bench_command.BENCHMARK == Path(__file__).resolve().parents[1] / "benchmarks" / "bench_dp.py"
    assert bench_command.BENCHMARK.is_file()


def test_bench_without_a_source_checkout_says_so(monkeypatch, tmp_path, capsys):
    monkeypatch.setattr(bench_command, "BENCHMARK", tmp_path / "benchmarks" / "bench_dp.py")
    assert main(["bench", "--json"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: the benchmark needs a source checkout") and err.count("\n") == 1


def test_bench_refuses_no_repeats(capsys):
    assert main(["bench", "--repeats", "0"]) == 2
    assert "at least 1" in capsys.readouterr().err


def test_benchmark_records_name_their_machine():
    from benchmarks.machine import machine

    record = machine()
    assert isinstance(record["cpu"], str) and record["cpu"]
    assert isinstance(record["llvm_cpu"], str) and record["llvm_cpu"] not in ("", "generic")
    assert isinstance(record["cores"], int) and record["cores"] >= 1
