"""The Which motor? page's calls into hevcore's recommendation (decision rules, the bootstrap over trips, the
economics, the sensitivity sweep), cached per results file and shared between sessions: read the answers, never
change them."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np
import pandas as pd
import streamlit as st

from dashboard.study_results import _results, results_stamp
from hevcore import analysis


def default_rule():
    """The decision rule of the headline answers (``hevcore.analysis.decision_rules.DEFAULT_RULE``)."""
    return analysis.DEFAULT_RULE


@st.cache_resource(show_spinner=False, max_entries=4)
def _savings(stamp: float):
    from hevcore.analysis.trip_savings import trip_savings  # the function: the package attribute is the module
    return trip_savings(_results(stamp, False))


def savings():
    """The study table as paired arrays (``hevcore.analysis.trip_savings``); shared between sessions, read only."""
    return _savings(results_stamp())


@st.cache_resource(show_spinner=False, max_entries=8)
def _counts(stamp: float, resamples: int, seed: int) -> np.ndarray:
    return analysis.resample_counts(_savings(stamp).drivers, resamples, seed)


def bootstrap_counts(resamples: int, seed: int) -> np.ndarray:
    """Resample counts of the study's trips within drivers (``hevcore.analysis.resample_counts``), shared, read
    only."""
    return _counts(results_stamp(), int(resamples), int(seed))


@st.cache_data(show_spinner=False, max_entries=32)
def _decision_curve(stamp: float, kind: str, driver: str, resamples: int, seed: int) -> pd.DataFrame:
    return analysis.decision_curve(_savings(stamp), kind, driver, _counts(stamp, resamples, seed))


def decision_curves(driver: str, resamples: int, seed: int) -> dict[str, pd.DataFrame]:
    """The recommended motor against the threshold of ``abs`` and of ``rel``, with the resamples' agreement."""
    stamp = results_stamp()
    return {kind: _decision_curve(stamp, kind, driver, int(resamples), int(seed)) for kind in ("abs", "rel")}


@st.cache_resource(show_spinner=False, max_entries=64)
def _threshold_recommendation(stamp: float, name: str, driver: str, resamples: int, seed: int):
    counts = _counts(stamp, resamples, seed) if resamples else None
    return analysis.recommend(_savings(stamp), analysis.parse_rule(name), driver, counts)


def recommendation(rule, driver: str, resamples: int, seed: int):
    """``hevcore.analysis.recommend`` for a cohort (``all`` or a driver) on the shared resamples (none when
    ``resamples`` is 0: the point estimates alone). Answers of the threshold rules are kept between runs (they do
    not depend on the economics); shared, read only."""
    if rule.kind != "npv":
        return _threshold_recommendation(results_stamp(), rule.name, driver, int(resamples), int(seed))
    counts = bootstrap_counts(resamples, seed) if resamples else None
    return analysis.recommend(savings(), rule, driver, counts)


def rule(name: str, economics=None):
    """A decision rule from its name (``hevcore.analysis.parse_rule``), ``npv`` at ``economics``."""
    return analysis.parse_rule(name, economics)


def npv_bands(economics, driver: str) -> dict[str, list]:
    """Per driving, the NPV-best motor over fuel prices (``hevcore.analysis.economics.npv_best_by_fuel_price``)
    from the cohort's mean fuel saved."""
    from hevcore.analysis.economics import npv_best_by_fuel_price
    found = savings()
    trips = found.cohort(driver)
    return {driving: npv_best_by_fuel_price(economics, found.motors_kw,
                                            found.means(driving, trips).fuel_saved_l_per_100km)
            for driving in found.drivings}


@st.cache_data(show_spinner=False, max_entries=16)
def _by_driver(stamp: float, names: tuple[str, ...], resamples: int, seed: int) -> pd.DataFrame:
    rules = [analysis.parse_rule(name) for name in names]
    return analysis.recommendations_by_driver(_savings(stamp), rules, _counts(stamp, resamples, seed))


def recommendations_by_driver(rules: list, resamples: int, seed: int) -> pd.DataFrame:
    """Every driver's recommended motor under each rule, with its probability; the rules that do not depend on
    the economics are kept between runs, so that an economic what-if recomputes only the NPV rule."""
    fixed = tuple(rule.name for rule in rules if rule.kind != "npv")
    costly = [rule for rule in rules if rule.kind == "npv"]
    parts = [_by_driver(results_stamp(), fixed, int(resamples), int(seed))] if fixed else []
    if costly:
        parts.append(analysis.recommendations_by_driver(savings(), costly, bootstrap_counts(resamples, seed)))
    return pd.concat(parts, ignore_index=True)


@lru_cache(maxsize=4)
def economics_defaults(drive_costs: str):
    """The cost model's shipped inputs with one motor-and-inverter cost case (``data/economics.toml``)."""
    return analysis.load_economics(drive_costs=drive_costs)


@lru_cache(maxsize=1)
def alternative_discount_rate() -> float:
    from hevcore.analysis.economics import alternative_discount_rate as rate
    return rate()


def _sensitivity_dir() -> Path:
    from hevcore import paths
    return paths.SENSITIVITY_DIR


def sensitivity_stamp() -> float | None:
    """Modification time of the sensitivity results' folder, or None when the sweep has not been run."""
    folder = _sensitivity_dir()
    return folder.stat().st_mtime if folder.is_dir() else None


@st.cache_resource(show_spinner=False, max_entries=2)
def _variant_pairs(folder: str, stamp: float) -> list:
    return analysis.variant_pairs(*analysis.load_sensitivity(folder, analysis.PAIR_COLUMNS))


def variant_pairs() -> list:
    """The sensitivity sweep's variants, each beside the base on their common trips (``hevcore.analysis``);
    shared, read only."""
    return _variant_pairs(str(_sensitivity_dir()), sensitivity_stamp())


@st.cache_data(show_spinner=False, max_entries=2)
def _tornado(folder: str, stamp: float) -> pd.DataFrame:
    return analysis.tornado(_variant_pairs(folder, stamp))


def tornado() -> pd.DataFrame:
    """The mean saving at 12 kW under each variant of the sensitivity sweep (``hevcore.analysis.tornado``)."""
    return _tornado(str(_sensitivity_dir()), sensitivity_stamp())


def recommendation_changes(rules: list) -> pd.DataFrame:
    """Which variants of the sensitivity sweep change the recommended motor under each rule."""
    return analysis.recommendation_changes(variant_pairs(), rules)
