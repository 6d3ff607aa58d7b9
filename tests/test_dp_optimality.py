"""The hybrid's dynamic programme is optimal: exhaustive enumeration, grid refinement, the NumPy oracle, the rules.

Certified against enumeration on tiny problems, converged in its grids, in agreement with the
plain NumPy implementation of the same DP, and never worse than the rule-based controller on the same model.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
import pytest

from hevcore.control import rule
from hevcore.cycles import STEP_S, get_cycle
from hevcore.dp import solve
from hevcore.dp.kernel_inputs import grid_battery
from hevcore.dp.solver import set_up
from hevcore.powertrain import configure, hybrid
from tests.oracles.numpy_dp import numpy_solve

FINE_SOC_CELL = 1e-5
"""SoC grid spacing at which the DP must find the enumeration's optimum (0.04 Wh of the 1.2 kWh pack)."""
COARSE_SOC_CELL = 1e-3
"""The reference problem's spacing (401 points over 0.4-0.8)."""
FIRST_HILLS = slice(0, 161)
"""UDDS's first 160 s: idle, two launches, a stop, and the first long hill's climb; short enough for the
literal NumPy DP (tens of milliseconds a step)."""


# --- Exhaustive enumeration on the exact model ---------------------------------------------------------------------

def transition(tables, battery, settings, k, gear_prev, mode_prev, soc, gear, mode, level):
    """One step of the exact model for arrays of previous states and controls (all broadcast together).

    Stage cost from the stage tables (fuel + alpha per gear step + beta per start), next SoC from the battery's own
    methods at the continuous SoC (eq. 17-19, the start's energy drawn in its step), and whether the control is
    allowed: a gear that exists and can follow the step, a torque level the tables list, a current the pack can
    deliver within its limits, and a next SoC within the window.
    """
    n_gears = tables.levels.shape[1]
    g = np.clip(gear, 0, n_gears - 1)
    ok = (gear == g) & (level < tables.levels[k, g, mode])
    start = tables.mode_on[mode] & ~tables.mode_on[mode_prev]
    power = tables.battery_power_w[k, g, mode, level] + start * settings.start_energy_j / STEP_S
    current = battery.current_a(power, soc)
    ok &= np.isfinite(current) & (current <= battery.max_discharge_a) & (current >= -battery.max_charge_a)
    new_soc = soc + battery.soc_change(np.where(ok, current, 0.0), STEP_S)
    ok &= (new_soc >= settings.soc_min) & (new_soc <= settings.soc_max)
    cost = (tables.fuel_g[k, g, mode, level] + settings.shift_penalty_g * np.abs(gear - gear_prev)
            + settings.start_penalty_g * start)
    return cost, new_soc, ok


@dataclass(frozen=True)
class Enumeration:
    best_g: float
    gears: np.ndarray
    modes: np.ndarray
    levels: np.ndarray
    sequences: int
    """Complete control sequences that respect every limit at every step (the terminal constraint aside)."""
    charge_sustaining: int
    """Of those, the ones that end at or above the initial SoC."""


def enumerate_sequences(tables, battery, settings, initial_mode: int) -> Enumeration:
    """The cheapest of all control sequences (shift -1/0/+1, engine state, torque level at every step), from 1st
    gear and ``initial_mode``, found by trying every one of them. A prefix that already breaks a limit is not
    extended; no two sequences are ever merged."""
    n_steps, _, n_modes, n_levels = tables.shape
    shift, mode, level = (a.ravel() for a in np.meshgrid([-1, 0, 1], np.arange(n_modes), np.arange(n_levels),
                                                          indexing="ij"))
    gear_now, mode_now = np.array([0]), np.array([initial_mode])
    soc, cost = np.array([settings.soc_initial]), np.zeros(1)
    steps = []
    for k in range(n_steps):
        g = gear_now[:, None] + shift[None, :]
        m, j = np.broadcast_to(mode, g.shape), np.broadcast_to(level, g.shape)
        stage, new_soc, ok = transition(tables, battery, settings, k, gear_now[:, None], mode_now[:, None],
                                        soc[:, None], g, m, j)
        parent, control = np.nonzero(ok)
        steps.append((parent, g[ok], m[ok], j[ok]))
        gear_now, mode_now, soc, cost = g[ok], m[ok], new_soc[ok], (cost[:, None] + stage)[ok]
    sustaining = soc >= settings.soc_initial
    assert sustaining.any(), "no sequence of the tiny problem ends charge sustaining"
    path = int(np.argmin(np.where(sustaining, cost, np.inf)))
    chosen = []
    for parent, g, m, j in reversed(steps):
        chosen.append((g[path], m[path], j[path]))
        path = parent[path]
    gears, modes, levels = (np.array(c) for c in zip(*reversed(chosen)))
    return Enumeration(float(cost[sustaining].min()), gears, modes, levels, int(cost.size), int(sustaining.sum()))


