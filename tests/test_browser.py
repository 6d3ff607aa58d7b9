"""The dashboard in a real browser: ``streamlit run app.py`` on a free port, driven by headless Chromium (Debian's
package, through Playwright) as a user would: choices made on one page and checked on the next and back, logs
uploaded, the ICEV trace looked at, every page at 1400 and 800 px in light and dark mode, screenshots saved to
build/screenshots/. Also: bad links and uploads give clear messages, and four sessions solving new trips at once
all finish.

These tests fail, rather than skip, when Chromium or Playwright is missing: the message says how to install them.
"""

from __future__ import annotations

import re
import time
from concurrent.futures import ThreadPoolExecutor
from urllib.parse import parse_qs, urlencode, urlparse

import pytest

from dashboard.library import trip_label
from hevcore.analysis import load_results, recommended_motor
from hevcore.cycles import export_csv, is_urban, list_cycles
from tests import e2e
from tests.log_corpus import base_trip, tcx, workbook

pytestmark = pytest.mark.browser

SHOTS = e2e.ROOT / "build" / "screenshots"
WIDE = {"width": 1400, "height": 1000}
EXPECTED_PLOTS = {"home": 0, "trip_explorer": 1, "motor_sizing": 4, "savings_by_source": 3,
                  "velocity_smoothing": 3, "components": 4, "your_drive": 0, "which_motor": 2,
                  "how_it_works": 4}


@pytest.fixture(scope="module")
def server():
    why = e2e.missing_requirements()
    if why:
        pytest.fail(why)
    with e2e.running_server(SHOTS.parent / "streamlit-browser-test.log") as running:
        yield running


@pytest.fixture(scope="module")
def browser(server):
    with e2e.chromium() as chromium:
        yield chromium


def visit(browser, server, name: str, plots: int, viewport=WIDE, scheme: str = "light", **query: str):
    """Open a page (by ``e2e.PAGE_PATHS`` name) in a new session and wait for its plots."""
    page = browser.new_context(viewport=viewport, color_scheme=scheme).new_page()
    url = server.url + e2e.PAGE_PATHS[name] + (f"?{urlencode(query)}" if query else "")
    page.goto(url)
    e2e.wait_until_idle(page, plots)
    return page


def link(page) -> dict[str, str]:
    return {k: v[-1] for k, v in parse_qs(urlparse(page.url).query).items()}


def selected(page, label: str) -> str:
    """The text a selectbox labelled ``label`` shows (its combobox input's value)."""
    return page.locator('[data-testid="stSelectbox"]').filter(has_text=label).first.locator(
        'input[role="combobox"]').input_value()


def thumb(page, label: str):
    """The (first) thumb of the slider labelled ``label``: a range input, moved with the arrow keys."""
    return page.locator('[data-testid="stSlider"]').filter(has_text=label).first.locator('input[type="range"]').first


def slider_value(page, label: str) -> str:
    return thumb(page, label).get_attribute("aria-valuetext")


def checked_radio(page, label: str) -> str:
    group = page.locator('[data-testid="stRadio"]').filter(has_text=label).first
    return group.locator('[data-testid="stRadioOption"][data-selected="true"]').inner_text()


def numbers(page) -> list[str]:
    return page.locator('[data-testid="stMetricValue"]').all_inner_texts()


def errors(page) -> str:
    return " ".join(page.locator(e2e.ERRORS).all_inner_texts())


# --- every page, wide and narrow, light and dark ------------------------------------------------------------

