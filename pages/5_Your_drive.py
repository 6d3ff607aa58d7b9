"""Your drive: upload a log (CSV or GPX), see it checked and cleaned, its automated twin, the sweep of the ICEV and
the six motors for human and automated driving, the recommended motor, and the optimal controller's trace."""

import streamlit as st

from dashboard import layout

layout.page("Your drive", "Upload a speed log of your own: a CSV with a time column (seconds or timestamps) and a "
            "speed column, or a GPX track. It goes through the same cleaning as the built-in trips, gets its "
            "automated twin, and is solved with the ICEV and all six motors. The file stays in this browser "
            "session's memory; nothing is stored on the server.", charts=True)

with layout.guarded():
    from dashboard import compute, figures
    from dashboard.style import DRIVING_NAMES, powertrain_name
    from dashboard.view import WHATIF_PARAMS, View, driving_list
    from hevcore.cycles import get_cycle
    from hevcore.errors import CycleError

    view = View(("motor", "driving", *WHATIF_PARAMS))
    motor_kw = view.motor()
    drivings = driving_list(view.driving())
    upload_column, unit_column = st.columns([3, 1])
    unit = unit_column.selectbox("Speed unit of a CSV", list(compute.UNITS), format_func=compute.UNITS.get,
                                 key="upload_unit",
                                 help="GPX speeds come from the positions; for a CSV, the speed column's name "
                                      "(e.g. speed_kmh) tells the unit unless you choose one here.")
    uploaded = upload_column.file_uploader("Your log", type=["csv", "gpx"], key="upload_file")
    whatif = view.whatif()
    view.finish()

    if uploaded is None:
        st.info("Upload a CSV or GPX log to begin. To try it out, download a built-in cycle below and upload it "
                "with the unit m/s.")
        st.download_button("Download an example log (EPA UDDS, CSV)", compute.cycle_csv(get_cycle("udds")),
                           file_name="udds.csv", mime="text/csv", key="example_download")
        st.stop()

    try:
        imported = compute.import_upload(uploaded.getvalue(), uploaded.name, unit)
    except CycleError as exc:
        st.error(f"This log cannot be used: {exc}.", icon=":material/error:")
        st.stop()
    cycle = imported.cycle
    for warning in imported.warnings:
        st.warning(warning)
    stats = cycle.stats
    columns = st.columns(5)
    columns[0].metric("Duration", f"{stats.duration_s / 60:.1f} min")
    columns[1].metric("Distance", f"{stats.distance_km:.2f} km")
    columns[2].metric("Mean speed", f"{stats.mean_speed_kmh:.1f} km/h")
    columns[3].metric("Mean acceleration", f"{stats.mean_accel_mps2:.2f} m/s²")
    columns[4].metric("Stops", f"{stats.stops_per_km:.1f} per km")
    st.caption(f"Cleaning: {imported.report.summary()}.")

    st.subheader("Your drive and its automated twin")
    twin = compute.twin(cycle)
    st.plotly_chart(figures.speed_gap_figure(cycle.speed_mps, twin.cycle.speed_mps, twin.lead.speed_mps, twin.gap_m,
                                             twin.window.d_min_m, twin.window.d_max_m), key="upload_twin")

    st.subheader("The ICEV and the six motors, human and automated")
    bar = st.progress(0.0, text="Solving...")
    sweep = compute.sweep(cycle, whatif, lambda fraction, message: bar.progress(min(fraction, 1.0), text=message))
    bar.empty()
    failed = sweep[sweep["status"] != "ok"]
    for _, row in failed.iterrows():
        st.warning(f"{powertrain_name(row['motor_kw'])}, {DRIVING_NAMES[row['driving']]}: {row['status']}.")
    if len(failed) == len(sweep):
        st.error("No powertrain can follow this trip; see the messages above.", icon=":material/error:")
        st.stop()

    recommended = compute.trip_summary("recommended_motor", sweep)
    columns = st.columns(len(recommended) + 1)
    for column, driving in zip(columns, ("hd", "av")):
        if driving in recommended:
            kw = recommended[driving]
            row = sweep[(sweep["driving"] == driving) & (sweep["motor_kw"] == kw)].iloc[0]
            column.metric(f"Recommended motor, {DRIVING_NAMES[driving]}", f"{kw:g} kW",
                          f"{row['dfc_h_pct']:.1f} % saving vs ICEV", delta_color="off", delta_arrow="off")
    av_icev = sweep[(sweep["driving"] == "av") & (sweep["motor_kw"] == 0)]["dfc_s_pct"]
    if not av_icev.empty:
        columns[-1].metric("Automated vs human, ICEV", f"{av_icev.iloc[0]:.1f} % less fuel")
    st.plotly_chart(figures.trip_sweep_figure(sweep), key="upload_sweep")
    left, right = st.columns(2)
    with left:
        st.plotly_chart(figures.source_split_figure(compute.trip_summary("source_split", sweep)),
                        key="upload_sources")
    with right:
        st.plotly_chart(figures.bsfc_figure(compute.trip_summary("average_bsfc", sweep)), key="upload_bsfc")

    st.subheader(f"The optimal controller: {powertrain_name(motor_kw)}")
    with st.spinner("Solving the optimal controller..."):
        traces = {d: compute.solution(compute.driven_cycle(cycle, d), motor_kw, whatif).trace for d in drivings}
    st.plotly_chart(figures.trace_figure(traces, motor_kw), key="upload_trace")
    downloads = st.columns(2)
    downloads[0].download_button("Download the cleaned log (CSV)", compute.cycle_csv(cycle),
                                 file_name=f"{cycle.id}.csv", mime="text/csv", key="cleaned_download")
    downloads[1].download_button("Download the sweep (CSV)", sweep.to_csv(index=False),
                                 file_name=f"{cycle.id}_sweep.csv", mime="text/csv", key="sweep_download")
