"""The typed bundles of arrays and numbers the dynamic-programming kernels take (study Sec. V, eq. 15-19).

The compiled kernels (``hevcore.dp.kernels``), the solver and the NumPy oracle of the tests all pass one
``KernelInputs``: the stage tables, the battery, the SoC grid and the penalties, each a ``NamedTuple`` so that Numba
compiles them as typed records. A new battery parameter is a new field of ``BatteryArrays`` and of
``BatteryArrays.of``; nothing else changes shape. ``GridBattery`` is what the backward pass derives from them once
per solve (the battery evaluated at every SoC grid point), computed here in NumPy rather than compiled.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from hevcore.components.battery import Battery
from hevcore.components.array_lookup import curve
from hevcore.cycles.drive_cycle import STEP_S
from hevcore.dp.kernels import LANES
from hevcore.dp.settings import ControlSettings
from hevcore.dp.stage_tables import StageTables
from hevcore.units import SECONDS_PER_HOUR

MAX_SEGMENT_SOC = 0.2
"""Longest stretch of SoC over which the backward pass models the SoC displacement by one quadratic."""


class StageArrays(NamedTuple):
    """The stage tables the kernels read (``hevcore.dp.stage_tables.StageTables``), N steps, G gears, M engine
    states, J levels."""

    fuel_g: np.ndarray
    """float64 (N, G, M, J): fuel burnt over the step, g."""
    battery_power_w: np.ndarray
    """float64 (N, G, M, J): battery terminal power before any start energy, W."""
    levels: np.ndarray
    """int64 (N, G, M): distinct torque levels; 0 where that gear and engine state cannot follow the step."""
    mode_on: np.ndarray
    """bool (M,): whether engine state m has the engine running."""

    @classmethod
    def of(cls, tables: StageTables) -> StageArrays:
        return cls(tables.fuel_g, tables.battery_power_w, tables.levels, tables.mode_on)


class BatteryArrays(NamedTuple):
    """The pack as the kernels see it (open-circuit voltage plus one resistance, eq. 17-19)."""

    soc: np.ndarray
    """Breakpoints of the tables below, state of charge 0-1."""
    ocv_v: np.ndarray
    """Open-circuit voltage of the pack, V."""
    discharge_resistance_ohm: np.ndarray
    charge_resistance_ohm: np.ndarray
    max_discharge_a: float
    """Current limits, A, both positive."""
    max_charge_a: float
    capacity_as: float
    """Capacity, A s."""

    @classmethod
    def of(cls, battery: Battery | None) -> BatteryArrays:
        """The arrays of ``battery``; for the baseline car (None) a flat stand-in the kernels never move on."""
        if battery is None:
            return cls(np.array([0.0, 1.0]), np.ones(2), np.ones(2), np.ones(2), np.inf, np.inf, 1.0)
        return cls(battery.soc, battery.ocv_v, battery.discharge_resistance_ohm, battery.charge_resistance_ohm,
                   float(battery.max_discharge_a), float(battery.max_charge_a),
                   float(battery.capacity_ah * SECONDS_PER_HOUR))


class SocGrid(NamedTuple):
    """The uniform SoC grid of the cost-to-go: point i at ``lowest + i * step``; one point without a battery."""

    lowest: float
    step: float
    points: int
    target_index: int
    """Terminal constraint: SoC at the end at or above grid point ``target_index`` (charge sustaining)."""

    @classmethod
    def of(cls, settings: ControlSettings, has_battery: bool) -> SocGrid:
        if not has_battery:
            return cls(float(settings.soc_initial), 1.0, 1, 0)
        target = int(np.ceil((settings.soc_initial - settings.soc_min) / settings.soc_step - 1e-9))
        return cls(float(settings.soc_min), float(settings.soc_step), int(settings.soc_points), target)


class Penalties(NamedTuple):
    """The stage cost's penalties and the step (eq. 15)."""

    step_s: float
    shift_g: float
    """alpha, per gear step, g."""
    start_g: float
    """beta, per engine start, g."""
    start_power_w: float
    """Battery power of one start spread over its step, W."""

    @classmethod
    def of(cls, settings: ControlSettings) -> Penalties:
        return cls(STEP_S, float(settings.shift_penalty_g), float(settings.start_penalty_g),
                   float(settings.start_energy_j / STEP_S))


