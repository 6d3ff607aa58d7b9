"""Every dashboard page under Streamlit's AppTest: it renders without an exception or an error, its widgets exist,
changing a choice changes what it shows and the URL, links (query parameters) set the view, bad input gives a clear
message instead of a traceback, and what the page shows is what hevcore computes (refused where hevcore cannot
stand behind a number)."""

from __future__ import annotations

import base64
import json
import re
import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from streamlit.testing.v1 import AppTest

from dashboard.site import PAGES
from hevcore.analysis import (controller_gap, controller_rows, load_results, recommended_by_controller,
                              recommended_motor)
from hevcore.cycles import export_csv, get_cycle, list_cycles

ROOT = Path(__file__).resolve().parents[1]
TIMEOUT_S = 90  # the first solve in a process loads the compiled kernels


def open_page(page: str = "home", **query: str) -> AppTest:
    """A new session opening ``/<page>?<query>`` (page by its file name under app_pages/), after one run."""
    at = AppTest.from_file(str(ROOT / "app.py"), default_timeout=TIMEOUT_S)
    at.switch_page(f"app_pages/{page}.py")
    at.query_params.update(query)
    return at.run()


def assert_clean(at: AppTest) -> None:
    """No exception element, no error message, no traceback text anywhere."""
    assert not at.exception, [e.value for e in at.exception]
    assert not at.error, [e.value for e in at.error]
    text = " ".join(m.value for m in at.markdown) + " ".join(w.value for w in at.warning)
    assert "Traceback" not in text


def charts(at: AppTest) -> list[dict]:
    """The page's figures as plotly JSON (the empty plotly preload left out)."""
    specs = [json.loads(chart.proto.spec) for chart in at.get("plotly_chart")]
    return [s for s in specs if s["data"] != [{"type": "scatter", "x": [], "y": []}]]


def metrics(at: AppTest) -> dict[str, str]:
    return {m.label: m.value for m in at.metric}


def texts(elements) -> str:
    return " ".join(e.value for e in elements)


def axis_titles(spec: dict) -> list[str]:
    return [v.get("title", {}).get("text", "") for k, v in spec["layout"].items()
            if k.startswith(("xaxis", "yaxis")) and isinstance(v, dict)]


def number(text: str) -> float:
    return float(re.match(r"-?[\d.]+", text.replace(",", "")).group())


def array(value) -> np.ndarray:
    """A plotly JSON array: a list, or the typed array plotly sends for numpy data (base64 with dtype and shape)."""
    if isinstance(value, dict) and "bdata" in value:
        flat = np.frombuffer(base64.b64decode(value["bdata"]), dtype=value["dtype"])
        shape = value.get("shape")
        return flat.reshape([int(n) for n in str(shape).split(",")]) if shape else flat
    return np.asarray(value, dtype=float)


# --- the frame --------------------------------------------------------------------------------------------------

@pytest.mark.parametrize("entry", PAGES, ids=[p.title for p in PAGES])
def test_every_page_renders_with_the_glossary(entry):
    at = open_page(Path(entry.file).stem)
    assert_clean(at)
    glossary = texts(at.markdown)
    for term in ("ICEV", "P2", "SoC", "BSFC", "IDM", "alpha", "beta"):
        assert term in glossary, term


@pytest.mark.parametrize("entry", PAGES, ids=[p.title for p in PAGES])
def test_every_figure_draws_its_tick_labels_without_measuring_them(entry):
    """plotly.js's default hides tick labels past the figure's edge by measuring each one at every draw."""
    at = open_page(Path(entry.file).stem)
    for chart in at.get("plotly_chart"):
        layout = json.loads(chart.proto.spec)["layout"]
        for name in (k for k in layout if k.startswith(("xaxis", "yaxis"))):
            assert layout[name].get("ticklabeloverflow") == "allow", (entry.title, name)


def test_no_page_writes_a_stray_string():
    """Streamlit's magic writes a page script's bare string statements on the page: only the docstring may be one."""
    import ast

    for entry in PAGES:
        tree = ast.parse((ROOT / entry.file).read_text(encoding="utf-8"))
        strays = [node.lineno for node in ast.walk(tree)
                  if isinstance(node, ast.Expr) and isinstance(node.value, ast.Constant)
                  and isinstance(node.value.value, str) and node is not tree.body[0]
                  and not any(node is f.body[0] for f in ast.walk(tree) if isinstance(f, ast.FunctionDef))]
        assert strays == [], (entry.file, strays)


def test_every_page_file_is_registered_once_at_its_old_address():
    files = sorted(p.name for p in (ROOT / "app_pages").glob("*.py"))
    assert sorted(Path(p.file).name for p in PAGES) == files
    assert [p.url_path for p in PAGES[1:]] == ["Trip_explorer", "Motor_sizing", "Savings_by_source",
                                               "Velocity_smoothing", "Your_drive", "Components", "Which_motor",
                                               "How_it_works"]



def _preloading_page() -> None:
    """A page with charts that notes, per run, whether it sent the plotly preload (before its guard removes it)."""
    import streamlit as st

    from dashboard import layout

    layout.page("Preload", charts=True)
    st.session_state.setdefault("preload_sent", []).append(layout.PRELOAD in st.session_state)
    with layout.guarded():
        st.plotly_chart({"data": [{"type": "bar", "x": [1], "y": [1]}]}, key="figure")


