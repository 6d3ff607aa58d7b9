"""Which motor? The recommended motor for a human driver and for an automated car under each decision rule, how
sure (a bootstrap over trips), how robust to the model's estimates (the sensitivity sweep) and at what cost."""

import math

import streamlit as st

from dashboard import layout
from hevcore.units import KM_PER_MILE, LITRES_PER_US_GALLON

layout.page("Which motor?", "Which motor to fit, for human drivers and for an automated car: the answer under the "
            "rule you choose and how it moves with the rule's threshold, how sure it is over the trips (a bootstrap "
            "that resamples each driver's trips), how far the model's estimates move it, and what each motor costs "
            "against the fuel it saves.", charts=True)

RULES = ("abs:1", "abs:1.5", "abs:2", "abs:2.5", "abs:3", "abs:4", "abs:5",
         "rel:90", "rel:92.5", "rel:95", "rel:97.5", "rel:98", "rel:99", "npv")
TABLE_RULES = ("abs:1.5", "rel:95")
RESAMPLES = (500, 1000, 2000, 5000)
DRIVE_CASES = {"epri": "EPRI's cost formulas", "doe_2025": "DOE's 2025 target (low case)"}
DRIVE_FIELDS = ("motor_usd_per_kw", "motor_fixed_usd", "inverter_usd_per_kw", "inverter_fixed_usd")
# Inputs shown in the units their sources quote: the page's value is the model's times the factor, and the link's
# parameter is named for the page's unit.
UNITS = {"fuel_usd_per_l": (LITRES_PER_US_GALLON, "fuel_usd_per_gal"),
         "km_per_year": (1.0 / KM_PER_MILE, "miles_per_year"), "discount_rate": (100.0, "discount_pct")}
ECONOMIC_INPUTS = {
    # field: (label, low, high, step) in the page's unit
    "fuel_usd_per_l": ("Fuel price ($/gal)", 0.0, 30.0, 0.05),
    "km_per_year": ("Distance per year (miles)", 0.0, 100_000.0, 500.0),
    "years": ("Life (years)", 1.0, 40.0, 1.0),
    "discount_rate": ("Real discount rate (%)", 0.0, 30.0, 0.5),
    "motor_usd_per_kw": ("Motor, per kW ($/kW)", 0.0, 200.0, 0.5),
    "motor_fixed_usd": ("Motor, fixed part ($)", 0.0, 5_000.0, 10.0),
    "inverter_usd_per_kw": ("Inverter, per kW ($/kW)", 0.0, 200.0, 0.5),
    "inverter_fixed_usd": ("Inverter, fixed part ($)", 0.0, 5_000.0, 10.0),
    "battery_usd_per_kwh": ("Battery pack ($/kWh)", 0.0, 5_000.0, 5.0),
    "battery_kwh": ("Battery capacity (kWh)", 0.1, 20.0, 0.1),
    "integration_usd": ("Clutch and integration ($)", 0.0, 10_000.0, 50.0),
}
ECONOMIC_HELP = {
    "fuel_usd_per_l": "US regular gasoline averaged about $3.30 a gallon in 2024 (EIA).",
    "km_per_year": "FHWA: 11,599 miles per light-duty vehicle in 2019.",
    "discount_rate": "OMB Circular A-4 uses 3 % and 7 % real.",
    "battery_usd_per_kwh": "BloombergNEF's 2024 average pack price, $115/kWh, times 3: small high-power hybrid "
                           "packs cost more per kWh (an estimate).",
    "battery_kwh": "Only the battery's cost: the fuel savings are the study's, with its 1.2 kWh pack.",
    "integration_usd": "The clutch, cabling, cooling and controls, net of the starter and alternator (an estimate).",
}
ECONOMIC_PARAMS = tuple(UNITS.get(field, (1.0, field))[1] for field in ECONOMIC_INPUTS)
# The tabs below the answer, by their name in the link. Only the open tab is computed and drawn: the first view is
# the answer, its decision curve and its bootstrap, and each other part costs its time only when opened.
VIEWS = {"sure": "How sure", "drivers": "Per driver", "robust": "How robust", "cost": "At what cost"}
VIEW_KEY = "which_motor_view"
HEADLINE_WIDTH_PX = 270  # the headline's cards: their longest label and note fit, four to a row on a wide screen


def _shown(economics, field: str) -> float:
    """An input in the page's unit, rounded so that the sources' figures read as they are quoted."""
    return round(getattr(economics, field) * UNITS.get(field, (1.0,))[0], 6)


