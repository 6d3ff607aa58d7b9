"""How far the model's estimates move the answer: from a sensitivity sweep, the mean saving at one motor size under
each variant (the tornado) and which variants change the recommended motor.

A sensitivity table has the study table's columns plus ``variant`` (the unperturbed model is ``"base"``),
``battery_kwh`` and ``controller``. Its variants table has ``variant``, ``parameter`` (a dotted parameter name such
as ``motor.loss_shares.iron``, or a model choice; a variant without one is named by itself), ``level`` (``"low"``,
``"high"``, or another word for a model choice), ``value`` and ``description``. On disk they are a sweep's results
folder (``python -m hevcore sweep``, by default ``data/results/sensitivity/``): one Parquet file per variant, and
the variants table ``_variants.csv`` (``load_variants``), whose ``why`` is the description.

Each variant is compared with the base on the trips both solved with every motor, as in
``hevcore.analysis.sensitivity``, so that a change is never a change of which trips count.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from hevcore.analysis.decision_rules import DecisionRule, NetPresentValue
from hevcore.analysis.trip_savings import REQUIRED_COLUMNS, ResultColumns, TripSavings, result_columns
from hevcore.components.motor_sizes import default_motor_sizes
from hevcore.errors import HevcoreError, RecommendationError
from hevcore.paths import SENSITIVITY_DIR

BASE = "base"
VARIANT_COLUMNS = ("variant", "parameter", "level", "value", "description")
TORNADO_MOTOR_KW = default_motor_sizes().default_kw
PAIR_COLUMNS = (*REQUIRED_COLUMNS, "status", "variant", "battery_kwh", "controller")
"""The sensitivity rows' columns that ``variant_pairs`` reads (those of them a sweep has): what ``tornado`` and
``recommendation_changes`` need."""


@dataclass(frozen=True)
class VariantPair:
    """One variant beside the base, both on the trips they both solved: the variants table's entry (``info``),
    the paired arrays of each and the battery capacity of each one's hybrids (kWh, None without the column)."""

    info: dict
    base: TripSavings
    variant: TripSavings
    base_battery_kwh: float | None
    battery_kwh: float | None


def load_variants(directory: str | Path = SENSITIVITY_DIR) -> pd.DataFrame:
    """The variants table of a sweep's results folder: variant, parameter, level, value, why, overrides."""
    file = Path(directory) / "_variants.csv"
    if not file.exists():
        raise RecommendationError(f"no sweep results at {directory}: run python -m hevcore sweep SCENARIO.toml")
    return pd.read_csv(file, keep_default_na=False)


