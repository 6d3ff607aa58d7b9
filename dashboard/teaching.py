"""The How it works page's calls into hevcore, cached by value (the five solves of the saving by mechanism,
``hevcore.analysis.mechanisms``, the energy flows of the ICEV and the full hybrid among them, and the one solve that
keeps its cost-to-go to explain its decisions, ``hevcore.dp.decision``), and its words: what each picture shows, in
two sentences, set large for a projector."""

from __future__ import annotations

import html
from dataclasses import replace

import numpy as np
import pandas as pd
import streamlit as st

from dashboard.solves import ensure_optimiser
from dashboard.style import grams
from dashboard.whatif import HASH, WhatIf
from hevcore.analysis import energy_flows as ef
from hevcore.analysis.mechanisms import STEP_NAMES, MechanismSplit, mechanism_split
from hevcore.cycles import DriveCycle
from hevcore.dp import Solution, solve
from hevcore.dp.decision import Decision, PathCostToGo, path_cost_to_go
from hevcore.units import KMH_PER_MPS, PERCENT

SOLVE_THREADS = 2
"""Threads for the five solves of a new trip (the kernels release the GIL; the server has two cores)."""
CACHE_ENTRIES = 32
"""Splits kept per server process: five solves of a trip each, about 1.3 MB for a 20-minute trip."""

STEP_WORDS = (
    ("The baseline car: its engine runs the whole trip, idling at every stop, and an alternator on the engine "
     "makes the accessories' electricity all the time. The optimiser only chooses its gears."),
    ("The hybrid's motor takes the alternator's place: it starts the engine and, while the car is not braking, "
     "makes electricity into the battery when the optimiser finds it cheapest. The engine still never stops, "
     "and the motor neither drives nor brakes the car."),
    ("Now the engine may stop while the car stands still, and the motor restarts it when the car moves off. "
     "The battery feeds the accessories during the stops, and each restart costs a little energy and fuel."),
    ("Now the motor may also brake the car, putting into the battery what the brakes would turn into heat, and "
     "use that energy to help the engine drive. The engine still stops only when the car stands still."),
    ("Nothing is restricted: the engine may also stop while the car moves, so the car can drive on the battery "
     "alone and brake and coast with the engine off. The optimiser chooses freely when the engine works and "
     "how hard."),
)
"""Two sentences per step of the guided sequence (``hevcore.analysis.mechanisms.STEP_NAMES``)."""

SPLIT_WORDS = (
    "The steps measure each mechanism by what allowing it adds to the steps before, so another order would split "
    "the saving differently, and engine operation here also holds what the motor in the alternator's place costs "
    "or saves. The study's accounting instead divides the full hybrid's saving after the fact, valuing the energy "
    "recovered and the idling avoided at the trip's average efficiencies.")

LARGE_TEXT = """<style>
[data-testid="stMain"] [data-testid="stRadio"] label p { font-size: 1.25rem; }
[data-testid="stMain"] [data-testid="stMetricLabel"] p { font-size: 1.2rem; }
[data-testid="stMain"] [data-testid="stMetricValue"] { font-size: 2.6rem; }
[data-testid="stMain"] [data-testid="stSlider"] label p { font-size: 1.25rem; }
[data-testid="stMain"] [data-testid="stSliderThumbValue"] { font-size: 1.25rem; }
</style>"""
"""The page's controls and numbers, enlarged for a projector (the sidebar keeps the app's sizes)."""


@st.cache_resource(show_spinner=False, max_entries=CACHE_ENTRIES, hash_funcs=HASH)
def _mechanisms(digest: str, motor_kw: float, whatif: WhatIf, _speed_mps: np.ndarray) -> MechanismSplit:
    return mechanism_split(_speed_mps, whatif.powertrain(motor_kw), whatif.control_settings(),
                           baseline=whatif.for_motor(0.0).powertrain(0.0), workers=SOLVE_THREADS)


def mechanisms(cycle: DriveCycle, motor_kw: float, whatif: WhatIf) -> MechanismSplit:
    """ICEV, motor as alternator, start/stop, + regeneration and full hybrid on one trace, cached by the trace's
    digest and the settings. Shared between sessions: read it, never change it."""
    ensure_optimiser()
    return _mechanisms(cycle.digest, float(motor_kw), whatif, cycle.speed_mps)


