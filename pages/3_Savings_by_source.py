"""Savings by source: regeneration, start/stop and engine operating point per motor size (Fig. 11a), the engine's
average BSFC (Fig. 11b), and the regeneration saving against the trip's mean deceleration (Fig. 12)."""

import streamlit as st

from dashboard import layout

layout.page("Savings by source", "Where the hybrid's saving comes from: energy recovered by regenerative braking, "
            "the engine switched off at standstill (start/stop), and the rest, a better engine operating point. "
            "Percentages are of the ICEV's fuel on the same driving.", charts=True)

with layout.guarded():
    from dashboard import compute, figures
    from dashboard.style import STUDY_MOTORS_KW, motor_label
    from dashboard.view import ALL, View, group_title, motor_text, parse_motor

    drivers = compute.result_drivers()
    view = View(("driver", "motors"))
    driver = view.choose("cohort", "Trips of", [ALL, *drivers], ALL, param="driver", format_func=group_title)
    motors = view.choose_many("regen_motors", "Motors in the deceleration plot", list(STUDY_MOTORS_KW), [8.0, 40.0],
                              param="motors", format_func=motor_label, to_text=motor_text,
                              parse_item=lambda raw: parse_motor(raw, icev=False),
                              help="The study shows the 8 kW and the 40 kW motor.")
    view.finish()
    subset = None if driver == ALL else driver

    st.subheader("Saving by source per motor size, human (HD) beside automated (AV) (study Fig. 11a)")
    st.plotly_chart(figures.source_split_figure(compute.summary("source_split", driver=subset)), key="source_split")

    st.subheader("The engine's average brake-specific fuel consumption (study Fig. 11b)")
    st.plotly_chart(figures.bsfc_figure(compute.summary("average_bsfc", driver=subset)), key="average_bsfc")

    st.subheader("Saving from regeneration against the trip's mean deceleration (study Fig. 12)")
    if not motors:
        st.info("Choose at least one motor in the sidebar.")
    else:
        regen = compute.summary("regen_vs_deceleration", driver=subset, motors=tuple(motors))
        marks = compute.driver_marks(regen["points"], None if subset is None else [subset])
        st.plotly_chart(figures.regen_figure(regen["points"], regen["fits"], marks), key="regen_vs_decel")
        st.caption("Filled markers: human driver; open markers: automated car; stars: a driver's average "
                   "(the most and the least braking-intensive drivers, or the chosen one). Dashed fits are the AV's.")
