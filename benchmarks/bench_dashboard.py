"""Dashboard benchmark in a real browser (headless Chromium, as the browser tests drive it).

Three timings against their targets, each repeated, reported as medians:

* results page: a fresh ``streamlit run app.py`` (Numba's cache on disk already warm), from the moment the server
  answers to Motor sizing's figure drawn in a browser that has visited the app before (target 3 s); the same
  from a browser with an empty cache is reported beside it;
* new trace: in an open Trip explorer, choosing a trip nobody has solved yet (both drivings: four optimal solves),
  from the choice to its numbers and trace drawn (target 1 s); opening a link to such a trip in a new tab, which
  adds loading the page and starting a session, is reported beside it;
* upload sweep: a 20-minute log uploaded on Your drive, from handing over the file to the sweep's plots drawn
  (its twin plus 14 solves; target 10 s);
* which motor: the Which motor? page's first view (its answer, decision curve and bootstrap) drawn after a fresh
  server answers, as for the results page (target 3 s), then in the same page the first opening of its How robust
  and At what cost tabs, each from the click to its figures drawn (reported beside it); and in an open page on the
  At what cost tab a new fuel price typed in, from Enter to the run finished and painted (target 0.5 s);
* how it works: in a server whose kernels are loaded, the How it works page opened on a 20-minute trip nobody has
  solved yet, from navigation to its four figures drawn (five restricted solves, the energy flows and the solve
  that keeps its cost-to-go; target 3 s), and in the open page the second slider moved one second with the arrow
  key, from the key press to the run finished and painted (target 0.5 s);
* first trace on a fresh install: a server started with an empty Numba cache, the Trip explorer opened 20 s after
  the server's health check answers (target 3 s to the trace drawn) and opened at once (target 12 s), each in a
  server of its own, started by ``python -m dashboard.warmup run app.py``, which loads or compiles the kernels in
  the background from the server's start.

And every page's control changes once their solves are cached: each change is made once to fill the caches, then
again, timed from the click or key press to the run finished and its figures painted; per page the median and the
largest, with the largest over all pages held to 1 s.

Usage: ``python benchmarks/bench_dashboard.py [--repeat N] [--json] [--controls-only | --first-visit-only]``. Exits 1
if a median misses its target or a cached control change takes more than 1 s.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from urllib.parse import urlencode

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.machine import machine  # noqa: E402
from dashboard.library import trip_label  # noqa: E402
from hevcore.cycles import export_csv, get_cycle, is_urban, list_cycles  # noqa: E402
from tests import e2e  # noqa: E402

TARGETS_S = {"results_page_first_load_s": 3.0, "new_trace_s": 1.0, "upload_sweep_20min_s": 10.0,
             "which_motor_first_load_s": 3.0, "which_motor_economic_change_s": 0.5,
             "how_it_works_first_draw_20min_s": 3.0, "how_it_works_slider_s": 0.5,
             "cold_trace_after_20s_s": 3.0, "cold_trace_at_once_s": 12.0}
COLD_DELAY_S = 20.0
"""How long after the health check the first visitor opens the Trip explorer in the first cold timing."""
WHICH_MOTOR_PLOTS = e2e.WHICH_MOTOR_TABS["How sure"]
"""Figures of the Which motor? page's first view: the decision curve and, in the tab open at first, the bootstrap."""
TIMED_TABS = ("How robust", "At what cost")
"""Which motor?'s tabs whose first opening is timed (their figures: ``e2e.WHICH_MOTOR_TABS``)."""
MOTOR_SIZING_PLOTS = 4
"""Motor sizing's figures: the combined saving, the per-driver view, the saving under a real-time controller
beside the optimum's, and the controller gap."""
HOW_IT_WORKS_PLOTS = 4
"""How it works: the Sankey diagrams, the steps' fuel, the step's trace, and the decision (the cost-to-go with the
controls weighed at one second)."""
CONTROL_MAX_S = 1.0
"""Every control change, once its solves are cached, ends within this."""
CONTEXT = ("results_page_first_load_new_browser_s", "new_trip_link_s", "which_motor_robust_tab_first_s",
           "which_motor_cost_tab_first_s")
