"""Figures of the components (``hevcore.analysis.component_maps``): the engine's BSFC map and a motor's efficiency
map, each with a trip's operating points, every machine's torque curve, the battery's and the torque converter's
curves. Maps are drawn in greys (good is light) so that the coloured curves and points on them stay readable."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import plotly.graph_objects as go
from plotly.subplots import make_subplots

from dashboard.figures.frame import finish
from dashboard.figures.iso_lines import iso_line_labels
from dashboard.style import (AXIS, DRIVING_COLOURS, DRIVING_NAMES, DRIVING_SYMBOL, GREEN, ORANGE, PURPLE,
                             SKY_BLUE, VERMILLION, motor_label, powertrain_colour)
from hevcore.analysis.component_maps import BatteryCurves, ConverterCurves, EngineMap, MachineCurve, MachineMap
from hevcore.units import PERCENT, RPM_PER_RADPS

MAP_GREYS = [[0.0, "#f2f2f2"], [1.0, "#5a5a5a"]]
"""Light where the component does well (low BSFC, high efficiency)."""

Points = Mapping[str, tuple[np.ndarray, np.ndarray]]
"""Operating points by driving: (speed in rad/s, torque in N m)."""
BSFC_LEVELS = tuple(range(230, 401, 10))
"""Iso-lines of the engine map, g/kWh."""
EFFICIENCY_LEVELS = tuple(range(50, 96, 5))
"""Iso-lines of a motor map, %."""
ISO_LABEL = {"showarrow": False, "font": {"size": 10, "color": "#222222"}, "bgcolor": "rgba(255,255,255,0.6)",
             "borderpad": 1}


def _map(fig: go.Figure, x: np.ndarray, y: np.ndarray, z: np.ndarray, levels: Sequence[float], *, name: str,
         colorbar: str, hover: str, reverse: bool = False) -> None:
    """A map as filled contours at ``levels`` (evenly spaced), each line labelled by an annotation
    (``iso_line_labels``) rather than by plotly.js."""
    fig.add_trace(go.Contour(x=x, y=y, z=z, name=name, colorscale=MAP_GREYS, reversescale=reverse,
                             contours={"start": levels[0], "end": levels[-1], "size": levels[1] - levels[0]},
                             colorbar={"title": {"text": colorbar}}, line={"width": 0.5}, hovertemplate=hover))
    fig.update_layout(annotations=[{"x": lx, "y": ly, "text": f"{level:g}", **ISO_LABEL}
                                   for lx, ly, level in iso_line_labels(x, y, z, levels)])


def _points(fig: go.Figure, points: Points, what: str) -> None:
    for driving, (speed, torque) in points.items():
        fig.add_trace(go.Scatter(
            x=np.asarray(speed) * RPM_PER_RADPS, y=torque, mode="markers", name=f"{what}, {DRIVING_NAMES[driving]}",
            marker={"size": 5, "symbol": DRIVING_SYMBOL[driving], "color": DRIVING_COLOURS[driving], "opacity": 0.6},
            hovertemplate="%{x:.0f} rpm, %{y:.0f} N m<extra>" + DRIVING_NAMES[driving] + "</extra>"))


def engine_map_figure(engine: EngineMap, points: Points, label: str) -> go.Figure:
    """The engine's BSFC map (contours, g/kWh) with its full-load and closed-throttle torque and a trip's
    operating points (``label`` names the powertrain and trip) by driving."""
    fig = go.Figure()
    _map(fig, engine.speed_radps * RPM_PER_RADPS, engine.torque_nm, engine.bsfc_g_per_kwh, BSFC_LEVELS,
         name="BSFC", colorbar="BSFC (g/kWh)", hover="%{x:.0f} rpm, %{y:.0f} N m: %{z:.0f} g/kWh<extra>BSFC</extra>")
    for speed, torque, name, colour, dash in (
            (engine.full_load_speed_radps, engine.full_load_torque_nm, "full-load torque", PURPLE, "solid"),
            (engine.closed_throttle_speed_radps, engine.closed_throttle_torque_nm, "closed-throttle torque",
             VERMILLION, "dot")):
        fig.add_trace(go.Scatter(x=np.asarray(speed) * RPM_PER_RADPS, y=torque, mode="lines", name=name,
                                 line={"color": colour, "width": 2.5, "dash": dash},
                                 hovertemplate="%{x:.0f} rpm: %{y:.0f} N m<extra>" + name + "</extra>"))
    _points(fig, points, label)
    fig.update_xaxes(title_text=AXIS["engine_speed"])
    fig.update_yaxes(title_text=AXIS["engine_torque"])
    return finish(fig, 540, top=60)


def motor_map_figure(machine: MachineMap, curves: Sequence[MachineCurve], points: Points | None = None,
                     label: str = "") -> go.Figure:
    """A motor-inverter's efficiency map (%, both quadrants) over the speeds it reaches in the P2 position, with
    every study machine's torque limit (the chosen one bold) and a trip's operating points by driving."""
    fig = go.Figure()
    _map(fig, machine.speed_radps * RPM_PER_RADPS, machine.torque_nm, machine.efficiency * PERCENT,
         EFFICIENCY_LEVELS, name=f"{motor_label(machine.motor_kw)} efficiency", colorbar="efficiency (%)",
         hover="%{x:.0f} rpm, %{y:.0f} N m: %{z:.1f} %<extra>efficiency</extra>", reverse=True)
    for curve in curves:
        bold = curve.motor_kw == machine.motor_kw
        name = f"{motor_label(curve.motor_kw)} torque limit"
        for sign in (1, -1):
            fig.add_trace(go.Scatter(
                x=curve.speed_radps * RPM_PER_RADPS, y=sign * curve.torque_nm, mode="lines", name=name,
                legendgroup=name, showlegend=sign == 1,
                line={"color": powertrain_colour(curve.motor_kw), "width": 3.5 if bold else 1.5,
                          "dash": "solid" if bold else "dash"},
                hovertemplate="%{x:.0f} rpm: %{y:.0f} N m<extra>" + name + "</extra>"))
    _points(fig, points or {}, label)
    fig.update_xaxes(title_text=AXIS["motor_speed"], range=[0, machine.top_speed_radps * RPM_PER_RADPS])
    fig.update_yaxes(title_text=AXIS["motor_torque"])
    return finish(fig, 560, top=90)


def battery_figure(battery: BatteryCurves, window: tuple[float, float]) -> go.Figure:
    """The battery's open-circuit voltage and resistances against SoC, with the SoC window (fractions) shaded."""
    fig = make_subplots(rows=1, cols=2, horizontal_spacing=0.15)
    pct = np.asarray(battery.soc) * PERCENT
    fig.add_trace(go.Scatter(x=pct, y=battery.ocv_v, mode="lines+markers", name="open-circuit voltage",
                             line={"color": SKY_BLUE, "width": 2},
                             hovertemplate="SoC %{x:.0f} %: %{y:.1f} V<extra></extra>"), row=1, col=1)
    for values, name, colour, dash in ((battery.discharge_ohm, "resistance, discharging", ORANGE, "solid"),
                                       (battery.charge_ohm, "resistance, charging", GREEN, "dash")):
        fig.add_trace(go.Scatter(x=pct, y=np.asarray(values) * 1000, mode="lines+markers", name=name,
                                 line={"color": colour, "width": 2, "dash": dash},
                                 hovertemplate="SoC %{x:.0f} %: %{y:.0f} mΩ<extra>" + name + "</extra>"),
                      row=1, col=2)
    for col in (1, 2):
        fig.add_vrect(x0=window[0] * PERCENT, x1=window[1] * PERCENT, fillcolor="rgba(153,153,153,0.18)",
                      line_width=0, row=1, col=col)
        fig.update_xaxes(title_text=AXIS["soc"], row=1, col=col)
    fig.update_yaxes(title_text=AXIS["voltage"], row=1, col=1)
    resistance_mohm = np.concatenate([battery.discharge_ohm, battery.charge_ohm]) * 1000
    fig.update_yaxes(title_text=AXIS["resistance"], type="log", row=1, col=2,
                     tickvals=_log_ticks(float(resistance_mohm.min()), float(resistance_mohm.max())))
    return finish(fig, 400, top=70)


