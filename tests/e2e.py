"""End-to-end harness: start ``streamlit run app.py`` on a free local port and drive it with headless Chromium
(Debian's ``chromium`` package, driven by Playwright), for the browser tests (tests/test_browser.py) and the
dashboard benchmark (benchmarks/bench_dashboard.py).

Playwright's own browser download is not used: the system Chromium at ``CHROMIUM`` is launched with the flags
below (no sandbox as root, no GPU, no background network traffic).
"""

from __future__ import annotations

import os
import shutil
import socket
import subprocess
import sys
import time
import urllib.request
from contextlib import contextmanager
from pathlib import Path
from collections.abc import Iterator

from dashboard.site import PAGES

ROOT = Path(__file__).resolve().parents[1]
CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync", "--no-first-run"]
INSTALL_HINT = ("the browser tests need Debian's Chromium at /usr/bin/chromium and Playwright for Python: "
                "run `apt-get install -y chromium` (as root) and `python -m pip install -r requirements.txt`")

FIGURES_JS = ("n => Array.from(document.querySelectorAll('.js-plotly-plot'))"
              ".filter(e => e.querySelector('.main-svg') && (e.data || [])"
              ".some(t => t.type === 'sankey' || ['x', 'y', 'z'].some(k => t[k] && (t[k].length > 0 ||"
              " (t[k].bdata || '').length > 0))))"
              ".length >= n")
"""Whether at least n figures are drawn: plotly plots with data, plain or base64 arrays (not layout.page's empty
preload)."""
ERRORS = '[data-testid="stException"], [data-testid="stAlertContentError"]'
WARNINGS = '[data-testid="stAlertContentWarning"]'
RUNNING = '[data-testid="stStatusWidget"]'
BUSY = f'{RUNNING}, [data-stale="true"]'
"""Shown while a script run is going on: Streamlit's status widget, and the last run's elements marked stale."""
GLOSSARY = '[data-testid="stPopover"]'
"""Every page draws its title with the glossary beside it first (dashboard.layout.page)."""

PAGE_PATHS = {Path(p.file).stem.lower(): p.url_path if i else "" for i, p in enumerate(PAGES)}
"""URL path of each page by a short name (``trip_explorer``: ``Trip_explorer``; ``home``: the root)."""
WHICH_MOTOR_TABS = {"How sure": 2, "Per driver": 1, "How robust": 2, "At what cost": 3}
"""Which motor?'s figures with each tab open: the decision curve and the tab's own (the bootstrap, none, the tornado
of the estimates with the shipped sensitivity results, two of economics)."""


def missing_requirements() -> str | None:
    """Why the browser tests cannot run here, or None when they can."""
    if not Path(CHROMIUM).exists() and shutil.which("chromium") is None:
        return f"Chromium is not installed; {INSTALL_HINT}"
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        return f"Playwright is not installed; {INSTALL_HINT}"
    return None


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Server:
    """A ``streamlit run app.py`` process on 127.0.0.1, its log in a file; started once ``/_stcore/health``
    answers. ``launcher`` is the module run with ``python -m``: ``streamlit``, or ``dashboard.warmup``, which
    prepares the optimiser from the server's start."""

    def __init__(self, log_path: Path, port: int | None = None, launcher: str = "streamlit") -> None:
        self.launcher = launcher
        self.port = port or free_port()
        self.url = f"http://127.0.0.1:{self.port}/"
        self.log_path = log_path
        self.process: subprocess.Popen | None = None
        self.started_s = 0.0

    def start(self, timeout_s: float = 60.0) -> Server:
        env = dict(os.environ, PYTHONUNBUFFERED="1")
        command = [sys.executable, "-m", self.launcher, "run", "app.py", "--server.headless", "true",
                   "--server.address", "127.0.0.1", "--server.port", str(self.port),
                   "--server.fileWatcherType", "none", "--browser.gatherUsageStats", "false"]
        self.log_path.parent.mkdir(parents=True, exist_ok=True)
        log = self.log_path.open("w")
        self.process = subprocess.Popen(command, cwd=ROOT, env=env, stdout=log, stderr=subprocess.STDOUT)
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if self.process.poll() is not None:
                raise RuntimeError(f"streamlit exited with {self.process.returncode}; see {self.log_path}")
            try:
                with urllib.request.urlopen(self.url + "_stcore/health", timeout=1) as response:
                    if response.status == 200:
                        self.started_s = time.monotonic()
                        return self
            except OSError:
                time.sleep(0.1)
        self.stop()
        raise RuntimeError(f"streamlit did not answer within {timeout_s:.0f} s; see {self.log_path}")

    def stop(self) -> None:
        if self.process is not None and self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        self.process = None

    def log(self) -> str:
        return self.log_path.read_text() if self.log_path.exists() else ""