def economic_inputs(choices, where, compute):
    """The economics what-ifs: the drive-cost case, then every input of the cost model; returns the Economics."""
    case = choices.choose(where.radio, "drive_costs", "Motor and inverter costs", list(DRIVE_CASES), "epri",
                          format_func=DRIVE_CASES.get, horizontal=True, on_change=_apply_case, args=(compute,))
    shipped = compute.economics_defaults(case)
    columns = where.columns(4)
    values = {}
    for i, (field, (label, low, high, step)) in enumerate(ECONOMIC_INPUTS.items()):
        scale, param = UNITS.get(field, (1.0, field))
        value = choices.number(columns[i % 4], f"econ_{field}", label, _shown(shipped, field), low, high, step,
                               param=param, help=ECONOMIC_HELP.get(field))
        values[field] = value / scale
    values["years"] = int(values["years"])
    where.button("Reset the economics to the shipped defaults", on_click=_reset_economics, args=(compute,),
                 key="economics_reset")
    return shipped.with_changes(**values)


def _apply_case(compute) -> None:
    shipped = compute.economics_defaults(st.session_state["drive_costs"])
    st.session_state.update({f"econ_{field}": _shown(shipped, field) for field in DRIVE_FIELDS})


def _reset_economics(compute) -> None:
    st.session_state["drive_costs"] = "epri"
    shipped = compute.economics_defaults("epri")
    st.session_state.update({f"econ_{field}": _shown(shipped, field) for field in ECONOMIC_INPUTS})


def answer_cell(motor_kw: float, probability: float) -> str:
    return f"{motor_kw:g} kW" + ("" if math.isnan(probability) else f" ({100 * probability:.0f} %)")