def _log_ticks(low: float, high: float) -> list[float]:
    """1, 2, 3 and 5 times the powers of ten from below ``low`` to above ``high`` (> 0): whole numbers on a log axis,
    where plotly's own ticks would label 300 to 900 as the digits 3 to 9."""
    return [m * 10.0 ** e for e in range(int(np.floor(np.log10(low))), int(np.ceil(np.log10(high))) + 1)
            for m in (1, 2, 3, 5) if low / 2 <= m * 10.0 ** e <= high * 2]


def converter_figure(converter: ConverterCurves) -> go.Figure:
    """The torque converter's torque ratio and K-factor against speed ratio."""
    fig = make_subplots(rows=1, cols=2, horizontal_spacing=0.15)
    fig.add_trace(go.Scatter(x=converter.speed_ratio, y=converter.torque_ratio, mode="lines+markers",
                             name="torque ratio", line={"color": SKY_BLUE, "width": 2},
                             hovertemplate=("speed ratio (turbine / pump) %{x:.2f}: torque ratio %{y:.2f}"
                                            "<extra></extra>")),
                  row=1, col=1)
    fig.add_trace(go.Scatter(x=converter.speed_ratio, y=converter.k_factor_rpm, mode="lines+markers",
                             name="K-factor", line={"color": ORANGE, "width": 2, "dash": "dash"},
                             hovertemplate="speed ratio %{x:.2f}: %{y:.0f} rpm/√(N m)<extra></extra>"),
                  row=1, col=2)
    for col in (1, 2):
        fig.update_xaxes(title_text=AXIS["speed_ratio"], row=1, col=col)
    fig.update_yaxes(title_text=AXIS["torque_ratio"], row=1, col=1)
    fig.update_yaxes(title_text=AXIS["k_factor"], row=1, col=2)
    return finish(fig, 400, top=70)
