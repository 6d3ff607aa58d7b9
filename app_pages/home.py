"""Home: what the tool is, the powertrain schematic, the headline findings read from the shipped results, and where
to go next."""

from pathlib import Path

import streamlit as st

from dashboard import layout

SCHEMATIC = Path(__file__).resolve().parents[1] / "assets" / "powertrain.svg"

layout.page("What motor does an automated car need?",
            "This tool puts a 2015 Ford Escape 1.6L EcoBoost through real-world city trips, as their drivers drove "
            "them and as an automated car following the same traffic would, and finds the globally optimal way "
            "to run it as a P2 parallel hybrid with a 5 to 40 kW electric motor between engine and gearbox. "
            "Comparing the fuel each motor saves, for human and for automated driving, tells how much "
            "hybridisation each needs.")


def headline() -> None:
    """The headline findings, read from the shipped study results, for all drivers or one."""
    from dashboard import selectors
    from dashboard import study_results as study
    from dashboard.choices import Choices
    from dashboard.site import PAGES
    from dashboard.style import DRIVING_NAMES, group_title
    from hevcore.analysis import (DEFAULT_RULE, combined_saving, recommended_motor, saving_by_motor,
                                  smoothing_saving_by_driver)

    st.subheader("Headline findings")
    choices = Choices(("driver",))
    driver = selectors.cohort(choices, study.result_drivers(), "Headline numbers for")
    choices.finish()
    chosen = None if driver is None else [driver]
    recommended = study.summarise(recommended_motor, chosen)
    by_motor = study.summarise(saving_by_motor, chosen).set_index(["driving", "motor_kw"])
    smoothing = study.summarise(smoothing_saving_by_driver, chosen)
    combined = study.summarise(combined_saving, chosen).set_index("motor_kw")
    trips = int(by_motor["n_trips"].max())
    numbers = [(f"Motor, {DRIVING_NAMES[d]}", f"{recommended[d]:g} kW",
                f"{by_motor.loc[(d, recommended[d]), 'mean']:.1f} % less fuel than the ICEV on average")
               for d in DRIVING_NAMES]
    av_kw = recommended["av"]
    numbers.append(("Fuel saved, automated hybrid", f"{combined.loc[av_kw, 'mean']:.1f} %",
                    (f"The automated {av_kw:g} kW hybrid against the same trips driven by their drivers in the "
                     f"ICEV, mean over {combined.loc[av_kw, 'n_trips']:.0f} trips.")))
    icev = smoothing[(smoothing["driver"] == "all") & (smoothing["motor_kw"] == 0)]["dfc_s_pct"]
    if not icev.empty:
        numbers.append(("Fuel saved, smoothing alone", f"{icev.iloc[0]:.1f} %",
                        "The ICEV driven as an automated car against the same ICEV driven by the human."))
    numbers.append(("Urban trips", f"{trips}", group_title(driver or selectors.ALL)))
    layout.metrics(numbers)
    largest = by_motor.reset_index().sort_values("motor_kw").groupby("driving").tail(1).set_index("driving")
    top = largest["motor_kw"].iloc[0]
    st.markdown(
        f"Rule `{DEFAULT_RULE.name}`, {DEFAULT_RULE.describe()}: **{recommended['hd']:g} kW** for the human "
        f"driver ({top:g} kW saves "
        f"{largest.loc['hd', 'mean']:.1f} %) and **{recommended['av']:g} kW** for the automated car "
        f"({largest.loc['av', 'mean']:.1f} %). Read from the shipped study results (`data/results/study/`); "
        "`python -m hevcore study` recomputes them.")
    which = next(entry for entry in PAGES if entry.url_path == "Which_motor")
    st.page_link(which.file, label=f"{which.title} The answer under other rules, how sure and at what cost",
                 icon=which.icon, query_params={"driver": driver} if driver else None)


with layout.guarded():
    from dashboard.site import PAGES

    left, right = st.columns([1, 1], gap="large")
    with left:
        st.image(str(SCHEMATIC), caption="The P2 parallel hybrid: the clutch lets the engine stop while the motor "
                                         "drives the car, brakes it regeneratively or helps the engine.")
    with right:
        headline()
    st.subheader("Where to go next")
    with st.container(horizontal=True, gap="medium"):
        for entry in PAGES[1:]:
            with st.container(width=300):
                st.page_link(entry.file, label=entry.title, icon=entry.icon)
                st.caption(entry.blurb)
