"""The optimiser and the automated twins as the trip pages call them, cached by value: a trace's digest, the motor
size and the what-if settings. The answers are shared between sessions: read them, never change them.

A ``DriveCycle`` cannot be hashed by Streamlit, so caches are keyed by the trace's digest and take the speeds as an
unhashed argument.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
import pandas as pd
import streamlit as st

from dashboard import warmup
from dashboard.whatif import HASH, WhatIf
from hevcore.cycles import DriveCycle
from hevcore.dp import Solution

if TYPE_CHECKING:  # the analysis loads with the first breakdown, not with this module
    from hevcore.analysis.saving_by_source import FuelBreakdown

SOLUTION_CACHE_ENTRIES = 256
"""Solutions kept per server process; a 20-minute trace is about 250 kB."""


def optimiser_ready() -> bool:
    """Whether this server process has its kernels loaded (``dashboard.warmup``)."""
    return warmup.status().ready


def ensure_optimiser() -> None:
    """Make sure the compiled kernels are loaded (``dashboard.warmup``), with a spinner saying what is happening and
    how long it usually takes while they are not."""
    state = warmup.status()
    if state.ready:
        return
    with st.spinner(state.message, show_time=True):
        state = warmup.wait()
    if state.error:
        st.error(state.message)
        st.stop()


def twin(cycle: DriveCycle):
    """The trip's automated twin (``hevcore.av.get_twin``: shipped for built-in trips, solved for uploads)."""
    from hevcore.av import get_twin  # on use: the results pages need no twins
    return get_twin(cycle)


@st.cache_data(show_spinner=False)
def library_accelerations() -> pd.DataFrame:
    """Per built-in urban trip: mean acceleration and deceleration, human and automated
    (``hevcore.analysis.trip_accelerations``)."""
    from hevcore.analysis import trip_accelerations
    from hevcore.av import library_twins
    return trip_accelerations(library_twins(urban=True))


def driven_cycle(cycle: DriveCycle, driving: str) -> DriveCycle:
    """The trip as the human drove it (``hd``) or as its automated twin drives it (``av``)."""
    return twin(cycle).cycle if driving == "av" else cycle


@st.cache_resource(show_spinner=False, max_entries=SOLUTION_CACHE_ENTRIES, hash_funcs=HASH)
def _solution(digest: str, motor_kw: float, whatif: WhatIf, controller: str, _speed_mps: np.ndarray) -> Solution:
    from hevcore.control import solve
    return solve(_speed_mps, whatif.powertrain(motor_kw), controller, whatif.control_settings(), whatif.tuning())


def solution(cycle: DriveCycle, motor_kw: float, whatif: WhatIf, controller: str = "dp") -> Solution:
    """A trace driven by ``controller`` (``hevcore.control.CONTROLLERS``; the optimum by default) with a powertrain
    (0 = ICEV), cached by the trace's digest, the settings and the controller."""
    ensure_optimiser()
    return _solution(cycle.digest, float(motor_kw), whatif.for_motor(motor_kw), controller, cycle.speed_mps)


def breakdown(cycle: DriveCycle, motor_kw: float, whatif: WhatIf) -> FuelBreakdown | None:
    """The hybrid's saving over the ICEV on the same trace, split by source (``hevcore.analysis.fuel_by_source``);
    None for the ICEV itself."""
    if not motor_kw:
        return None
    from hevcore.analysis import fuel_by_source
    hybrid = solution(cycle, motor_kw, whatif)
    return fuel_by_source(hybrid, solution(cycle, 0.0, whatif), hybrid.settings)


class TripView(NamedTuple):
    """A trip as the Trip explorer shows it, per driving: the trace driven, the optimum's solution and its saving by
    source (None for the ICEV)."""

    cycles: dict[str, DriveCycle]
    solutions: dict[str, Solution]
    splits: dict[str, FuelBreakdown | None]


def trip_view(trip: DriveCycle, motor_kw: float, drivings: Sequence[str], whatif: WhatIf) -> TripView:
    """The solves of a trip shown with a powertrain (0 = ICEV) and drivings (``hd``, ``av``), through the caches
    above: each solve is made once per server process."""
    cycles = {d: driven_cycle(trip, d) for d in drivings}
    return TripView(cycles, {d: solution(cycles[d], motor_kw, whatif) for d in drivings},
                    {d: breakdown(cycles[d], motor_kw, whatif) for d in drivings})
