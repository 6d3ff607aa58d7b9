"""Your drive: upload a log (CSV, Excel, GPX or TCX), see it checked and cleaned, its automated twin, the sweep of
the ICEV and the six motors for human and automated driving, the recommended motor, the optimal controller's trace,
and on request the same under a real-time controller beside the optimum."""

import streamlit as st

from dashboard import layout

layout.page("Your drive", "Upload a speed log of your own: a CSV or an Excel workbook with a time column (seconds "
            "or timestamps) and a speed column, a GPX track or a Garmin TCX activity. It goes through the same "
            "cleaning as the built-in trips, gets its automated twin, and is solved with the ICEV and all six "
            "motors. The file stays in this browser session's memory (so it is still here after a visit to another "
            "page); nothing is stored on the server.", charts=True)

with layout.guarded():
    import pandas as pd

    from dashboard import selectors, solves, uploads, whatif
    from dashboard.choices import Choices
    from dashboard.controller_views import compare_on_trip, compare_sweep, trace_chart
    from dashboard.export import chart, file_stem
    from dashboard.figures.study import bsfc_figure, source_split_figure
    from dashboard.figures.trip import speed_gap_figure, trip_sweep_figure
    from dashboard.style import CONTROLLER_NAMES, DRIVING_NAMES, powertrain_name
    from hevcore.analysis import (DEFAULT_RULE, average_bsfc, combined_saving, controller_gap, recommend_for_trip,
                                  source_split)
    from hevcore.cycles import export_csv, get_cycle
    from hevcore.errors import CycleError

    # What a log shows that only the what-ifs change (its twin, the sweep's figures, the recommendation), built
    # once and shared, read only: plotly's checks made the figures most of a rerun's time.
    @st.cache_resource(show_spinner=False, max_entries=8)
    def twin_view(digest: str, _cycle, _twin):
        return speed_gap_figure(_cycle.speed_mps, _twin.cycle.speed_mps, _twin.lead.speed_mps, _twin.gap_m,
                                _twin.window.d_min_m, _twin.window.d_max_m)

    @st.cache_resource(show_spinner=False, max_entries=8, hash_funcs=whatif.HASH)
    def sweep_view(digest: str, settings: whatif.WhatIf, _sweep: pd.DataFrame) -> dict:
        split, bsfc = source_split(_sweep), average_bsfc(_sweep)
        return {"advice": recommend_for_trip(_sweep), "together": combined_saving(_sweep).set_index("motor_kw"),
                "sweep": trip_sweep_figure(_sweep), "split": split, "split_figure": source_split_figure(split),
                "bsfc": bsfc, "bsfc_figure": bsfc_figure(bsfc)}

    @st.cache_resource(show_spinner=False, max_entries=8, hash_funcs=whatif.HASH)
    def controller_view(digest: str, settings: whatif.WhatIf, controller: str, _rows: pd.DataFrame):
        return {who: recommend_for_trip(_rows, who) for who in ("dp", controller)}, controller_gap(_rows, controller)

    choices = Choices(("motor", "driving", "controller", *whatif.PARAMS))
    with layout.choices_box():
        # Any file reaches the importer, which names what a refused one is and what to export instead.
        uploaded = st.file_uploader("Your log", key="upload_file", width=420)
        unit = choices.choose(st.selectbox, "upload_unit", uploads.UNIT_LABEL, list(uploads.UNITS), uploads.FROM_COLUMN,
                              format_func=uploads.UNITS.get, parse=lambda raw: None, width=200,
                              help="GPX and TCX speeds come from the file itself. For a CSV or a workbook, the "
                                   "speed column's name (speed_kmh, speed_mph, speed_mps) tells the unit unless you "
                                   "choose one here.")
        motor_kw, drivings, controller = selectors.trip_powertrain(choices)
    settings = whatif.panel(choices, motor_kw)
    choices.finish()
    causal = controller != selectors.OPTIMUM_ONLY

    kept = uploads.kept_log()
    if uploaded is not None:
        try:
            kept = uploads.import_upload(uploaded.getvalue(), uploaded.name, unit)
        except CycleError as exc:
            st.error(f"This log cannot be used: {layout.sentence(str(exc))}", icon=":material/error:")
            st.stop()
    elif kept is not None:
        note, forget = st.columns([5, 1], vertical_alignment="center")
        note.info(f"Showing your log **{kept.name}**, uploaded earlier in this session. Upload another to replace "
                  "it.", icon=":material/history:")
        forget.button("Forget this log", on_click=uploads.forget_log, key="forget_log", icon=":material/delete:")
    if kept is None:
        st.info("Upload a log to begin: CSV, Excel (.xlsx), GPX or TCX. To try it out, download a built-in cycle "
                "below and upload it as it is: its `speed_mps` column says the speeds are in m/s.")
        st.download_button("Download an example log (EPA UDDS, CSV)", export_csv(get_cycle("udds")),
                           file_name="udds.csv", mime="text/csv", key="example_download")
        st.stop()

    cycle = kept.imported.cycle
    for warning in kept.imported.warnings:
        st.warning(layout.sentence(uploads.for_the_page(warning)))
    stats = cycle.stats
    layout.metrics([("Duration", f"{stats.duration_s / 60:.1f} min", None),
                    ("Distance", f"{stats.distance_km:.2f} km", None),
                    ("Mean speed", f"{stats.mean_speed_kmh:.1f} km/h", None),
                    ("Mean acceleration", f"{stats.mean_accel_mps2:.2f} m/s²", None),
                    ("Stops", f"{stats.stops_per_km:.1f} per km", None)])
    st.caption(f"Cleaning: {kept.imported.report.summary()}.")

    st.subheader("Your drive and its automated twin")
    twin = solves.twin(cycle)
    chart(twin_view(cycle.digest, cycle, twin), file_stem("speed_and_gap", cycle.id),
          lambda: pd.DataFrame({"time_s": range(len(cycle.speed_mps)), "human_speed_mps": cycle.speed_mps,
                                "av_speed_mps": twin.cycle.speed_mps, "gap_m": twin.gap_m}),
          key="upload_twin")

    st.subheader("The ICEV and the six motors, human and automated")
    sweep = uploads.sweep(cycle, settings)
    failed = sweep[sweep["status"] != "ok"]
    for _, row in failed.iterrows():
        st.warning(f"{powertrain_name(row['motor_kw'])}, {DRIVING_NAMES[row['driving']]}: {row['status']}.")
    if len(failed) == len(sweep):
        st.error("No powertrain can follow this trip; see the messages above.", icon=":material/error:")
        st.stop()

    view = sweep_view(cycle.digest, settings, sweep)
    advice = view["advice"]
    numbers = []
    for driving in DRIVING_NAMES:
        pick = advice.get(driving)
        if pick is not None and pick.motor_kw is not None:
            numbers.append((f"Motor, {DRIVING_NAMES[driving]}", f"{pick.motor_kw:g} kW",
                            f"{pick.saving_pct:.1f} % less fuel than the ICEV on this trip."))
    if len(numbers) == len(DRIVING_NAMES):
        av_icev = sweep[(sweep["driving"] == "av") & (sweep["motor_kw"] == 0)].iloc[0]
        numbers.append(("Fuel saved, smoothing alone", f"{av_icev['dfc_s_pct']:.1f} %",
                        "Your trip in the ICEV, driven as the automated car would, against your own driving."))
        together = view["together"].loc[advice["av"].motor_kw, "mean"]
        numbers.append(("Fuel saved, automated hybrid", f"{together:.1f} %",
                        (f"The automated {advice['av'].motor_kw:g} kW hybrid against your own driving in the "
                         "ICEV.")))
        layout.metrics(numbers)
        st.caption(f"The rule: {DEFAULT_RULE.describe()}, on this trip, as for the study's trips. One trip says "
                   "less than the study's: see Motor sizing for the spread over trips.")
    else:
        reasons = "; ".join(f"{DRIVING_NAMES[d]}: {a.reason}" for d, a in advice.items() if a.reason)
        st.info(f"No motor is recommended for this trip ({reasons}). The figures below show what the solves "
                "found.", icon=":material/info:")
    chart(view["sweep"], file_stem("sweep", cycle.id), sweep, key="upload_sweep")
    chart(view["split_figure"], file_stem("saving_by_source", cycle.id), view["split"], key="upload_sources")
    chart(view["bsfc_figure"], file_stem("average_bsfc", cycle.id), view["bsfc"], key="upload_bsfc")

    if causal:
        name = CONTROLLER_NAMES[controller]
        st.subheader(f"The six motors under {name} beside the optimum")
        rows = uploads.controller_sweep(cycle, settings, controller)
        for _, row in rows[(rows["status"] != "ok") & (rows["controller"] == controller)].iterrows():
            st.warning(f"{name}, {powertrain_name(row['motor_kw'])}, {DRIVING_NAMES[row['driving']]}: "
                       f"{row['status']}.")
        advice, gap = controller_view(cycle.digest, settings, controller, rows)
        compare_sweep(gap,
                      {who: {d: a.motor_kw for d, a in found.items()} for who, found in advice.items()},
                      controller, list(DRIVING_NAMES), cycle.id, key="upload_controllers",
                      reasons={(who, d): a.reason for who, found in advice.items() for d, a in found.items()})

    st.subheader(f"{powertrain_name(motor_kw)}, second by second: the optimum" +
                 (f" and {CONTROLLER_NAMES[controller]}" if causal else ""))
    with st.spinner("Solving the optimal controller..."):
        driven = {d: solves.driven_cycle(cycle, d) for d in drivings}
        optimum = {d: solves.solution(driven[d], motor_kw, settings) for d in drivings}
        rivals = {d: solves.solution(driven[d], motor_kw, settings, controller) for d in drivings} if causal else {}
    if causal:
        compare_on_trip(optimum, rivals, controller, motor_kw)
    shown = {("dp", d): s for d, s in optimum.items()} | {(controller, d): s for d, s in rivals.items()}
    chart(trace_chart(cycle.digest, settings, motor_kw, tuple(drivings), controller, optimum, rivals),
          file_stem("trace", cycle.id, powertrain_name(motor_kw), controller if causal else ""),
          lambda: pd.concat([s.trace.assign(driving=d, controller=c) for (c, d), s in shown.items()],
                            ignore_index=True), key="upload_trace")
    st.download_button("Download the cleaned log (CSV)", lambda: export_csv(cycle), file_name=f"{cycle.id}.csv",
                       mime="text/csv", key="cleaned_download", icon=":material/download:", on_click="ignore")