@contextmanager
def running_server(log_path: Path, launcher: str = "streamlit", port: int | None = None) -> Iterator[Server]:
    server = Server(log_path, port=port, launcher=launcher).start()
    try:
        yield server
    finally:
        server.stop()


@contextmanager
def chromium() -> Iterator[object]:
    """A headless Chromium browser (Playwright's sync API)."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        try:
            yield browser
        finally:
            browser.close()


def wait_until_idle(page, plots: int = 0, timeout_ms: float = 60_000) -> None:
    """Wait until the script run has finished and at least ``plots`` plotly charts are drawn."""
    page.wait_for_selector('[data-testid="stAppViewContainer"]', timeout=timeout_ms)
    page.wait_for_selector(GLOSSARY, timeout=timeout_ms)  # the page's script has started
    if plots:
        page.wait_for_function(FIGURES_JS, arg=plots, timeout=timeout_ms)
    # Streamlit shows its status widget ("Running...") and marks the last run's elements stale only while a
    # script run is going on.
    for _ in range(2):  # idle twice, a moment apart: a rerun may start right after the first one
        page.wait_for_function("selector => document.querySelector(selector) === null", arg=BUSY,
                               timeout=timeout_ms)
        page.wait_for_timeout(250)


RUN_COUNTER_JS = """() => {
    const app = document.querySelector('[data-testid="stApp"]');
    if (window.__runsDone !== undefined && window.__observed === app) return;
    window.__runsDone = 0; window.__observed = app; window.__inputAt = null;
    new MutationObserver(() => {
        if (app.getAttribute('data-test-script-state') === 'notRunning') window.__runsDone++;
    }).observe(app, {attributes: true, attributeFilter: ['data-test-script-state']});
    for (const type of ['pointerdown', 'keydown']) {
        document.addEventListener(type, e => { window.__inputAt = e.timeStamp; }, true);
    }
}"""
"""Counts the script runs that finish (Streamlit's app element says ``notRunning`` when a run is over) and notes
when the last pointer press or key press reached the page (its event's time stamp, on ``performance.now``'s
clock)."""
RUN_OVER_JS = ("n => window.__runsDone > n && document.querySelector('[data-testid=\"stApp\"]')"
               ".getAttribute('data-test-script-state') === 'notRunning'")
PAINTED_JS = """() => new Promise(done => requestAnimationFrame(() => requestAnimationFrame(
    () => done([performance.now(), window.__inputAt]))))"""
"""Resolves once the browser has painted the current state: the time then, and the last input's time stamp."""


def rerun(page, action, plots: int = 0, timeout_ms: float = 60_000) -> float:
    """Do what makes the page run again (a choice, a click) and wait until that run has finished, its figures are
    drawn and the browser has painted them.

    Returns seconds from the input that made the change (the last pointer or key press the action gave the page:
    the click, the Enter after typing into a select box, the arrow key on a slider) to that paint, as the page's
    own clock measures them: what the user waits for. Playwright's own work before the input (finding the element,
    typing an option's name) is not counted; an action without such an input (an upload) is timed from its start.
    """
    page.evaluate(RUN_COUNTER_JS)
    before = page.evaluate("() => { window.__inputAt = null; return window.__runsDone; }")
    started = time.perf_counter()
    action()
    page.wait_for_function(RUN_OVER_JS, arg=before, timeout=timeout_ms)
    if plots:
        page.wait_for_function(FIGURES_JS, arg=plots, timeout=timeout_ms)
    painted_ms, input_ms = page.evaluate(PAINTED_JS)
    if input_ms is None:
        return time.perf_counter() - started
    return (painted_ms - input_ms) / 1000.0


def wait_for_plots(page, plots: int, timeout_ms: float = 60_000) -> None:
    """Wait until ``plots`` plotly charts are drawn and the script run has finished, without extra settling
    time (for timings; ``wait_until_idle`` is the more patient one)."""
    page.wait_for_function(FIGURES_JS, arg=plots, timeout=timeout_ms)
    page.wait_for_function("selector => document.querySelector(selector) === null", arg=RUNNING,
                           timeout=timeout_ms)


def wait_for_change(page, selector: str, before: str, timeout_ms: float = 60_000) -> None:
    """Wait until the first element matching ``selector`` no longer reads ``before`` and the run has finished."""
    page.wait_for_function("([selector, before]) => { const e = document.querySelector(selector);"
                           " return e !== null && e.innerText !== before; }", arg=[selector, before],
                           timeout=timeout_ms)
    page.wait_for_function("selector => document.querySelector(selector) === null", arg=RUNNING,
                           timeout=timeout_ms)


def choose(page, label: str, option_text: str, index: int = 0) -> None:
    """Pick an option of the ``index``-th selectbox labelled ``label`` by typing it and pressing Enter."""
    box = page.locator('[data-testid="stSelectbox"]').filter(has_text=label).nth(index)
    box.click()
    page.keyboard.type(option_text)
    page.keyboard.press("Enter")


def go_to(page, title: str) -> None:
    """Move to another page the way a user does: its link in the navigation bar (or in its "more" menu), then
    wait for the page's script to finish."""
    link = page.locator('[data-testid="stTopNavLink"]').filter(has_text=title)
    if link.count() and link.first.is_visible():
        rerun(page, link.first.click)
    else:
        page.locator('[data-testid="stTopNavSection"]').last.click()
        rerun(page, page.get_by_text(title, exact=True).last.click)
    page.wait_for_function("title => document.title.startsWith(title)", arg=title)
    wait_until_idle(page)


def full_height_screenshot(page, path: Path) -> Path:
    """A screenshot of the whole page: the viewport grown to the height of the page's scrolling content."""
    height = page.evaluate("() => document.querySelector('[data-testid=\"stMain\"]').scrollHeight")
    size = page.viewport_size
    page.set_viewport_size({"width": size["width"], "height": min(int(height) + 40, 12_000)})
    page.wait_for_timeout(800)  # plots re-lay themselves out to the new size
    path.parent.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(path))
    page.set_viewport_size(size)
    return path


