"""How it works, for a classroom projector: where the fuel's energy goes in the ICEV and in the hybrid (Sankey
diagrams), the hybrid's saving built up one mechanism at a time from restricted optimal solves, and how the
optimiser decides: its cost-to-go over time and SoC, and the controls it weighs at a chosen second."""

import streamlit as st

from dashboard import layout

layout.page("How it works", "One trip, two cars: where the energy of the fuel goes, how each thing a hybrid "
            "can do, one after the other, lowers the fuel the optimiser needs, and how the optimiser decides, "
            "second by second.", charts=True)

with layout.guarded():
    from dashboard import selectors, solves, teaching, teaching_figures
    from dashboard.choices import Choices
    from dashboard.export import chart, file_stem
    from dashboard.style import DRIVING_NAMES, powertrain_name
    from dashboard.whatif import default_whatif
    from hevcore.analysis.mechanisms import STEP_NAMES
    from hevcore.components import default_machines

    choices = Choices((*selectors.TRIP_PARAMS, "motor", "driving", "step", "second"))
    with layout.choices_box():
        trip = selectors.trip(choices)
        sizes = default_machines().study_sizes_kw
        motor_kw = float(choices.choose(st.select_slider, "motor", "Powertrain", list(sizes),
                                        selectors.default_motor_kw(), format_func=powertrain_name,
                                        to_text=selectors.motor_text, width=selectors.WIDTHS["motor"],
                                        parse=lambda raw: selectors.parse_motor(raw, sizes, icev=False)))
        driving = choices.choose(st.radio, "driving", "Driving", list(DRIVING_NAMES), "hd",
                                 format_func=DRIVING_NAMES.get, horizontal=True, width=selectors.WIDTHS["driving"])
    whatif = default_whatif()
    with st.spinner("Solving the trip five times: the ICEV, three restricted hybrids and the full hybrid..."):
        cycle = solves.driven_cycle(trip, driving)
        split = teaching.mechanisms(cycle, motor_kw, whatif)
        icev_flows, hybrid_flows = teaching.flows(cycle, motor_kw, whatif)
    hybrid_name = powertrain_name(motor_kw)
    teaching.enlarge()

    st.header("Where the fuel's energy goes")
    teaching.say(teaching.sankey_words(icev_flows, hybrid_flows, hybrid_name, DRIVING_NAMES[driving]))
    st.plotly_chart(teaching_figures.energy_sankey_figure(icev_flows, hybrid_flows, hybrid_name), key="sankey")

    st.header("The saving, one mechanism at a time")

    @st.fragment
    def guided_sequence() -> None:
        """The steps, redrawn alone when another step is chosen (the diagrams above stay as they are)."""
        with layout.guarded():  # a fragment reruns outside the page's guard
            step = choices.choose(st.radio, "step", "Step", list(range(len(STEP_NAMES))), 0,
                                  format_func=lambda i: f"{i + 1}. {STEP_NAMES[i]}", parse=teaching.parse_step,
                                  to_text=lambda i: str(i + 1), horizontal=True)
            choices.write_url()  # a fragment's rerun does not reach choices.finish()
            teaching.say(teaching.STEP_WORDS[step])
            solution = split.solutions[step]
            columns = st.columns(3)
            columns[0].metric("Fuel over the trip (g)", f"{solution.totals.fuel_g:.0f}")
            saving = 100.0 * (split.fuel_g[0] - split.fuel_g[step]) / split.fuel_g[0]
            columns[1].metric("Less than the ICEV (%)", f"{saving:.1f}" if step else "baseline")
            columns[2].metric("Engine starts", f"{solution.totals.engine_starts}")
            st.plotly_chart(teaching_figures.step_fuel_figure(STEP_NAMES, split.fuel_g, step, motor_kw), key="steps")
            colour = teaching_figures.step_colours(STEP_NAMES, motor_kw)[step]
            st.plotly_chart(teaching_figures.step_trace_figure(solution.trace, colour), key="step_trace")

    guided_sequence()

    st.subheader("Two ways to split the same saving")
    teaching.say(teaching.SPLIT_WORDS)
    teaching.show_table(teaching.split_table(split))

    st.header("How the optimiser decides")
    with st.spinner("Solving the full hybrid once more, keeping its cost-to-go..."):
        cost_map = teaching.cost_map(cycle, motor_kw, whatif)
    teaching.say(teaching.COST_TO_GO_WORDS)
    stem = file_stem(trip.id, hybrid_name, driving)
    st.download_button("The cost-to-go map's data (CSV)", lambda: teaching.cost_map_table(cost_map).to_csv(index=False),
                       file_name=f"{file_stem('cost_to_go', stem)}.csv", mime="text/csv", key="cost_to_go_csv",
                       icon=":material/table:", type="tertiary", on_click="ignore")

    @st.fragment
    def decision_at_a_second() -> None:
        """The cost-to-go with a marker at the chosen second and the controls weighed there, in one figure redrawn
        alone when the second changes."""
        with layout.guarded():
            from hevcore.dp.decision import explain_decision

            seconds = len(cycle.speed_mps)
            choices.seed("second", teaching.first_move(cycle), lambda v: isinstance(v, int) and 0 <= v < seconds,
                         lambda raw: teaching.parse_second(raw, seconds))
            second = int(st.slider("Second of the trip", 0, seconds - 1, key="second", step=1,
                                   persist_state="session", help="Move the marker along the optimal path; the "
                                   "arrow keys step one second."))
            choices.keep("second", str(second))
            choices.write_url()
            decision = explain_decision(teaching.kept_solve(cycle, motor_kw, whatif), second)
            teaching.say(teaching.decision_words(decision, float(cycle.speed_mps[second])))
            layers = teaching.cost_map_layers(cycle, motor_kw, whatif)
            chart(teaching_figures.decision_figure(cost_map, decision, layers),
                  file_stem("decision", stem, f"{second}s"), decision.table(), key="decision")

    decision_at_a_second()
    choices.finish()
