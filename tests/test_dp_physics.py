"""The hybrid's optimal traces obey the model: limits, battery energy balance, charge sustaining, fuel bookkeeping,
and the sanity of the results across motor sizes (issue 5, "Must show")."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from hevcore.components import default_machines
from hevcore.cycles import STEP_S
from hevcore.dp import solve
from hevcore.powertrain import configure

MOTORS_KW = default_machines().study_sizes_kw
TOLERANCE = 1e-9
"""Slack on limits: the traces are computed from the very functions that define the limits, so only rounding."""
TIGHT_BATTERY = {"battery_kwh": 0.3, "soc_min": 0.55, "soc_max": 0.65}
"""A small pack in a narrow window, so that the current limits and the SoC window bind on UDDS with 40 kW."""
CASES = {f"{trip}-{kw:g}kW": (trip, kw, None) for trip in ("udds", "hwfet", "urban") for kw in MOTORS_KW}
CASES["udds-40kW-tight-battery"] = ("udds", 40, TIGHT_BATTERY)


@pytest.fixture(scope="module", params=list(CASES))
def solution(request, optimum, trips, settings):
    trip, motor_kw, tight = CASES[request.param]
    if tight is None:
        return optimum(trip, motor_kw)
    car = configure(motor_kw, battery_kwh=tight["battery_kwh"])
    return solve(trips[trip].speed_mps, car,
                 dataclasses.replace(settings, soc_min=tight["soc_min"], soc_max=tight["soc_max"]))


def columns(trace, *names):
    return (trace[name].to_numpy() for name in names)


def test_trace_never_breaks_a_limit(solution):
    car, settings, trace = solution.powertrain, solution.settings, solution.trace
    engine, motor, battery = car.engine, car.motor, car.battery
    on, w_e, t_e, w_m, t_m, current, fuel_rate = columns(
        trace, "engine_on", "engine_speed_radps", "engine_torque_nm", "motor_speed_radps", "motor_torque_nm",
        "battery_current_a", "fuel_rate_gps")
    tol = TOLERANCE

    assert np.all((w_e[on] >= engine.idle_speed_radps - tol) & (w_e[on] <= engine.max_speed_radps + tol))
    assert np.all(t_e[on] >= engine.min_torque_nm(w_e[on]) - tol)
    assert np.all(t_e[on] <= engine.max_torque_nm(w_e[on]) + tol)
    assert np.all(fuel_rate[on] >= engine.min_fuel_rate_gps - tol)
    assert np.all((w_e[~on] == 0) & (t_e[~on] == 0) & (fuel_rate[~on] == 0))

    assert np.all(w_m[on] == w_e[on]), "the motor turns with the engine when it runs"
    assert np.all(np.abs(t_m) <= motor.max_torque_nm(w_m) + tol)

    assert np.all(np.isfinite(current))
    assert np.all((current <= battery.max_discharge_a + tol) & (current >= -battery.max_charge_a - tol))
    soc = np.append(trace["soc"].to_numpy(), solution.totals.soc_final)
    assert np.all((soc >= settings.soc_min - tol) & (soc <= settings.soc_max + tol))

    gear = trace["gear"].to_numpy()
    assert np.all((gear >= 1) & (gear <= car.gearbox.n_gears))
    assert np.all(np.abs(np.diff(np.concatenate([[1], gear]))) <= 1)
    # Engine and motor together deliver what the trip asks of the shaft; any surplus goes to the friction brakes.
    crank, = columns(trace, "crank_torque_nm")
    assert np.all(t_e + t_m >= crank - tol)


def test_battery_energy_balance_closes(solution):
    battery, trace = solution.powertrain.battery, solution.trace
    soc, current, terminal = columns(trace, "soc", "battery_current_a", "battery_power_w")
    open_circuit = battery.open_circuit_voltage_v(soc) * current
    joule = current**2 * battery.resistance_ohm(soc, terminal < 0)
    # Per step and over the trip: the cells' open-circuit power is what reaches the terminals plus the I^2 R loss.
    np.testing.assert_allclose(open_circuit, terminal + joule, rtol=1e-9, atol=1e-6)
    assert open_circuit.sum() * STEP_S == pytest.approx((terminal + joule).sum() * STEP_S, rel=1e-9, abs=1e-3)
    # Coulomb counting: the SoC the optimiser integrated moves by the trace's current over the capacity.
    samples = np.append(soc, solution.totals.soc_final)
    np.testing.assert_allclose(np.diff(samples), battery.soc_change(current, STEP_S), rtol=0, atol=1e-12)
    assert samples[-1] - samples[0] == pytest.approx(float(battery.soc_change(current.sum(), STEP_S)), abs=1e-10)


def test_totals_come_from_the_trace(solution):
    trace, totals, settings = solution.trace, solution.totals, solution.settings
    assert totals.soc_initial == settings.soc_initial
    assert totals.soc_final >= totals.soc_initial - 1e-4
    assert totals.engine_starts == int(trace["engine_start"].sum())
    burnt_g = trace["fuel_rate_gps"].sum() * STEP_S
    assert totals.fuel_g == pytest.approx(burnt_g + settings.start_penalty_g * totals.engine_starts, rel=1e-12)
    # The optimiser's own cost, summed from its stage tables, equals the trace's fuel plus the shift penalty.
    assert solution.objective_g == pytest.approx(totals.fuel_g + settings.shift_penalty_g * totals.gear_shifts,
                                                 rel=1e-9)


@pytest.mark.parametrize("trip", ["udds", "urban"])
def test_every_hybrid_burns_less_than_the_icev(optimum, trip):
    icev_g = optimum(trip, 0).totals.fuel_g
    fuel = {kw: optimum(trip, kw).totals.fuel_g for kw in MOTORS_KW}
    assert all(f < icev_g for f in fuel.values()), f"ICEV {icev_g:.1f} g, hybrids {fuel}"


@pytest.mark.parametrize("trip", ["udds", "urban"])
def test_more_motor_never_costs_more_than_half_a_percent(optimum, trip):
    fuel = [optimum(trip, kw).totals.fuel_g for kw in MOTORS_KW]
    worst = max(fuel[j] / fuel[i] - 1 for i in range(len(fuel)) for j in range(i + 1, len(fuel)))
    assert worst <= 0.005, f"fuel by motor size {dict(zip(MOTORS_KW, fuel))}: up to {100 * worst:.2f} % more"