class KernelInputs(NamedTuple):
    """Everything one solve hands to the backward and forward passes."""

    stages: StageArrays
    battery: BatteryArrays
    grid: SocGrid
    penalties: Penalties


class GridBattery(NamedTuple):
    """The battery at every SoC grid point, and the stretches over which the backward pass fits displacements."""

    ocv_v: np.ndarray
    discharge_resistance_ohm: np.ndarray
    charge_resistance_ohm: np.ndarray
    max_power_w: np.ndarray
    """Largest terminal power the pack delivers (current limit, or the peak of U I), W."""
    min_power_w: np.ndarray
    """Most negative terminal power it accepts (charge-current limit), W."""
    segments: np.ndarray
    """int64 (S, 3): first, middle and last grid index of each stretch where the battery tables are linear in SoC,
    at most ``MAX_SEGMENT_SOC`` long."""
    segment_inverses: np.ndarray
    """float64 (S, 3): 1 / (last - first), 1 / (middle - first), 1 / (last - middle), zero where undefined."""
    ramp: np.ndarray
    """float32 (points + LANES,): 0, 1, 2, ...; grid offsets as single-precision numbers, read rather than converted
    (and read up to a vector block past the grid, ``hevcore.dp.kernels.LANES``)."""
    max_power_all_w: float
    """The least of ``max_power_w``: a power every grid point can deliver."""
    min_power_all_w: float
    """The greatest of ``min_power_w``: a charging power every grid point can take."""


def grid_battery(battery: BatteryArrays, grid: SocGrid) -> GridBattery:
    """Evaluate the pack at every grid point and split the grid into the stretches of ``GridBattery.segments``."""
    soc = grid.lowest + np.arange(grid.points) * grid.step
    uoc = curve(battery.soc, battery.ocv_v, soc)
    r_dis = curve(battery.soc, battery.discharge_resistance_ohm, soc)
    r_chg = curve(battery.soc, battery.charge_resistance_ohm, soc)
    # Beyond the peak of U I the pack cannot deliver at all, whatever the current limit.
    i_top = np.minimum(battery.max_discharge_a, uoc / (2.0 * r_dis))
    p_max = i_top * (uoc - i_top * r_dis)
    p_min = -battery.max_charge_a * (uoc + battery.max_charge_a * r_chg)
    segments = _segments(grid, battery.soc)
    return GridBattery(uoc, r_dis, r_chg, p_max, p_min, segments, _segment_inverses(segments),
                       np.arange(grid.points + LANES, dtype=np.float32), float(p_max.min()), float(p_min.max()))


def _segments(grid: SocGrid, breakpoints: np.ndarray) -> np.ndarray:
    n = grid.points
    inner = [int(np.floor((b - grid.lowest) / grid.step + 1e-9)) for b in breakpoints
             if 0.0 < (b - grid.lowest) / grid.step < n - 1]
    edges = [0, *inner, n - 1]
    longest = max(2, int(MAX_SEGMENT_SOC / grid.step))
    rows = []
    for e in range(len(edges) - 1):
        a, b = edges[e] + (1 if e > 0 else 0), edges[e + 1]
        while a <= b:
            stop = min(b, a + longest)
            rows.append((a, (a + stop) // 2, stop))
            a = stop + 1
    return np.array(rows, dtype=np.int64).reshape(-1, 3)


def _segment_inverses(segments: np.ndarray) -> np.ndarray:
    a, mid, b = (segments[:, c].astype(float) for c in range(3))
    with np.errstate(divide="ignore"):
        out = np.stack([np.where(b > a, 1.0 / (b - a), 0.0), np.where(mid > a, 1.0 / (mid - a), 0.0),
                        np.where(mid > a, 1.0 / (b - mid), 0.0)], axis=1)
    return np.ascontiguousarray(out)


def kernel_inputs(tables: StageTables, battery: Battery | None, settings: ControlSettings) -> KernelInputs:
    """Bundle one problem for the kernels: the stage tables, the pack (None for the baseline car), grid, penalties."""
    return KernelInputs(StageArrays.of(tables), BatteryArrays.of(battery), SocGrid.of(settings, battery is not None),
                        Penalties.of(settings))
