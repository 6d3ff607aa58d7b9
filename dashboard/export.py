"""Every figure with its downloads: the data behind it (CSV) and the figure itself (SVG, and PNG at twice its size),
each file named for its content. Files are made only when the button is clicked, so drawing a page costs nothing.

The images are rendered on the server by Kaleido in a headless Chromium kept open between exports; where no
Chromium is installed the image buttons say so and stay disabled.
"""

from __future__ import annotations

import re
import threading
from collections.abc import Callable
from functools import lru_cache

import pandas as pd
import plotly.graph_objects as go
import plotly.io as pio
import streamlit as st

EXPORT_WIDTH_PX = 1200
"""Width of an exported figure at scale 1 (its height is the figure's own)."""
PNG_SCALE = 2

_RENDER = threading.Lock()
"""One export at a time: Kaleido's server renders figures one after the other."""


def file_stem(*parts: object) -> str:
    """A file name from what a figure shows: ``trace_D1-trip-2_HEV-12kW``."""
    text = "_".join(str(p) for p in parts if str(p))
    return re.sub(r"[^A-Za-z0-9._-]+", "-", text).strip("-_.") or "figure"


@lru_cache(maxsize=1)
def images_available() -> bool:
    """Whether Kaleido and a Chromium-based browser are installed on the server."""
    try:
        from choreographer.browsers.chromium import Chromium
    except ImportError:
        return False
    return Chromium.find_browser(skip_local=False) is not None


def image_bytes(fig: go.Figure, fmt: str) -> bytes:
    """The figure as SVG or PNG (at ``PNG_SCALE``), on a white background as it would go into a paper."""
    import kaleido

    printable = go.Figure(fig).update_layout(template="plotly_white")
    opts = {"format": fmt, "width": EXPORT_WIDTH_PX, "height": fig.layout.height or pio.defaults.default_height,
            "scale": PNG_SCALE if fmt == "png" else 1}
    with _RENDER:
        kaleido.start_sync_server(silence_warnings=True)
        # Kaleido's own call rather than plotly's to_image, which hands the running server plotly's default request
        # headers: the server ignores them and warns in the log at every export.
        return kaleido.calc_fig_sync(printable.to_dict(), opts=opts)


def chart(fig: go.Figure, name: str, data: pd.DataFrame | Callable[[], pd.DataFrame], key: str) -> None:
    """Draw a figure with its three downloads below it.

    Parameters
    ----------
    fig : the figure
    name : file name stem, saying what the figure shows (``file_stem``)
    data : the table behind the figure, or a function returning it (called only when downloaded)
    key : the figure's widget key, unique on the page
    """
    config = {"displaylogo": False, "toImageButtonOptions": {"format": "png", "filename": name, "scale": PNG_SCALE}}
    st.plotly_chart(fig, key=key, config=config)
    table = data if callable(data) else (lambda: data)
    can_draw = images_available()
    why = None if can_draw else "Image export needs Chromium on the server (apt-get install chromium)."
    with st.container(horizontal=True, horizontal_alignment="right", gap="small", key=f"{key}_downloads"):
        st.download_button("Data (CSV)", lambda: table().to_csv(index=False), file_name=f"{name}.csv",
                           mime="text/csv", key=f"{key}_csv", icon=":material/table:", type="tertiary",
                           on_click="ignore")
        st.download_button("Figure (SVG)", lambda: image_bytes(fig, "svg"), file_name=f"{name}.svg",
                           mime="image/svg+xml", key=f"{key}_svg", icon=":material/image:", type="tertiary",
                           on_click="ignore", disabled=not can_draw, help=why)
        st.download_button("Figure (PNG, 2×)", lambda: image_bytes(fig, "png"), file_name=f"{name}.png",
                           mime="image/png", key=f"{key}_png", icon=":material/image:", type="tertiary",
                           on_click="ignore", disabled=not can_draw, help=why)
