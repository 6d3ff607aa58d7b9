"""The choices the pages share: a driver and one of its trips, the powertrain, the driving, a set of drivers.

Each keeps one key on every page (``driver``, ``trip``, ``motor``, ``driving``, ``drivers``), so a choice made on
one page is the choice on the next; a page whose options do not include the session's value shows its default.
"""

from __future__ import annotations

from collections.abc import Sequence

import streamlit as st

from dashboard.choices import Choices
from dashboard.library import default_trip, group_of, trip_groups, trip_label, trips_of
from dashboard.style import CONTROLLER_NAMES, DRIVING_NAMES, group_title, motor_label, powertrain_name
from hevcore.components.motor_sizes import default_motor_sizes
from hevcore.cycles import DriveCycle, get_cycle

DEFAULT_GROUP = "D1"
DRIVING_OPTIONS = ("hd", "av", "both")
DRIVING_TITLES = {"hd": "human driver", "av": "automated car", "both": "both"}
ALL = "all"
TRIP_PARAMS = ("driver", "trip")
WIDTHS = {"driver": 190, "trip": 380, "motor": 300, "driving": 330, "controller": 260}
"""Widget widths, px: a row of choices wraps onto a second line on a narrow screen instead of squeezing."""


def default_motor_kw() -> float:
    """The motor shown when none is chosen, kW (data/components)."""
    return default_motor_sizes().default_kw


def default_trip_view() -> tuple[DriveCycle, float, list[str]]:
    """What a trip page shows before anything is chosen: the default driver's first urban trip, the default motor
    (kW) and both drivings."""
    trips = trips_of(DEFAULT_GROUP)
    trip_id = default_trip(trips)
    return next(c for c in trips if c.id == trip_id), default_motor_kw(), list(DRIVING_NAMES)


def _not_from_link(raw: str) -> None:
    return None


def trip(choices: Choices) -> DriveCycle:
    """Driver (or the EPA cycles) then one of its trips; a link's trip picks its own driver."""
    if "driver" not in st.session_state:
        linked = choices.linked("trip", get_cycle)
        if linked is not None:
            own = group_of(linked)
            asked = choices.link.get("driver")
            if asked is not None and asked != own:
                choices.notes.append(f"The link's trip {linked.id} belongs to {group_title(own)}, not `{asked}`; "
                                     f"showing {group_title(own)}.")
            st.session_state["driver"], st.session_state["trip"] = own, linked.id
    group = choices.choose(st.selectbox, "driver", "Driver", trip_groups(), DEFAULT_GROUP, format_func=group_title,
                           width=WIDTHS["driver"])
    by_id = {cycle.id: cycle for cycle in trips_of(group)}
    trip_id = choices.choose(st.selectbox, "trip", "Trip", list(by_id), default_trip(list(by_id.values())),
                             parse=_not_from_link, format_func=lambda i: trip_label(by_id[i]), width=WIDTHS["trip"],
                             help="Trips marked 'not urban' fall outside the study's definition (mean speed under "
                                  "50 km/h, 3 to 40 minutes).")
    return by_id[trip_id]


def motor(choices: Choices, sizes: Sequence[float]) -> float:
    """The powertrain: the ICEV (0) or one of the motor sizes, kW."""
    return float(choices.choose(st.select_slider, "motor", "Powertrain", [0.0, *sizes], default_motor_kw(),
                                format_func=powertrain_name, to_text=motor_text,
                                parse=lambda raw: parse_motor(raw, sizes), width=WIDTHS["motor"],
                                help="ICEV: the 2015 Ford Escape as built. HEV: the same car as a P2 hybrid with "
                                     "that motor between engine and gearbox."))


def driving(choices: Choices, default: str = "both") -> list[str]:
    """Human (``hd``), automated (``av``) or both, as the list of drivings to show."""
    choice = choices.choose(st.radio, "driving", "Driving", DRIVING_OPTIONS, default, format_func=DRIVING_TITLES.get,
                            horizontal=True, width=WIDTHS["driving"],
                            help="The trip as its driver drove it, as its automated twin drives the same traffic, "
                                 "or both overlaid.")
    return list(DRIVING_NAMES) if choice == "both" else [choice]


OPTIMUM_ONLY = "dp"
"""The controller choice that shows the optimum alone."""
CONTROLLER_HELP = ("The optimum (dynamic programming) knows the whole trip in advance; no car does. A real-time "
                   "controller decides each second from the trip so far: its fuel beside the optimum's is what a "
                   "car could actually get. SoC-corrected fuel prices the charge each leaves in the battery.")


def controller(choices: Choices, options: Sequence[str], default: str, label: str = "Real-time controller") -> str:
    """A real-time controller to show beside the optimum (``hevcore.control.CAUSAL``), or ``OPTIMUM_ONLY`` where
    ``options`` hold it."""
    def name(c: str) -> str:
        return "none: the optimum only" if c == OPTIMUM_ONLY else CONTROLLER_NAMES[c]

    return choices.choose(st.selectbox, "controller", label, options, default, format_func=name,
                          width=WIDTHS["controller"], help=CONTROLLER_HELP)


def trip_powertrain(choices: Choices) -> tuple[float, list[str], str]:
    """A trip page's car (motor kW, 0 for the ICEV), drivings and real-time controller (``OPTIMUM_ONLY`` for the
    optimum alone)."""
    from hevcore.control import CAUSAL  # the controllers' modules load with the first trip page, not with the app

    motor_kw = motor(choices, default_motor_sizes().study_kw)
    return motor_kw, driving(choices), controller(choices, (OPTIMUM_ONLY, *CAUSAL), OPTIMUM_ONLY)


def cohort(choices: Choices, drivers: Sequence[str], label: str) -> str | None:
    """All drivers or one; None for all."""
    chosen = choices.choose(st.selectbox, "driver", label, [ALL, *drivers], ALL, format_func=group_title,
                            width=WIDTHS["driver"] + 40)
    return None if chosen == ALL else chosen


def drivers(choices: Choices, options: Sequence[str], default: Sequence[str], label: str = "Drivers") -> list[str]:
    """Several drivers, as chips that all stay visible however many are chosen."""
    return choices.choose_many(st.pills, "drivers", label, options, default, selection_mode="multi",
                               format_func=lambda d: d)


def parse_motor(raw: str, sizes: Sequence[float], icev: bool = True) -> float:
    """``icev`` or ``0`` for the baseline car (when allowed), else one of ``sizes`` in kW."""
    text = raw.strip().lower().removesuffix("kw")
    if icev and text in ("icev", "0"):
        return 0.0
    listed = ", ".join(f"{kw:g}" for kw in sizes)
    try:
        kw = float(text)
    except ValueError:
        raise ValueError(f"the motor must be {'icev or ' if icev else ''}one of {listed} kW") from None
    if kw not in sizes:
        raise ValueError(f"there is no {kw:g} kW motor in the study; choose {'icev or ' if icev else ''}"
                         f"one of {listed} kW")
    return kw


def motor_text(motor_kw: float) -> str:
    """A powertrain as the link writes it: ``icev`` or ``12``."""
    return "icev" if not motor_kw else f"{motor_kw:g}"


def motors(choices: Choices, sizes: Sequence[float], default: Sequence[float], label: str) -> list[float]:
    """Several motor sizes (no ICEV), as chips."""
    return choices.choose_many(st.pills, "motors", label, list(sizes), default, selection_mode="multi",
                               format_func=motor_label, to_text=motor_text,
                               parse_item=lambda raw: parse_motor(raw, sizes, icev=False))