@st.cache_resource(show_spinner=False, max_entries=CACHE_ENTRIES, hash_funcs=HASH)
def _flows(digest: str, motor_kw: float, whatif: WhatIf,
           _split: MechanismSplit) -> tuple[ef.EnergyFlows, ef.EnergyFlows]:
    return ef.energy_flows(_split.solutions[0]), ef.energy_flows(_split.solutions[-1])


def flows(cycle: DriveCycle, motor_kw: float, whatif: WhatIf) -> tuple[ef.EnergyFlows, ef.EnergyFlows]:
    """The energy flows of the ICEV and of the full hybrid on one trace (``hevcore.analysis.energy_flows``)."""
    return _flows(cycle.digest, float(motor_kw), whatif, mechanisms(cycle, motor_kw, whatif))


KEPT_SOLVES = 1
"""Solves kept with their cost-to-go, per server process: only the one shown (about 40 MB for a 20-minute trip)."""
MAP_COLUMNS, MAP_ROWS = 300, 101
"""At most this many seconds and SoC points of the cost-to-go are drawn: a heat map of 30,000 cells redraws within
the slider's half second, and is finer than a projector shows."""


@st.cache_resource(show_spinner=False, max_entries=KEPT_SOLVES, hash_funcs=HASH)
def _kept_solve(digest: str, motor_kw: float, whatif: WhatIf, _speed_mps: np.ndarray) -> Solution:
    return solve(_speed_mps, whatif.powertrain(motor_kw), whatif.control_settings(), keep_cost_to_go=True)


def kept_solve(cycle: DriveCycle, motor_kw: float, whatif: WhatIf) -> Solution:
    """The full hybrid's optimal solve of a trace with its cost-to-go kept (``hevcore.dp.solve(...,
    keep_cost_to_go=True)``), for the one trace shown: a new trace replaces it. Shared between sessions: read it,
    never change it."""
    ensure_optimiser()
    return _kept_solve(cycle.digest, float(motor_kw), whatif, cycle.speed_mps)


@st.cache_resource(show_spinner=False, max_entries=CACHE_ENTRIES, hash_funcs=HASH)
def _cost_map(digest: str, motor_kw: float, whatif: WhatIf, _cycle: DriveCycle) -> PathCostToGo:
    return thinned(path_cost_to_go(kept_solve(_cycle, motor_kw, whatif)))


def cost_map(cycle: DriveCycle, motor_kw: float, whatif: WhatIf) -> PathCostToGo:
    """The cost-to-go over time and SoC along the optimal path's gear and engine state
    (``hevcore.dp.decision.path_cost_to_go``), thinned for drawing (``thinned``); kept for more traces than the
    solve itself, as it is small."""
    return _cost_map(cycle.digest, float(motor_kw), whatif, cycle)


@st.cache_resource(show_spinner=False, max_entries=CACHE_ENTRIES, hash_funcs=HASH)
def _cost_map_layers(digest: str, motor_kw: float, whatif: WhatIf, _cycle: DriveCycle) -> dict:
    from dashboard.teaching_figures import cost_to_go_layers
    return cost_to_go_layers(cost_map(_cycle, motor_kw, whatif))


def cost_map_layers(cycle: DriveCycle, motor_kw: float, whatif: WhatIf) -> dict:
    """The parts of the cost-to-go figure that stay while the second moves (``cost_to_go_layers``), built once per
    trace. Shared between sessions: read them, never change them."""
    return _cost_map_layers(cycle.digest, float(motor_kw), whatif, cycle)


