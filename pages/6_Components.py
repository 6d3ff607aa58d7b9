"""Components: the engine's BSFC map with a trip's operating points, the motors' efficiency maps and torque curves,
the battery's open-circuit voltage and resistance, and the torque converter's curves."""

import streamlit as st

from dashboard import layout

layout.page("Components", "The parts the optimiser works with, from `data/components`: where the chosen trip puts "
            "the engine and the motor on their maps.", charts=True)

with layout.guarded():
    from dashboard import compute, figures
    from dashboard.style import STUDY_MOTORS_KW, powertrain_name
    from dashboard.view import TRIP_PARAMS, View, driving_list

    view = View((*TRIP_PARAMS, "motor", "driving"))
    trip = view.trip()
    motor_kw = view.motor()
    drivings = driving_list(view.driving(default="hd"))
    view.finish()
    whatif = compute.default_whatif()

    with st.spinner("Solving the optimal controller..."):
        traces = {d: compute.solution(compute.driven_cycle(trip, d), motor_kw, whatif).trace for d in drivings}

    st.subheader(f"Engine: brake-specific fuel consumption, with the operating points of {powertrain_name(motor_kw)}")
    engine = compute.engine_map()
    points = {}
    for driving, t in traces.items():
        running = t[t["engine_on"]]
        points[driving] = (running["engine_speed_radps"].to_numpy(), running["engine_torque_nm"].to_numpy())
    st.plotly_chart(figures.engine_map_figure(engine["speed_radps"], engine["torque_nm"], engine["bsfc_g_per_kwh"],
                                              engine["full_load"], engine["closed_throttle"], points, motor_kw),
                    key="engine_map")

    map_kw = motor_kw or 12.0
    st.subheader(f"Motor and inverter: efficiency of the {map_kw:g} kW machine, torque curves of all six")
    if not motor_kw:
        st.caption("The ICEV has no motor; the map shows the 12 kW machine without operating points.")
    motor = compute.motor_map(map_kw)
    motor_points = None
    if motor_kw:
        motor_points = {d: (t["motor_speed_radps"].to_numpy(), t["motor_torque_nm"].to_numpy())
                        for d, t in traces.items()}
    st.plotly_chart(figures.motor_map_figure(motor["speed_radps"], motor["torque_nm"], motor["efficiency"],
                                             compute.torque_curves(STUDY_MOTORS_KW), map_kw, motor_points),
                    key="motor_map")

    left, right = st.columns(2)
    with left:
        st.subheader("Battery")
        battery = compute.battery_curves(whatif)
        st.plotly_chart(figures.battery_figure(battery["soc"], battery["ocv_v"], battery["discharge_ohm"],
                                               battery["charge_ohm"], (whatif.soc_min, whatif.soc_max)),
                        key="battery_curves")
        st.caption(f"{whatif.battery_kwh:g} kWh, {battery['capacity_ah']:.2f} A h; the shaded band is the SoC window "
                   "the optimiser keeps to.")
    with right:
        st.subheader("Torque converter")
        converter = compute.converter_curves()
        st.plotly_chart(figures.converter_figure(converter["speed_ratio"], converter["torque_ratio"],
                                                 converter["k_factor_rpm"]), key="converter_curves")
