"""Figures of the How it works page, sized for a classroom projector: where the fuel's energy goes (Sankey
diagrams of ``hevcore.analysis.energy_flows``), the hybrid's saving step by step (``hevcore.analysis.mechanisms``),
and how the optimiser decides: its cost-to-go over time and SoC, and the controls it weighs at one second
(``hevcore.dp.decision``).

Pure functions: data in, ``go.Figure`` out, no streamlit, no physics.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Sequence

import numpy as np
import pandas as pd
import plotly.graph_objects as go
from plotly.subplots import make_subplots

from dashboard.figures import sankey_layout
from dashboard.figures.frame import TICK_LABELS
from dashboard.style import (AXIS, BLUE, GREY, PURPLE, QUANTITY_COLOURS, SEQUENTIAL, SKY_BLUE, SOURCE_COLOURS,
                             VERMILLION, grams, powertrain_colour)
from hevcore.analysis import energy_flows as ef
from hevcore.dp.decision import Decision, PathCostToGo
from hevcore.units import KMH_PER_MPS, PERCENT

FONT_PX = 18
"""Text size of these figures: readable from the back of a classroom."""
SMALLEST_SHOWN = 0.005
"""Flows under this share of the fuel's energy are left out of the pictures (they are in the numbers)."""
LABELLED = 0.01
"""Nodes under this share of the fuel's energy carry no label (their hover still names them)."""
SANKEY_FIGURE_PX = 1000
"""Height of the figure of the two Sankey diagrams."""
NODE_PAD_PX, NODE_PX = 18, 20
"""Space between the nodes of a Sankey diagram's column, and their width."""

LOSS_GREY, DRIVELINE_GREY = "#c8c8c8", "#8c8c8c"
ROAD, KINETIC, BRAKES = BLUE, SKY_BLUE, VERMILLION
ACCESSORY = PURPLE
ENGINE, ELECTRIC = QUANTITY_COLOURS["engine"], QUANTITY_COLOURS["motor"]
PATH = VERMILLION
"""The optimal path and the chosen control: reads on every colour of the cost-to-go's scale."""

DRIVELINE, DRIVELINE_LOSSES, ELECTRIC_LOSSES = "Driveline", "Driveline losses", "Electrical losses"
CHARGED, KINETIC_NET_OUT, KINETIC_NET_IN = "Battery charged", "Kinetic energy, net gain", "Kinetic energy, net loss"
SHOWN_AS = {ef.SHAFT: DRIVELINE, ef.CONVERTER: DRIVELINE, ef.GEARBOX: DRIVELINE,
            ef.CONVERTER_LOSSES: DRIVELINE_LOSSES, ef.GEARBOX_LOSSES: DRIVELINE_LOSSES,
            ef.MOTOR_LOSSES: ELECTRIC_LOSSES, ef.BATTERY_LOSSES: ELECTRIC_LOSSES,
            ef.ALTERNATOR_LOSSES: ELECTRIC_LOSSES, ef.BRAKING: ef.KINETIC,
            ef.KINETIC_GAINED: KINETIC_NET_OUT, ef.KINETIC_GIVEN: KINETIC_NET_IN}
"""The pictures merge the driveline's shafts into one node and its losses into two, and show braking as the kinetic
energy leaving the car. The battery appears twice: what the generator puts in is drawn on the right ("Battery
charged"), what the battery gives out on the left, so that no flow runs backwards."""

UNLABELLED = {CHARGED}
"""Named by hover only: the generator's node, in the column before, says where its energy goes, and two labels
there would overlap."""

COLOURS = {ef.FUEL: ENGINE, ef.BATTERY: ELECTRIC, ef.BATTERY_DRAWN: ELECTRIC, KINETIC_NET_IN: KINETIC,
           ef.ENGINE: ENGINE, ef.MOTOR: ELECTRIC, DRIVELINE: DRIVELINE_GREY, ef.WHEELS: DRIVELINE_GREY,
           ef.ALTERNATOR: ACCESSORY, ef.KINETIC: KINETIC, ef.GENERATOR: ELECTRIC,
           ef.ENGINE_LOSSES: LOSS_GREY, DRIVELINE_LOSSES: LOSS_GREY, ELECTRIC_LOSSES: LOSS_GREY, ef.STARTS: LOSS_GREY,
           ef.AERO: ROAD, ef.ROLLING: ROAD, ef.FRICTION_BRAKES: BRAKES, ef.ACCESSORIES: ACCESSORY,
           CHARGED: ELECTRIC, ef.BATTERY_STORED: ELECTRIC, KINETIC_NET_OUT: KINETIC}
