"""Components: the engine's BSFC map with a trip's operating points, the motors' efficiency maps and torque curves,
the battery's open-circuit voltage and resistance, and the torque converter's curves."""

import streamlit as st

from dashboard import layout

layout.page("Components", "The parts the optimiser works with, from `data/components`: where the chosen trip puts "
            "the engine and the motor on their maps.", charts=True)

with layout.guarded():
    import pandas as pd

    from dashboard import component_maps as maps
    from dashboard import selectors, solves
    from dashboard.choices import Choices
    from dashboard.export import chart, file_stem
    from dashboard.figures.components import battery_figure, converter_figure, engine_map_figure, motor_map_figure
    from dashboard.selectors import default_motor_kw
    from dashboard.style import motor_label, powertrain_name
    from dashboard.whatif import default_whatif
    from hevcore.units import RPM_PER_RADPS

    # The figures are built once per view and shared, read only: a change of trip, motor or driving rebuilds only
    # the two maps it changes, where plotly's checks would rebuild all four (tens of milliseconds each).
    @st.cache_resource(show_spinner=False, max_entries=32)
    def engine_chart(digest: str, motor_kw: float, drivings: tuple[str, ...], label: str, _points):
        return engine_map_figure(maps.engine_map(), _points, label)

    @st.cache_resource(show_spinner=False, max_entries=32)
    def motor_chart(map_kw: float, digest: str, motor_kw: float, drivings: tuple[str, ...], label: str, _points):
        return motor_map_figure(maps.machine_map(map_kw), maps.machine_curves(), _points, label)

    @st.cache_resource(show_spinner=False, max_entries=8)
    def battery_chart(energy_kwh: float, window: tuple[float, float]):
        return battery_figure(maps.battery_curves(energy_kwh), window)

    @st.cache_resource(show_spinner=False, max_entries=1)
    def converter_chart():
        return converter_figure(maps.converter_curves())

    curves = maps.machine_curves()
    choices = Choices((*selectors.TRIP_PARAMS, "motor", "driving"))
    with layout.choices_box():
        trip = selectors.trip(choices)
        motor_kw = selectors.motor(choices, [c.motor_kw for c in curves])
        drivings = selectors.driving(choices, default="hd")
    choices.finish()
    settings = default_whatif()

    solves.ensure_optimiser()
    with st.spinner("Solving the optimal controller..."):
        traces = {d: solves.solution(solves.driven_cycle(trip, d), motor_kw, settings).trace for d in drivings}
    label = f"{powertrain_name(motor_kw)}, {trip.name}"

    st.subheader(f"Engine: brake-specific fuel consumption, with the operating points of {powertrain_name(motor_kw)}")
    points = {d: (t.loc[t["engine_on"], "engine_speed_radps"].to_numpy(),
                  t.loc[t["engine_on"], "engine_torque_nm"].to_numpy()) for d, t in traces.items()}
    chart(engine_chart(trip.digest, motor_kw, tuple(drivings), label, points),
          file_stem("engine_map", trip.id, powertrain_name(motor_kw)),
          lambda: pd.concat([t.loc[t["engine_on"], ["time_s", "engine_speed_radps", "engine_torque_nm"]]
                             .assign(driving=d) for d, t in traces.items()], ignore_index=True), key="engine_map")
    st.caption("The map is light where the engine burns least per kWh. Operating points are the seconds the engine "
               "runs; the CSV holds them (speed in rad/s).")

    map_kw = motor_kw or default_motor_kw()
    st.subheader(f"Motor and inverter: efficiency of the {map_kw:g} kW machine, torque curves of all six")
    machine = maps.machine_map(map_kw)
    motor_points = None
    if motor_kw:
        working = {d: t[t["motor_torque_nm"] != 0] for d, t in traces.items()}  # the seconds the motor works
        motor_points = {d: (t["motor_speed_radps"].to_numpy(), t["motor_torque_nm"].to_numpy())
                        for d, t in working.items()}
    else:
        st.caption(f"The ICEV has no motor; the map shows the {map_kw:g} kW machine without operating points.")
    chart(motor_chart(map_kw, trip.digest, motor_kw, tuple(drivings), label, motor_points),
          file_stem("motor_map", f"{map_kw:g}kW", trip.id),
          lambda: pd.DataFrame([{"motor": motor_label(c.motor_kw), "machine": c.name,
                                 "speed_rpm": w * RPM_PER_RADPS, "torque_nm": t}
                                for c in curves for w, t in zip(c.speed_radps, c.torque_nm)]), key="motor_map")
    top_rpm = machine.top_speed_radps * RPM_PER_RADPS
    st.caption(f"In the P2 position the motor turns with the crank, so the map stops at the engine's "
               f"{top_rpm:,.0f} rpm, whatever the machine could reach on its own.")
    st.dataframe(pd.DataFrame([{"motor": motor_label(c.motor_kw), "machine": c.name,
                                "peak torque (N m)": round(c.peak_torque_nm),
                                "base speed (rpm)": round(c.base_speed_radps * RPM_PER_RADPS),
                                "measured or scaled": "scaled" if c.scaled else "measured"} for c in curves]),
                 hide_index=True, key="machines")
    scaled = [c for c in curves if c.scaled and any(o.peak_torque_nm < c.peak_torque_nm and o.motor_kw > c.motor_kw
                                                   for o in curves)]
    for c in scaled:
        reference = next(o for o in curves if o.motor_kw == c.reference_kw)
        st.caption(f"Why the {c.motor_kw:g} kW curve lies above larger machines': it is the measured "
                   f"{reference.motor_kw:g} kW machine scaled in power at the same base speed "
                   f"({c.base_speed_radps * RPM_PER_RADPS:,.0f} rpm), so its torque grows with the power to "
                   f"{c.peak_torque_nm:.0f} N m, while the larger measured machines reach their power at higher "
                   "base speeds, with less torque.")

    left, right = st.columns(2)
    with left:
        st.subheader("Battery")
        battery = maps.battery_curves(settings.battery_kwh)
        chart(battery_chart(settings.battery_kwh, (settings.soc_min, settings.soc_max)), file_stem("battery"),
              pd.DataFrame({"soc": battery.soc, "ocv_v": battery.ocv_v, "discharge_ohm": battery.discharge_ohm,
                            "charge_ohm": battery.charge_ohm}), key="battery_curves")
        st.caption(f"{battery.energy_kwh:g} kWh, {battery.capacity_ah:.2f} A h; the shaded band is the SoC window "
                   "the optimiser keeps to.")
    with right:
        st.subheader("Torque converter")
        converter = maps.converter_curves()
        chart(converter_chart(), file_stem("torque_converter"),
              pd.DataFrame({"speed_ratio": converter.speed_ratio, "torque_ratio": converter.torque_ratio,
                            "k_factor_rpm_per_sqrt_nm": converter.k_factor_rpm}), key="converter_curves")