"""Reported beside the targets, for context, without a target of their own."""
LOG_DIR = e2e.ROOT / "build" / "bench"
PORT = e2e.free_port()
"""Every server of a run listens here, one after another: a browser that has visited the app before then finds
Streamlit's scripts in its cache, which is kept per address and port, as a returning visitor does."""
README_LAUNCHER = "dashboard.warmup"
"""The servers of the first traces start as the README says, ``python -m dashboard.warmup run app.py``: the
optimiser's kernels and the dashboard's modules then load from the server's start. (A results page opened the
moment such a server answers shares the machine with that work: 3.9 s against 3.5 s from ``streamlit run`` in one
A/B run of four servers each, so the results pages are timed from ``streamlit run``, which starts it after them.)"""


def warm_numba_cache() -> float:
    """Load (or compile into the on-disk cache) the kernels once, in a separate process, as a deployment would."""
    import subprocess
    started = time.perf_counter()
    subprocess.run([sys.executable, "-c", ("from hevcore.cycles import get_cycle; from hevcore.dp import solve; "
                                           "from hevcore.powertrain import configure; c = get_cycle('udds'); "
                                           "solve(c.speed_mps, configure(12)); solve(c.speed_mps, configure(None))")],
                   cwd=e2e.ROOT, check=True)
    return time.perf_counter() - started


def results_page_first_load(open_page, repeat: int, name: str, page_name: str = "motor_sizing",
                            plots: int = MOTOR_SIZING_PLOTS, then: Callable | None = None) -> list[float]:
    """Seconds from a fresh server answering to a results page's figures drawn (Motor sizing's by default), over
    ``repeat`` fresh servers; ``then(page)``, if given, runs in each page once it is timed."""
    times = []
    for i in range(repeat):
        with e2e.running_server(LOG_DIR / f"{name}-{i}.log", port=PORT) as server:
            page = open_page()
            page.goto(server.url + e2e.PAGE_PATHS[page_name])
            e2e.wait_for_plots(page, plots)
            times.append(time.monotonic() - server.started_s)
            if then is not None:
                then(page)
            assert not e2e.problems(page), e2e.problems(page)
            page.close()
    return times


def which_motor_first_loads(open_page, repeat: int) -> tuple[list[float], dict[str, list[float]]]:
    """Seconds from a fresh server answering to Which motor?'s first view drawn, over ``repeat`` fresh servers, and
    in each the first opening of the tabs of ``TIMED_TABS``, from the click to their figures drawn."""
    tabs: dict[str, list[float]] = {label: [] for label in TIMED_TABS}

    def open_tabs(page) -> None:
        for label in TIMED_TABS:
            tabs[label].append(e2e.rerun(page, _tab(page, label), e2e.WHICH_MOTOR_TABS[label]))

    first = results_page_first_load(open_page, repeat, "which-motor", "which_motor", WHICH_MOTOR_PLOTS, open_tabs)
    return first, tabs


def twenty_minute_trips(count: int, exclude_driver: str) -> list:
    """Urban library trips closest to 20 minutes (none of ``exclude_driver``'s)."""
    trips = sorted((c for c in list_cycles(source="cmap2007") if is_urban(c) and c.driver != exclude_driver),
                   key=lambda c: abs(c.stats.duration_s - 1200))
    return trips[:count]


def one_drivers_trips(driver: str, count: int) -> list:
    """Urban trips of one driver, so that the Trip selector lists them all."""
    return [c for c in list_cycles(driver=driver) if is_urban(c)][:count]


def new_traces(browser, server, trips) -> list[float]:
    """In one open Trip explorer session, choose trips nobody has solved yet, one after the other: seconds from
    the choice (Enter in the trip selector) to the new trace's numbers drawn and the run finished."""
    page = browser.new_page()
    page.goto(server.url + e2e.PAGE_PATHS["trip_explorer"] + "?" + urlencode({"trip": trips[0].id}))
    e2e.wait_until_idle(page, plots=1)
    times = []
    for cycle in trips[1:]:
        numbers = '[data-testid="stMetricValue"]'
        before = page.locator(numbers).first.inner_text()
        box = page.locator('[data-testid="stSelectbox"]').nth(1)
        box.click()
        page.keyboard.type(trip_label(cycle).split(" · ")[0])
        started = time.perf_counter()
        page.keyboard.press("Enter")
        e2e.wait_for_change(page, numbers, before)
        times.append(time.perf_counter() - started)
        assert cycle.id in page.url, page.url
        assert not e2e.problems(page), e2e.problems(page)
    page.close()
    return times


