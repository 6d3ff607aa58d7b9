"""The dashboard's entry point: ``streamlit run app.py``. It declares the pages (``dashboard.site.PAGES``) to
Streamlit's navigation, configures the browser tab and runs the page the user is on, then makes sure the optimiser
is being prepared (``dashboard.warmup``).

The warm-up starts after the first page has run, from a thread of its own: a results page, which needs no
optimiser, then draws without waiting for the optimiser's modules to import and its kernels to load, and a trip
page starts the warm-up itself as soon as it needs a solve. ``python -m dashboard.warmup run app.py`` starts it
with the server instead.
"""

import threading
from pathlib import Path

import streamlit as st

from dashboard import heap
from dashboard.layout import ICON
from dashboard.site import PAGES


@st.cache_resource(show_spinner=False)
def _warmup_started() -> threading.Thread:
    """A thread importing the warm-up and starting it, once per server process."""
    def start() -> None:
        from dashboard import warmup
        warmup.start()

    thread = threading.Thread(target=start, name="hevcore-warmup-start", daemon=True)
    thread.start()
    return thread


STYLE = Path(__file__).resolve().parent / "assets" / "dashboard.css"

current = st.navigation([st.Page(p.file, title=p.title, icon=p.icon, url_path=p.url_path if i else None,
                                 default=i == 0)
                         for i, p in enumerate(PAGES)], position="top")
st.set_page_config(page_title=f"{current.title} · hevcore", page_icon=str(ICON), layout="wide")
st.html(STYLE)
with heap.first_run():  # what it imports and caches lasts as long as the server (dashboard.heap)
    try:
        current.run()
    finally:  # also after a page's st.stop()
        _warmup_started()
