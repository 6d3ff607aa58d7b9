"""The How it works figures: the Sankey diagrams show the energy balance without loops and leave out only the
smallest flows; the guided sequence's bars are the steps' fuel."""

from __future__ import annotations

from collections import defaultdict

import numpy as np
import pytest

from dashboard import teaching_figures as tf
from hevcore.analysis.energy_flows import energy_flows
from hevcore.analysis.mechanisms import STEP_NAMES


@pytest.mark.parametrize("motor_kw", [0, 12, 40])
def test_shown_flows_run_one_way_and_keep_the_balance(optimum, motor_kw):
    flows = energy_flows(optimum("urban", motor_kw))
    shown = tf.shown_flows(flows)
    # No loops: repeatedly removing nodes without an inflow empties the graph.
    links = set(shown)
    nodes = {n for link in links for n in link}
    while nodes:
        sources = {n for n in nodes if not any(t == n for _, t in links)}
        assert sources, f"a loop among {sorted(nodes)}"
        nodes -= sources
        links = {(s, t) for s, t in links if s not in sources}
    into, out = defaultdict(float), defaultdict(float)
    for (source, target), j in shown.items():
        out[source] += j
        into[target] += j
    left_out = sum(f.j for f in flows.flows) - sum(shown.values())
    assert 0 <= left_out
    # A node's balance is off by no more than the flows left out (each under SMALLEST_SHOWN of the fuel).
    for node in ("Engine", "Driveline", "Wheels", "Kinetic energy"):
        assert abs(into[node] - out[node]) <= 3 * tf.SMALLEST_SHOWN * flows.fuel_j, node
    assert out["Fuel"] == pytest.approx(flows.fuel_j, rel=0.01)


def test_step_figures(optimum):
    fuel = [900.0, 880.0, 810.0, 715.0, 643.0]
    fig = tf.step_fuel_figure(STEP_NAMES, fuel, 2, 12.0)
    (bars,) = fig.data
    assert list(bars.y) == fuel and bars.x[0] == "1. ICEV"
    assert [c.startswith("rgba") for c in bars.marker.color] == [False, False, False, True, True]
    trace = optimum("udds", 12).trace
    fig = tf.step_trace_figure(trace, "#2ca02c")
    assert [t.name for t in fig.data] == ["speed", "engine running", "motor drives", "motor brakes or charges"]
    assert max(fig.data[2].y) > 0 and min(fig.data[3].y) < 0


def test_the_cost_to_go_map_is_the_solves_thinned_for_drawing(urban_trip):
    from dashboard.teaching import MAP_COLUMNS, MAP_ROWS, cost_map_table, thinned
    from hevcore.dp import solve
    from hevcore.dp.decision import explain_decision, path_cost_to_go
    from hevcore.powertrain import hybrid

    kept = solve(urban_trip.speed_mps, hybrid(12), keep_cost_to_go=True)
    full = path_cost_to_go(kept)
    drawn = thinned(full)
    assert drawn.seconds.size <= MAP_COLUMNS and drawn.soc.size <= MAP_ROWS
    assert drawn.seconds[0] == 0 and drawn.soc[0] == full.soc[0]
    every = int(drawn.seconds[1] - drawn.seconds[0])
    np.testing.assert_allclose(drawn.value_g, full.value_g[::every, ::4], rtol=1e-6)
    np.testing.assert_array_equal(drawn.path_soc, full.path_soc)  # the path keeps every second
    fig = tf.decision_figure(drawn, explain_decision(kept, 300))
    heat, path, marker = fig.data[:3]
    np.testing.assert_allclose(np.asarray(heat.z), drawn.value_g.T)
    # Evenly spaced cells given as start and step (plotly.js then draws the map as one image), at the map's points.
    assert heat.x is None and heat.y is None
    np.testing.assert_allclose(heat.x0 + heat.dx * np.arange(drawn.seconds.size), drawn.seconds)
    np.testing.assert_allclose(heat.y0 + heat.dy * np.arange(drawn.soc.size), 100 * drawn.soc, rtol=1e-12)
    assert list(marker.x) == [300] and marker.y[0] == pytest.approx(100 * full.path_soc[300])
    assert path.y.size == full.path_soc.size
    table = cost_map_table(drawn)
    assert len(table) == drawn.value_g.size and table["cost_to_go_g"].max() == pytest.approx(np.nanmax(drawn.value_g))


def test_the_decision_chart_draws_every_candidate_and_the_runners_up(udds):
    from hevcore.dp import solve
    from hevcore.dp.decision import explain_decision
    from hevcore.powertrain import hybrid

    from hevcore.dp.decision import path_cost_to_go

    kept = solve(udds.speed_mps, hybrid(12), keep_cost_to_go=True)
    decision = explain_decision(kept, 200)
    fig = tf.decision_figure(path_cost_to_go(kept), decision)
    lines = [t for t in fig.data if t.type == "scatter" and t.xaxis == "x2" and t.name != "the choice"]
    assert sum(len(t.x) for t in lines) == len(decision.candidates)
    assert min(min(t.y) for t in lines) == pytest.approx(0.0)  # the winner costs nothing extra
    (star,) = [t for t in fig.data if t.name == "the choice"]
    assert star.x[0] == decision.winner.motor_torque_nm
    (bars,) = [t for t in fig.data if t.type == "bar"]
    assert list(bars.y) == [a.kind for a in decision.alternatives]
    for value, text, alternative in zip(bars.x, bars.text, decision.alternatives, strict=True):
        if alternative.candidate is None:
            assert text == "not possible" and value == 0
        else:
            assert value == pytest.approx(alternative.extra_cost_g) and text.startswith("+")


def test_heat_map_cells_are_a_start_and_a_step_only_where_evenly_spaced():
    assert tf._cell_centres("x", np.arange(0.0, 20.0, 4.0)) == {"x0": 0.0, "dx": 4.0}
    uneven = tf._cell_centres("y", np.array([40.0, 40.4, 41.2]))
    assert list(uneven) == ["y"] and list(uneven["y"]) == [40.0, 40.4, 41.2]
    assert list(tf._cell_centres("x", np.array([3.0]))) == ["x"]  # one cell has no step