@pytest.mark.parametrize("width", [1400, 800])
@pytest.mark.parametrize("scheme", ["light", "dark"])
@pytest.mark.parametrize("name", list(EXPECTED_PLOTS))
def test_every_page_renders_wide_and_narrow_light_and_dark(browser, server, name, scheme, width):
    page = visit(browser, server, name, EXPECTED_PLOTS[name], viewport={"width": width, "height": 1000},
                 scheme=scheme)
    try:
        assert e2e.problems(page) == [], server.log()[-3000:]
        assert e2e.figure_count(page) == EXPECTED_PLOTS[name]
        background = page.evaluate("() => getComputedStyle(document.querySelector('[data-testid=stApp]'))"
                                   ".backgroundColor")
        darkness = sum(int(c) for c in re.findall(r"\d+", background)[:3])
        assert (darkness < 150) == (scheme == "dark"), background
        # Nothing wider than the window: no sideways scrolling at 800 px.
        assert page.evaluate("() => document.querySelector('[data-testid=stMain]').scrollWidth") <= width
        for label in page.locator('[data-testid="stMetricLabel"]').all():
            assert label.evaluate("e => e.scrollWidth <= e.clientWidth + 1"), label.inner_text()
        if name == "home":
            assert page.locator('[data-testid="stImage"]').count() == 1
        shot = e2e.full_height_screenshot(page, SHOTS / f"{name}_{width}_{scheme}.png")
        assert shot.stat().st_size > 10_000
    finally:
        page.close()


# --- item 1: choices stay from page to page ------------------------------------------------------------------

def test_choices_stay_when_moving_between_pages_and_in_the_url(browser, server):
    trip = list_cycles(driver="D3")[3]
    page = visit(browser, server, "trip_explorer", 1)
    try:
        e2e.rerun(page, lambda: e2e.choose(page, "Driver", "Driver 3"), 1)
        e2e.rerun(page, lambda: e2e.choose(page, "Trip", trip_label(trip).split(" · ")[0]), 1)
        thumb(page, "Powertrain").focus()
        e2e.rerun(page, lambda: page.keyboard.press("ArrowLeft"), 1)  # 12 kW -> 8 kW
        assert link(page) == {"driver": "D3", "trip": trip.id, "motor": "8", "driving": "both", "controller": "dp"}
        solved = numbers(page)

        e2e.go_to(page, "Motor sizing")
        assert checked_radio(page, "Driving") == "both"
        e2e.go_to(page, "Components")
        assert selected(page, "Driver") == "Driver 3" and selected(page, "Trip").startswith(
            trip_label(trip).split(" · ")[0])
        assert slider_value(page, "Powertrain") == "HEV 8 kW" and checked_radio(page, "Driving") == "both"
        assert link(page)["trip"] == trip.id
        e2e.go_to(page, "Your drive")  # a page with the what-if fields, no upload
        e2e.go_to(page, "Trip explorer")
        e2e.wait_until_idle(page, 1)
        assert link(page) == {"driver": "D3", "trip": trip.id, "motor": "8", "driving": "both", "controller": "dp"}
        assert numbers(page) == solved  # the same solve: no what-if setting was changed on the way
        page.get_by_text("What-if settings").click()
        battery = page.locator('[data-testid="stNumberInput"]').filter(has_text="Battery capacity").locator("input")
        assert float(battery.input_value()) > 0.5
        assert page.get_by_text("What-if settings: shipped defaults").count() == 1
        e2e.full_height_screenshot(page, SHOTS / "journey_choices_kept.png")
    finally:
        page.close()


# --- item 2: a degenerate log is refused -----------------------------------------------------------------------

def refused_upload(browser, server, path, text: str):
    """Your drive with a log of ``text`` uploaded, once its error is shown."""
    path.write_text(text)
    page = visit(browser, server, "your_drive", 0)
    e2e.upload(page, path)
    page.wait_for_selector(e2e.ERRORS, timeout=30_000)
    e2e.wait_until_idle(page)
    return page


def test_a_two_second_log_is_refused_without_a_recommendation(browser, server, tmp_path):
    page = refused_upload(browser, server, tmp_path / "blip.csv", "time_s,speed_kmh\n0,0\n1,20\n2,22\n")
    try:
        assert "This log cannot be used" in errors(page) and "120 s" in errors(page) and "0.5 km" in errors(page)
        assert page.get_by_text("Motor, human driver").count() == 0
        assert e2e.figure_count(page) == 0
        e2e.full_height_screenshot(page, SHOTS / "journey_short_log_refused.png")
    finally:
        page.close()


# --- item 3: the ICEV trace ----------------------------------------------------------------------------------------

