"""The user's choices, kept for the whole session and in the URL.

Every choice is a widget with a fixed key shared by all pages (``driver``, ``trip``, ``motor``, ...) and
``persist_state="session"``, so Streamlit keeps its value when the user moves to a page without it and back.
The URL holds the current page's choices: a link sets them when the session starts, and after the widgets are
drawn the URL is rewritten to hold exactly what the page shows, and the choices of its parts not drawn in this run
(a closed tab) as the link holds them. A link's parameter that the page does not use, or a value it cannot use,
gives a one-line note and the default (a value for a part not drawn, once that part is drawn).

Widgets are not bound to the URL by Streamlit (``bind="query-params"``): that would write a choice's display
label into the link (``?trip=trip 2, 2007-05-21 15:32 · 20 min · 5.1 km``) and drop a bad value without a word.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence

import streamlit as st

from hevcore.errors import HevcoreError

Parse = Callable[[str], object]
_ASIDE = "_aside_"
"""Prefix of the session keys holding a choice the current page cannot show (``Choices.seed``)."""


class Choices:
    """The choices of one page run: draw them with ``choose``, ``choose_many`` or ``number``, then ``finish()``.

    Parameters
    ----------
    params : the link parameters this page reads (the keys of its choices)
    """

    def __init__(self, params: Sequence[str]) -> None:
        self.params = tuple(params)
        self.notes: list[str] = []
        self.link = {key: st.query_params[key] for key in st.query_params}
        self.url: dict[str, str] = {}
        self.drawn: set[str] = set()
        """The parameters of the choices drawn in this run (``keep``)."""
        self._slot = st.container()  # notes about the link go here, above the page's content
        for key, raw in self.link.items():
            if key not in self.params:
                self.notes.append(f"The link's `{key}={raw}` is not something this page shows and was ignored "
                                  f"(it reads: {', '.join(self.params) or 'nothing'}).")

    def linked(self, param: str, parse: Parse):
        """The link's value of ``param`` parsed, or None (with a note when it is there but unusable)."""
        if param not in self.params or param not in self.link:
            return None
        raw = self.link[param]
        try:
            return parse(raw)
        except (ValueError, HevcoreError) as exc:
            self.notes.append(f"The link's `{param}={raw}` cannot be used: {exc}. Showing the default instead.")
            return None

    def seed(self, key: str, default: object, valid: Callable[[object], bool], parse: Parse | None,
             param: str | None = None) -> None:
        """Give a widget its value before it is drawn: from the link when the session first meets it, the default
        when it has none or one that is no longer an option, else the value the session holds.

        The value is written back every run: a widget drawn for the first time on this page (after moving here
        from another page) would otherwise start from its first option until the run after. A value this page
        cannot show is kept aside, and comes back on a page that can unless the user has chosen anew meanwhile
        (``choose``'s on_change): passing through a page with fewer options does not change a choice.
        """
        aside = _ASIDE + key
        if key not in st.session_state:
            value = self.linked(param or key, parse) if parse is not None else None
            value = default if value is None or not valid(value) else value
        else:
            value = st.session_state[key]
            if not valid(value):
                st.session_state[aside] = value
                value = default
            elif aside in st.session_state and valid(st.session_state[aside]):
                value = st.session_state.pop(aside)
        st.session_state[key] = value

    def keep(self, key: str, text: str | None) -> None:
        """Put a choice into the URL if the page links it (None keeps it out, as for settings left at their
        defaults)."""
        if key not in self.params:
            return
        self.drawn.add(key)
        if text is None:
            self.url.pop(key, None)  # a fragment's rerun may bring a setting back to its default
        else:
            self.url[key] = text

    def choose(self, widget: Callable, key: str, label: str, options: Sequence, default, *,
               to_text: Callable[[object], str] = str, parse: Parse | None = None, **kwargs):
        """One of ``options`` with a Streamlit selection widget (``st.selectbox``, ``st.radio``, ...)."""
        options = list(options)
        parse = parse or (lambda raw: one_of(raw, options, key))
        self.seed(key, default, lambda value: value in options, parse)
        then = kwargs.pop("on_change", None)
        then_args = kwargs.pop("args", ())

        def changed() -> None:  # the user chose anew: a value kept aside for this choice is no longer wanted
            st.session_state.pop(_ASIDE + key, None)
            if then is not None:
                then(*then_args)

        value = widget(label, options, key=key, persist_state="session", on_change=changed, **kwargs)
        self.keep(key, to_text(value))
        return value

    def choose_many(self, widget: Callable, key: str, label: str, options: Sequence, default: Sequence, *,
                    to_text: Callable[[object], str] = str, parse_item: Parse | None = None, **kwargs) -> list:
        """Several of ``options`` (``st.multiselect`` or ``st.pills``); the link lists them with commas."""
        options = list(options)
        parse_item = parse_item or (lambda raw: one_of(raw, options, key))

        def parse(raw: str) -> list:
            return [parse_item(item) for item in raw.split(",") if item.strip()]

        self.seed(key, list(default), lambda v: isinstance(v, list) and all(x in options for x in v), parse)
        value = list(widget(label, options, key=key, persist_state="session", **kwargs) or [])
        self.keep(key, ",".join(map(to_text, value)))
        return value

    def number(self, where, key: str, label: str, default: float, low: float, high: float, step: float, *,
               param: str | None = None, **kwargs) -> float:
        """A number between ``low`` and ``high``; in the URL (as ``param``, by default the key) only when it
        differs from the default."""
        self.seed(key, float(default), lambda v: isinstance(v, float) and low <= v <= high,
                  lambda raw: number_in(raw, low, high), param)
        value = float(where.number_input(label, min_value=low, max_value=high, step=step, key=key, format="%g",
                                         persist_state="session", **kwargs))
        self.keep(param or key, None if value == default else f"{value:g}")
        return value

    def finish(self) -> None:
        """Show the notes about the link and make the URL hold the current choices."""
        for note in self.notes:
            self._slot.warning(note, icon=":material/link_off:")
        self.write_url()

    def write_url(self) -> None:
        """Make the URL hold the current choices (also from a fragment's rerun, which cannot show notes above the
        page), keeping those of the page's parts not drawn in this run."""
        now = {key: st.query_params[key] for key in st.query_params}
        wanted = {**self.url, **{key: raw for key, raw in now.items()
                                 if key in self.params and key not in self.drawn}}
        if now != wanted:
            st.query_params.from_dict(wanted)


def one_of(raw: str, options: Iterable, what: str):
    """The option whose text is ``raw`` (case-insensitive); ValueError naming the choices otherwise."""
    options = list(options)
    for option in options:
        if str(option).lower() == raw.strip().lower():
            return option
    shown = ", ".join(map(str, options[:8])) + (", ..." if len(options) > 8 else "")
    raise ValueError(f"there is no {what} {raw.strip()!r}; choose one of {shown}")


def number_in(raw: str, low: float, high: float) -> float:
    """A number from a link, between ``low`` and ``high``."""
    try:
        value = float(raw)
    except ValueError:
        raise ValueError("it is not a number") from None
    if not low <= value <= high:
        raise ValueError(f"it must lie between {low:g} and {high:g}")
    return value