def thinned(found: PathCostToGo, columns: int = MAP_COLUMNS, rows: int = MAP_ROWS) -> PathCostToGo:
    """Every n-th second and SoC point of a cost-to-go map, so that it has at most ``columns`` x ``rows`` cells; the
    path keeps every second."""
    every_s = -(-found.seconds.size // columns)
    every_soc = -(-found.soc.size // rows)
    return replace(found, seconds=found.seconds[::every_s], soc=found.soc[::every_soc],
                   value_g=found.value_g[::every_s, ::every_soc].astype(np.float32))


def cost_map_table(found: PathCostToGo) -> pd.DataFrame:
    """A cost-to-go map as a long table (second, SoC as a fraction, cost-to-go in g; empty where unreachable)."""
    seconds, soc = np.meshgrid(found.seconds, found.soc, indexing="ij")
    return pd.DataFrame({"time_s": seconds.ravel(), "soc": soc.ravel(), "cost_to_go_g": found.value_g.ravel()})


def first_move(cycle: DriveCycle) -> int:
    """The first second the car moves (the slider's start: the optimiser's first real choice), 0 if never."""
    moving = np.flatnonzero(cycle.speed_mps > 0)
    return int(moving[0]) if moving.size else 0


def parse_second(raw: str, seconds: int) -> int:
    """A link's ``second``: a whole second of the trip."""
    value = int(raw)
    if not 0 <= value < seconds:
        raise ValueError(f"the trip runs from second 0 to {seconds - 1}")
    return value


COST_TO_GO_WORDS = (
    "Each column is one second of the trip and each row a state of charge; the colour is the least fuel the "
    "optimiser still needs from there to the end, its cost-to-go, worked out backwards from the last second. "
    "Then it drives forwards along the line, each second choosing the control whose fuel now plus the cost-to-go "
    "where it lands is least; a fuller battery (higher up) means less fuel still to burn.")


def decision_words(decision: Decision, speed_mps: float) -> str:
    """Two sentences on the decision at one second, with its numbers."""
    w = decision.winner
    engine = "on" if w.engine_on else "off"
    runners = [a for a in decision.alternatives if a.candidate is not None]
    nearest = min(runners, key=lambda a: a.extra_cost_g) if runners else None
    first = (f"At {decision.second} s the car drives at {speed_mps * KMH_PER_MPS:.0f} km/h with the battery at "
             f"{PERCENT * decision.soc:.1f} %, and of the {len(decision.candidates)} controls it may choose the "
             f"optimiser takes gear {w.gear}, engine {engine} and {w.motor_torque_nm:.0f} N m from the motor: "
             f"{grams(w.stage_fuel_g)} of fuel now and {grams(w.cost_to_go_g)} for the rest of the trip.")
    if nearest is None:
        return first + " No other kind of control could follow the trip here."
    return first + (f" The nearest alternative, {nearest.kind}, would cost {grams(nearest.extra_cost_g)} more "
                    "over the rest of the trip.")


def enlarge() -> None:
    """Set the page's controls and numbers large (``LARGE_TEXT``)."""
    st.html(LARGE_TEXT)


def say(text: str) -> None:
    """Plain words beside a picture, large enough for the back of a classroom."""
    st.markdown(f'<p style="font-size: 1.35rem; line-height: 1.5">{html.escape(text)}</p>', unsafe_allow_html=True)


def sankey_words(icev: ef.EnergyFlows, hybrid: ef.EnergyFlows, hybrid_name: str, driving: str) -> str:
    """Two sentences on the two Sankey diagrams, with this trip's numbers."""
    def pct(flows: ef.EnergyFlows, target: str, source: str | None = None) -> float:
        return 100.0 * flows.total(source=source, target=target) / flows.fuel_j

    return (f"Each band is energy over the whole trip ({driving}), as a share of the car's own fuel, and the "
            f"{hybrid_name} burns {100.0 * (1 - hybrid.fuel_j / icev.fuel_j):.0f} % less fuel, so its diagram is "
            f"drawn smaller. The engine turns {pct(icev, ef.ENGINE_LOSSES):.0f} % of the ICEV's fuel into heat "
            f"and its friction brakes take {pct(icev, ef.FRICTION_BRAKES):.0f} %; in the hybrid the generator "
            f"recovers braking energy worth {pct(hybrid, ef.GENERATOR, ef.BRAKING):.0f} % of its fuel.")


def parse_step(raw: str) -> int:
    """A link's ``step`` (1 to 5) as the index of a step."""
    number = int(raw)
    if not 1 <= number <= len(STEP_NAMES):
        raise ValueError(f"steps run from 1 to {len(STEP_NAMES)}")
    return number - 1


def split_table(split: MechanismSplit) -> pd.DataFrame:
    """The saving by mechanism from the restricted solves beside the study's accounting split, % of the ICEV's
    fuel."""
    rows = (("start/stop", "start_stop_pct"), ("regenerative braking", "regen_pct"),
            ("engine operation and the rest", "engine_op_pct"), ("total", "total_pct"))
    return pd.DataFrame({"saving vs ICEV (%)": [name for name, _ in rows],
                         "restricted solves": [getattr(split, key) for _, key in rows],
                         "study's accounting": [getattr(split.accounting, key) for _, key in rows]})


def show_table(table: pd.DataFrame) -> None:
    """A small table in the page's large text, numbers to one decimal."""
    styled = table.style.format(precision=1).hide(axis="index").set_properties(**{"font-size": "1.25rem"})
    st.table(styled)