"""Every node the pictures may show, in the order plotly is given them, and its colour."""


def _large(fig: go.Figure) -> go.Figure:
    """Projector-sized text everywhere: axis titles and ticks, legend, hover (the dashboard's theme sets its own
    smaller sizes per axis, which a figure-wide font would not override)."""
    fig.update_xaxes(tickfont={"size": FONT_PX - 2}, title_font={"size": FONT_PX}, **TICK_LABELS)
    fig.update_yaxes(tickfont={"size": FONT_PX - 2}, title_font={"size": FONT_PX}, **TICK_LABELS)
    fig.update_layout(font={"size": FONT_PX}, legend_font={"size": FONT_PX}, hoverlabel_font={"size": FONT_PX})
    return fig


def _rgba(colour: str, alpha: float) -> str:
    red, green, blue = (int(colour[i:i + 2], 16) for i in (1, 3, 5))
    return f"rgba({red}, {green}, {blue}, {alpha})"


def shown_flows(flows: ef.EnergyFlows) -> dict[tuple[str, str], float]:
    """The flows as the pictures show them (merged as ``SHOWN_AS`` says, the smallest left out), J."""
    shown: dict[tuple[str, str], float] = defaultdict(float)
    for f in flows.flows:
        source = SHOWN_AS.get(f.source, f.source)
        target = CHARGED if f.target == ef.BATTERY else SHOWN_AS.get(f.target, f.target)
        if source != target:
            shown[source, target] += f.j
    return {link: j for link, j in shown.items() if j >= SMALLEST_SHOWN * flows.fuel_j}


def sankey_nodes(links: dict[tuple[str, str], float]) -> list[str]:
    """The nodes of the shown flows (``shown_flows``), in the order plotly is given them."""
    return sorted({name for link in links for name in link}, key=list(COLOURS).index)


def sankey_trace(flows: ef.EnergyFlows, domain: dict, height_px: float) -> go.Sankey:
    """One trip's energy flows as a Sankey diagram ``height_px`` high; node labels give each part's share of the
    fuel's energy, and the nodes are placed so that the labels keep apart (``dashboard.figures.sankey_layout``)."""
    links = shown_flows(flows)
    nodes = sankey_nodes(links)
    index = {name: i for i, name in enumerate(nodes)}
    size = sankey_layout.node_sizes(nodes, links)
    share = {name: size[name] / flows.fuel_j for name in nodes}
    labels = [f"{name} {PERCENT * share[name]:.0f} %" if share[name] >= LABELLED and name not in UNLABELLED else ""
              for name in nodes]
    x, y = sankey_layout.node_positions(nodes, links, labels, height_px, NODE_PAD_PX, FONT_PX, NODE_PX)
    return go.Sankey(
        domain=domain, arrangement="snap", valueformat=".0f", valuesuffix=" kJ",
        node={"label": labels, "x": x, "y": y, "color": [COLOURS[name] for name in nodes], "pad": NODE_PAD_PX,
              "thickness": NODE_PX, "line": {"width": 0},
              "customdata": [f"{name}, {PERCENT * share[name]:.1f} % of the fuel" for name in nodes],
              "hovertemplate": "%{customdata}: %{value}<extra></extra>"},
        link={"source": [index[s] for s, _ in links], "target": [index[t] for _, t in links],
              "value": [j / 1e3 for j in links.values()],
              "color": [_rgba(COLOURS[s], 0.42) for s, _ in links]},
        textfont={"size": FONT_PX, "color": "#1a1a1a"})


