"""Simple feasible strategies on the same model, against which the optimum is checked.

* A speed-based shift schedule for the baseline car: the gear follows the vehicle speed through fixed
  thresholds, one gear step per second at most, capped by the highest gear that can carry the next few seconds
  (a kick-down), and held or shifted by one when the scheduled gear cannot carry the step.
* A rule-based hybrid controller: the same schedule; engine off at standstill and while braking, with all the
  braking the motor and battery can take regenerated; otherwise the motor assists or charges by a thermostat
  on state of charge.

Both choose among the stage tables' controls, so the forward simulation and every reported number come from
exactly the model the dynamic programme optimises.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hevcore.cycles.drive_cycle import STEP_S
from hevcore.dp.settings import ControlSettings
from hevcore.dp.solver import Solution, set_up, summarise
from hevcore.dp.stage_tables import ENGINE_OFF, ENGINE_ON
from hevcore.dp.trace import simulate_trace
from hevcore.errors import InfeasibleError
from hevcore.powertrain.configuration import Powertrain


@dataclass(frozen=True)
class ShiftSchedule:
    """Upshift speeds, m/s: gear n + 1 is scheduled from ``upshift_mps[n - 1]`` up; kick-down looks this many
    seconds ahead."""

    upshift_mps: tuple[float, ...] = (15 / 3.6, 25 / 3.6, 40 / 3.6, 55 / 3.6, 70 / 3.6)
    look_ahead_s: int = 4

    def gear_index(self, speed_mps: float) -> int:
        return int(np.searchsorted(self.upshift_mps, speed_mps, side="right"))


@dataclass(frozen=True)
class Thermostat:
    """SoC thresholds of the rule-based hybrid: assist above ``assist_above``, charge below ``charge_below``."""

    charge_below: float = 0.58
    assist_above: float = 0.62


def _next_gear(schedule: ShiftSchedule, speed: float, previous: int, feasible: np.ndarray, ceiling: int) -> int:
    target = min(schedule.gear_index(speed), ceiling)
    step = int(np.sign(target - previous))
    for gear in (previous + step, previous, previous - 1, previous + 1):
        if 0 <= gear < feasible.size and feasible[gear]:
            return gear
    return -1


def simulate_rules(speed_mps: np.ndarray, powertrain: Powertrain, settings: ControlSettings,
                   schedule: ShiftSchedule = ShiftSchedule(), thermostat: Thermostat = Thermostat()) -> Solution:
    """Drive the trip by the rules above and simulate it on the optimiser's model.

    Raises
    ------
    InfeasibleError
        If at some step no gear within one step of the last can follow the trip, or the battery leaves its window.
    """
    problem = set_up(speed_mps, powertrain, settings)
    tables, demand = problem.tables, problem.demand
    n = demand.n_steps
    gears = np.zeros(n, np.int64)
    modes = np.zeros(n, np.int64)
    levels = np.zeros(n, np.int64)
    soc = np.empty(n + 1)
    soc[0] = settings.soc_initial
    battery = powertrain.battery
    gear, mode = 0, problem.initial_mode
    usable = tables.levels.max(axis=2) > 0
    highest = np.where(usable.any(axis=1), tables.levels.shape[1] - 1 - np.argmax(usable[:, ::-1], axis=1), 0)
    for k in range(n):
        ceiling = int(highest[k:k + schedule.look_ahead_s].min())
        gear = _next_gear(schedule, demand.speed_mps[k], gear, usable[k], ceiling)
        if gear < 0:
            raise InfeasibleError(f"the shift schedule finds no gear at t = {k} s")
        mode, level = (0, 0) if battery is None else _hybrid_choice(k, gear, mode, soc[k], tables, demand,
                                                                   battery, settings, thermostat)
        gears[k], modes[k], levels[k] = gear, mode, level
        if battery is None:
            soc[k + 1] = soc[k]
            continue
        start = tables.mode_on[mode] and not tables.mode_on[modes[k - 1] if k else problem.initial_mode]
        power = tables.battery_power_w[k, gear, mode, level] + start * settings.start_energy_j / STEP_S
        current = float(battery.current_a(power, soc[k]))
        if not np.isfinite(current) or not -battery.max_charge_a <= current <= battery.max_discharge_a:
            raise InfeasibleError(f"the rule-based controller exceeds the battery's limits at t = {k} s")
        soc[k + 1] = soc[k] + float(battery.soc_change(current, STEP_S))
    trace = simulate_trace(demand, tables, gears, modes, levels, soc, powertrain, settings, problem.initial_mode)
    totals = summarise(trace, powertrain, settings)
    objective = totals.fuel_g + settings.shift_penalty_g * totals.gear_shifts
    return Solution(powertrain, settings, trace, totals, objective, 0.0, 0.0, 0.0)


def _hybrid_choice(k, gear, mode, soc, tables, demand, battery, settings, thermostat):
    """Engine state and torque level of the rule-based hybrid at one step."""
    n_off, n_on = tables.levels[k, gear, ENGINE_OFF], tables.levels[k, gear, ENGINE_ON]
    crank = tables.crank_torque_nm[k, gear, ENGINE_OFF]
    # Power a level asks of the battery, and whether the pack and window can take it.
    def fits(m, j):
        p = tables.battery_power_w[k, gear, m, j]
        current = float(battery.current_a(p, soc))
        nxt = soc + float(battery.soc_change(current, STEP_S))
        return (np.isfinite(current) and -battery.max_charge_a <= current <= battery.max_discharge_a
                and settings.soc_min <= nxt <= settings.soc_max)

    if demand.speed_mps[k] == 0.0 or crank <= 0.0:
        # Standstill or braking: engine off, regenerating as much as fits (levels run from most to none).
        for j in range(n_off):
            if fits(ENGINE_OFF, j):
                return ENGINE_OFF, j
    if n_on == 0:
        for j in range(n_off):
            if fits(ENGINE_OFF, j):
                return ENGINE_OFF, j
        raise InfeasibleError(f"the rule-based controller finds no feasible control at t = {k} s")
    motor = tables.motor_torque_nm(k, gear, ENGINE_ON, np.arange(n_on))
    if soc > thermostat.assist_above:
        order = np.argsort(-motor)
    elif soc < thermostat.charge_below:
        order = np.argsort(motor)
    else:
        order = np.argsort(np.abs(motor))
    for j in order:
        if fits(ENGINE_ON, int(j)):
            return ENGINE_ON, int(j)
    raise InfeasibleError(f"the rule-based controller finds no feasible control at t = {k} s")