with layout.guarded():
    import pandas as pd

    from dashboard import recommendation as compute
    from dashboard import selectors
    from dashboard.choices import Choices, one_of
    from dashboard.export import chart, file_stem
    from dashboard.figures import recommendation as figures
    from dashboard.study_results import result_drivers
    from dashboard.style import DRIVING_NAMES, group_title
    from hevcore.errors import HevcoreError

    # Figures that an economic input cannot change are built once (plotly's checks cost tens of milliseconds a
    # figure) and shared, read only.
    @st.cache_resource(show_spinner=False, max_entries=32)
    def decision_curve_chart(driver: str, resamples: int, seed: int, kind: str, threshold: float | None):
        curves = compute.decision_curves(driver, resamples, seed)
        return curves, figures.decision_curve_figure(curves, compute.savings().motors_kw, kind, threshold)

    @st.cache_resource(show_spinner=False, max_entries=32)
    def bootstrap_chart(rule_name: str, driver: str, resamples: int, seed: int):
        return figures.recommendation_figure(compute.recommendation(compute.rule(rule_name), driver, resamples, seed))

    @st.cache_resource(show_spinner=False, max_entries=2)
    def tornado_chart(stamp: float):
        spread = compute.tornado()
        return spread, figures.tornado_figure(spread)

    drivers = result_drivers()
    choices = Choices(("driver", "rule", "resamples", "seed", "view", "drive_costs", *ECONOMIC_PARAMS))
    with layout.choices_box():
        driver = selectors.cohort(choices, drivers, "Trips of") or selectors.ALL
        rule_name = choices.choose(st.selectbox, "rule", "Decision rule", RULES, compute.default_rule().name,
                                   width=200,
                                   help="abs:X: the smallest motor within X percentage points of the largest "
                                        "motor's mean saving. rel:P: the smallest motor reaching P % of it. npv: "
                                        "the motor with the largest net present value (the economics below).")
        resamples = choices.choose(st.select_slider, "resamples", "Bootstrap resamples", RESAMPLES, 2000,
                                   width=300,
                                   help="Each resample draws every driver's trips with replacement, as many as "
                                        "the driver has; human and automated share the draws.")
        seed = int(choices.number(st, "seed", "Bootstrap seed", 1.0, 0.0, 1e6, 1.0, width=160))

    headline, curve_box = st.container(), st.container()
    labels = list(VIEWS.values())
    choices.seed(VIEW_KEY, labels[0], lambda label: label in labels,
                 lambda raw: VIEWS[one_of(raw, VIEWS, "view")], "view")
    sure_box, table_box, robust_box, money_box = st.tabs(labels, key=VIEW_KEY, on_change="rerun")
    view = next(name for name, label in VIEWS.items() if label == st.session_state[VIEW_KEY])
    choices.keep("view", None if view == "sure" else view)

    def economics_view():
        """The economics: its inputs, the NPV of each motor and its best motor per driver and per estimate;
        returns the Economics and the npv rule's answer. Everything an economic input changes is drawn here, so
        that unless the page's rule is npv an economic what-if reruns only this part of the page."""
        inputs = st.expander("Economics: prices, use, discounting, costs (defaults and sources in "
                             "data/economics.toml)", expanded=True)
        economics = economic_inputs(choices, inputs, compute)
        choices.write_url()
        npv_rule = compute.rule("npv", economics)
        money = compute.recommendation(npv_rule, driver, resamples, seed)
        columns = st.columns(2)
        for column, (driving, found) in zip(columns, money.drivings.items()):
            switch = found.fuel_price_switch
            best = found.by_motor.set_index("motor_kw").loc[found.motor_kw]
            sides = [f"the {switch['below_motor_kw']:g} kW motor below ${switch['below_usd_per_l']:.2f}/L"
                     if switch["below_motor_kw"] is not None else None,
                     f"the {switch['above_motor_kw']:g} kW motor above ${switch['above_usd_per_l']:.2f}/L"
                     if switch["above_motor_kw"] is not None else None]
            column.metric(f"Largest NPV, {DRIVING_NAMES[driving]}", f"{found.motor_kw:g} kW",
                          f"${best['npv_usd']:,.0f} over {economics.years} years · pays back in "
                          f"{best['payback_years']:.1f} years", delta_color="off", delta_arrow="off")
            others = " and ".join(s for s in sides if s)
            column.caption(f"At other fuel prices another motor has the largest NPV: {others}." if others
                           else "The same motor has the largest NPV at every fuel price.")
            if best["npv_usd"] < 0:
                column.warning("No motor pays for itself at these inputs: the largest NPV is negative.")
        left, right = st.columns(2)
        by_motor = pd.concat([f.by_motor.assign(driving=d) for d, f in money.drivings.items()], ignore_index=True)
        with left:
            chart(figures.npv_figure({d: f.by_motor for d, f in money.drivings.items()}),
                  file_stem("npv_by_motor", driver), by_motor, key="npv")
        top = max(3.0 * economics.fuel_usd_per_l, 1.0)
        bands = compute.npv_bands(economics, driver)
        with right:
            chart(figures.npv_best_by_price_figure(bands, economics.fuel_usd_per_l, top, compute.savings().motors_kw),
                  file_stem("npv_best_by_fuel_price", driver),
                  pd.DataFrame([{"driving": d, "low_usd_per_l": b.low_usd_per_l, "high_usd_per_l": b.high_usd_per_l,
                                 "motor_kw": b.motor_kw} for d, found in bands.items() for b in found]),
                  key="npv_by_price")
        rows = []
        for driving, found in money.drivings.items():
            for row in found.by_motor.itertuples():
                rows.append({"driving": DRIVING_NAMES[driving], "motor (kW)": row.motor_kw,
                             "extra cost ($)": round(row.cost_usd), "fuel saved (L/yr)": round(row.fuel_l_per_year),
                             "fuel saved ($/yr)": round(row.fuel_usd_per_year),
                             "payback (years)": round(row.payback_years, 1), "NPV ($)": round(row.npv_usd),
                             "largest NPV in resamples (%)": round(100 * row.probability)})
        st.dataframe(rows, hide_index=True, key="economics_table")
        alternative = compute.alternative_discount_rate()
        if abs(alternative - economics.discount_rate) > 1e-9:
            other = compute.recommendation(compute.rule("npv", economics.with_changes(discount_rate=alternative)),
                                           driver, 0, seed)
            st.caption(f"At {100 * alternative:g} % (OMB Circular A-4's other rate) the largest NPV is "
                       + " and ".join(f"{f.motor_kw:g} kW for the {DRIVING_NAMES[d]}"
                                      for d, f in other.drivings.items()) + ".")
        st.markdown("**The largest NPV per driver**")
        st.dataframe(per_driver_table([npv_rule]), hide_index=True, key="npv_per_driver")
        if compute.sensitivity_stamp() is not None:
            changes_table([npv_rule], "npv_changes", "the motor with the largest NPV")
        return economics, money

    def per_driver_table(rules):
        """Per driver and trips, the motor under each rule with its share of resamples, human beside automated."""
        table = compute.recommendations_by_driver(rules, resamples, seed)
        table["answer"] = [answer_cell(kw, p) for kw, p in zip(table["motor_kw"], table["probability"])]
        table["column"] = [f"{'human' if d == 'hd' else 'automated'} · {r}" for d, r in
                           zip(table["driving"], table["rule"])]
        wide = table.pivot_table(index=["driver", "trips"], columns="column", values="answer", aggfunc="first",
                                 sort=False)
        return wide[[f"{who} · {r.name}" for r in rules for who in ("human", "automated")]].reset_index()

    def changes_table(rules, key: str, what: str = "the recommended motor") -> None:
        """The sensitivity variants that change ``what`` (the motor recommended under ``rules``), or that none
        does."""
        try:
            changes = compute.recommendation_changes(rules)
        except HevcoreError as exc:
            st.warning(f"The sensitivity results cannot be read: {layout.sentence(str(exc))}")
            return
        changed = changes[changes["changed"]]
        if changed.empty:
            st.success(f"No variant of the sensitivity sweep changes {what} under "
                       + ", ".join(r.name for r in rules) + ".")
        else:
            st.markdown(f"**Estimates that change {what}**")
            st.dataframe(changed[["parameter", "level", "value", "description", "driving", "rule",
                                  "base_motor_kw", "motor_kw"]], hide_index=True, key=key)

    @st.fragment
    def economics_fragment() -> None:
        with layout.guarded():  # a fragment's own rerun is not inside the page's guard
            economics_view()

    # The economics run only in their open tab, where an economic input reruns them alone (a fragment), unless the
    # page's own answer is the npv rule's: then they run first, in their tab whether it is open or not.
    economics = money = None
    if rule_name == "npv":
        with money_box:
            economics, money = economics_view()
    rule = compute.rule(rule_name, economics)

    answer = money if rule.kind == "npv" else compute.recommendation(rule, driver, resamples, seed)

    with headline:
        st.caption(f"Rule `{rule.name}`: {rule.describe()}. {answer.trips} trips of {group_title(driver).lower()}; "
                   f"probabilities from {resamples} bootstrap resamples of each driver's trips (seed {seed}).")
        numbers, notes = [], []
        for driving, found in answer.drivings.items():
            saving = found.by_motor.set_index("motor_kw").loc[found.motor_kw, "mean_saving_pct"]
            numbers.append((f"Motor for the {DRIVING_NAMES[driving]}", f"{found.motor_kw:g} kW", None))
            notes.append(f"{100 * found.probability:.0f} % of resamples · saves {saving:.1f} %")
        for driving, found in answer.drivings.items():
            if found.gain_pp is not None:
                numbers.append((f"Gain 12 to 40 kW, {DRIVING_NAMES[driving]}", f"{found.gain_pp.mean:.1f} points",
                                None))
                notes.append(f"95 %: {found.gain_pp.ci95_low:.1f} to {found.gain_pp.ci95_high:.1f}")
        layout.metrics(numbers, notes, width_px=HEADLINE_WIDTH_PX)
        if answer.gain_difference_pp is not None:
            d = answer.gain_difference_pp
            st.caption(f"From 12 to 40 kW the human driver gains {d.mean:.1f} points more than the automated car "
                       f"(95 % interval {d.ci95_low:.1f} to {d.ci95_high:.1f}; paired: the twins drive the same "
                       "trips).")

    with curve_box:
        st.subheader("The answer against the rule's threshold")
        kind, _, threshold = rule.name.partition(":")
        curves, curve_figure = decision_curve_chart(driver, resamples, seed, kind,
                                                    float(threshold) if threshold else None)
        chart(curve_figure, file_stem("decision_curve", driver),
              pd.concat([c.assign(rule=k) for k, c in curves.items()], ignore_index=True), key="decision_curve")
        st.caption("Where a line steps, the answer hinges on the threshold; hover for the share of resamples that "
                   "agree. The dotted line is the chosen rule.")

    if sure_box.open:
        with sure_box:
            st.caption("The bootstrap over trips: how often each motor is the answer when each driver's trips are "
                       "drawn again.")
            chart(figures.recommendation_figure(answer) if rule.kind == "npv"
                  else bootstrap_chart(rule.name, driver, resamples, seed), file_stem("bootstrap", rule.name, driver),
                  pd.concat([f.by_motor.assign(driving=d) for d, f in answer.drivings.items()], ignore_index=True),
                  key="bootstrap")

    rules = [rule, *(compute.rule(name) for name in TABLE_RULES if name != rule.name)]
    if table_box.open:
        with table_box:
            st.dataframe(per_driver_table(rules), hide_index=True, key="per_driver")
            st.caption("In brackets: the share of resamples giving the same motor. A driver with few trips is "
                       "resampled from few trips; with one trip the answer is certain only in this narrow sense.")

    if robust_box.open:
        with robust_box:
            st.caption("How far each of the model's estimates moves the answer: the sensitivity sweep.")
            if compute.sensitivity_stamp() is None:
                st.info("No sensitivity results yet: `python -m hevcore sweep scenarios/sensitivity.toml` writes them "
                        "to `data/results/sensitivity/`. Then this tab shows how far each estimate moves the mean "
                        "saving at 12 kW (a tornado, human beside automated) and which estimates change the "
                        "recommended motor.", icon=":material/info:")
            else:
                try:
                    spread, tornado_figure = tornado_chart(compute.sensitivity_stamp())
                    chart(tornado_figure, file_stem("tornado"), spread, key="tornado")
                    changes_table(rules, "changes")
                except HevcoreError as exc:
                    st.warning(f"The sensitivity results cannot be read: {layout.sentence(str(exc))}")

    if rule_name != "npv" and money_box.open:
        with money_box:
            economics_fragment()
    choices.finish()