def energy_sankey_figure(icev: ef.EnergyFlows, hybrid: ef.EnergyFlows, hybrid_name: str) -> go.Figure:
    """The ICEV's energy flows above the hybrid's on the same trip, each diagram's height in proportion to its
    fuel (approximately: plotly fits a diagram to its panel by its tallest column)."""
    scale = hybrid.fuel_j / icev.fuel_j
    top, gap = 0.47, 0.06
    margin = {"l": 10, "r": 10, "t": 40, "b": 10}
    plot_px = SANKEY_FIGURE_PX - margin["t"] - margin["b"]
    fig = go.Figure([sankey_trace(icev, {"x": [0, 1], "y": [1 - top, 1]}, top * plot_px),
                     sankey_trace(hybrid, {"x": [0, 1], "y": [top * (1 - scale), top]}, top * scale * plot_px)])
    for y, name, flows in ((1.0, "ICEV", icev), (top + gap / 3, hybrid_name, hybrid)):
        fig.add_annotation(text=f"<b>{name}</b>: fuel {flows.fuel_j / 1e6:.1f} MJ", x=0, y=y, xref="paper",
                           yref="paper", xanchor="left", yanchor="bottom", showarrow=False,
                           font={"size": FONT_PX + 2})
    fig.update_layout(height=SANKEY_FIGURE_PX, margin=margin)
    return _large(fig)


def step_colours(names: Sequence[str], motor_kw: float) -> list[str]:
    """A colour per mechanism step: the ICEV's, grey for the motor as alternator, then each source's colour."""
    return [powertrain_colour(0.0), DRIVELINE_GREY, SOURCE_COLOURS["start_stop_pct"], SOURCE_COLOURS["regen_pct"],
            powertrain_colour(motor_kw)][:len(names)]


def step_fuel_figure(names: Sequence[str], fuel_g: Sequence[float], step: int, motor_kw: float) -> go.Figure:
    """The fuel of each step of the guided sequence, the steps up to ``step`` in colour, the rest faded; each bar
    says how much less than the ICEV it burns."""
    colours = step_colours(names, motor_kw)
    shown = [c if i <= step else _rgba(c, 0.18) for i, c in enumerate(colours)]
    saving = [PERCENT * (fuel_g[0] - f) / fuel_g[0] for f in fuel_g]
    text = [f"{f:.0f} g" if i == 0 else f"{f:.0f} g<br>{-s:+.1f} %" for i, (f, s) in enumerate(zip(fuel_g, saving))]
    labels = [f"{i + 1}. {name}" for i, name in enumerate(names)]
    fig = go.Figure(go.Bar(x=labels, y=list(fuel_g), marker={"color": shown}, text=text, textposition="outside",
                           textfont={"size": FONT_PX}, cliponaxis=False,
                           hovertemplate="%{x}: %{y:.1f} g<extra></extra>"))
    fig.update_yaxes(title_text="fuel over the trip (g)", range=[0, 1.22 * max(fuel_g)])
    fig.update_layout(height=440, showlegend=False, margin={"l": 80, "r": 20, "t": 30, "b": 60})
    return _large(fig)


def step_trace_figure(trace: pd.DataFrame, colour: str) -> go.Figure:
    """What the car does in one step of the sequence: speed, when the engine runs, and the motor's torque
    (driving the car above zero, braking it or charging below), on one time axis."""
    time = trace["time_s"]
    fig = make_subplots(rows=3, cols=1, shared_xaxes=True, vertical_spacing=0.06, row_heights=[0.45, 0.2, 0.35])
    fig.add_trace(go.Scatter(x=time, y=trace["speed_mps"] * KMH_PER_MPS, name="speed",
                             line={"color": QUANTITY_COLOURS["speed"], "width": 2}), row=1, col=1)
    fig.add_trace(go.Scatter(x=time, y=trace["engine_on"].astype(float), name="engine running", fill="tozeroy",
                             line={"color": ENGINE, "width": 1, "shape": "hv"}), row=2, col=1)
    torque = trace["motor_torque_nm"].to_numpy()
    for sign, name in ((1, "motor drives"), (-1, "motor brakes or charges")):
        part = np.where(sign * torque > 0, torque, 0.0)
        fig.add_trace(go.Scatter(x=time, y=part, name=name, fill="tozeroy", line={"width": 0.8, "shape": "hv",
                                 "color": colour if sign > 0 else KINETIC}), row=3, col=1)
    fig.update_yaxes(title_text=AXIS["speed"], row=1, col=1)
    fig.update_yaxes(title_text="engine", tickvals=[0, 1], ticktext=["off", "on"], range=[-0.05, 1.1], row=2, col=1)
    fig.update_yaxes(title_text="motor (N m)", row=3, col=1)
    fig.update_xaxes(title_text=AXIS["time"], row=3, col=1)
    fig.update_layout(height=560, hovermode="x unified",
                      legend={"orientation": "h", "yanchor": "bottom", "y": 1.02, "x": 0},
                      margin={"l": 90, "r": 20, "t": 50, "b": 60})
    return _large(fig)