def test_plotly_preload_goes_to_a_sessions_first_run_only():
    """The empty chart that starts the browser loading plotly.js is sent once per session: a rerun (a control
    change) would otherwise draw and remove it again, a plot more for the browser on every change."""
    at = AppTest.from_function(_preloading_page).run()
    at.run()
    assert at.session_state["preload_sent"] == [True, False]
    assert not at.exception and len(at.get("plotly_chart")) >= 1
    # A new session (a reloaded tab, which has to load plotly.js again) gets it again.
    assert AppTest.from_function(_preloading_page).run().session_state["preload_sent"] == [True]

# --- home -------------------------------------------------------------------------------------------------------

def test_home_shows_schematic_findings_and_links():
    at = open_page()
    assert_clean(at)
    assert at.get("imgs") or at.get("image")
    links = at.get("page_link")
    assert len(links) == len(PAGES)  # the headline's and one per page but this one
    assert links[0].proto.page == "Which_motor" and not links[0].proto.query_string
    found = metrics(at)
    assert found["Motor, human driver"].endswith("kW")
    assert number(found["Fuel saved, automated hybrid"]) > number(found["Fuel saved, smoothing alone"]) > 0
    assert at.query_params.get("driver") == "all"


def test_home_findings_follow_the_chosen_driver():
    at = open_page()
    before = metrics(at)
    at.selectbox(key="driver").set_value("D2").run()
    assert_clean(at)
    assert metrics(at) != before
    assert at.query_params["driver"] == "D2"
    assert at.get("page_link")[0].proto.query_string == "driver=D2"  # Which motor? opens on the same trips


def test_home_unknown_link_parameters_give_a_message_then_defaults():
    at = open_page(driver="D99", colour="red")
    assert_clean(at)
    text = texts(at.warning)
    assert "driver=D99" in text and "colour=red" in text
    assert at.selectbox(key="driver").value == "all"
    assert "colour" not in at.query_params


# --- trip explorer ----------------------------------------------------------------------------------------------

def test_trip_explorer_draws_the_optimal_trace_and_key_numbers():
    at = open_page("Trip_explorer")
    assert_clean(at)
    # Each accessor raises KeyError when its widget is missing.
    assert at.selectbox(key="driver").value == "D1" and at.selectbox(key="trip").value
    assert at.select_slider(key="motor").value == 12.0 and at.radio(key="driving").value == "both"
    assert at.slider(key="soc_window").value == (40, 80)
    for key in ("battery_kwh", "alpha", "beta", "aux_w"):
        assert at.number_input(key=key).value > 0
    (spec,) = charts(at)
    titles = axis_titles(spec)
    for unit in ("speed (km/h)", "torque (N m)", "state of charge (%)", "time (s)", "gear", "engine"):
        assert unit in titles
    numbers = metrics(at)
    assert number(numbers["Fuel consumption"]) > 0 and numbers["Fuel consumption"].endswith("L/100 km")
    assert {"Saving vs ICEV", "Engine starts", "Gear shifts", "Braking energy recovered"} <= set(numbers)
    assert "Automated and hybrid together" in texts(at.success)
    assert {b.label for b in at.get("download_button")} >= {"Data (CSV)", "Figure (SVG)", "Figure (PNG, 2×)"}
    assert at.query_params["motor"] == "12" and at.query_params["driving"] == "both"


def test_trip_explorer_trace_is_readable():
    (spec,) = charts(open_page("Trip_explorer"))
    shown = [t for t in spec["data"] if t.get("showlegend", True)]
    assert len(shown) <= 9  # one entry per quantity, and two for what the dashes mean
    colours = {t["name"]: t["line"]["color"] for t in shown if t.get("x") is not None and t["x"] != [None]}
    assert len(set(colours.values())) == len(colours)  # every quantity its own colour
    dashes = {t["line"]["dash"] for t in spec["data"] if t["name"] == "speed"}
    assert dashes == {"solid", "dash"}  # human and automated told apart by the dash
    for trace in spec["data"]:
        if trace.get("hovertemplate"):
            assert re.search(r"km/h|N m|%|gear|engine", trace["hovertemplate"]), trace["name"]
            assert ":.4f" not in trace["hovertemplate"]
    engine_axis = next(v for k, v in spec["layout"].items() if k.startswith("yaxis") and
                       v.get("title", {}).get("text") == "engine")
    assert engine_axis["ticktext"] == ["off", "on"]


def test_trip_explorer_icev_trace_starts_at_zero_without_battery_panels():
    at = open_page("Trip_explorer", motor="icev", driving="av")
    assert_clean(at)
    assert metrics(at)["Saving vs ICEV"] == "baseline"
    (spec,) = charts(at)
    names = [trace["name"] for trace in spec["data"]]
    assert not any("motor" in name or "charge" in name for name in names)
    assert not spec["layout"].get("annotations")  # nothing printed over the trace
    xaxes = [v for k, v in spec["layout"].items() if k.startswith("xaxis")]
    assert all(axis["range"][0] == 0 for axis in xaxes)
    assert "time (s)" in axis_titles(spec)
    assert at.query_params["motor"] == "icev" and at.query_params["driving"] == "av"


