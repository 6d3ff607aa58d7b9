"""The study table as paired arrays for deciding on a motor: per trip and motor, the saving against the baseline car
on the same driving, human and automated on the same trips.

A trip counts only when every powertrain solved on every driving present, so that every motor is judged on the
same trips and human against automated is a paired comparison (their twins share the traffic).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
import pandas as pd

from hevcore.drivings import DRIVINGS
from hevcore.errors import RecommendationError

ALL_DRIVERS = "all"
"""The cohort of every trip."""
MEMO_ENTRIES = 16
"""Means kept per table: the cohorts of both drivings under a few resample sets."""
REQUIRED_COLUMNS = ("cycle", "driver", "driving", "powertrain", "motor_kw", "fc_l_per_100km", "dfc_h_pct",
                    "distance_km")
"""The study table's columns that ``result_columns`` needs to pair trips (``status`` is optional)."""


@dataclass(frozen=True)
class MotorMeans:
    """Cohort means per motor; the last axis runs over ``motors_kw`` (ascending), leading axes over resamples.

    ``saving_pct`` is the mean over trips of Delta FC_h (study eq. 20), %. ``fuel_saved_l_per_100km`` is the fuel
    the hybrid saves per distance, total over total distance (a year of driving is the sum of its trips), L/100 km.
    """

    motors_kw: np.ndarray
    saving_pct: np.ndarray
    fuel_saved_l_per_100km: np.ndarray


@dataclass(frozen=True)
class TripSavings:
    """Per trip (rows, ``cycles``) and motor (columns, ``motors_kw``), for each driving: Delta FC_h (%), the fuel
    saved against the baseline car (L/100 km) and the distance (km)."""

    motors_kw: np.ndarray
    cycles: np.ndarray
    drivers: np.ndarray
    drivings: tuple[str, ...]
    saving_pct: dict[str, np.ndarray]
    fuel_saved_l_per_100km: dict[str, np.ndarray]
    distance_km: dict[str, np.ndarray]
    _memo: dict = field(default_factory=dict, init=False, repr=False, compare=False)
    """Means already taken over read-only weights (a cache: a page asks for the same resamples on every run)."""

    @property
    def driver_names(self) -> list[str]:
        """The drivers in the library's order (D1, D2, ..., D10: by number)."""
        return sorted({str(name) for name in self.drivers}, key=_driver_key)

    def cohort(self, driver: str | None = None) -> np.ndarray:
        """Indices of the trips of ``driver`` (None or ``"all"``: every trip)."""
        if driver in (None, ALL_DRIVERS):
            return np.arange(self.cycles.size)
        found = np.flatnonzero(self.drivers == driver)
        if found.size == 0:
            known = ", ".join(self.driver_names[:12]) + (", ..." if len(self.driver_names) > 12 else "")
            raise RecommendationError(f"no trips of driver {driver!r} in the results; the drivers are {known}")
        return found

    def means(self, driving: str, trips: np.ndarray | None = None, weights: np.ndarray | None = None) -> MotorMeans:
        """Means over ``trips`` (indices; None: every trip), each counted once, or as often as ``weights[..., i]``
        says for trip i (a resample's counts over all trips; the leading axes are kept)."""
        return self._means(driving, [self.cohort() if trips is None else trips], weights, keep_axis=False)

    def cohort_means(self, driving: str, weights: np.ndarray | None = None) -> tuple[list[str], MotorMeans]:
        """The means of every cohort, all trips first and then each driver (``driver_names``): the names and
        ``MotorMeans`` whose second-to-last axis runs over them."""
        names = [ALL_DRIVERS, *self.driver_names]
        return names, self._means(driving, [self.cohort(name) for name in names], weights, keep_axis=True)

    def _means(self, driving: str, cohorts: list[np.ndarray], weights: np.ndarray | None,
               keep_axis: bool) -> MotorMeans:
        # Weights that cannot change (None, or a read-only array such as resample_counts') make the means a
        # function of the key; the weights are kept with them, so that their id cannot be reused meanwhile.
        if weights is not None and (not isinstance(weights, np.ndarray) or weights.flags.writeable):
            return self._sums(driving, cohorts, weights, keep_axis)
        key = (driving, id(weights), keep_axis, *(trips.tobytes() for trips in cohorts))
        if key in self._memo and self._memo[key][0] is weights:
            return self._memo[key][1]
        found = self._sums(driving, cohorts, weights, keep_axis)
        if len(self._memo) >= MEMO_ENTRIES:
            self._memo.pop(next(iter(self._memo)))
        self._memo[key] = (weights, found)
        return found

    def _sums(self, driving: str, cohorts: list[np.ndarray], weights: np.ndarray | None,
              keep_axis: bool) -> MotorMeans:
        # One product per cohort over a table of every summed quantity (savings, fuel saved times distance,
        # distance, one), taken over a slice where the cohort's trips are contiguous (a driver's trips usually
        # are): a fancy index would copy the resamples' counts for every cohort.
        n = self.motors_kw.size
        distance = self.distance_km[driving][:, None]
        table = np.concatenate([self.saving_pct[driving], distance * self.fuel_saved_l_per_100km[driving],
                                distance, np.ones_like(distance)], axis=1)
        blocks = [_as_slice(trips) for trips in cohorts]
        if weights is None:
            sums = np.stack([table[block].sum(axis=0) for block in blocks])
        else:
            weights = np.asarray(weights, dtype=float)
            sums = np.stack([weights[..., block] @ table[block] for block in blocks], axis=-2)
        saving = sums[..., :n] / sums[..., -1:]
        fuel = sums[..., n:2 * n] / sums[..., 2 * n:2 * n + 1]
        if not keep_axis:
            saving, fuel = saving[..., 0, :], fuel[..., 0, :]
        for shared in (saving, fuel):
            shared.flags.writeable = False
        return MotorMeans(self.motors_kw, saving, fuel)