def plot_layouts(page) -> list[dict]:
    """The drawn figures' layouts as plotly.js computed them (axis ranges, heights), for checks on what is seen."""
    return page.evaluate("""() => Array.from(document.querySelectorAll('.js-plotly-plot'))
        .filter(e => e._fullLayout && (e.data || []).length)
        .map(e => { const l = e._fullLayout; const axes = {};
            Object.keys(l).filter(k => /^[xy]axis\\d*$/.test(k)).forEach(k => axes[k] = {range: l[k].range,
                title: (l[k].title || {}).text || '', ticks: (l[k]._vals || []).map(v => v.text)});
            return {height: l.height, axes: axes, names: e.data.map(t => t.name || '')}; })""")


def figure_count(page) -> int:
    """Figures drawn on the page (plotly plots with data)."""
    for n in range(20, -1, -1):
        if page.evaluate(FIGURES_JS, n):
            return n
    return 0


def problems(page) -> list[str]:
    """Error elements, tracebacks and Streamlit's 'page not found' on the page, as text."""
    found = [f"error element: {text}" for text in page.locator(ERRORS).all_inner_texts()]
    body = page.inner_text("body")
    for marker in ("Traceback (most recent call last)", "Page not found"):
        if marker in body:
            found.append(f"text on the page: {marker}")
    return found


def upload(page, path: Path) -> None:
    """Put a file into the page's (first) file uploader."""
    page.locator('[data-testid="stFileUploader"] input[type="file"]').set_input_files(str(path))


def replace_upload(page, path: Path, plots: int = 0) -> None:
    """Put a file into an uploader that already holds one and wait for every run that causes: Streamlit runs the
    page once with the old file removed and again with the new one, and the first of those runs may end before
    the page shows the new file's results."""
    rerun(page, lambda: upload(page, path), plots=plots)
    wait_until_idle(page, plots=plots)
