"""The optimum beside a real-time controller, as the Trip explorer, Motor sizing and Your drive pages show it: one
trip's totals and trace under both, and over a set of trips (or one uploaded trip) the saving against motor size
under each with the motor each recommends and the controller gap. The numbers come from hevcore (``Solution.totals``,
``hevcore.analysis.controller_gap``, ``corrected_savings``); this module only lays them out."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import pandas as pd
import streamlit as st

from dashboard import layout
from dashboard.export import chart, file_stem
from dashboard.figures.controllers import controller_gap_figure, controller_saving_figure
from dashboard.figures.trip import trace_figure
from dashboard.style import CONTROLLER_NAMES, DRIVING_NAMES, motor_label
from dashboard.whatif import HASH, WhatIf
from hevcore.analysis import relative_saving_pct
from hevcore.units import PERCENT

if TYPE_CHECKING:  # the results pages draw without loading the optimiser
    from hevcore.dp import Solution

CORRECTION = ("SoC-corrected fuel adds to the fuel burnt the fuel worth of the charge the trip takes from the "
              "battery (and takes off what it leaves there), so a controller ending with more or less charge "
              "than it started with compares fairly with the optimum, which ends where it started.")


def totals_table(solutions: Mapping[tuple[str, str], Solution]) -> pd.DataFrame:
    """One row per (controller, driving) solve: fuel as burnt and SoC-corrected (g), L/100 km, the SoC at the end
    (%), engine starts, gear shifts, and the corrected fuel above the optimum's on the same driving (%)."""
    rows = []
    for (controller, driving), solution in solutions.items():
        t = solution.totals
        optimum = solutions.get(("dp", driving))
        above = (0.0 if controller == "dp" else float("nan") if optimum is None else
                 -relative_saving_pct(optimum.totals.fuel_corrected_g, t.fuel_corrected_g))
        rows.append({"driving": DRIVING_NAMES[driving], "controller": CONTROLLER_NAMES[controller],
                     "fuel_g": t.fuel_g, "fuel_corrected_g": t.fuel_corrected_g, "fc_l_per_100km": t.fc_l_per_100km,
                     "soc_final_pct": PERCENT * t.soc_final, "engine_starts": t.engine_starts,
                     "gear_shifts": t.gear_shifts, "above_optimum_pct": above})
    return pd.DataFrame(rows)


TOTALS_COLUMNS = {
    "driving": st.column_config.TextColumn("driving"),
    "controller": st.column_config.TextColumn("controller"),
    "fuel_g": st.column_config.NumberColumn("fuel (g)", format="%.1f"),
    "fuel_corrected_g": st.column_config.NumberColumn("SoC-corrected fuel (g)", format="%.1f"),
    "fc_l_per_100km": st.column_config.NumberColumn("L/100 km", format="%.2f"),
    "soc_final_pct": st.column_config.NumberColumn("SoC at the end (%)", format="%.1f"),
    "engine_starts": st.column_config.NumberColumn("engine starts", format="%d"),
    "gear_shifts": st.column_config.NumberColumn("gear shifts", format="%d"),
    "above_optimum_pct": st.column_config.NumberColumn("corrected fuel above the optimum (%)", format="%+.1f"),
}


def compare_on_trip(optimum: Mapping[str, Solution], rivals: Mapping[str, Solution], controller: str,
                    motor_kw: float) -> None:
    """One trip under the optimum and ``controller``, per driving: a sentence and the totals side by side."""
    name = CONTROLLER_NAMES[controller]
    said = []
    for driving, rival in rivals.items():
        best, other = optimum[driving].totals.fuel_corrected_g, rival.totals.fuel_corrected_g
        above = -relative_saving_pct(best, other)
        more = "more" if above >= 0 else "less"
        said.append(f"{DRIVING_NAMES[driving].capitalize()}: {name} needs **{abs(above):.1f} % {more}** "
                    f"SoC-corrected fuel than the optimum ({other:.1f} g against {best:.1f} g)")
    st.markdown("; ".join(said) + ".")
    table = totals_table({("dp", d): s for d, s in optimum.items()} | {(controller, d): s for d, s in rivals.items()})
    st.dataframe(table, hide_index=True, key="controller_totals", column_config=TOTALS_COLUMNS)
    st.caption(f"{CORRECTION} The trace below draws {name} dotted (human driver) and dash-dotted (automated car) "
               "over the optimum's lines." + ("" if motor_kw else " In the ICEV a controller only chooses gears."))