@pytest.mark.parametrize("widget, key, value, param, text", [
    ("select_slider", "motor", 40.0, "motor", "40"),       # another motor
    ("number_input", "aux_w", 1500.0, "aux_w", "1500"),    # a what-if setting re-solves
])
def test_trip_explorer_a_changed_choice_changes_the_numbers(widget, key, value, param, text):
    at = open_page("Trip_explorer")
    before = [m.value for m in at.metric]
    getattr(at, widget)(key=key).set_value(value).run()
    assert_clean(at)
    assert [m.value for m in at.metric] != before
    assert at.query_params[param] == text


def test_trip_explorer_what_if_panel_says_what_differs_in_words():
    at = open_page("Trip_explorer")
    assert at.expander[0].label.endswith("shipped defaults")
    at.number_input(key="battery_kwh").set_value(2.4).run()
    at.number_input(key="beta").set_value(0.5).run()
    assert_clean(at)
    assert "2 changed" in at.expander[0].label  # a closed panel says settings changed
    said = texts(at.caption)
    assert "battery 2.4 kWh (shipped: battery" in said and "β 0.5 g per engine start" in said
    assert "start_penalty_g" not in said and "soc_min" not in said
    assert at.number_input(key="alpha").proto.help  # alpha and beta are explained


def test_trip_explorer_link_sets_the_view():
    trip = list_cycles(driver="D3")[2]
    at = open_page("Trip_explorer", trip=trip.id, motor="30", driving="hd", battery_kwh="2.4", beta="0.5")
    assert_clean(at)
    assert at.selectbox(key="driver").value == "D3"
    assert at.selectbox(key="trip").value == trip.id
    assert at.select_slider(key="motor").value == 30.0
    assert at.radio(key="driving").value == "hd"
    assert at.number_input(key="battery_kwh").value == 2.4
    assert at.query_params["battery_kwh"] == "2.4" and at.query_params["beta"] == "0.5"
    assert "alpha" not in at.query_params  # defaults stay out of the link


def test_trip_explorer_bad_link_parameters_give_messages_then_defaults():
    at = open_page("Trip_explorer", trip="nosuchtrip", motor="17", driving="robot", alpha="lots",
                   soc_min="0.9", soc_max="0.2")
    assert_clean(at)
    text = texts(at.warning)
    for part in ("trip=nosuchtrip", "motor=17", "driving=robot", "alpha=lots", "SoC window"):
        assert part in text
    assert at.select_slider(key="motor").value == 12.0
    assert at.radio(key="driving").value == "both"
    assert number(metrics(at)["Fuel consumption"]) > 0


def test_trip_explorer_infeasible_settings_give_a_clear_message():
    at = open_page("Trip_explorer", soc_min="0.59", soc_max="0.6")
    assert not at.exception
    (error,) = at.error
    assert "no way to drive this" in error.value and "SoC window" in error.value


def test_trip_explorer_driver_change_picks_one_of_its_trips():
    at = open_page("Trip_explorer")
    at.selectbox(key="driver").set_value("EPA").run()
    assert_clean(at)
    assert at.selectbox(key="trip").value in {c.id for c in list_cycles(source="epa")}


def test_trip_explorer_puts_a_real_time_controller_beside_the_optimum():
    from hevcore.control import solve
    from hevcore.powertrain import hybrid

    at = open_page("Trip_explorer", driving="hd")
    assert at.selectbox(key="controller").value == "dp" and not at.dataframe  # the optimum alone by default
    at.selectbox(key="controller").set_value("aecms").run()
    assert_clean(at)
    assert at.query_params["controller"] == "aecms"
    trip = get_cycle(at.selectbox(key="trip").value)
    optimum, rival = (solve(trip.speed_mps, hybrid(12), who) for who in ("dp", "aecms"))
    table = at.dataframe[0].value.set_index("controller")
    assert table.loc["A-ECMS", "fuel_g"] == pytest.approx(rival.totals.fuel_g)
    assert table.loc["A-ECMS", "fuel_corrected_g"] == pytest.approx(rival.totals.fuel_corrected_g)
    assert table.loc["optimum (DP)", "fuel_corrected_g"] == pytest.approx(optimum.totals.fuel_corrected_g)
    above = 100 * (rival.totals.fuel_corrected_g / optimum.totals.fuel_corrected_g - 1)
    assert table.loc["A-ECMS", "above_optimum_pct"] == pytest.approx(above) and above > 0
    assert f"{above:.1f} % more" in texts(at.markdown)
    (spec,) = charts(at)
    dotted = {t["name"]: t for t in spec["data"] if t["line"]["dash"] == "dot" and t.get("x") != [None]}
    assert set(dotted) == {"τ<sub>e</sub> engine", "τ<sub>m</sub> motor", "gear n<sub>g</sub>",
                           "engine on u<sub>e</sub>", "state of charge"}
    np.testing.assert_allclose(array(dotted["state of charge"]["y"]), 100 * rival.trace["soc"])
    np.testing.assert_allclose(array(dotted["gear n<sub>g</sub>"]["y"]), rival.trace["gear"])
    config = json.loads(at.get("plotly_chart")[-1].proto.config)
    assert config["toImageButtonOptions"]["filename"].endswith("_hd_aecms")


