"""Trip explorer: one trip, one powertrain, human and/or automated driving; the optimal controller's trace (Fig. 6),
with a real-time controller's beside it on request."""

import streamlit as st

from dashboard import layout

layout.page("Trip explorer", "Pick a driver, a trip and a powertrain. The dynamic programme finds the fuel-optimal "
            "gear, engine on/off and motor torque for every second of the trip, knowing the whole trip in "
            "advance; the automated car drives the same traffic as smoothly as safe gaps allow.", charts=True)

with layout.guarded():
    import pandas as pd

    from dashboard import selectors, solves, whatif
    from dashboard.choices import Choices
    from dashboard.controller_views import compare_on_trip, trace_chart
    from dashboard.export import chart, file_stem
    from dashboard.style import CONTROLLER_NAMES, DRIVING_NAMES, powertrain_name
    from hevcore.analysis import relative_saving_pct

    choices = Choices((*selectors.TRIP_PARAMS, "motor", "driving", "controller", *whatif.PARAMS))
    with layout.choices_box():
        trip = selectors.trip(choices)
        motor_kw, drivings, controller = selectors.trip_powertrain(choices)
    settings = whatif.panel(choices, motor_kw)
    choices.finish()
    causal = controller != selectors.OPTIMUM_ONLY

    solves.ensure_optimiser()
    with st.spinner("Solving the optimal controller..."):
        cycles, solutions, splits = solves.trip_view(trip, motor_kw, drivings, settings)
    if causal:
        with st.spinner(f"Driving the trip with {CONTROLLER_NAMES[controller]}..."):
            rivals = {d: solves.solution(cycles[d], motor_kw, settings, controller) for d in drivings}

    for driving, sol in solutions.items():
        t, split = sol.totals, splits[driving]
        st.markdown(f"**{powertrain_name(motor_kw)}, {DRIVING_NAMES[driving]}** · {t.distance_km:.2f} km · "
                    f"SoC {100 * t.soc_initial:.1f} → {100 * t.soc_final:.1f} % · solved in {sol.solve_s:.2f} s")
        layout.metrics([
            ("Fuel consumption", f"{t.fc_l_per_100km:.2f} L/100 km", "Fuel used over the trip, per 100 km."),
            ("Saving vs ICEV", f"{split.total_pct:.1f} %" if split else "baseline",
             "Less fuel than the ICEV driven the same way." if split else "The ICEV is the baseline."),
            ("Engine starts", f"{t.engine_starts}", None),
            ("Gear shifts", f"{t.gear_shifts}", None),
            ("Braking energy recovered", f"{split.recovered_energy_j / 1000:.0f} kJ" if split else "none",
             "Electrical energy the motor recovers while the car brakes."),
        ])
    if motor_kw and set(drivings) == set(DRIVING_NAMES):
        human_icev = solves.solution(cycles["hd"], 0.0, settings).totals.fc_l_per_100km
        automated = solutions["av"].totals.fc_l_per_100km
        st.success(f"Automated and hybrid together: the automated {powertrain_name(motor_kw)} uses "
                   f"**{relative_saving_pct(human_icev, automated):.1f} % less fuel** on this trip than the ICEV "
                   f"driven by its driver ({automated:.2f} against {human_icev:.2f} L/100 km).",
                   icon=":material/electric_car:")

    if causal:
        st.subheader(f"The optimum beside {CONTROLLER_NAMES[controller]}")
        compare_on_trip(solutions, rivals, controller, motor_kw)

    shown = {("dp", d): s for d, s in solutions.items()} | ({(controller, d): s for d, s in rivals.items()}
                                                            if causal else {})
    stem = file_stem("trace", trip.id, powertrain_name(motor_kw), "-".join(drivings), controller if causal else "")
    chart(trace_chart(trip.digest, settings, motor_kw, tuple(drivings), controller, solutions,
                      rivals if causal else {}), stem,
          lambda: pd.concat([s.trace.assign(driving=d, controller=c) for (c, d), s in shown.items()],
                            ignore_index=True), key="trace_figure")
    st.caption("The CSV's columns are SI: s, m/s, N m, rad/s, W, g/s; `soc` is a fraction. The sweep over every "
               "motor size for all trips is on the Motor sizing page.")