LARGE_LAYOUT = {"font": {"size": FONT_PX}, "hoverlabel": {"font": {"size": FONT_PX}}}
"""``_large``'s sizes for the figures of the second slider, which are built as plain dicts: a figure made from one
dict is validated once, several times faster than ``make_subplots`` and updates, and the slider redraws them."""


def _axis(title: str, **more) -> dict:
    """An axis with ``_large``'s fonts and tick labels."""
    return {"title": {"text": title, "font": {"size": FONT_PX}}, "tickfont": {"size": FONT_PX - 2}, **TICK_LABELS,
            **more}


MAP_ROW, CHOICE_ROW = [0.55, 1.0], [0.0, 0.38]
"""Where the cost-to-go map and the candidates sit in the decision figure, as fractions of its height."""
CANDIDATES_X, ALTERNATIVES_X = [0.0, 0.56], [0.74, 0.94]


def _cell_centres(axis: str, values: np.ndarray) -> dict:
    """A heat map's cell centres along ``axis`` ("x" or "y") as a start and a step where they are evenly spaced, as
    the thinned map's always are, else as they are: plotly.js draws an evenly spaced map as one image with a pixel
    per cell, but one given by arrays cell by cell (the decision figure drew in about 57 ms instead of 95 ms in
    headless Chromium, and it is drawn again at every second chosen)."""
    values = np.asarray(values, dtype=float)
    steps = np.diff(values)
    if values.size > 1 and steps[0] > 0 and np.allclose(steps, steps[0], rtol=1e-9, atol=0.0):
        return {f"{axis}0": float(values[0]), f"d{axis}": float(steps[0])}
    return {axis: values}


def cost_to_go_layers(found: PathCostToGo) -> dict:
    """The parts of the decision figure that do not move with the second: the heat map of the cost-to-go over time
    and SoC (``hevcore.dp.decision.path_cost_to_go``, thinned for drawing) and the optimal path over it, as plotly
    trace dicts (``data``), and the map's axes (``axes``)."""
    heat = {"type": "heatmap", **_cell_centres("x", found.seconds), **_cell_centres("y", PERCENT * found.soc),
            "z": found.value_g.T,
            "colorscale": SEQUENTIAL, "zmin": 0.0,
            "colorbar": {"title": {"text": "g", "side": "top"}, "thickness": 18, "tickfont": {"size": FONT_PX - 2},
                         "y": sum(MAP_ROW) / 2, "len": MAP_ROW[1] - MAP_ROW[0], "yanchor": "middle"},
            "hovertemplate": "%{x:.0f} s, SoC %{y:.1f} %: %{z:.1f} g still to burn<extra>cost-to-go</extra>"}
    path = {"type": "scatter", "x": np.arange(found.path_soc.size), "y": PERCENT * found.path_soc, "mode": "lines",
            "name": "the optimal path", "line": {"color": PATH, "width": 2.5},
            "hovertemplate": "%{x:.0f} s: SoC %{y:.1f} %<extra>optimal path</extra>"}
    axes = {"xaxis": _axis(AXIS["time"], range=[0, found.path_soc.size - 1], anchor="y"),
            "yaxis": _axis(AXIS["soc"], domain=MAP_ROW, anchor="x")}
    return {"data": [heat, path], "axes": axes}


CANDIDATE_GEARS = {-1: SKY_BLUE, 0: BLUE, 1: PURPLE}
"""Candidates by their gear against the previous second's: one down, the same, one up."""