def test_the_icev_trace_has_its_time_axis_from_zero_and_no_battery_panel(browser, server):
    page = visit(browser, server, "trip_explorer", 1)
    try:
        thumb(page, "Powertrain").focus()
        e2e.rerun(page, lambda: page.keyboard.press("Home"), 1)  # the ICEV
        assert link(page)["motor"] == "icev"
        (trace,) = e2e.plot_layouts(page)
        xaxes = [a for k, a in trace["axes"].items() if k.startswith("x")]
        assert all(a["range"][0] == 0 for a in xaxes)
        bottom = [a for a in xaxes if a["title"] == "time (s)"]
        assert len(bottom) == 1 and "0" in bottom[0]["ticks"] and len(bottom[0]["ticks"]) >= 4
        assert not any("charge" in n or "motor" in n for n in trace["names"])
        assert page.get_by_text("no traction battery").count() == 0
        e2e.full_height_screenshot(page, SHOTS / "journey_icev_trace.png")
    finally:
        page.close()


# --- item 4: the recommendation follows the drivers ------------------------------------------------------------

def test_motor_sizing_recommends_for_the_chosen_drivers_and_warns_on_few_trips(browser, server):
    results = load_results()
    expected = recommended_motor(results[results["driver"] == "D2"])
    page = visit(browser, server, "motor_sizing", 4)
    try:
        chips = page.locator('[data-testid="stButtonGroup"]').first
        for driver in ("D1", "D3"):  # leave D2 alone of the default D1, D2, D3
            e2e.rerun(page, chips.get_by_role("button", name=driver, exact=True).click, 4)
        assert link(page)["drivers"] == "D2"
        assert numbers(page)[:2] == [f"{expected['hd']:g} kW", f"{expected['av']:g} kW"]
        e2e.rerun(page, chips.get_by_role("button", name="D2", exact=True).click, 3)
        e2e.rerun(page, chips.get_by_role("button", name="D18", exact=True).click, 4)
        assert "Only 2 trips" in " ".join(page.locator(e2e.WARNINGS).all_inner_texts())
        e2e.full_height_screenshot(page, SHOTS / "journey_motor_sizing_few_trips.png")
    finally:
        page.close()


