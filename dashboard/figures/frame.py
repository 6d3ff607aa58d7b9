"""What every figure shares: its layout (legend above the plot, margins), hover formats with units, the motor-size
axis, and integer ticks for counts."""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
import plotly.graph_objects as go

from dashboard.style import AXIS, motor_label

LEGEND_TOP = {"orientation": "h", "yref": "container", "y": 1.0, "yanchor": "top", "xanchor": "left", "x": 0,
              "font": {"size": 12}}
"""Legends sit at the top of the figure, above any panel titles, and wrap to its width, so they never take width
from the plot or need a scrollbar; each figure's top margin leaves them room."""

HOVER = {
    "time": "%{x:.0f} s",
    "speed": "%{y:.1f} km/h",
    "torque": "%{y:.0f} N m",
    "soc": "%{y:.1f} %",
    "pct": "%{y:.1f} %",
    "fc": "%{y:.2f} L/100 km",
    "bsfc": "%{y:.0f} g/kWh",
    "gap": "%{y:.1f} m",
    "motor": "%{x:g} kW",
}
"""Hover formats, each with its unit: as many decimals as the model stands behind."""


TICK_LABELS = {"ticklabeloverflow": "allow"}
"""Tick labels are drawn where they fall. By default plotly.js hides those that pass the figure's edge, which it
finds by measuring every label of every axis one by one, each time it draws (three times per figure on arrival in
Streamlit's chart): about 0.2 s of the 3.5 s the browser is busy drawing the Which motor? page. The margins leave
the labels room."""


def finish(fig: go.Figure, height: int, *, hovermode: str = "closest", top: int = 40, **layout) -> go.Figure:
    """Common layout: the legend above the plot, modest margins, full-length hover names, ``TICK_LABELS``."""
    fig.update_layout(height=height, margin={"l": 70, "r": 20, "t": top, "b": 50}, hovermode=hovermode,
                      legend=LEGEND_TOP,
                      hoverlabel={"namelength": -1}, **layout)
    fig.update_xaxes(**TICK_LABELS)
    fig.update_yaxes(**TICK_LABELS)
    return fig


def motor_axis(fig: go.Figure, sizes: Iterable[float], include_icev: bool, **where) -> None:
    """A motor-size axis with a tick per size (the ICEV as 0 when included) and room either side."""
    sizes = sorted({float(kw) for kw in sizes if kw or include_icev})
    if not sizes:
        return
    pad = 0.05 * (max(sizes) - min(sizes) or 10.0)
    fig.update_xaxes(tickvals=sizes, ticktext=[motor_label(kw).removesuffix(" kW") for kw in sizes], tickangle=0,
                     range=[min(sizes) - pad, max(sizes) + pad], title_text=AXIS["motor"], **where)


def count_ticks(fig: go.Figure, largest: float, **where) -> None:
    """Whole-number ticks for a count axis (trips): no fractional counts."""
    step = max(1, int(np.ceil(max(largest, 1) / 6)))
    fig.update_yaxes(tick0=0, dtick=step, tickformat="d", rangemode="tozero", **where)


def legend_key(fig: go.Figure, name: str, dash: str, symbol: str | None = None, **where) -> None:
    """A legend entry alone (no data): says what a dash or marker means when colour carries the quantity."""
    mode = "lines+markers" if symbol else "lines"
    fig.add_trace(go.Scatter(x=[None], y=[None], mode=mode, name=name, hoverinfo="skip",
                             line={"color": "#999999", "dash": dash, "width": 2},
                             marker={"symbol": symbol or "circle", "color": "#999999", "size": 8}), **where)