def load_sensitivity(directory: str | Path = SENSITIVITY_DIR,
                     columns: tuple[str, ...] | None = None) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The sensitivity rows and the variants table of a sweep's results folder; raises ``RecommendationError``
    when the sweep has not been run there.

    ``columns``: read only those of the rows' columns the sweep wrote (e.g. ``PAIR_COLUMNS``); all if None. Text
    columns come as categories.
    """
    directory = Path(directory)
    hint = "run python -m hevcore sweep scenarios/sensitivity.toml"
    files = sorted(directory.glob("*.parquet")) if directory.is_dir() else []
    if not files:
        raise RecommendationError(f"no sensitivity results at {directory}: {hint}")
    try:
        variants = load_variants(directory)
    except HevcoreError:
        raise RecommendationError(f"the sensitivity results at {directory} lack their variants table: {hint}") from None
    # A sweep's files share one schema. Its few distinct strings are read as categories, which pairing compares and
    # factorises by their codes; converting columns nobody reads took most of the read.
    schema = pq.read_schema(files[0])
    read = schema.names if columns is None else [name for name in columns if name in schema.names]
    strings = [name for name in read if pa.types.is_string(schema.field(name).type)
               or pa.types.is_large_string(schema.field(name).type)]
    rows = pq.read_table(files, columns=read, read_dictionary=strings).to_pandas()
    return rows, variants.rename(columns={"why": "description"})


def _check(rows: pd.DataFrame, variants: pd.DataFrame) -> None:
    missing = [c for c in VARIANT_COLUMNS if c not in variants.columns]
    if missing:
        raise RecommendationError(f"the variants table lacks the columns {', '.join(missing)}")
    if "variant" not in rows.columns or not (rows["variant"] == BASE).any():
        raise RecommendationError(f"the sensitivity rows need a 'variant' column with the unperturbed '{BASE}'")


def _reference(rows: pd.DataFrame, column: str):
    """The base variant's hybrids' value of a grid column (battery_kwh, controller), when the table has it (the
    baseline car has no battery, so its rows carry none)."""
    if column not in rows.columns:
        return None
    values = rows.loc[(rows["variant"] == BASE) & (rows["powertrain"] == "hev"), column].unique()
    if len(values) != 1:
        raise RecommendationError(f"the base variant has several values of {column} "
                                  f"({', '.join(map(str, values))}); pass the one to compare")
    return values[0]


def _variant_rows(rows: pd.DataFrame, battery_kwh: float | None,
                  controller: str | None) -> tuple[np.ndarray, list[str], np.ndarray, dict[str, float | None]]:
    """Each row's variant (an index into the variant names, in order of appearance), the names, which rows count
    and each variant's hybrids' battery (kWh, None without the column).

    A variant whose hybrids were solved at several batteries or controllers counts its hybrids at the base's (or
    the given) one, and its baseline cars at that value where they have it (else all of them: one baseline car
    serves every battery).
    """
    given = {"battery_kwh": battery_kwh, "controller": controller}
    chosen = {column: _reference(rows, column) if value is None else value for column, value in given.items()}
    variant_of, names = pd.factorize(rows["variant"])
    names = [str(name) for name in names]
    hybrid = (rows["powertrain"] == "hev").to_numpy()
    counts = variant_of >= 0  # rows without a variant belong to none

    def per_variant(mask: np.ndarray) -> np.ndarray:
        return np.bincount(variant_of[mask], minlength=len(names)) > 0

    for column, value in chosen.items():
        if value is None or column not in rows.columns:
            continue
        here = hybrid & counts
        several = rows.loc[here, column].groupby(variant_of[here]).nunique().reindex(range(len(names)),
                                                                                     fill_value=0) > 1
        matches = (rows[column] == value).to_numpy(dtype=bool, na_value=False)
        icev_matches = per_variant(~hybrid & matches & counts)
        at_value = (hybrid & matches) | (~hybrid & (matches | ~icev_matches[variant_of]))
        counts &= ~several.to_numpy()[variant_of] | at_value
    has_hybrids = per_variant(hybrid & counts)
    if not has_hybrids.all():
        variant = names[int(np.argmin(has_hybrids))]
        raise RecommendationError(f"variant {variant!r} has no hybrids at the base's battery and controller")
    batteries: dict[str, float | None] = dict.fromkeys(names)
    if "battery_kwh" in rows.columns:
        first = np.unique(variant_of[hybrid & counts], return_index=True)[1]
        values = rows["battery_kwh"].to_numpy(dtype=float)[np.flatnonzero(hybrid & counts)[first]]
        batteries = {name: float(value) for name, value in zip(names, values)}
    return variant_of, names, counts, batteries


def variant_pairs(rows: pd.DataFrame, variants: pd.DataFrame, battery_kwh: float | None = None,
                  controller: str | None = None) -> list[VariantPair]:
    """Every variant but the base, paired with the base on their common trips (``VariantPair``).

    A variant swept over several battery sizes or controllers is read at the base's (or the given) one.
    """
    _check(rows, variants)
    variant_of, names, counts, batteries = _variant_rows(rows, battery_kwh, controller)
    # The table's columns are read once and every variant paired from its rows by index: some sixty variants
    # paired through pandas each took most of the Which motor? page's first draw.
    table = result_columns(rows)
    order = np.argsort(variant_of, kind="stable")
    order = order[counts[order]]
    bounds = np.searchsorted(variant_of[order], np.arange(len(names) + 1))
    own_rows = {name: order[bounds[i]:bounds[i + 1]] for i, name in enumerate(names)}  # each in the table's order
    base_rows = own_rows[BASE]
    base = table.savings(base_rows)
    base_trips = frozenset(base.cycles)
    # Most variants solve every trip the base does: their pair then reuses the base's arrays.
    base_on: dict[frozenset, TripSavings] = {base_trips: base}
    listed = variants.drop_duplicates("variant").set_index("variant")[list(VARIANT_COLUMNS[1:])].to_dict("index")
    pairs = []
    for variant in names:
        if variant == BASE:
            continue
        if variant not in listed:
            raise RecommendationError(f"variant {variant!r} of the sensitivity rows is not in the variants table")
        info = {"variant": variant, **listed[variant]}
        if not isinstance(info["parameter"], str) or not info["parameter"]:
            info["parameter"] = variant
        own = table.savings(own_rows[variant])
        common = base_trips & frozenset(own.cycles)
        if not common:
            raise RecommendationError(f"variant {variant!r} and the base have no trip solved by both")
        if common not in base_on:
            base_on[common] = table.savings(_on_trips(table, base_rows, common))
        if common != frozenset(own.cycles):
            own = table.savings(_on_trips(table, own_rows[variant], common))
        pairs.append(VariantPair(info, base_on[common], own, batteries[BASE], batteries[variant]))
    return pairs


def _on_trips(table: ResultColumns, rows: np.ndarray, trips: frozenset) -> np.ndarray:
    """Those of ``rows`` (indices into ``table``) on ``trips`` (names)."""
    return rows[np.isin(table.cycles[table.cycle_of[rows]], list(trips))]


def _mean_at(savings: TripSavings, driving: str, motor_kw: float) -> float:
    motors = list(savings.motors_kw)
    if motor_kw not in motors:
        raise RecommendationError(f"the sensitivity rows have no {motor_kw:g} kW motor")
    return float(savings.saving_pct[driving][:, motors.index(motor_kw)].mean())


def tornado(pairs: list[VariantPair], motor_kw: float = TORNADO_MOTOR_KW) -> pd.DataFrame:
    """The mean saving at ``motor_kw`` under each variant against the base, human and automated.

    One row per variant and driving: parameter, level, value, description, the mean saving (%), the base's on the
    same trips (%) and the change (points); ``rank`` orders the parameters by their largest change in either
    driving, the largest first, as a tornado chart stacks them.
    """
    out = []
    for pair in pairs:
        for driving in (d for d in pair.base.drivings if d in pair.variant.drivings):
            reference = _mean_at(pair.base, driving, motor_kw)
            mean = _mean_at(pair.variant, driving, motor_kw)
            out.append({**pair.info, "driving": driving, "motor_kw": motor_kw, "mean_saving_pct": mean,
                        "base_pct": reference, "change_pp": mean - reference})
    table = pd.DataFrame(out, columns=["variant", "parameter", "level", "value", "description", "driving",
                                       "motor_kw", "mean_saving_pct", "base_pct", "change_pp"])
    swing = table.assign(size=table["change_pp"].abs()).groupby("parameter")["size"].max()
    order = swing.sort_values(ascending=False, kind="stable").index
    table["rank"] = table["parameter"].map({name: i for i, name in enumerate(order)})
    return table.sort_values(["rank", "driving", "level"], kind="stable").reset_index(drop=True)


SOURCES = ("regen_pct", "start_stop_pct", "engine_op_pct")
"""The study's split of a saving: regenerative braking, start/stop, the engine's operating point (% of the baseline
car's fuel)."""


def source_changes(rows: pd.DataFrame, pairs: list[VariantPair], motor_kw: float = TORNADO_MOTOR_KW) -> pd.DataFrame:
    """The mean of each source of the saving at ``motor_kw`` under each variant against the base, on the trips of
    its pair (``variant_pairs``), human and automated: one row per variant and driving with ``SOURCES`` and their
    changes (``d_regen_pct``, ..., points)."""
    hybrids = rows[(rows["powertrain"] == "hev") & (rows["motor_kw"] == motor_kw) & (rows["status"] == "ok")]
    if "controller" in hybrids.columns:
        hybrids = hybrids[hybrids["controller"] == (_reference(rows, "controller") or "dp")]
    out = []
    for pair in pairs:
        trips = set(pair.base.cycles)
        for driving in (d for d in pair.base.drivings if d in pair.variant.drivings):
            here = hybrids[hybrids["cycle"].isin(trips) & (hybrids["driving"] == driving)]
            mine = here[here["variant"] == pair.info["variant"]][list(SOURCES)].mean()
            base = here[here["variant"] == BASE][list(SOURCES)].mean()
            out.append({**pair.info, "driving": driving, "motor_kw": motor_kw, **mine.to_dict(),
                        **{f"d_{name}": mine[name] - base[name] for name in SOURCES}})
    return pd.DataFrame(out)


def _rule_for(rule: DecisionRule, battery_kwh: float | None) -> DecisionRule:
    """The NPV rule pays for the variant's own battery; other rules do not look at costs."""
    if isinstance(rule, NetPresentValue) and battery_kwh is not None:
        return NetPresentValue(rule.economics.with_changes(battery_kwh=battery_kwh))
    return rule


def recommendation_changes(pairs: list[VariantPair], rules: list[DecisionRule]) -> pd.DataFrame:
    """For every variant, driving and rule: the motor recommended under the variant beside the base's on the same
    trips, and whether it changed. Filter on ``changed`` for the estimates that can change the answer."""
    out = []
    for pair in pairs:
        for driving in (d for d in pair.base.drivings if d in pair.variant.drivings):
            for rule in rules:
                before = _pick(pair.base, driving, _rule_for(rule, pair.base_battery_kwh))
                after = _pick(pair.variant, driving, _rule_for(rule, pair.battery_kwh))
                out.append({**pair.info, "driving": driving, "rule": rule.name, "base_motor_kw": before,
                            "motor_kw": after, "changed": bool(before != after)})
    return pd.DataFrame(out, columns=["variant", "parameter", "level", "value", "description", "driving", "rule",
                                      "base_motor_kw", "motor_kw", "changed"])


def _pick(savings: TripSavings, driving: str, rule: DecisionRule) -> float:
    return float(savings.motors_kw[int(rule.pick(savings.means(driving)))])