def test_trip_explorer_controller_from_a_link_and_a_bad_one():
    at = open_page("Trip_explorer", controller="rule", motor="icev", driving="av")
    assert_clean(at)
    assert at.selectbox(key="controller").value == "rule"
    assert "only chooses gears" in texts(at.caption)
    assert set(at.dataframe[0].value["controller"]) == {"optimum (DP)", "rules"}
    bad = open_page("Trip_explorer", controller="mpc")
    assert_clean(bad)
    assert "controller=mpc" in texts(bad.warning) and bad.selectbox(key="controller").value == "dp"


# --- motor sizing -----------------------------------------------------------------------------------------------

def test_motor_sizing_recommendation_follows_the_chosen_drivers():
    results = load_results()
    at = open_page("Motor_sizing", drivers="D2")
    assert_clean(at)
    expected = recommended_motor(results[results["driver"] == "D2"])
    numbers = metrics(at)
    assert number(numbers["Motor, human driver"]) == expected["hd"]
    assert number(numbers["Motor, automated car"]) == expected["av"]
    assert "D2 (29 trips)" in texts(at.subheader)
    at.get("button_group")[0].set_value(["D18"]).run()  # the drivers' chips
    assert_clean(at)
    assert "Only 2 trips" in texts(at.warning)
    assert at.query_params["drivers"] == "D18"


def test_motor_sizing_views_draw_consumption_and_distribution():
    at = open_page("Motor_sizing", view="consumption")
    assert_clean(at)
    combined, per_driver, _, _ = charts(at)
    assert "saving vs human-driven ICEV (%)" in axis_titles(combined)
    assert "fuel consumption (L/100 km)" in axis_titles(per_driver)
    at.get("button_group")[1].set_value("distribution").run()
    assert_clean(at)
    assert {t["type"] for t in charts(at)[1]["data"]} == {"box"}
    assert not charts(at)[1]["layout"].get("annotations")  # statistics in the table, not over the titles
    table = at.dataframe[0].value
    assert set(table["driving"]) == {"human driver", "automated car"}
    assert at.query_params["view"] == "distribution"