def controls_of(solution, tables):
    """Gear, engine-state and torque-level indices of a solution, read back from its trace (exact torque match)."""
    trace = solution.trace
    k = np.arange(len(trace))
    gears = trace["gear"].to_numpy() - 1
    modes = trace["engine_on"].to_numpy().astype(np.int64)
    assert tables.mode_on.tolist() == [False, True]
    candidates = tables.motor_torque_nm(k[:, None], gears[:, None], modes[:, None], np.arange(tables.shape[3]))
    candidates = np.where(np.arange(tables.shape[3]) < tables.levels[k, gears, modes][:, None], candidates, np.inf)
    miss = np.abs(candidates - trace["motor_torque_nm"].to_numpy()[:, None])
    assert np.all(miss.min(axis=1) <= 1e-9), "the trace's motor torque is not one of the tabulated levels"
    return gears, modes, miss.argmin(axis=1)


def replay(tables, battery, settings, initial_mode, gears, modes, levels):
    """Cost, SoC at every sample and feasibility of one control sequence on the exact model."""
    soc, cost, feasible = [settings.soc_initial], 0.0, True
    gear_prev, mode_prev = 0, initial_mode
    for k, (g, m, j) in enumerate(zip(gears, modes, levels)):
        stage, new_soc, ok = transition(tables, battery, settings, k, gear_prev, mode_prev, soc[-1], g, m, j)
        cost, feasible = cost + float(stage), feasible and bool(ok)
        soc.append(float(new_soc))
        gear_prev, mode_prev = g, m
    return cost, np.array(soc), feasible and soc[-1] >= settings.soc_initial


def grid(settings, cell):
    """The settings with a SoC grid of spacing ``cell`` over their window (which keeps the start on the grid)."""
    return dataclasses.replace(settings, soc_points=int(round((settings.soc_max - settings.soc_min) / cell)) + 1)


TINY_PROBLEMS = {
    # Five steps from standstill to 14 km/h: when to start the engine, and what the motor does until then.
    "launch-12kW": (slice(18, 24), 12, {}),
    # Five steps of acceleration from 24 km/h with the big motor, a 1.2-point SoC window and the pack's current
    # limits in play: gear, engine state and torque split all matter.
    "accelerate-40kW-narrow-window": (slice(40, 46), 40, {"soc_min": 0.598, "soc_max": 0.61}),
}


@pytest.fixture(scope="module", params=list(TINY_PROBLEMS))
def tiny(request, udds, settings):
    """A tiny problem (5 torque levels), its stage tables and its exhaustive optimum."""
    steps, motor_kw, window = TINY_PROBLEMS[request.param]
    speed = udds.speed_mps[steps]
    car = hybrid(motor_kw)
    problem_settings = dataclasses.replace(settings, torque_levels=5, **window)
    problem = set_up(speed, car, problem_settings)
    optimum = enumerate_sequences(problem.tables, car.battery, problem_settings, problem.initial_mode)
    return speed, car, problem_settings, problem, optimum


def test_exhaustive_optimum_is_a_real_choice(tiny):
    *_, optimum = tiny
    # The problem is not degenerate: many sequences are feasible, and not all of them end charge sustaining.
    assert optimum.sequences > 10_000
    assert 0 < optimum.charge_sustaining < optimum.sequences


@pytest.mark.parametrize("cell", [COARSE_SOC_CELL, FINE_SOC_CELL], ids=["coarse", "fine"])
def test_dp_sequence_is_feasible_and_costs_what_it_reports(tiny, cell):
    speed, car, problem_settings, problem, optimum = tiny
    solution = solve(speed, car, grid(problem_settings, cell))
    gears, modes, levels = controls_of(solution, problem.tables)
    cost, soc, feasible = replay(problem.tables, car.battery, problem_settings, problem.initial_mode, gears, modes,
                                 levels)
    assert feasible
    assert solution.objective_g == pytest.approx(cost, rel=1e-12, abs=1e-12)
    np.testing.assert_allclose(np.append(solution.trace["soc"], solution.totals.soc_final), soc, rtol=0, atol=1e-12)
    # A feasible sequence costed exactly can never beat the exhaustive optimum.
    assert solution.objective_g >= optimum.best_g - 1e-9


