"""Trip explorer: one trip, one powertrain, human and/or automated driving; the optimal controller's trace (Fig. 6)."""

import streamlit as st

from dashboard import layout

layout.page("Trip explorer", "Pick a driver, a trip and a powertrain. The dynamic programme finds the fuel-optimal "
            "gear, engine on/off and motor torque for every second of the trip, knowing the whole trip in "
            "advance; the automated car drives the same traffic as smoothly as safe gaps allow.", charts=True)

with layout.guarded():
    import pandas as pd
    from dashboard import compute, figures
    from dashboard.style import DRIVING_NAMES, powertrain_name
    from dashboard.view import TRIP_PARAMS, WHATIF_PARAMS, View, driving_list

    view = View((*TRIP_PARAMS, "motor", "driving", *WHATIF_PARAMS))
    trip = view.trip()
    motor_kw = view.motor()
    drivings = driving_list(view.driving())
    whatif = view.whatif()
    view.finish()

    with st.spinner("Solving the optimal controller..."):
        cycles = {d: compute.driven_cycle(trip, d) for d in drivings}
        solutions = {d: compute.solution(cycles[d], motor_kw, whatif) for d in drivings}
        splits = {d: compute.breakdown(cycles[d], motor_kw, whatif) for d in drivings}

    for driving, sol in solutions.items():
        t, split = sol.totals, splits[driving]
        st.markdown(f"**{powertrain_name(motor_kw)}, {DRIVING_NAMES[driving]}** · {t.distance_km:.2f} km · "
                    f"SoC {100 * t.soc_initial:.1f} → {100 * t.soc_final:.1f} % · solved in {sol.solve_s:.2f} s")
        columns = st.columns(5)
        columns[0].metric("Fuel consumption (L/100 km)", f"{t.fc_l_per_100km:.2f}")
        columns[1].metric("Saving vs ICEV (%)", f"{split.total_pct:.1f}" if split else "baseline")
        columns[2].metric("Engine starts", f"{t.engine_starts}")
        columns[3].metric("Gear shifts", f"{t.gear_shifts}")
        recovered_kj = f"{split.recovered_energy_j / 1000:.0f}" if split else "none"
        columns[4].metric("Recovered braking energy (kJ)", recovered_kj)
    st.plotly_chart(figures.trace_figure({d: s.trace for d, s in solutions.items()}, motor_kw), key="trace_figure")

    table = pd.concat([s.trace.assign(driving=d) for d, s in solutions.items()], ignore_index=True)
    st.download_button("Download the trace (CSV)", table.to_csv(index=False).encode(),
                       file_name=f"{trip.id}_{'icev' if not motor_kw else f'hev{motor_kw:g}kw'}.csv",
                       mime="text/csv", key="trace_download")
    st.caption("Columns are SI: s, m/s, N m, rad/s, W, g/s; `soc` is a fraction. The sweep over every motor "
               "size for all trips is on the Motor sizing page.")