def _as_slice(trips: np.ndarray) -> slice | np.ndarray:
    """``trips`` (indices) as a slice when they run one after the other."""
    if trips.size and bool(np.all(np.diff(trips) == 1)):
        return slice(int(trips[0]), int(trips[-1]) + 1)
    return trips


def _driver_key(name: str) -> tuple:
    digits = name[1:]
    return (0, int(digits), name) if name[:1] == "D" and digits.isdigit() else (1, 0, name)


class ResultColumns(NamedTuple):
    """A study table's columns that ``trip_savings`` reads, as arrays over all its rows, read once so that any
    subset of the rows (one variant of a sweep, a set of trips) is paired without pandas (``savings``)."""

    cycle_of: np.ndarray
    """Each row's trip, an index into ``cycles``."""
    cycles: np.ndarray
    """The table's trips (ascending)."""
    driver: np.ndarray
    driving_of: np.ndarray
    """Each row's driving, an index into ``DRIVINGS`` (-1: another)."""
    hybrid: np.ndarray
    icev: np.ndarray
    ok: np.ndarray
    """Whether the row was solved (no ``status`` column: every row)."""
    motor_kw: np.ndarray
    dfc_h_pct: np.ndarray
    fc_l_per_100km: np.ndarray
    distance_km: np.ndarray

    def savings(self, rows: np.ndarray | None = None) -> TripSavings:
        """``trip_savings`` of the table's rows ``rows`` (indices, ascending; None: every row)."""
        return _savings(self, np.arange(self.ok.size) if rows is None else rows)


def result_columns(results: pd.DataFrame) -> ResultColumns:
    """The columns of a study table (``hevcore.analysis.load_results`` or a sweep's rows) that pair trips.

    Raises ``RecommendationError`` when a column is missing.
    """
    missing = set(REQUIRED_COLUMNS) - set(results.columns)
    if missing:
        raise RecommendationError(f"the results table lacks the columns {', '.join(sorted(missing))}")
    cycle_of, cycles = pd.factorize(results["cycle"], sort=True)
    driving_code, drivings = pd.factorize(results["driving"])
    powertrain = results["powertrain"]
    ok = np.ones(len(results), bool) if "status" not in results.columns else (results["status"] == "ok").to_numpy()
    return ResultColumns(
        cycle_of=cycle_of, cycles=np.asarray(cycles, dtype=object), driver=results["driver"].to_numpy(dtype=object),
        driving_of=np.append(pd.Index(DRIVINGS).get_indexer(drivings), -1)[driving_code],
        hybrid=(powertrain == "hev").to_numpy(), icev=(powertrain == "icev").to_numpy(), ok=ok,
        **{name: results[name].to_numpy(dtype=float) for name in
           ("motor_kw", "dfc_h_pct", "fc_l_per_100km", "distance_km")})


