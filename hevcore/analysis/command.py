"""``python -m hevcore study``: the study's scenario (scenarios/study.toml) through the sweep engine; resumable."""

from __future__ import annotations

import argparse
from pathlib import Path

from hevcore.analysis.decision_rules import DEFAULT_RULE
from hevcore.analysis.recommendation import recommended_motor
from hevcore.analysis.results import RESULTS_PATH, load_results
from hevcore.analysis.study import run_study
from hevcore.analysis.summaries import controller_gap, saving_by_motor
from hevcore.errors import HevcoreError
from hevcore.sweep.command import describe


def configure(parser: argparse.ArgumentParser) -> None:
    """Declare the options of ``study``."""
    parser.add_argument("--cycles", default=None,
                        help="urban (the scenario's: the real-world urban trips), all, or ids separated by commas")
    parser.add_argument("--motors", default=None, help="motor sizes, kW, comma-separated (default: the study's six)")
    parser.add_argument("--workers", type=int, default=None,
                        help="worker processes (default: one per core; 0: in this process)")
    parser.add_argument("--out", type=Path, default=RESULTS_PATH, help="results folder (default: data/results/study)")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")


def _motors(text: str | None) -> tuple[float, ...] | None:
    if text is None:
        return None
    try:
        motors = tuple(float(part) for part in text.split(",") if part.strip())
    except ValueError:
        raise HevcoreError(f"--motors must be numbers of kW separated by commas, got {text!r}") from None
    if not motors or min(motors) <= 0:
        raise HevcoreError("--motors needs at least one positive size")
    return motors


def run(args: argparse.Namespace) -> int:
    """Run the study and print what it found."""
    _, report = run_study(args.cycles, _motors(args.motors), args.workers, args.out, progress=not args.quiet)
    print(describe(report))
    table = load_results(args.out)
    means = saving_by_motor(table)
    for driving, group in means.groupby("driving"):
        text = ", ".join(f"{kw:g} kW {mean:.1f} %" for kw, mean in zip(group["motor_kw"], group["mean"]))
        print(f"  mean saving vs ICEV, {driving}: {text}")
    choice = ", ".join(f"{driving} {kw:g} kW" for driving, kw in recommended_motor(table).items())
    print(f"  recommended motor ({DEFAULT_RULE.describe()}): {choice}")
    everything = load_results(args.out, controller=None)
    for controller in sorted(set(everything["controller"].unique()) - {"dp"}):
        gap = controller_gap(everything, controller)
        for driving, group in gap.groupby("driving"):
            text = ", ".join(f"{kw:g} kW {value:.1f}" for kw, value in zip(group["motor_kw"], group["gap_pp"]))
            print(f"  optimum's saving minus {controller}'s, {driving}, points: {text}")
    return 0
