"""Velocity smoothing: what the automated car saves over the human on each powertrain (Fig. 10), how much less it
accelerates and brakes (Fig. 3), and one trip's human and automated speed with the gap to the lead."""

import streamlit as st

from dashboard import layout

layout.page("Velocity smoothing", "The automated twin follows the lead the human followed (recovered by inverting "
            "the Intelligent Driver Model) as smoothly as a safe gap window allows: same traffic, same trip "
            "length, gentler speed. Saving from smoothing is the automated car's fuel saving over the human on "
            "the same powertrain.", charts=True)

with layout.guarded():
    from dashboard import compute, figures
    from dashboard.view import TRIP_PARAMS, View, group_title

    view = View((*TRIP_PARAMS, "scope"))
    trip = view.trip()
    own = group_title(compute.group_of(trip))
    scope = view.choose("scope", "Distributions over", ["all", "driver"], "all", widget="radio",
                        format_func=lambda s: "all urban trips" if s == "all" else f"the urban trips of {own}")
    view.finish()

    st.subheader("Saving from smoothing against motor size, per driver, ICEV first (study Fig. 10)")
    try:
        smoothing = compute.summary("smoothing_by_driver")
    except compute.ResultsMissing as exc:
        st.info(str(exc))
    else:
        st.plotly_chart(figures.smoothing_figure(smoothing, highlight=[trip.driver] if trip.driver else []),
                        key="smoothing_by_driver")

    st.subheader("Mean acceleration and deceleration per trip, human vs automated (study Fig. 3)")
    stats = compute.library_smoothing()
    if scope == "driver":
        stats = stats[stats["driver"] == compute.group_of(trip)]
    st.plotly_chart(figures.acceleration_figure(stats), key="acceleration_distributions")

    st.subheader(f"One trip: {trip.name}")
    twin = compute.twin(trip)
    columns = st.columns(4)
    human, av = twin.human.stats, twin.cycle.stats
    columns[0].metric("Mean acceleration, human → AV (m/s²)",
                      f"{human.mean_accel_mps2:.2f} → {av.mean_accel_mps2:.2f}")
    columns[1].metric("Mean deceleration, human → AV (m/s²)",
                      f"{human.mean_decel_mps2:.2f} → {av.mean_decel_mps2:.2f}")
    columns[2].metric("Distance, human / AV (km)", f"{human.distance_km:.2f} / {av.distance_km:.2f}")
    columns[3].metric("Largest gap-window violation (m)", f"{twin.max_window_violation_m:.2f}")
    st.plotly_chart(figures.speed_gap_figure(twin.human.speed_mps, twin.cycle.speed_mps, twin.lead.speed_mps,
                                             twin.gap_m, twin.window.d_min_m, twin.window.d_max_m),
                    key="speed_and_gap")