def decision_figure(found: PathCostToGo, decision: Decision, layers: dict | None = None) -> go.Figure:
    """The optimiser's decision at one second in one figure (one figure, so that moving the second redraws one):

    * above, the cost-to-go over time and SoC with the optimal path (``cost_to_go_layers``, given or built) and a
      marker at the second;
    * below left, how much more than the chosen control each candidate costs (stage fuel, penalties and
      cost-to-go; ``hevcore.dp.decision.explain_decision``) against its motor torque, a line per gear with the
      engine on and a point per gear with it off, the choice starred;
    * below right, the best alternative of each kind and how much more it costs.
    """
    layers = layers or cost_to_go_layers(found)
    second = decision.second
    marker = {"type": "scatter", "x": [second], "y": [PERCENT * found.path_soc[second]], "mode": "markers",
              "name": f"{second} s",
              "marker": {"symbol": "circle-open", "size": 22, "color": PATH, "line": {"width": 4}},
              "hovertemplate": "%{x:.0f} s: SoC %{y:.1f} %<extra>the second chosen</extra>"}
    table = decision.table()
    table["extra_g"] = table["total_g"] - decision.winner.total_g
    data = [*layers["data"], marker]
    for (gear, engine_on), rows in table.groupby(["gear", "engine_on"]):
        colour = CANDIDATE_GEARS[gear - decision.previous_gear]
        name = f"gear {gear}, engine {'on' if engine_on else 'off'}"
        rows = rows.sort_values("motor_torque_nm")
        data.append({"type": "scatter", "xaxis": "x2", "yaxis": "y2", "x": rows["motor_torque_nm"].to_numpy(),
                     "y": rows["extra_g"].to_numpy(), "mode": "lines+markers" if engine_on else "markers",
                     "name": name, "line": {"color": colour, "width": 2.5},
                     "marker": {"color": colour, "size": 7 if engine_on else 16,
                                "symbol": "circle" if engine_on else "square-open",
                                "line": {"width": 0 if engine_on else 3, "color": colour}},
                     "hovertemplate": f"{name}, motor %{{x:.0f}} N m: %{{y:+.3f}} g<extra></extra>"})
    w = decision.winner
    data.append({"type": "scatter", "xaxis": "x2", "yaxis": "y2", "x": [w.motor_torque_nm], "y": [0.0],
                 "mode": "markers", "name": "the choice",
                 "marker": {"symbol": "star", "size": 24, "color": PATH, "line": {"color": "#1a1a1a", "width": 1}},
                 "hovertemplate": "the choice: motor %{x:.0f} N m<extra></extra>"})
    data.append({"type": "bar", "orientation": "h", "xaxis": "x3", "yaxis": "y3", "showlegend": False,
                 "y": [a.kind for a in decision.alternatives],
                 "x": [a.extra_cost_g if a.candidate is not None else 0.0 for a in decision.alternatives],
                 "text": [f"+{grams(a.extra_cost_g)}" if a.candidate is not None else "not possible"
                          for a in decision.alternatives],
                 "textposition": "outside", "cliponaxis": False, "marker": {"color": GREY},
                 "textfont": {"size": FONT_PX}, "hovertemplate": "%{y}: %{x:.3f} g more<extra></extra>"})
    titles = [{"text": text, "x": sum(where) / 2, "y": CHOICE_ROW[1] + 0.02, "xref": "paper", "yref": "paper",
               "xanchor": "center", "yanchor": "bottom", "showarrow": False, "font": {"size": FONT_PX}}
              for text, where in ((f"every control it may choose at {second} s", CANDIDATES_X),
                                  ("the best of each other kind", ALTERNATIVES_X))]
    layout = {"height": 1000, "margin": {"l": 90, "r": 60, "t": 90, "b": 60}, **LARGE_LAYOUT,
              "legend": {"orientation": "h", "yanchor": "bottom", "y": 1.01, "x": 0, "font": {"size": FONT_PX}},
              **layers["axes"],
              "xaxis2": _axis(AXIS["motor_torque_candidates"], domain=CANDIDATES_X, anchor="y2"),
              "yaxis2": _axis(AXIS["extra_cost"], domain=CHOICE_ROW, anchor="x2"),
              "xaxis3": _axis("g more than the choice", domain=ALTERNATIVES_X, anchor="y3", rangemode="tozero"),
              "yaxis3": _axis("", domain=CHOICE_ROW, anchor="x3", autorange="reversed"), "annotations": titles}
    return go.Figure({"data": data, "layout": layout})