@st.cache_resource(show_spinner=False, max_entries=32, hash_funcs=HASH)
def trace_chart(digest: str, whatif: WhatIf, motor_kw: float, drivings: tuple[str, ...], controller: str,
                _optimum: Mapping[str, Solution], _rivals: Mapping[str, Solution]):
    """A trip's trace figure (``dashboard.figures.trip.trace_figure``): the optimum's solutions per driving and,
    when ``controller`` is a real-time one, its solutions (``_rivals``) beside them; built once per trace (its
    digest), settings, motor, drivings and controller and shared, read only: plotly's checks cost more than the rest
    of a cached rerun."""
    return trace_figure({d: s.trace for d, s in _optimum.items()}, motor_kw,
                        {d: s.trace for d, s in _rivals.items()} or None, controller)


def recommended_numbers(gap: pd.DataFrame, recommended: Mapping[str, Mapping[str, float | None]], controller: str,
                        drivings: Sequence[str], reasons: Mapping[tuple[str, str], str] | None = None) -> None:
    """The motor each controller recommends per driving, as key numbers with the saving behind them."""
    numbers = []
    means = gap.set_index(["driving", "motor_kw"])
    for driving in drivings:
        for who, column in (("dp", "dp_saving_pct"), (controller, "controller_saving_pct")):
            kw = recommended.get(who, {}).get(driving)
            label = f"{DRIVING_NAMES[driving].capitalize()}, {CONTROLLER_NAMES[who]}"
            if kw is None or (driving, kw) not in means.index:
                why = (reasons or {}).get((who, driving), "no motor can be recommended")
                numbers.append((label, "none", why))
                continue
            row = means.loc[(driving, kw)]
            why = f"{row[column]:.1f} % less SoC-corrected fuel than the ICEV, mean over {row['n_trips']:.0f} trips"
            numbers.append((label, motor_label(kw), why))
    layout.metrics(numbers)


def compare_sweep(gap: pd.DataFrame, recommended: Mapping[str, Mapping[str, float | None]], controller: str,
                  drivings: Sequence[str], what: str, key: str,
                  reasons: Mapping[tuple[str, str], str] | None = None) -> None:
    """The saving against motor size under the optimum and ``controller`` with the motor each recommends, then the
    controller gap, each figure with its downloads.

    Parameters
    ----------
    gap : ``hevcore.analysis.controller_gap`` of the trips shown
    recommended : per controller, per driving, the recommended motor (kW; None for none)
    what : what the trips are, for the file names (``all drivers``, an uploaded log's id)
    key : prefix of the figures' widget keys, unique on the page
    reasons : why a controller and driving have no recommendation, if any
    """
    name = CONTROLLER_NAMES[controller]
    recommended_numbers(gap, recommended, controller, drivings, reasons)
    shown = gap[gap["driving"].isin(drivings)]
    saving_figure, gap_figure = _sweep_figures(shown, recommended, controller, tuple(drivings))
    chart(saving_figure, file_stem("saving_by_controller", what, controller), shown, key=f"{key}_saving")
    st.caption(f"Both on SoC-corrected fuel. A star marks the motor each controller recommends under the same rule "
               f"as above. {CORRECTION}")
    chart(gap_figure, file_stem("controller_gap", what, controller), shown, key=f"{key}_gap")
    st.caption(f"The controller gap: how many percentage points of the optimum's saving {name} misses by deciding "
               "from the trip so far rather than knowing all of it. A gap below zero means the real-time controller "
               "did better on SoC-corrected fuel: the optimum also avoids gear shifts (α) that cost no fuel, and with "
               "the smallest motors its SoC grid is coarse for a few trips (docs/controllers.md).")


@st.cache_resource(show_spinner=False, max_entries=64)
def _sweep_figures(shown: pd.DataFrame, recommended: Mapping[str, Mapping[str, float | None]], controller: str,
                   drivings: tuple[str, ...]):
    """``compare_sweep``'s two figures, built once per table shown (the pages rerun it on every change of theirs,
    and plotly's checks cost tens of milliseconds a figure); shared between sessions, read only."""
    return (controller_saving_figure(shown, recommended, controller, drivings),
            controller_gap_figure(shown, controller, drivings))
