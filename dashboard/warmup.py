"""Load or compile the optimiser's kernels in the background as soon as the server starts.

``start()`` returns at once; a daemon thread then solves a one-minute problem for each kind of car, which loads the
Numba kernels from their on-disk cache (about 2 s). On a fresh install the cache is filled first by two separate
processes, one per half of the compiled code (``hevcore.dp.prepare``), which compile side by side on two cores in
about half the time of one and leave the server free to answer meanwhile (a compile in the server's own process
would hold its interpreter). ``app.py`` calls ``start()`` on every run (only the first does anything), and
``python -m dashboard.warmup run app.py [streamlit options]`` serves the app as ``streamlit run`` does with the
warm-up started with the server itself, so that not even the first visitor waits for it to begin. A page that
needs the optimiser asks ``status()`` for what to tell the visitor and ``wait()`` for it to finish. A second thread
imports the dashboard's modules, reads the shipped results and, once the kernels are ready, solves the trip pages'
first view into their caches. Everything here is idempotent and safe from several sessions.
"""

from __future__ import annotations

import importlib
import os
import pkgutil
import subprocess
import sys
import threading
import time
from dataclasses import dataclass
from pathlib import Path

from dashboard import heap
from hevcore.cycles import get_cycle
from hevcore.dp import solve
from hevcore.dp.prepare import PARTS, prepare
from hevcore.errors import HevcoreError
from hevcore.powertrain import configure

COMPILE_S = 8.0
"""Usual first start with an empty Numba cache (compiling in two processes, then loading), s, on the two-core
machine of benchmarks/."""
LOAD_S = 2.0
"""Usual start with the kernels in the cache (loading), s."""
WARM_UP_MOTORS_KW = (None, 12.0)
"""The cars whose solve prepares the kernels: the baseline car and a hybrid (every kernel a solve runs)."""
WARM_UP_SECONDS = 60
"""Length of the warm-up trip (the start of UDDS), s."""
ROOT = Path(__file__).resolve().parents[1]
PRELOAD_WAIT_S = 30.0
"""How long the dashboard's modules wait for the server's runtime before importing anyway, s."""

_lock = threading.Lock()
_done = threading.Event()
_started_at: list[float] = []
_outcome: dict[str, object] = {}


@dataclass(frozen=True)
class Status:
    """Where the warm-up stands: ready or not, how long it has run and usually takes, s, and what to say."""

    ready: bool
    elapsed_s: float
    usual_s: float
    compiling: bool
    error: str | None

    @property
    def message(self) -> str:
        """One sentence for the visitor while the optimiser is not ready."""
        if self.error:
            return f"The optimiser could not be prepared: {self.error}"
        if self.ready:
            return "The optimiser is ready."
        what = ("Compiling the optimiser's kernels, once per installation" if self.compiling
                else "Loading the optimiser's compiled kernels, once per server start")
        return f"{what}: usually about {self.usual_s:.0f} s ({self.elapsed_s:.0f} s so far)."


def _cache_is_warm() -> bool:
    """Whether Numba's on-disk cache (wherever ``NUMBA_CACHE_DIR`` puts it) holds the two passes of a solve, one
    from each part of the compile."""
    from hevcore.dp.kernels import backward_pass, forward_pass

    try:
        return all(Path(kernel._cache._cache_file._index_path).exists() for kernel in (backward_pass, forward_pass))
    except AttributeError:  # another Numba's internals: assume a compile, which the message then overstates
        return False


def _trip():
    return get_cycle("udds").speed_mps[:WARM_UP_SECONDS]


def _compile_in_parts() -> None:
    """Fill the on-disk cache with one process per part (``hevcore.dp.prepare``), side by side."""
    processes = [subprocess.Popen([sys.executable, "-m", "dashboard.warmup", "compile", part], cwd=ROOT,
                                  stdout=subprocess.DEVNULL, stderr=subprocess.PIPE) for part in PARTS]
    failed = [p.stderr.read().decode(errors="replace").strip().splitlines()[-1:] for p in processes
              if p.wait() != 0]
    if failed:
        # The solve below then compiles what is missing in this process: slower, but the pages still work.
        _outcome["compile_failure"] = "; ".join(line for lines in failed for line in lines)


def _warm() -> None:
    try:
        if _outcome["compiling"]:
            _compile_in_parts()
        speed = _trip()
        with heap.long_lived():  # the loaded kernels last as long as the server
            for motor_kw in WARM_UP_MOTORS_KW:
                solve(speed, configure(motor_kw))
    except Exception as exc:  # noqa: BLE001 - reported to the visitor by status(), never raised in a page
        _outcome["error"] = f"{type(exc).__name__}: {exc}"
    finally:
        _outcome["seconds"] = time.perf_counter() - _started_at[0]
        _done.set()


def _preload() -> None:
    """``_preload_heap``, the long-lived heap it builds then frozen (``dashboard.heap``), and ``_solve_default_view``
    (outside the freeze: it waits for the kernels, seconds of other sessions' runs whose garbage would stay)."""
    with heap.long_lived():
        _preload_heap()
    _solve_default_view()