def trip_savings(results: pd.DataFrame) -> TripSavings:
    """The paired arrays of a study table (``hevcore.analysis.load_results`` or a sweep's rows).

    Raises ``RecommendationError`` when the table has no hybrid with its baseline car on a complete trip.
    """
    return result_columns(results).savings()


def _savings(table: ResultColumns, rows: np.ndarray) -> TripSavings:
    # Arrays indexed by (trip, driving, motor) rather than pivoted tables: the Which motor? page pairs some sixty
    # sweep variants with the base, and pandas' reshaping cost most of its first draw.
    rows = rows[table.ok[rows]]
    trips, first_row, cycle_of = np.unique(table.cycle_of[rows], return_index=True, return_inverse=True)
    present = np.zeros(len(DRIVINGS) + 1, bool)
    present[table.driving_of[rows]] = True  # an unknown driving (-1) marks the extra last cell
    drivings = tuple(d for i, d in enumerate(DRIVINGS) if present[i])
    hybrid, icev = table.hybrid[rows], table.icev[rows]
    motor = table.motor_kw[rows]
    motors = np.unique(motor[hybrid])
    if not drivings or motors.size == 0 or not icev.any():
        raise RecommendationError("the results table needs hybrids and the baseline car on the same trips")
    local = np.cumsum(present[:-1]) - 1
    driving_of = np.where(table.driving_of[rows] >= 0, local[table.driving_of[rows]], -1)
    known = driving_of >= 0
    n_cycles, n_drivings, n_motors = trips.size, len(drivings), motors.size
    hev_rows = hybrid & known
    hev_cell = (cycle_of[hev_rows] * n_drivings + driving_of[hev_rows]) * n_motors \
        + np.searchsorted(motors, motor[hev_rows])
    icev_rows = icev & known
    icev_cell = cycle_of[icev_rows] * n_drivings + driving_of[icev_rows]
    if (np.bincount(hev_cell).max(initial=0) > 1) or (np.bincount(icev_cell).max(initial=0) > 1):
        raise RecommendationError("the results table has a trip twice for one driving and powertrain; pass one "
                                  "variant of a sweep at a time")

    def spread(values: np.ndarray, which: np.ndarray, cells: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
        out = np.full(int(np.prod(shape)), np.nan)
        out[cells] = values[rows][which]
        return out.reshape(shape)

    saving = spread(table.dfc_h_pct, hev_rows, hev_cell, (n_cycles, n_drivings, n_motors))
    fc = spread(table.fc_l_per_100km, hev_rows, hev_cell, (n_cycles, n_drivings, n_motors))
    base_fc = spread(table.fc_l_per_100km, icev_rows, icev_cell, (n_cycles, n_drivings))
    distance = spread(table.distance_km, icev_rows, icev_cell, (n_cycles, n_drivings))
    complete = ~(np.isnan(saving).any(axis=(1, 2)) | np.isnan(fc).any(axis=(1, 2))
                 | np.isnan(base_fc).any(axis=1) | np.isnan(distance).any(axis=1))
    if not complete.any():
        raise RecommendationError("no trip of the results table solved with every motor and the baseline car")
    drivers = table.driver[rows][first_row][complete]
    drivers = np.array(["" if d is None or d != d else d for d in drivers], dtype=object)
    keep = np.flatnonzero(complete)
    return TripSavings(
        motors_kw=motors, cycles=table.cycles[trips[keep]], drivers=drivers, drivings=drivings,
        saving_pct={d: saving[keep, i] for i, d in enumerate(drivings)},
        fuel_saved_l_per_100km={d: base_fc[keep, i, None] - fc[keep, i] for i, d in enumerate(drivings)},
        distance_km={d: distance[keep, i] for i, d in enumerate(drivings)})
