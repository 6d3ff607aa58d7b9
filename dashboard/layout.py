"""The frame of every page: title with the glossary beside it, introduction, a row of key numbers that wraps on a
narrow screen, and the guard that turns errors into messages."""

from __future__ import annotations

import logging
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path

import streamlit as st

from dashboard import glossary
from hevcore.errors import HevcoreError, InfeasibleError

LOG = logging.getLogger("dashboard")

ICON = Path(__file__).resolve().parents[1] / "assets" / "icon.svg"
"""The browser tab's icon, served by the app itself (a Material icon would be fetched from the internet)."""

PRELOAD = "_plotly_preload_slot"
PRELOADED = "_plotly_preloaded"
"""Session state: the preload chart has been sent in this session, so its browser tab has loaded plotly.js."""
PRELOAD_FIGURE = {"data": [{"type": "scatter", "x": [], "y": []}],
                  "layout": {"height": 10, "margin": {"t": 0, "b": 0, "l": 0, "r": 0}}}

METRIC_WIDTH_PX = 230
"""Width of one key number: its label fits on one line, and a row of them wraps rather than cuts labels."""

UNEXPECTED = ("Something went wrong on the server while drawing this page; the details are in the server's log. "
              "Try another choice, or reload the page.")


def page(title: str, intro: str | None = None, charts: bool = False) -> None:
    """Write the page's title (with the glossary beside it) and its one-paragraph introduction.

    Pages call this first and import the rest of the dashboard inside ``guarded()``: the title (and, with
    ``charts``, on a session's first run with charts, the plotly preload) reach the browser before the imports and
    the computing, and an import that fails shows a message rather than a traceback.
    """
    with st.container(horizontal=True, vertical_alignment="center"):
        st.title(title, width="stretch")
        with st.popover("Glossary", icon=":material/menu_book:", key="glossary"):
            st.markdown(glossary.markdown())
    if intro:
        st.markdown(intro)
    if charts:
        # An empty chart, sent before the page imports and computes, makes the browser load plotly.js meanwhile
        # rather than afterwards (about half a second on a first visit); guarded() removes it when the page is done.
        # Once per session: the tab keeps plotly.js, and drawing and removing the chart on every rerun cost each
        # control change a plot. The slot itself stays, so that the elements after it keep their places.
        slot = st.empty()
        if not st.session_state.get(PRELOADED):
            try:
                slot.plotly_chart(PRELOAD_FIGURE, key="_plotly_preload")
            except AttributeError:
                # Plotly's checks of a figure look for pandas among the loaded modules without importing it, and fail
                # on it half initialised while another session's run is importing it (several visitors at once on a
                # fresh server). Importing it waits for that import to finish.
                import pandas  # noqa: F401
                slot.plotly_chart(PRELOAD_FIGURE, key="_plotly_preload")
            st.session_state[PRELOAD] = slot
            st.session_state[PRELOADED] = True


def choices_box():
    """The bordered box at the top of a page that holds its choices, laid out in a row that wraps."""
    return st.container(border=True, horizontal=True, gap="medium", key="choices")


def metrics(numbers: Sequence[tuple[str, str, str | None]], notes: Sequence[str] | None = None,
            width_px: int = METRIC_WIDTH_PX) -> None:
    """A row of key numbers (label, value with its unit, help), wrapping on a narrow screen; ``notes``, if given,
    one line under each value (Streamlit's delta, neither coloured nor with an arrow)."""
    with st.container(horizontal=True, gap="small"):
        for i, (label, value, help_text) in enumerate(numbers):
            note = notes[i] if notes is not None else None
            st.metric(label, value, note, help=help_text, width=width_px, border=True, delta_color="off",
                      delta_arrow="off")


def sentence(message: str) -> str:
    """A library message (lower case, no full stop) as a sentence."""
    message = message.strip().rstrip(".")
    return message[:1].upper() + message[1:] + "."


@contextmanager
def guarded() -> Iterator[None]:
    """Run a page's body: an input error shows hevcore's message; anything else a short note, never a traceback.

    Streamlit's own control flow (rerun, stop) derives from BaseException and passes through.
    """
    try:
        yield
    except InfeasibleError as exc:
        st.error(f"The optimiser found no way to drive this: {sentence(str(exc))} Widen the SoC window, enlarge the "
                 "battery or lower the auxiliary load in the what-if settings, or choose another powertrain.",
                 icon=":material/error:")
    except HevcoreError as exc:
        st.error(sentence(str(exc)), icon=":material/error:")
    except Exception:
        LOG.exception("unexpected error while drawing a page")
        st.error(UNEXPECTED, icon=":material/error:")
    finally:
        slot = st.session_state.pop(PRELOAD, None)
        if slot is not None:
            slot.empty()
