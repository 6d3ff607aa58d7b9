"""Stage tables: for every step, gear and engine state, the motor-torque levels and what each costs.

Nothing here depends on the state of charge, so the tables are built once per trip and powertrain and the
dynamic programme only adds the battery (study Sec. V, eq. 15-16).

Engine on, the shaft torque tau_cp is shared: tau_e = max(tau_e^min, tau_cp - tau_m) (eq. 10). Levels span
[max(tau_m^min, tau_cp - tau_e^max), min(tau_m^max, max(tau_cp - tau_e^min, 0))]: below that range the engine would
exceed full load; above it the motor would only push against the friction brakes while the engine is already at
closed throttle. Engine off (clutch open, converter locked) the same rule holds with the engine's limits at zero:
the motor alone drives (one level), or when braking regenerates anything between all of it and nothing, the
friction brakes taking the rest. The baseline car has one level (no motor) and carries its accessories on the
crank through the alternator; a hybrid feeds them from the battery.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from numba import njit

from hevcore.components.grid_lookup import bilinear, segment
from hevcore.components.motor import electric_power
from hevcore.cycles.drive_cycle import STEP_S
from hevcore.dp.kernels import INFEASIBLE
from hevcore.powertrain.backward import DrivelineDemand
from hevcore.powertrain.configuration import Powertrain

ENGINE_OFF, ENGINE_ON = 0, 1
UNREACHABLE_POWER_W = 1e9
"""Battery power of a control taken out by ``restrict``: more than any battery here can deliver at any SoC."""


@dataclass(frozen=True, eq=False)
class StageTables:
    """Per step k (N), gear g (G), engine state m (M) and torque level j (J), SI units.

    Attributes
    ----------
    mode_on : ndarray of bool (M,)
        Whether engine state m has the engine running: ``[True]`` for the baseline car, ``[False, True]`` else.
    levels : ndarray of int (N, G, M)
        Number of distinct torque levels; 0 where that gear and engine state cannot follow the trace.
    fraction : ndarray (J,)
        Position of each level in its range, 0 to 1.
    lowest_motor_torque_nm, motor_torque_span_nm : ndarray (N, G, M)
        Level j has motor torque lowest + span x fraction[j] (``motor_torque_nm``) ...
    zero_level : ndarray of int (N, G, M)
        ... except the level nearest zero torque where the range spans zero, which is exactly zero (a motor
        carrying no torque draws no power, eq. 13); -1 where the range does not span zero.
    engine_floor_torque_nm, required_torque_nm : ndarray (N, G, M)
        The engine's closed-throttle torque (zero when off) and the torque the shaft needs from engine and motor
        together, tau_cp plus the alternator's load (``engine_torque_nm``).
    fuel_g : ndarray (N, G, M, J)
        Fuel burnt over the step (fuel rate times step), g.
    battery_power_w : ndarray (N, G, M, J)
        P_b = P_m + P_aux before any start energy (eq. 17a), W; zero for the baseline car.
    shaft_speed_radps : ndarray (N, G, M)
        Speed of the motor shaft (engine speed when on, gearbox input when off), rad/s.
    crank_torque_nm : ndarray (N, G, M)
        tau_cp, torque on the converter input shaft, N m.
    accessory_torque_nm : ndarray (N, G, M)
        Alternator load on the crank, N m (baseline car only).
    """

    mode_on: np.ndarray
    levels: np.ndarray
    fraction: np.ndarray
    lowest_motor_torque_nm: np.ndarray
    motor_torque_span_nm: np.ndarray
    zero_level: np.ndarray
    engine_floor_torque_nm: np.ndarray
    required_torque_nm: np.ndarray
    fuel_g: np.ndarray
    battery_power_w: np.ndarray
    shaft_speed_radps: np.ndarray
    crank_torque_nm: np.ndarray
    accessory_torque_nm: np.ndarray

    @property
    def shape(self) -> tuple[int, int, int, int]:
        return self.fuel_g.shape

    def motor_torque_nm(self, k, g, m, j):
        """Motor torque of level j, N m (indices broadcast)."""
        torque = self.lowest_motor_torque_nm[k, g, m] + self.motor_torque_span_nm[k, g, m] * self.fraction[j]
        return np.where(np.asarray(j) == self.zero_level[k, g, m], 0.0, torque)

    def engine_torque_nm(self, k, g, m, j):
        """Engine torque of level j, tau_e = max(tau_e^min, tau_cp - tau_m) (eq. 10), N m; zero when off."""
        torque = np.maximum(self.engine_floor_torque_nm[k, g, m],
                            self.required_torque_nm[k, g, m] - self.motor_torque_nm(k, g, m, j))
        return np.where(self.mode_on[m], torque, 0.0)


def build_stage_tables(demand: DrivelineDemand, powertrain: Powertrain, torque_levels: int) -> StageTables:
    """Tabulate every feasible control of every step (motor torque levels x gears x engine states).

    Parameters
    ----------
    demand : DrivelineDemand
        Backward simulation of the trip with this powertrain.
    powertrain : Powertrain
    torque_levels : int
        Levels spanning each feasible motor-torque range (ignored for the baseline car, which has one).

    Returns
    -------
    StageTables
    """
    engine, motor = powertrain.engine, powertrain.motor
    hybrid = powertrain.is_hybrid
    mode_on = np.array([False, True]) if hybrid else np.array([True])
    n_levels = torque_levels if hybrid else 1

    on_speed = demand.engine_speed_radps
    speed = np.stack([demand.motor_speed_off_radps, on_speed], axis=2) if hybrid else on_speed[:, :, None]
    crank = (np.stack([demand.crank_torque_off_nm, demand.crank_torque_nm], axis=2) if hybrid
             else demand.crank_torque_nm[:, :, None])
    accessory = np.zeros_like(crank)
    if not hybrid:
        accessory[...] = powertrain.accessories.alternator_shaft_power_w / on_speed[:, :, None]
    required = crank + accessory

    on = mode_on[None, None, :]
    # Looked up only where the engine runs (half the lookups for a hybrid); zero where it is off.
    e_min, e_max = np.zeros_like(speed), np.zeros_like(speed)
    e_min[..., mode_on] = engine.min_torque_nm(speed[..., mode_on])
    e_max[..., mode_on] = engine.max_torque_nm(speed[..., mode_on])
    m_max = motor.max_torque_nm(speed) if motor is not None else np.zeros_like(speed)
    lo = np.maximum(-m_max, required - e_max)
    hi = np.minimum(m_max, np.maximum(required - e_min, 0.0))
    speed_ok = np.where(on, demand.engine_speed_ok[:, :, None], True)
    feasible = speed_ok & (lo <= hi)
    single = hi - lo <= 1e-9
    levels = np.where(feasible, np.where(single, 1, n_levels), 0).astype(np.int64)

    fraction = np.linspace(0.0, 1.0, n_levels) if n_levels > 1 else np.zeros(1)
    span = np.where(feasible & ~single, hi - lo, 0.0)
    if motor is not None:
        copper, speed_loss, accessory_w = motor.copper_loss_w_per_nm2, motor.speed_loss_w(speed), \
            powertrain.accessories.power_w
    else:
        copper, speed_loss, accessory_w = 0.0, np.zeros_like(speed), 0.0
    lowest = np.where(feasible, lo, 0.0)
    spans_zero = (lowest < 0.0) & (lowest + span > 0.0)
    zero_level = np.where(spans_zero, np.rint(-lowest / np.where(spans_zero, span, 1.0) * (n_levels - 1)),
                          -1).astype(np.int64)
    fuel, power = np.zeros((*levels.shape, n_levels)), np.zeros((*levels.shape, n_levels))
    _fill_controls(
        fuel, power, lowest, span, zero_level, levels, mode_on, e_min, required, speed, fraction, hybrid, copper,
        speed_loss, accessory_w,
        engine.fuel_speed_radps, engine.fuel_torque_nm, engine.fuel_rate_table_gps, engine.min_fuel_rate_gps,
        engine.fuel_cutoff_speed_radps, STEP_S)
    return StageTables(mode_on=mode_on, levels=levels, fraction=fraction, lowest_motor_torque_nm=lowest,
                       motor_torque_span_nm=span, zero_level=zero_level, engine_floor_torque_nm=e_min,
                       required_torque_nm=required,
                       fuel_g=fuel, battery_power_w=power, shaft_speed_radps=speed, crank_torque_nm=crank,
                       accessory_torque_nm=accessory)


@njit(cache=True, nogil=True, _nrt=False)
def _fill_controls(fuel, power, lo, span, zero_level, levels, mode_on, e_min, required, speed, fraction, hybrid,
                   copper, speed_loss, accessory_w, fuel_speed, fuel_torque, fuel_table, fuel_floor, cutoff_speed, dt):
    """Fuel over the step (eq. 10, 12) and battery power (eq. 13, 17a) of every distinct level into ``fuel`` and
    ``power`` (N, G, M, J, zeroed by the caller; zero beyond the levels); one pass, the fuel map's speed cell found
    once per step, gear and engine state. At closed throttle from ``cutoff_speed`` up (infinite unless deceleration
    fuel cut-off is on) the engine burns nothing."""
    n_steps, n_gears, n_modes = lo.shape
    for k in range(n_steps):
        for g in range(n_gears):
            for m in range(n_modes):
                if levels[k, g, m] == 0:
                    continue
                w = speed[k, g, m]
                i, wx = segment(fuel_speed, w)
                c = fuel_torque.size - 2
                for j in range(levels[k, g, m]):
                    tm = 0.0 if j == zero_level[k, g, m] else lo[k, g, m] + span[k, g, m] * fraction[j]
                    if mode_on[m]:
                        te = max(e_min[k, g, m], required[k, g, m] - tm)
                        # Engine torque falls as the level rises: walk down the torque axis, not search it.
                        while c > 0 and fuel_torque[c] > te:
                            c -= 1
                        wy = min(max((te - fuel_torque[c]) / (fuel_torque[c + 1] - fuel_torque[c]), 0.0), 1.0)
                        if te <= e_min[k, g, m] and w >= cutoff_speed:
                            fuel[k, g, m, j] = 0.0
                        else:
                            fuel[k, g, m, j] = max(bilinear(fuel_table, i, wx, c, wy), fuel_floor) * dt
                    if hybrid:
                        power[k, g, m, j] = electric_power(tm, w, copper, speed_loss[k, g, m]) + accessory_w


def restrict(tables: StageTables, allowed: np.ndarray) -> StageTables:
    """The same tables with only the controls where ``allowed`` (bool, N x G x M x J) is true.

    Per step, gear and engine state the levels from the first control allowed to the last one become levels
    0, 1, ...: the level spacing is uniform, so the range keeps its torques with its lowest level moved up, and the
    kernels do no work for controls outside it. A control taken out between two allowed ones gets a battery power
    no battery can deliver and an infeasible fuel cost: the optimiser treats it as it treats a control beyond the
    current limits, so a restricted solve is the exact optimum over the controls left. Such a control never
    dominates another (only controls within the current limits may), and among the controls left the fuel still
    never rises with the level, which the dominance pruning of the kernels relies on. A step, gear and engine
    state with no control left gets zero levels.
    """
    allowed = np.asarray(allowed, dtype=bool)
    if allowed.shape != tables.shape:
        raise ValueError(f"the mask has shape {allowed.shape}, the tables {tables.shape}")
    n_levels = tables.shape[3]
    level = np.arange(n_levels)
    keep = allowed & (level < tables.levels[..., None])
    some = keep.any(axis=3)
    first = np.where(some, np.argmax(keep, axis=3), 0)
    last = n_levels - 1 - np.argmax(keep[..., ::-1], axis=3)
    levels = np.where(some, last - first + 1, 0)
    source = np.minimum(first[..., None] + level, n_levels - 1)
    inside = level < levels[..., None]
    kept = inside & np.take_along_axis(keep, source, axis=3)

    def moved(table: np.ndarray, removed: float) -> np.ndarray:
        return np.where(kept, np.take_along_axis(table, source, axis=3), np.where(inside, removed, 0.0))

    zero_kept = some & (tables.zero_level >= first) & (tables.zero_level <= last)
    return replace(tables, levels=levels,
                   lowest_motor_torque_nm=tables.lowest_motor_torque_nm + tables.motor_torque_span_nm
                   * tables.fraction[first],
                   zero_level=np.where(zero_kept, tables.zero_level - first, -1),
                   fuel_g=moved(tables.fuel_g, INFEASIBLE),
                   battery_power_w=moved(tables.battery_power_w, UNREACHABLE_POWER_W))