def test_dp_equals_exhaustive_enumeration_on_a_fine_soc_grid(tiny):
    """The DP approximates its cost-to-go between SoC grid points: linear interpolation (which also rules out the
    cells next to a constraint) and the kernels' shortcuts within 1e-3 of a cell. Its forward pass costs the chosen
    sequence exactly, so once that error, of the order of the fuel worth of one cell (about 4 mg at 1e-5 of the
    1.2 kWh pack), is below the cost gap between the best and the next-best sequence (tens of milligrams here), the
    DP's optimum is the true one to rounding: 1e-9 g is asserted. On the reference problem's grid (1e-3 per cell;
    one kilowatt for one step moves the SoC by about a quarter of a cell) five steps are too few for that, and the
    DP is only asserted never to beat the optimum (above)."""
    speed, car, problem_settings, _, optimum = tiny
    solution = solve(speed, car, grid(problem_settings, FINE_SOC_CELL))
    assert solution.objective_g == pytest.approx(optimum.best_g, rel=0, abs=1e-9)


# --- Grids, oracle and rules on whole trips -------------------------------------------------------------------------

@pytest.mark.parametrize("motor_kw", [12, 40])
def test_grid_refinement_converges(udds, settings, motor_kw):
    car = hybrid(motor_kw)
    reference = solve(udds.speed_mps, car, dataclasses.replace(settings, soc_points=401, torque_levels=41))
    refined = solve(udds.speed_mps, car, dataclasses.replace(settings, soc_points=801, torque_levels=81))
    change = abs(reference.totals.fuel_g - refined.totals.fuel_g) / refined.totals.fuel_g
    assert change <= 0.003, f"401 x 41 -> 801 x 81 changes the fuel by {100 * change:.3f} %"


def _relative_gap(speed, car, settings) -> float:
    compiled = solve(speed, car, settings)
    oracle = numpy_solve(speed, car, settings)
    return abs(compiled.objective_g - oracle.objective_g) / oracle.objective_g


@pytest.mark.slow
@pytest.mark.parametrize("motor_kw", [12, 40])
def test_numpy_oracle_agrees(udds, settings, motor_kw):
    """The same DP in plain NumPy, state by state and control by control, is the oracle: optimal costs within
    0.1 % (the full reference problem is compared by benchmarks/bench_dp.py)."""
    gap = _relative_gap(udds.speed_mps[FIRST_HILLS], hybrid(motor_kw), settings)
    assert gap <= 1e-3, f"compiled and NumPy optima differ by {100 * gap:.4f} %"


@pytest.mark.slow
def test_numpy_oracle_agrees_where_the_path_meets_the_window_edge(settings):
    """A 30-minute real trip with the 5 kW motor whose optimum runs along the bottom of the SoC window: there a
    single-precision landing fraction next to the infeasible padding once cancelled the cost-to-go to nothing, and
    the compiled optimum came out 6.7 % above the oracle's (a path drained to 0.40 SoC instead of 0.58)."""
    trip = get_cycle("cmap-4113492_1-t01")
    gap = _relative_gap(trip.speed_mps, hybrid(5), settings)
    assert gap <= 1e-6, f"compiled and NumPy optima differ by {100 * gap:.4f} %"


@pytest.mark.slow
def test_numpy_oracle_agrees_where_regeneration_exceeds_a_small_packs_charge_limit(settings):
    """The 40 kW motor on a 0.6 kWh pack over US06's first 200 s regenerates more than the pack takes, and with a
    start's power added some of those levels come within the limit: they exist for a landing with a start and not
    without, where the kernels relax a start only where W without one says it could win. The optima agree."""
    speed, car = get_cycle("us06").speed_mps[:200], hybrid(40, battery_kwh=0.6)
    inputs = set_up(speed, car, settings).inputs
    cells = grid_battery(inputs.battery, inputs.grid)
    stages = inputs.stages
    used = stages.levels[..., None] > np.arange(stages.battery_power_w.shape[3])
    power = stages.battery_power_w[:, :, stages.mode_on][used[:, :, stages.mode_on]]
    brought_within = (power < cells.min_power_all_w) & (power + inputs.penalties.start_power_w
                                                          >= cells.min_power_w.min())
    assert np.count_nonzero(brought_within) > 100, "the case this test is for does not arise"
    gap = _relative_gap(speed, car, settings)
    assert gap <= 1e-9, f"compiled and NumPy optima differ by {100 * gap:.6f} %"


@pytest.mark.parametrize("motor_kw", [5, 12, 40])
@pytest.mark.parametrize("trip", ["udds", "hwfet", "urban"])
def test_never_worse_than_the_rule_based_controller(trips, optimum, settings, trip, motor_kw):
    # Where the rules end below the initial SoC they have borrowed energy the DP may not; that only favours them.
    rules = rule(trips[trip].speed_mps, configure(motor_kw), settings)
    best = optimum(trip, motor_kw)
    assert best.objective_g <= rules.objective_g
    assert best.totals.fuel_g <= rules.totals.fuel_g