def test_motor_sizing_panels_keep_their_height_with_every_driver():
    at = open_page("Motor_sizing", drivers=",".join(f"D{i}" for i in range(1, 21)), driving="av")
    assert_clean(at)
    spec = charts(at)[1]
    rows = -(-20 // 3)
    assert spec["layout"]["height"] >= 240 * rows
    assert not any("human" in trace.get("name", "") for trace in spec["data"])
    assert sum("⚠" in a["text"] for a in spec["layout"]["annotations"]) >= 5  # drivers with few trips flagged


def test_motor_sizing_real_time_controller_curves_and_gap_are_hevcores():
    every = load_results(controller=None)
    mine = every[every["driver"].isin(["D2", "D3"])]
    at = open_page("Motor_sizing", drivers="D2,D3")
    assert_clean(at)
    assert at.selectbox(key="controller").value == "aecms"
    for controller in ("aecms", "rule"):
        if controller != "aecms":
            at.selectbox(key="controller").set_value(controller).run()
            assert_clean(at)
            assert at.query_params["controller"] == controller
        specs = charts(at)
        assert len(specs) == 4  # combined, per driver, saving by controller, controller gap
        gap = controller_gap(mine, controller)
        bars = specs[3]["data"]
        assert [b["name"] for b in bars] == ["human driver", "automated car"]
        for bar, driving in zip(bars, ("hd", "av"), strict=True):
            expected = gap[gap["driving"] == driving].sort_values("motor_kw")["gap_pp"]
            np.testing.assert_allclose(array(bar["y"]), expected)
        curves = [t for t in specs[2]["data"] if t["mode"] == "lines+markers"]
        np.testing.assert_allclose(array(curves[1]["y"]), gap[gap["driving"] == "hd"].sort_values("motor_kw")[
            "controller_saving_pct"])
        best = recommended_by_controller(mine, ("dp", controller))
        numbers = metrics(at)
        name = {"aecms": "A-ECMS", "rule": "rules"}[controller]
        assert number(numbers[f"Human driver, {name}"]) == best[controller]["hd"]
        assert number(numbers["Automated car, optimum (DP)"]) == best["dp"]["av"]
    assert "gap below zero" in texts(at.caption)


# --- savings by source ------------------------------------------------------------------------------------------

def test_savings_by_source_figures_and_driver_filter():
    at = open_page("Savings_by_source")
    assert_clean(at)
    specs = charts(at)
    assert len(specs) == 3
    assert {t["name"] for t in specs[0]["data"]} >= {"regenerative braking", "start/stop", "engine operating point"}
    assert "average BSFC (g/kWh)" in axis_titles(specs[1])
    fits = [t["name"] for t in specs[2]["data"] if t.get("name", "").startswith("fit")]
    assert fits and all("n = " in f and "R² = " in f for f in fits)
    at.selectbox(key="driver").set_value("D2").run()
    assert_clean(at)
    assert charts(at)[0] != specs[0]
    assert at.query_params["driver"] == "D2"


def test_savings_by_source_motor_choice_and_bad_link():
    at = open_page("Savings_by_source", motors="8,99")
    assert_clean(at)
    assert "motors=8,99" in texts(at.warning)
    motors = at.get("button_group")[0]
    assert motors.value == [8.0, 40.0]
    motors.set_value([12.0]).run()
    assert_clean(at)
    names = {t.get("name", "") for t in charts(at)[2]["data"]}
    assert any("12 kW" in n for n in names) and not any("40 kW" in n for n in names)
    assert at.query_params["motors"] == "12"


# --- velocity smoothing -----------------------------------------------------------------------------------------

def test_velocity_smoothing_figures_and_trip_view():
    at = open_page("Velocity_smoothing")
    assert_clean(at)
    smoothing, accelerations, speed_gap = charts(at)
    assert "saving from smoothing (%)" in axis_titles(smoothing)
    assert sum(t.get("showlegend", True) for t in smoothing["data"]) <= 3  # pooled, chosen driver, the others
    assert "gap to the lead (m)" in axis_titles(speed_gap)
    # Whole trips: integer counts (plotly sends numpy arrays typed) on an axis with whole-number ticks.
    assert all(t["y"]["dtype"][0] in "iu" for t in accelerations["data"])
    assert accelerations["layout"]["yaxis"]["tickformat"] == "d"
    before = metrics(at)
    other = [c.id for c in list_cycles(driver="D1")][5]
    at.selectbox(key="trip").set_value(other).run()
    assert_clean(at)
    assert metrics(at) != before
    at.radio(key="scope").set_value("driver").run()
    assert_clean(at)
    assert at.query_params["scope"] == "driver" and at.query_params["trip"] == other


# --- your drive -------------------------------------------------------------------------------------------------

def _data_files() -> dict[str, float]:
    return {str(p): p.stat().st_mtime for p in (ROOT / "data").rglob("*") if p.is_file()}


def upload(at: AppTest, name: str, content: bytes) -> AppTest:
    at.file_uploader(key="upload_file").upload(name, content, "text/csv")
    return at.run()


def test_your_drive_without_upload_explains_what_to_do():
    at = open_page("Your_drive")
    assert_clean(at)
    hint = texts(at.info)
    assert "Upload a log to begin: CSV, Excel (.xlsx), GPX or TCX" in hint
    assert "speed_mps" in hint and "with the unit m/s" not in hint
    assert at.selectbox(key="upload_unit").value == "auto"  # "from the column name", as the hint says


def test_your_drive_sweeps_an_upload_in_memory_only():
    before = _data_files()
    at = upload(open_page("Your_drive"), "my drive.csv", export_csv(get_cycle("udds")).encode())
    assert_clean(at)
    numbers = metrics(at)
    assert numbers["Motor, human driver"].endswith("kW") and numbers["Duration"].endswith("min")
    assert number(numbers["Fuel saved, automated hybrid"]) > 0
    assert "The rule: the smallest motor" in texts(at.caption)
    # The importer's note on the unit, as a sentence (the library's messages start lower case, without a stop).
    assert [w.value for w in at.warning] == ["Speed unit not given; column name 'speed_mps' suggests mps, which is "
                                             "used."]
    assert len(charts(at)) == 5
    first = [m.value for m in at.metric]
    at.select_slider(key="motor").set_value(5.0).run()
    assert_clean(at)
    assert any(t["name"] == "state of charge" for t in charts(at)[-1]["data"])
    assert [m.value for m in at.metric] == first  # the sweep does not depend on the trace's motor
    assert _data_files() == before


def test_your_drive_refuses_a_two_second_log():
    at = upload(open_page("Your_drive"), "blip.csv", b"time_s,speed_kmh\n0,0\n1,20\n2,22\n")
    assert not at.exception
    (error,) = at.error
    assert "This log cannot be used" in error.value and "120 s" in error.value and "0.5 km" in error.value
    assert not any(label.startswith("Motor,") for label in metrics(at))  # no recommendation
    assert not charts(at)


def test_your_drive_bad_upload_names_the_unit_box_not_a_command_line_flag():
    at = upload(open_page("Your_drive"), "broken.csv", b"time_s,speed_kmh\n0,0\n1,abc\n2,3\n")
    assert not at.exception
    (error,) = at.error
    assert "This log cannot be used" in error.value and "line 3" in error.value.lower()
    at = upload(open_page("Your_drive"), "odd.csv", b"time_s,velocity\n" + b"".join(
        f"{t},{10 + t % 7}\n".encode() for t in range(400)))
    assert not at.exception
    message = texts(at.error) + texts(at.warning)
    assert "Speed unit of a CSV" in message and "--unit" not in message


def test_your_drive_solves_the_upload_with_a_real_time_controller_too():
    from hevcore.av import get_twin

    at = upload(open_page("Your_drive", controller="aecms"), "my drive.csv", export_csv(get_cycle("udds")).encode())
    assert_clean(at)
    specs = charts(at)
    assert len(specs) == 7  # twin, sweep, sources, BSFC, saving by controller, controller gap, trace
    cycle = at.session_state["_your_drive_log"].imported.cycle
    twin = get_twin(cycle).cycle
    rows = pd.concat([controller_rows(cycle, who, twin=twin) for who in ("dp", "aecms")], ignore_index=True)
    gap = controller_gap(rows, "aecms")
    for bar, driving in zip(specs[5]["data"], ("hd", "av"), strict=True):
        np.testing.assert_allclose(array(bar["y"]), gap[gap["driving"] == driving].sort_values("motor_kw")["gap_pp"],
                                   atol=1e-9)
    numbers = metrics(at)
    assert numbers["Human driver, A-ECMS"].endswith("kW") or numbers["Human driver, A-ECMS"] == "none"
    assert set(at.dataframe[0].value["controller"]) == {"optimum (DP)", "A-ECMS"}
    assert any(t["line"]["dash"] == "dot" for t in specs[6]["data"] if t.get("line"))
    at.selectbox(key="controller").set_value("dp").run()
    assert_clean(at)
    assert len(charts(at)) == 5 and at.query_params["controller"] == "dp"


# --- components -------------------------------------------------------------------------------------------------

def test_components_maps_follow_the_motor_and_explain_the_curves():
    at = open_page("Components")
    assert_clean(at)
    engine, motor, _, _ = charts(at)
    assert "engine speed (rpm)" in axis_titles(engine) and "motor speed (rpm)" in axis_titles(motor)
    assert motor["layout"]["xaxis"]["range"][1] <= 6001  # the P2 machine turns with the crank
    full, closed = (t for t in engine["data"] if "torque" in t.get("name", ""))
    assert (full["line"]["color"], full["line"]["dash"]) != (closed["line"]["color"], closed["line"]["dash"])
    assert "20 kW curve lies above" in texts(at.caption)
    at.radio(key="driving").set_value("both").run()
    points = [t for t in charts(at)[0]["data"] if t.get("mode") == "markers"]
    assert len(points) == 2 and points[0]["marker"]["color"] != points[1]["marker"]["color"]
    at.select_slider(key="motor").set_value(30.0).run()
    assert_clean(at)
    assert charts(at)[1] != motor
    at.select_slider(key="motor").set_value(0.0).run()
    assert_clean(at)
    assert "ICEV has no motor" in texts(at.caption)


# --- which motor? -----------------------------------------------------------------------------------------------

def test_which_motor_opens_on_the_answer_and_computes_only_the_open_tab():
    at = open_page("Which_motor")
    assert_clean(at)
    numbers = metrics(at)
    assert numbers["Motor for the human driver"] == "30 kW" and numbers["Motor for the automated car"] == "30 kW"
    assert numbers["Gain 12 to 40 kW, human driver"].endswith("points")
    assert not any(label.startswith("Largest NPV") for label in numbers)  # the economics' tab is closed
    specs = charts(at)
    assert len(specs) == 2  # decision curve, bootstrap
    assert "recommended motor (kW)" in axis_titles(specs[0])
    assert {t["name"] for t in specs[0]["data"]} == {"human driver", "automated car"}
    assert len(at.dataframe) == 0 and not [box for box in at.number_input if box.key.startswith("econ_")]
    assert [t.label for t in at.tabs] == ["How sure", "Per driver", "How robust", "At what cost"]
    assert at.query_params["rule"] == "abs:1.5" and at.query_params["driver"] == "all"
    assert "view" not in at.query_params and "fuel_usd_per_gal" not in at.query_params  # defaults stay out


def test_which_motor_tabs_draw_their_sections():
    drivers = open_page("Which_motor", view="drivers")
    assert_clean(drivers)
    (per_driver,) = (d.value for d in drivers.dataframe)
    assert "human · abs:1.5" in per_driver.columns and "automated · rel:95" in per_driver.columns
    assert drivers.query_params["view"] == "drivers"
    robust = open_page("Which_motor", view="robust")
    assert_clean(robust)
    specs = charts(robust)
    assert len(specs) == 2  # the decision curve and the tornado of the estimates
    # The shipped sensitivity results: the tornado and the estimates that change the motor under the rules.
    assert "change of the mean saving (points)" in axis_titles(specs[1])
    assert {"low", "high"} <= {t["name"] for t in specs[1]["data"]}
    assert not robust.info
    (changes,) = (d.value for d in robust.dataframe)
    assert len(changes) > 0 and set(changes["rule"]) <= {"abs:1.5", "rel:95"}
    assert (changes["motor_kw"] != changes["base_motor_kw"]).all()
    cost = open_page("Which_motor", view="cost")
    assert_clean(cost)
    assert metrics(cost)["Largest NPV, automated car"].endswith("kW")
    specs = charts(cost)
    assert len(specs) == 3 and "fuel price ($/L)" in axis_titles(specs[2])  # and NPV per motor, NPV-best by price
    assert len(cost.dataframe) == 3  # economics, npv per driver, npv changes
    npv_per_driver = next(d.value for d in cost.dataframe if "driver" in d.value.columns)
    assert list(npv_per_driver.columns) == ["driver", "trips", "human · npv", "automated · npv"]
    assert list(npv_per_driver["driver"]) == list(per_driver["driver"])
    npv_changes = next(d.value for d in cost.dataframe if "parameter" in d.value.columns)
    assert set(npv_changes["rule"]) == {"npv"} and (npv_changes["motor_kw"] != npv_changes["base_motor_kw"]).all()


def test_which_motor_rule_and_driver_change_the_answer():
    at = open_page("Which_motor")
    at.selectbox(key="rule").set_value("rel:95").run()
    assert_clean(at)
    assert metrics(at)["Motor for the automated car"] == "12 kW"
    assert at.query_params["rule"] == "rel:95"
    at.selectbox(key="driver").set_value("D20").run()  # a driver with a single trip
    assert_clean(at)
    assert "1 trips of driver 20" in texts(at.caption)


def test_which_motor_an_economic_input_changes_the_npv_answer():
    at = open_page("Which_motor", view="cost")
    before = metrics(at)
    at.number_input(key="econ_fuel_usd_per_l").set_value(12.0).run()
    assert_clean(at)
    after = metrics(at)
    assert after["Largest NPV, automated car"] != before["Largest NPV, automated car"]
    assert after["Motor for the human driver"] == before["Motor for the human driver"]  # abs:1.5 ignores money
    assert at.query_params["fuel_usd_per_gal"] == "12"
    at.radio(key="drive_costs").set_value("doe_2025").run()
    assert_clean(at)
    assert at.number_input(key="econ_motor_usd_per_kw").value == 3.3
    assert at.query_params["drive_costs"] == "doe_2025" and "motor_usd_per_kw" not in at.query_params
    at.button(key="economics_reset").click().run()
    assert at.number_input(key="econ_fuel_usd_per_l").value == 3.3
    assert at.radio(key="drive_costs").value == "epri"


def test_which_motor_link_sets_the_view_and_bad_values_give_notes():
    at = open_page("Which_motor", rule="npv", fuel_usd_per_gal="5", discount_pct="7", miles_per_year="20000",
                   drive_costs="doe_2025", seed="4")
    assert_clean(at)
    assert at.selectbox(key="rule").value == "npv" and at.radio(key="drive_costs").value == "doe_2025"
    assert at.number_input(key="econ_fuel_usd_per_l").value == 5.0
    assert at.number_input(key="econ_discount_rate").value == 7.0
    assert at.number_input(key="econ_km_per_year").value == 20000.0
    assert at.number_input(key="seed").value == 4.0
    assert at.number_input(key="econ_motor_usd_per_kw").value == 3.3  # DOE's case
    assert "npv" in texts(at.caption)
    assert metrics(at)["Largest NPV, automated car"].endswith("kW")  # the npv rule's answer needs the economics
    assert at.query_params["fuel_usd_per_gal"] == "5" and "view" not in at.query_params
    # The economics of a link stay in it while their tab is closed, and apply once it opens.
    closed = open_page("Which_motor", fuel_usd_per_gal="5")
    assert_clean(closed)
    assert closed.query_params["fuel_usd_per_gal"] == "5" and not any(m.startswith("Largest") for m in metrics(closed))
    closed.session_state["which_motor_view"] = "At what cost"
    closed.run()
    assert_clean(closed)
    assert closed.number_input(key="econ_fuel_usd_per_l").value == 5.0 and closed.query_params["view"] == "cost"
    bad = open_page("Which_motor", rule="biggest", resamples="7", fuel_usd_per_gal="-1", view="money")
    assert_clean(bad)
    text = texts(bad.warning)
    for part in ("rule=biggest", "resamples=7", "view=money"):
        assert part in text
    assert bad.selectbox(key="rule").value == "abs:1.5" and len(charts(bad)) == 2
    assert "fuel_usd_per_gal=-1" not in text  # its tab is closed: the value is not used, and is reported when it is
    bad_cost = open_page("Which_motor", fuel_usd_per_gal="-1", view="cost")
    assert "fuel_usd_per_gal=-1" in texts(bad_cost.warning)


def test_which_motor_shows_the_tornado_when_sensitivity_results_exist(tmp_path, monkeypatch):
    from hevcore import paths
    from tests.hand_tables import sensitivity_tables, write_sweep_folder

    folder = tmp_path / "sensitivity"
    write_sweep_folder(folder, *sensitivity_tables())
    monkeypatch.setattr(paths, "SENSITIVITY_DIR", folder)
    at = open_page("Which_motor", view="robust")
    assert_clean(at)
    specs = charts(at)
    assert len(specs) == 2
    tornado = specs[1]
    assert {t["name"] for t in tornado["data"]} == {"low", "high", "on"}
    assert "change of the mean saving (points)" in axis_titles(tornado)
    assert not at.info
    changed = at.dataframe[0].value
    assert set(changed["parameter"]) == {"engine.fuel_cut_off", "motor.loss_shares.iron"}


# --- how it works -----------------------------------------------------------------------------------------------

def test_how_it_works_draws_both_sankeys_and_the_steps():
    at = open_page("How_it_works", trip="cmap-4107032_1-t02")
    assert_clean(at)
    specs = charts(at)
    assert len(specs) == 4
    sankeys = [t for t in specs[0]["data"] if t["type"] == "sankey"]
    assert len(sankeys) == 2
    labels = " ".join(label for t in sankeys for label in t["node"]["label"])
    for part in ("Fuel 100 %", "Engine losses", "Aerodynamic drag", "Rolling resistance", "Friction brakes",
                 "Generator"):
        assert part in labels
    assert any(name.startswith("Battery charged") for name in sankeys[1]["node"]["customdata"])
    assert specs[1]["data"][0]["x"][0] == "1. ICEV"
    assert "fuel over the trip (g)" in axis_titles(specs[1])
    assert {"speed (km/h)", "time (s)", "motor (N m)"} <= set(axis_titles(specs[2]))
    assert metrics(at)["Less than the ICEV (%)"] == "baseline"
    table = at.table[0].value
    assert list(table.columns) == ["saving vs ICEV (%)", "restricted solves", "study's accounting"]


def test_how_it_works_steps_lower_the_fuel_and_follow_the_link():
    at = open_page("How_it_works", trip="cmap-4107032_1-t02", step="3")
    assert_clean(at)
    assert at.radio(key="step").value == 2
    fuel = []
    for step in (2, 3, 4):
        at.radio(key="step").set_value(step).run()
        assert_clean(at)
        assert at.query_params["step"] == str(step + 1)
        fuel.append(float(metrics(at)["Fuel over the trip (g)"]))
    assert fuel[0] > fuel[1] > fuel[2]
    assert float(metrics(at)["Less than the ICEV (%)"]) > 20


def test_how_it_works_bad_step_gives_a_message_then_the_first():
    at = open_page("How_it_works", step="9", driving="both")
    assert_clean(at)
    assert "step=9" in texts(at.warning) and "driving=both" in texts(at.warning)
    assert at.radio(key="step").value == 0 and at.radio(key="driving").value == "hd"


def test_how_it_works_shows_the_cost_to_go_and_the_decision_at_a_second():
    from hevcore.dp import solve
    from hevcore.dp.decision import explain_decision
    from hevcore.powertrain import hybrid

    trip = get_cycle("cmap-4107032_1-t02")
    at = open_page("How_it_works", trip=trip.id, second="300")
    assert_clean(at)
    specs = charts(at)
    assert len(specs) == 4
    heat, path, marker = specs[3]["data"][:3]
    kept = solve(trip.speed_mps, hybrid(12), keep_cost_to_go=True)
    assert heat["type"] == "heatmap" and "state of charge (%)" in axis_titles(specs[3])
    np.testing.assert_allclose(array(path["y"]), 100 * kept.trace["soc"])
    assert array(marker["x"])[0] == 300
    decision = explain_decision(kept, 300)
    star = next(t for t in specs[3]["data"] if t.get("name") == "the choice")
    assert array(star["x"])[0] == pytest.approx(decision.winner.motor_torque_nm)
    said = texts(at.markdown)
    assert "At 300 s" in said and f"gear {decision.winner.gear}" in said
    assert at.slider(key="second").value == 300 and at.query_params["second"] == "300"
    at.slider(key="second").set_value(301).run()
    assert_clean(at)
    assert at.query_params["second"] == "301"
    assert array(charts(at)[3]["data"][2]["x"])[0] == 301 and "At 301 s" in texts(at.markdown)


def test_how_it_works_bad_second_in_a_link_gives_a_message_then_the_first_move():
    trip = get_cycle("cmap-4107032_1-t02")
    at = open_page("How_it_works", trip=trip.id, second="99999")
    assert_clean(at)
    assert "second=99999" in texts(at.warning)
    assert at.slider(key="second").value == int(np.flatnonzero(trip.speed_mps > 0)[0])


# --- exports ----------------------------------------------------------------------------------------------------

def test_every_figure_has_its_three_downloads_named_for_its_content():
    at = open_page("Trip_explorer")
    buttons = at.get("download_button")
    assert [b.proto.label for b in buttons] == ["Data (CSV)", "Figure (SVG)", "Figure (PNG, 2×)"] * len(charts(at))
    assert all(b.proto.HasField("deferred_file_id") and b.proto.ignore_rerun for b in buttons)  # made on click
    config = json.loads(at.get("plotly_chart")[-1].proto.config)
    assert config["toImageButtonOptions"]["scale"] == 2
    assert config["toImageButtonOptions"]["filename"].startswith("trace_cmap-4107032_1-t")


@pytest.mark.browser
def test_figures_export_as_svg_and_as_png_at_twice_their_size():
    from dashboard.export import EXPORT_WIDTH_PX, image_bytes, images_available
    from dashboard.figures.study import bsfc_figure
    from hevcore.analysis import average_bsfc

    assert images_available()
    fig = bsfc_figure(average_bsfc(load_results()))
    svg = image_bytes(fig, "svg").decode()  # which starts the renderer (its threads outside the block below)
    assert svg.startswith("<svg") and "average BSFC (g/kWh)" in svg
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # an export writes nothing into the server's log
        png = image_bytes(fig, "png")
    width, height = int.from_bytes(png[16:20], "big"), int.from_bytes(png[20:24], "big")
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and (width, height) == (2 * EXPORT_WIDTH_PX, 2 * fig.layout.height)
