"""The shipped study results as the results pages read them: the table, its drivers and motor sizes, and any
``hevcore.analysis`` summary of it over a set of drivers, cached until the results file changes."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TypeVar

import pandas as pd
import streamlit as st

from dashboard.library import trip_groups
from hevcore.analysis import results as stored
from hevcore.errors import HevcoreError, ResultsError

R = TypeVar("R")


def results_stamp() -> float:
    """When the study results were last written, so that caches refresh when the study is re-run."""
    try:
        return stored.results_stamp()
    except HevcoreError:
        raise ResultsError("the study results have not been computed yet; run `python -m hevcore study` and reload "
                           "this page") from None


@st.cache_data(show_spinner=False, max_entries=4)
def _results(stamp: float, every_controller: bool) -> pd.DataFrame:
    return stored.load_results(controller=None if every_controller else "dp")


def results(every_controller: bool = False) -> pd.DataFrame:
    """The study table: one row per cycle x driving x powertrain, the hybrids driven by the optimum, or with
    ``every_controller`` also by each real-time controller the study ran (its ``controller`` column)."""
    return _results(results_stamp(), every_controller)


def result_drivers() -> list[str]:
    """The drivers in the study table, in library order (most urban trips first)."""
    present = set(results()["driver"].unique())
    return [group for group in trip_groups() if group in present]


def study_motors() -> list[float]:
    """The hybrids' motor sizes in the study table, kW."""
    return sorted(float(kw) for kw in results()["motor_kw"].unique() if kw > 0)


def study_controllers() -> list[str]:
    """The real-time controllers the study table holds besides the optimum (``hevcore.control.CAUSAL`` names, in
    alphabetical order; read from the table, so that a results page does not load the controllers)."""
    return sorted(set(results(every_controller=True)["controller"].unique()) - {"dp"})


def of_drivers(drivers: Sequence[str] | None, every_controller: bool = False) -> pd.DataFrame:
    """The study table over these drivers' trips (all of them for None)."""
    table = results(every_controller)
    if drivers is None:
        return table
    table = table[table["driver"].isin(drivers)]
    if table.empty:
        raise ResultsError(f"the study results have no trips of {', '.join(drivers) or 'no driver'}")
    return table


@st.cache_data(show_spinner=False, max_entries=256)
def _summary(name: str, stamp: float, drivers: tuple[str, ...] | None, every_controller: bool, options: tuple,
             _function: Callable) -> object:
    return _function(of_drivers(drivers, every_controller), **dict(options))


def summarise(function: Callable[..., R], drivers: Sequence[str] | None = None, every_controller: bool = False,
              **options) -> R:
    """``function(table, **options)`` for a ``hevcore.analysis`` summary, over the trips of ``drivers`` (all for
    None) in the optimum's table or, with ``every_controller``, the one holding every controller's rows; cached per
    results file."""
    key = f"{function.__module__}.{function.__qualname__}"
    chosen = None if drivers is None else tuple(drivers)
    return _summary(key, results_stamp(), chosen, every_controller, tuple(sorted(options.items())), function)