def test_motor_sizing_panels_stay_readable_with_every_driver(browser, server):
    drivers = ",".join(sorted(set(load_results()["driver"]), key=lambda d: int(d[1:])))
    page = visit(browser, server, "motor_sizing", 4, drivers=drivers)
    try:
        per_driver = e2e.plot_layouts(page)[1]
        rows = -(-len(drivers.split(",")) // 3)
        assert per_driver["height"] >= 240 * rows
        e2e.full_height_screenshot(page, SHOTS / "journey_motor_sizing_all_drivers.png")
    finally:
        page.close()


# --- item 8: your drive ------------------------------------------------------------------------------------------

def _twenty_minute_trip():
    """An urban library trip of about 20 minutes, as the CSV a user would upload."""
    return min((c for c in list_cycles(source="cmap2007") if is_urban(c)), key=lambda c: abs(c.stats.duration_s - 1200))


def test_your_drive_speaks_of_its_own_boxes_and_keeps_the_log_across_pages(browser, server, tmp_path):
    odd = tmp_path / "odd.csv"
    odd.write_text("time_s,velocity\n" + "".join(f"{t},{10 + t % 7}\n" for t in range(400)))
    log = tmp_path / "my_drive.csv"
    log.write_text(export_csv(_twenty_minute_trip()))
    page = visit(browser, server, "your_drive", 0)
    try:
        hint = page.get_by_text("Upload a log to begin").inner_text()
        assert "speed_mps" in hint and "with the unit m/s" not in hint
        assert selected(page, "Speed unit of a CSV") == "from the column name"
        e2e.rerun(page, lambda: e2e.upload(page, odd))
        said = errors(page) + " ".join(page.locator(e2e.WARNINGS).all_inner_texts())
        assert "Speed unit of a CSV" in said and "--unit" not in said

        e2e.replace_upload(page, log, plots=5)
        assert e2e.problems(page) == [], server.log()[-3000:]
        assert page.get_by_text("The rule: the smallest motor").count() == 1
        recommended = numbers(page)
        e2e.go_to(page, "Home")
        e2e.go_to(page, "Your drive")
        e2e.wait_until_idle(page, plots=5)
        assert page.get_by_text("uploaded earlier in this session").count() == 1
        assert numbers(page) == recommended
        e2e.full_height_screenshot(page, SHOTS / "journey_your_drive_kept.png")
    finally:
        page.close()


def test_your_drive_takes_a_garmin_activity_and_an_excel_workbook(browser, server, tmp_path):
    page = visit(browser, server, "your_drive", 0, driving="hd")
    try:
        for log in (tcx(base_trip(), with_speed=True), workbook(base_trip())):
            path = tmp_path / log.name
            path.write_bytes(log.data)
            e2e.replace_upload(page, path, plots=5)
            assert e2e.problems(page) == [], server.log()[-3000:]
            assert page.get_by_text("The rule: the smallest motor").count() == 1, page.inner_text("body")[-3000:]
    finally:
        page.close()


def test_bad_upload_gives_a_clear_message(browser, server, tmp_path):
    page = refused_upload(browser, server, tmp_path / "broken.csv", "time_s,speed_kmh\n0,0\n1,fast\n2,3\n")
    try:
        messages = page.locator(e2e.ERRORS).all_inner_texts()
        assert len(messages) == 1 and "This log cannot be used" in messages[0] and "line 3" in messages[0].lower()
        assert "Traceback" not in page.inner_text("body")
    finally:
        page.close()


def test_the_home_headline_links_to_which_motor_for_its_drivers(browser, server):
    page = visit(browser, server, "home", 0, driver="D2")
    try:
        page.get_by_role("link", name="The answer under other rules").click()
        page.wait_for_url("**/" + e2e.PAGE_PATHS["which_motor"] + "*")
        e2e.wait_until_idle(page, EXPECTED_PLOTS["which_motor"])
        assert e2e.problems(page) == [], server.log()[-3000:]
        assert link(page)["driver"] == "D2" and selected(page, "Trips of") == "Driver 2"
    finally:
        page.close()


def test_which_motor_tabs_open_their_sections_and_the_link_follows(browser, server):
    page = visit(browser, server, "which_motor", EXPECTED_PLOTS["which_motor"], driver="D1")
    views = {"Per driver": "drivers", "How robust": "robust", "At what cost": "cost"}
    try:
        for label, plots in (*list(e2e.WHICH_MOTOR_TABS.items())[1:], ("How sure", 2)):
            page.get_by_role("tab", name=label).click()
            # The run writes the tab into the link; a quick run can end before the page shows it running.
            page.wait_for_function("view => (new URL(location.href)).searchParams.get('view') === view",
                                   arg=views.get(label))
            e2e.wait_until_idle(page, plots)
            assert e2e.problems(page) == [], server.log()[-3000:]
            assert e2e.figure_count(page) == plots, label
            assert link(page)["driver"] == "D1"
            if label != "How sure":
                e2e.full_height_screenshot(page, SHOTS / f"journey_which_motor_{link(page)['view']}.png")
        assert page.get_by_role("spinbutton", name="Fuel price ($/gal)").count() == 0  # closed: not computed
    finally:
        page.close()


def test_which_motor_economic_input_changes_the_answer(browser, server):
    cost = e2e.WHICH_MOTOR_TABS["At what cost"]
    page = visit(browser, server, "which_motor", cost, rule="npv", view="cost")
    try:
        before = numbers(page)
        box = page.get_by_role("spinbutton", name="Fuel price ($/gal)")
        box.fill("6")
        e2e.rerun(page, lambda: box.press("Enter"), cost)
        assert e2e.problems(page) == [], server.log()[-3000:]
        assert numbers(page) != before
        assert link(page)["fuel_usd_per_gal"] == "6" and link(page)["rule"] == "npv"
        e2e.full_height_screenshot(page, SHOTS / "journey_which_motor_fuel_price.png")
    finally:
        page.close()


def test_which_motor_economic_input_under_a_threshold_rule_keeps_the_link(browser, server):
    """Under a threshold rule an economic input reruns the economics alone (a fragment): the answers above stay,
    the largest NPV changes, and the link keeps every choice with the new price, and drops it back at the
    default."""
    cost = e2e.WHICH_MOTOR_TABS["At what cost"]
    page = visit(browser, server, "which_motor", cost, driver="D1", view="cost")
    try:
        def metrics() -> list[str]:
            return page.locator('[data-testid="stMetric"]').all_inner_texts()

        before = metrics()
        box = page.get_by_role("spinbutton", name="Fuel price ($/gal)")
        box.fill("9")
        e2e.rerun(page, lambda: box.press("Enter"), cost)
        assert e2e.problems(page) == [], server.log()[-3000:]
        after = metrics()
        assert after[:4] == before[:4]  # the motors and gains under abs:1.5
        assert after[4:] != before[4:]  # the largest NPV
        kept = link(page)
        assert (kept["driver"], kept["rule"], kept["fuel_usd_per_gal"], kept["view"]) == ("D1", "abs:1.5", "9", "cost")
        box.fill("3.3")
        e2e.rerun(page, lambda: box.press("Enter"), cost)
        assert "fuel_usd_per_gal" not in link(page) and link(page)["driver"] == "D1"
        assert metrics() == before
    finally:
        page.close()


# --- real-time controllers ----------------------------------------------------------------------------------------

def test_a_real_time_controller_beside_the_optimum_from_page_to_page(browser, server):
    page = visit(browser, server, "trip_explorer", 1, driving="hd")
    try:
        (before,) = e2e.plot_layouts(page)
        e2e.rerun(page, lambda: e2e.choose(page, "Real-time controller", "A-ECMS"), 1)
        assert e2e.problems(page) == [], server.log()[-3000:]
        assert link(page)["controller"] == "aecms"
        (after,) = e2e.plot_layouts(page)
        assert len(after["names"]) == len(before["names"]) + 5 + 2  # five of its quantities, two legend keys
        assert "A-ECMS (dotted)" in after["names"]
        table = page.locator('[data-testid="stDataFrame"]')
        assert table.count() == 1 and "SoC-corrected fuel than the optimum" in page.inner_text("body")
        e2e.full_height_screenshot(page, SHOTS / "journey_controller_trip_explorer.png")

        e2e.go_to(page, "Motor sizing")
        e2e.wait_until_idle(page, 4)
        assert selected(page, "Real-time controller") == "A-ECMS"  # the same choice on the next page
        gap = e2e.plot_layouts(page)[3]
        assert gap["names"] == ["human driver"]  # the driving chosen on the Trip explorer, too
        e2e.rerun(page, lambda: e2e.choose(page, "Real-time controller", "rules"), 4)
        assert link(page)["controller"] == "rule"
        assert "Human driver, rules" in page.locator('[data-testid="stMetricLabel"]').all_inner_texts()
        e2e.full_height_screenshot(page, SHOTS / "journey_controller_motor_sizing.png")
        e2e.go_to(page, "Trip explorer")
        e2e.wait_until_idle(page, 1)
        assert selected(page, "Real-time controller") == "rules" and link(page)["controller"] == "rule"
    finally:
        page.close()


def test_your_drive_solves_an_upload_with_a_real_time_controller(browser, server, tmp_path):
    log = tmp_path / "my_drive.csv"
    log.write_text(export_csv(_twenty_minute_trip()))
    page = visit(browser, server, "your_drive", 0, controller="ecms")
    try:
        e2e.rerun(page, lambda: e2e.upload(page, log), plots=7)
        assert e2e.problems(page) == [], server.log()[-3000:]
        assert e2e.figure_count(page) == 7
        labels = page.locator('[data-testid="stMetricLabel"]').all_inner_texts()
        assert "Human driver, ECMS" in labels and "Automated car, optimum (DP)" in labels
        e2e.full_height_screenshot(page, SHOTS / "journey_controller_your_drive.png")
    finally:
        page.close()


# --- how it works: the decision at a second ------------------------------------------------------------------

def test_the_second_slider_moves_the_marker_and_the_decision(browser, server):
    page = visit(browser, server, "how_it_works", 4, second="300")
    try:
        def said() -> str:
            return page.get_by_text("the optimiser takes gear").inner_text()

        assert said().startswith("At 300 s") and slider_value(page, "Second of the trip") == "300"
        thumb(page, "Second of the trip").focus()
        elapsed = e2e.rerun(page, lambda: page.keyboard.press("ArrowRight"), 4)
        assert e2e.problems(page) == [], server.log()[-3000:]
        assert link(page)["second"] == "301" and said().startswith("At 301 s")
        marker = page.evaluate("() => Array.from(document.querySelectorAll('.js-plotly-plot'))"
                               ".map(e => e.data).find(d => d.some(t => t.type === 'heatmap'))[2].x[0]")
        assert marker == 301
        assert elapsed < 5  # the target (0.5 s) is benchmarked; here it must not rerun the solves
        from hevcore.analysis.mechanisms import STEP_NAMES

        step = page.locator('[data-testid="stRadio"]').get_by_text(f"3. {STEP_NAMES[2]}", exact=True)
        e2e.rerun(page, step.click, 4)  # the other fragment: both keep the link whole
        assert (link(page)["step"], link(page)["second"]) == ("3", "301")
        e2e.full_height_screenshot(page, SHOTS / "journey_how_it_works_second.png")
    finally:
        page.close()


# --- links -------------------------------------------------------------------------------------------------------

def test_bad_link_gives_messages_then_defaults(browser, server):
    page = visit(browser, server, "trip_explorer", 1, trip="nosuchtrip", motor="17", colour="red")
    try:
        assert e2e.problems(page) == []
        text = " ".join(page.locator(e2e.WARNINGS).all_inner_texts())
        for part in ("trip=nosuchtrip", "motor=17", "colour=red"):
            assert part in text
        assert link(page)["motor"] == "12" and "colour" not in link(page)
    finally:
        page.close()


def test_infeasible_settings_give_a_clear_message(browser, server):
    page = visit(browser, server, "trip_explorer", 0, soc_min="0.59", soc_max="0.6")
    try:
        page.wait_for_selector(e2e.ERRORS, timeout=30_000)
        (message,) = page.locator(e2e.ERRORS).all_inner_texts()
        assert "no way to drive this" in message
        assert "Traceback" not in page.inner_text("body")
    finally:
        page.close()


# --- several users at once ---------------------------------------------------------------------------------------

def _solve_in_own_browser(url: str) -> tuple[float, list[str]]:
    """One user: their own Chromium opening a trip nobody has solved yet; seconds until drawn, and problems."""
    from playwright.sync_api import TimeoutError as PlaywrightTimeout

    with e2e.chromium() as own:
        page = own.new_page(viewport={"width": 1280, "height": 1600})
        started = time.perf_counter()
        page.goto(url)
        e2e.wait_until_idle(page, plots=1, timeout_ms=120_000)
        elapsed = time.perf_counter() - started
        found = e2e.problems(page)
        numbers = page.get_by_text("Braking energy recovered")
        try:  # four browsers and four solves on two cores: a page may look idle a moment before its last run
            numbers.nth(1).wait_for(timeout=30_000)
        except PlaywrightTimeout:
            pass
        if numbers.count() != 2:
            found.append(f"key numbers missing: {numbers.count()} of 2")
        return elapsed, found


def test_four_sessions_solving_new_trips_at_once(server):
    # Four urban trips of four drivers that no other test opens, each with both drivings and a new motor size.
    trips = [next(c for c in list_cycles(driver=d) if is_urban(c)) for d in ("D7", "D8", "D9", "D10")]
    urls = [server.url + e2e.PAGE_PATHS["trip_explorer"] + "?" + urlencode({"trip": c.id, "motor": kw})
            for c, kw in zip(trips, ("5", "8", "20", "40"))]
    with ThreadPoolExecutor(max_workers=4) as pool:
        outcomes = list(pool.map(_solve_in_own_browser, urls))
    for elapsed, found in outcomes:
        assert found == [], server.log()[-3000:]
        assert elapsed < 60
    assert "Traceback" not in server.log()