def new_trip_links(browser, server, trips) -> list[float]:
    """A link to a trip nobody has solved yet opened in a new tab: seconds from navigation to the trace drawn
    (includes loading the page and starting a session; no target, reported for context)."""
    times = []
    for cycle in trips:
        page = browser.new_page()
        started = time.perf_counter()
        page.goto(server.url + e2e.PAGE_PATHS["trip_explorer"] + "?" + urlencode({"trip": cycle.id}))
        e2e.wait_for_plots(page, 1)
        times.append(time.perf_counter() - started)
        assert not e2e.problems(page), e2e.problems(page)
        page.close()
    return times


def upload_sweeps(browser, server, trips, folder: Path) -> list[float]:
    """Seconds from handing a 20-minute log to the uploader to the sweep's plots drawn, one new log each time."""
    times = []
    for i, cycle in enumerate(trips):
        log = folder / f"drive_{i}.csv"
        log.write_text(export_csv(cycle))
        page = browser.new_page()
        page.goto(server.url + e2e.PAGE_PATHS["your_drive"])
        e2e.wait_until_idle(page)
        started = time.perf_counter()
        e2e.upload(page, log)
        e2e.wait_for_plots(page, 5)
        times.append(time.perf_counter() - started)
        assert not e2e.problems(page), e2e.problems(page)
        page.close()
    return times


def cold_first_trace(open_page, delay_s: float, name: str) -> float:
    """Seconds from opening the Trip explorer, ``delay_s`` after a server with an empty Numba cache answered its
    health check, to the trace drawn; the server started by ``dashboard.warmup``, which prepares the optimiser
    from the start."""
    saved = os.environ.get("NUMBA_CACHE_DIR")
    with tempfile.TemporaryDirectory() as empty_cache:
        os.environ["NUMBA_CACHE_DIR"] = empty_cache
        try:
            with e2e.running_server(LOG_DIR / f"{name}.log", launcher=README_LAUNCHER, port=PORT) as server:
                time.sleep(max(0.0, server.started_s + delay_s - time.monotonic()))
                page = open_page()
                started = time.perf_counter()
                page.goto(server.url + e2e.PAGE_PATHS["trip_explorer"])
                e2e.wait_for_plots(page, 1, timeout_ms=120_000)
                elapsed = time.perf_counter() - started
                assert not e2e.problems(page), e2e.problems(page)
                page.close()
        finally:
            if saved is None:
                os.environ.pop("NUMBA_CACHE_DIR", None)
            else:
                os.environ["NUMBA_CACHE_DIR"] = saved
    return elapsed


def first_visit_only(as_json: bool) -> int:
    """``--first-visit-only``: the two first-trace timings of a fresh install, once each; exits 1 if one misses."""
    with e2e.chromium() as browser:
        returning = browser.new_context(viewport={"width": 1400, "height": 1000})
        results_page_first_load(returning.new_page, 1, "first-visit")  # Streamlit's scripts in the browser's cache
        report = {"cold_trace_after_20s_s": cold_first_trace(returning.new_page, COLD_DELAY_S, "cold-20s"),
                  "cold_trace_at_once_s": cold_first_trace(returning.new_page, 0.0, "cold-at-once")}
    missed = [name for name, seconds in report.items() if seconds > TARGETS_S[name]]
    if as_json:
        print(json.dumps({name: {"seconds": round(v, 3), "target": TARGETS_S[name]} for name, v in report.items()},
                         indent=2))
    else:
        for name, seconds in report.items():
            verdict = "MISSED" if name in missed else "ok"
            print(f"{name:40s} {seconds:6.2f} s  (target {TARGETS_S[name]:g} s, {verdict})")
    return 1 if missed else 0


def economic_changes(browser, server, repeat: int) -> list[float]:
    """In one open Which motor? page, type a new fuel price and press Enter: seconds until the run has finished
    and its figures are painted."""
    plots = e2e.WHICH_MOTOR_TABS["At what cost"]
    page = browser.new_page()
    page.goto(server.url + e2e.PAGE_PATHS["which_motor"] + "?view=cost")
    e2e.wait_until_idle(page, plots=plots)
    box = page.get_by_role("spinbutton", name="Fuel price ($/gal)")
    times = []
    for i in range(repeat):
        box.fill(f"{3.5 + 0.25 * i:g}")
        times.append(e2e.rerun(page, lambda: box.press("Enter"), plots))
        assert not e2e.problems(page), e2e.problems(page)
    page.close()
    return times