def _preload_heap() -> None:
    """Import every module of the dashboard and of the study's analysis, and with them what the pages use (pandas,
    plotly, the results' readers), look for the image exporter's browser and read the shipped results (the study
    table, the sensitivity sweep paired with its base) into the pages' caches, once the server's runtime exists
    (Streamlit's caches then find it): a visitor's first page run then finds all of it done instead of doing it
    itself, two seconds or more on the machine of benchmarks/."""
    import dashboard
    import hevcore.analysis
    from streamlit import runtime

    deadline = time.monotonic() + PRELOAD_WAIT_S
    while not runtime.exists() and time.monotonic() < deadline:
        time.sleep(0.02)
    for package in (dashboard, hevcore.analysis):
        for module in pkgutil.walk_packages(package.__path__, f"{package.__name__}."):
            importlib.import_module(module.name)
    from dashboard import recommendation, study_results
    from dashboard.export import images_available

    images_available()
    try:  # the shipped results, read into the caches the pages read them from
        study_results.result_drivers()
        study_results.results(every_controller=True)
        recommendation.savings()
        if recommendation.sensitivity_stamp() is not None:
            recommendation.tornado()
    except HevcoreError:
        pass  # the page that needs them says what is missing


def _solve_default_view() -> None:
    """Once the kernels are ready, solve what the trip pages show before anything is chosen (the Trip explorer's
    trip, motor and drivings, the shipped settings) and build its trace figure, into the pages' caches: the first
    visitor's trace is then drawn without a solve, and without the figure's build, which took half of that page's
    first run on the machine of benchmarks/. Being full-length, the solves also touch the working memory of a solve
    first, which a virtual machine may be slow to hand over the first time (there, the first full UDDS solve of a
    process took 0.37 s, the next 0.07 s)."""
    from dashboard import selectors, solves
    from dashboard.controller_views import trace_chart
    from dashboard.whatif import default_whatif

    if not wait().ready:
        return  # the pages report why
    trip, motor_kw, drivings = selectors.default_trip_view()
    settings = default_whatif()
    try:
        view = solves.trip_view(trip, motor_kw, drivings, settings)
    except HevcoreError:
        return  # the page then solves, and says what failed
    trace_chart(trip.digest, settings, motor_kw, tuple(drivings), selectors.OPTIMUM_ONLY, view.solutions, {})


def start() -> None:
    """Start the warm-up threads, once per server process; later calls do nothing."""
    with _lock:
        if _started_at:
            return
        _outcome["compiling"] = not _cache_is_warm()
        _started_at.append(time.perf_counter())
        threading.Thread(target=_warm, name="hevcore-warmup", daemon=True).start()
        threading.Thread(target=_preload, name="hevcore-preload", daemon=True).start()


def status() -> Status:
    """The warm-up's state (starting it if nobody has)."""
    start()
    compiling = bool(_outcome.get("compiling"))
    elapsed = float(_outcome["seconds"]) if _done.is_set() else time.perf_counter() - _started_at[0]
    return Status(ready=_done.is_set() and "error" not in _outcome, elapsed_s=elapsed,
                  usual_s=COMPILE_S if compiling else LOAD_S, compiling=compiling,
                  error=_outcome.get("error"))  # type: ignore[arg-type]


def wait(timeout_s: float | None = None) -> Status:
    """Block until the warm-up has finished (or ``timeout_s`` passed); returns its status."""
    start()
    _done.wait(timeout_s)
    return status()


def _exit_with_parent() -> None:
    """End this compiling process if the server that started it has gone (a stopped server leaves no compiler
    running)."""
    parent = os.getppid()
    while os.getppid() == parent:
        time.sleep(0.5)
    os._exit(1)


def compile_part(part: str) -> int:
    """``python -m dashboard.warmup compile PART``: load or compile one part (``hevcore.dp.prepare.PARTS``) of the
    kernels into the on-disk cache; exit status 2 with a one-line message for an unknown part."""
    threading.Thread(target=_exit_with_parent, name="hevcore-warmup-parent", daemon=True).start()
    try:
        prepare(part, _trip(), [configure(motor_kw) for motor_kw in WARM_UP_MOTORS_KW])
    except HevcoreError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0


def main(argv: list[str] | None = None) -> int:
    """``streamlit <argv>`` in this process, the warm-up started first (see the module's docstring); or, with
    ``compile PART``, one part of the warm-up's compile."""
    args = sys.argv[1:] if argv is None else argv
    if args[:1] == ["compile"] and len(args) == 2:
        return compile_part(args[1])
    from streamlit.web import cli

    start()
    sys.argv = ["streamlit", *args]
    return cli.main()


if __name__ == "__main__":
    # Run as ``python -m``, this file is the module ``__main__``; the app imports ``dashboard.warmup``, a second copy
    # with a state of its own. Start the warm-up from that one, so that the server has one.
    from dashboard.warmup import main as canonical_main

    sys.exit(canonical_main())