def how_it_works(browser, server, trips, presses: int) -> tuple[list[float], list[float]]:
    """Seconds from opening How it works on each of ``trips`` (solved by nobody yet) to its figures drawn, and, in
    the last one, from each press of the right arrow on the second slider to that run finished and painted."""
    first, moves = [], []
    for cycle in trips:
        page = browser.new_page()
        started = time.perf_counter()
        page.goto(server.url + e2e.PAGE_PATHS["how_it_works"] + "?" + urlencode({"trip": cycle.id}))
        e2e.wait_for_plots(page, HOW_IT_WORKS_PLOTS)
        first.append(time.perf_counter() - started)
        assert not e2e.problems(page), e2e.problems(page)
        if cycle is not trips[-1]:
            page.close()
    e2e.wait_until_idle(page, HOW_IT_WORKS_PLOTS)
    move = _key(page, "Second of the trip", "ArrowRight")
    for _ in range(presses):
        moves.append(e2e.rerun(page, move, HOW_IT_WORKS_PLOTS))
    assert not e2e.problems(page), e2e.problems(page)
    page.close()
    return first, moves


def _select(page, label: str, text: str):
    return lambda: e2e.choose(page, label, text)


def _key(page, slider: str, key: str):
    def press():
        page.locator('[data-testid="stSlider"]').filter(has_text=slider).first.locator('input[type="range"]').first.focus()
        page.keyboard.press(key)
    return press


def _click(page, group: str, name: str):
    return lambda: page.locator(f'[data-testid="{group}"]').get_by_text(name, exact=True).first.click()


def _tab(page, label: str):
    return page.get_by_role("tab", name=label).click


def _controls(page, name: str, upload_path: Path) -> list[tuple[str, object, int]]:
    """The control changes of a page, as (what, action, figures to wait for): each list returns to its start."""
    from hevcore.analysis.mechanisms import STEP_NAMES

    d1 = [c for c in list_cycles(driver="D1") if is_urban(c)]
    if name == "home":
        return [("driver D2", _select(page, "Headline numbers for", "Driver 2"), 0),
                ("all drivers", _select(page, "Headline numbers for", "All drivers"), 0)]
    if name == "trip_explorer":
        return [("motor down", _key(page, "Powertrain", "ArrowLeft"), 1),
                ("motor up", _key(page, "Powertrain", "ArrowRight"), 1),
                ("driving human", _click(page, "stRadio", "human driver"), 1),
                ("driving both", _click(page, "stRadio", "both"), 1),
                ("another trip", _select(page, "Trip", trip_label(d1[1]).split(" · ")[0]), 1),
                ("first trip", _select(page, "Trip", trip_label(d1[0]).split(" · ")[0]), 1),
                ("controller A-ECMS", _select(page, "Real-time controller", "A-ECMS"), 1),
                ("controller rules", _select(page, "Real-time controller", "rules"), 1),
                ("optimum only", _select(page, "Real-time controller", "none"), 1)]
    if name == "motor_sizing":
        n = MOTOR_SIZING_PLOTS
        return [("driver D4 added", _click(page, "stButtonGroup", "D4"), n),
                ("driver D4 removed", _click(page, "stButtonGroup", "D4"), n),
                ("driving automated", _click(page, "stRadio", "automated car"), n),
                ("driving both", _click(page, "stRadio", "both"), n),
                ("distribution view", _click(page, "stButtonGroup", "Distribution over trips (Figs. 7-8)"), n),
                ("saving view", _click(page, "stButtonGroup", "Saving per driver (Fig. 9a)"), n),
                ("controller rules", _select(page, "Real-time controller", "rules"), n),
                ("controller A-ECMS", _select(page, "Real-time controller", "A-ECMS"), n)]
    if name == "savings_by_source":
        return [("driver D2", _select(page, "Trips of", "Driver 2"), 3),
                ("all drivers", _select(page, "Trips of", "All drivers"), 3),
                ("motor 12 added", _click(page, "stButtonGroup", "12 kW"), 3),
                ("motor 12 removed", _click(page, "stButtonGroup", "12 kW"), 3)]
    if name == "velocity_smoothing":
        return [("scope driver", _click(page, "stRadio", "the urban trips of Driver 1"), 3),
                ("scope all", _click(page, "stRadio", "all urban trips"), 3),
                ("another trip", _select(page, "Trip", trip_label(d1[1]).split(" · ")[0]), 3),
                ("first trip", _select(page, "Trip", trip_label(d1[0]).split(" · ")[0]), 3)]
    if name == "components":
        return [("motor down", _key(page, "Powertrain", "ArrowLeft"), 4),
                ("motor up", _key(page, "Powertrain", "ArrowRight"), 4),
                ("driving both", _click(page, "stRadio", "both"), 4),
                ("driving human", _click(page, "stRadio", "human driver"), 4),
                ("another trip", _select(page, "Trip", trip_label(d1[1]).split(" · ")[0]), 4),
                ("first trip", _select(page, "Trip", trip_label(d1[0]).split(" · ")[0]), 4)]
    if name == "which_motor":
        return [("rule rel:95", _select(page, "Decision rule", "rel:95"), WHICH_MOTOR_PLOTS),
                ("rule abs:1.5", _select(page, "Decision rule", "abs:1.5"), WHICH_MOTOR_PLOTS),
                ("driver D2", _select(page, "Trips of", "Driver 2"), WHICH_MOTOR_PLOTS),
                ("all drivers", _select(page, "Trips of", "All drivers"), WHICH_MOTOR_PLOTS)]
    if name == "how_it_works":
        steps = [(f"step {i + 1}", _click(page, "stRadio", text), HOW_IT_WORKS_PLOTS) for i, text in
                 enumerate(("3. " + STEP_NAMES[2], "4. " + STEP_NAMES[3], "1. " + STEP_NAMES[0]))]
        return [*steps, ("second +1", _key(page, "Second of the trip", "ArrowRight"), HOW_IT_WORKS_PLOTS),
                ("second -1", _key(page, "Second of the trip", "ArrowLeft"), HOW_IT_WORKS_PLOTS)]
    if name == "your_drive":
        e2e.rerun(page, lambda: e2e.upload(page, upload_path), plots=5, timeout_ms=180_000)
        return [("motor down", _key(page, "Powertrain", "ArrowLeft"), 5),
                ("motor up", _key(page, "Powertrain", "ArrowRight"), 5),
                ("driving automated", _click(page, "stRadio", "automated car"), 5),
                ("driving both", _click(page, "stRadio", "both"), 5),
                ("controller A-ECMS", _select(page, "Real-time controller", "A-ECMS"), 7),
                ("optimum only", _select(page, "Real-time controller", "none"), 5)]
    raise ValueError(name)


def control_changes(browser, server, folder: Path, repeat: int) -> dict[str, list[tuple[str, float]]]:
    """Per page, each cached control change's name and seconds (each change made once uncounted, then ``repeat``
    times)."""
    upload_path = folder / "udds.csv"
    upload_path.write_text(export_csv(get_cycle("udds")))
    timings = {}
    for name, path in e2e.PAGE_PATHS.items():
        page = browser.new_page()
        page.goto(server.url + path)
        e2e.wait_until_idle(page, timeout_ms=180_000)
        controls = _controls(page, name, upload_path)
        for _, action, plots in controls:  # fill the caches
            e2e.rerun(page, action, plots, timeout_ms=180_000)
        times = []
        for _ in range(repeat):
            times += [(what, e2e.rerun(page, action, plots)) for what, action, plots in controls]
        assert not e2e.problems(page), (name, e2e.problems(page))
        timings[name] = times
        page.close()
    return timings


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5, help="repetitions of each timing (default 5)")
    parser.add_argument("--json", action="store_true", help="print the results as JSON")
    parser.add_argument("--controls-only", action="store_true", help="time only the cached control changes")
    parser.add_argument("--first-visit-only", action="store_true",
                        help="time only the first trace on a fresh install (once each, whatever --repeat says)")
    args = parser.parse_args(argv)
    why = e2e.missing_requirements()
    if why:
        print(f"error: {why}", file=sys.stderr)
        return 2
    if args.first_visit_only:
        return first_visit_only(args.json)
    warm_s = warm_numba_cache()
    viewport = {"width": 1400, "height": 1000}
    timings: dict[str, list[float]] = {}
    report: dict[str, object] = {"machine": machine(), "numba_warm_up_s": round(warm_s, 2), "repeat": args.repeat}
    with e2e.chromium() as browser, tempfile.TemporaryDirectory() as folder:
        returning = browser.new_context(viewport=viewport)
        if not args.controls_only:
            trips = twenty_minute_trips(3 * args.repeat + 1, exclude_driver="D2")
            own = one_drivers_trips("D2", args.repeat + 1)
            # A returning visitor: one browser profile whose HTTP cache holds Streamlit's scripts from a first visit.
            results_page_first_load(returning.new_page, 1, "first-visit")
            timings["results_page_first_load_s"] = results_page_first_load(returning.new_page, args.repeat, "results")
            timings["results_page_first_load_new_browser_s"] = results_page_first_load(
                lambda: browser.new_page(viewport=viewport), args.repeat, "results-new-browser")
            timings["which_motor_first_load_s"], tabs = which_motor_first_loads(returning.new_page, args.repeat)
            timings["which_motor_robust_tab_first_s"] = tabs["How robust"]
            timings["which_motor_cost_tab_first_s"] = tabs["At what cost"]
            timings["cold_trace_after_20s_s"] = [cold_first_trace(returning.new_page, COLD_DELAY_S, "cold-20s")]
            timings["cold_trace_at_once_s"] = [cold_first_trace(returning.new_page, 0.0, "cold-at-once")]
            report["upload_minutes"] = [round(c.stats.duration_s / 60, 1)
                                        for c in trips[1 + args.repeat:1 + 2 * args.repeat]]
            report["how_it_works_minutes"] = [round(c.stats.duration_s / 60, 1) for c in trips[1 + 2 * args.repeat:]]
            report["new_trace_minutes"] = [round(c.stats.duration_s / 60, 1) for c in own[1:]]
        with e2e.running_server(LOG_DIR / "warm.log", port=PORT) as server:
            if not args.controls_only:
                new_trip_links(browser, server, trips[:1])  # the server's first solve loads the kernels
                timings["new_trace_s"] = new_traces(returning, server, own)
                timings["new_trip_link_s"] = new_trip_links(returning, server, trips[1:1 + args.repeat])
                timings["upload_sweep_20min_s"] = upload_sweeps(returning, server,
                                                                trips[1 + args.repeat:1 + 2 * args.repeat],
                                                                Path(folder))
                timings["which_motor_economic_change_s"] = economic_changes(returning, server, args.repeat)
                timings["how_it_works_first_draw_20min_s"], timings["how_it_works_slider_s"] = how_it_works(
                    returning, server, trips[1 + 2 * args.repeat:], 2 * args.repeat)
            controls = control_changes(returning, server, Path(folder), args.repeat)
    failed = []
    for name, values in timings.items():
        median = statistics.median(values)
        report[name] = {"median": round(median, 3), "min": round(min(values), 3), "max": round(max(values), 3),
                        "target": TARGETS_S.get(name), "runs": [round(v, 3) for v in values]}
        if name in TARGETS_S and median > TARGETS_S[name]:
            failed.append(name)
    report["control_change_s"] = {}
    for page, changes in controls.items():
        seconds = [t for _, t in changes]
        worst = max(changes, key=lambda change: change[1])
        report["control_change_s"][page] = {"median": round(statistics.median(seconds), 3),
                                            "max": round(worst[1], 3), "slowest": worst[0], "changes": len(changes)}
    slowest = max(r["max"] for r in report["control_change_s"].values())
    report["control_change_max_s"] = {"max": round(slowest, 3), "target": CONTROL_MAX_S}
    if slowest > CONTROL_MAX_S:
        failed.append("control_change_max_s")
    if args.json:
        print(json.dumps(report, indent=2))
    else:
        print("on {cpu} ({llvm_cpu}, {cores} cores)".format(**report["machine"]))
        for name in (*TARGETS_S, *CONTEXT):
            if name not in report:
                continue
            r = report[name]
            target = f"target {r['target']:g} s, {'MISSED' if name in failed else 'ok'}" if r["target"] else "context"
            print(f"{name:40s} median {r['median']:6.2f} s  (min {r['min']:.2f}, max {r['max']:.2f}; {target})")
        for page, r in report["control_change_s"].items():
            print(f"control change, {page:24s} median {r['median']:6.2f} s  (max {r['max']:.2f}, "
                  f"{r['slowest']}; {r['changes']} changes)")
        verdict = "MISSED" if "control_change_max_s" in failed else "ok"
        print(f"{'control change, slowest of all':40s} max    {slowest:6.2f} s  (target {CONTROL_MAX_S:g} s, "
              f"{verdict})")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
