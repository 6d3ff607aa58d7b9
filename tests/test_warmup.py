"""The dashboard's background warm-up of the optimiser: started once, says what it does, ends ready."""

from __future__ import annotations

import subprocess
import sys
import threading
from pathlib import Path

from dashboard import warmup

ROOT = Path(__file__).resolve().parents[1]


def test_warm_up_runs_once_and_ends_ready():
    warmup.start()
    first = warmup.status()
    warmup.start()  # a second call starts nothing new
    assert first.usual_s in (warmup.COMPILE_S, warmup.LOAD_S)
    if not first.ready:
        assert "usually about" in first.message and ("Compiling" in first.message or "Loading" in first.message)
    done = warmup.wait(timeout_s=300)
    assert done.ready and done.error is None, done.message
    assert done.elapsed_s >= 0 and done.message == "The optimiser is ready."
    assert warmup.status().elapsed_s == done.elapsed_s  # finished: the time stays put


def test_the_launcher_starts_the_warm_up_the_app_sees():
    """``python -m dashboard.warmup run app.py`` runs this file as ``__main__``; the app imports
    ``dashboard.warmup``. Both must share one warm-up, or a fresh install compiles twice at once."""
    code = ("import runpy, sys\n"
            "import streamlit.web.cli as cli\n"
            "cli.main = lambda: 0\n"
            "sys.argv = ['warmup', 'run', 'app.py']\n"
            "try:\n"
            "    runpy.run_module('dashboard.warmup', run_name='__main__')\n"
            "except SystemExit:\n"
            "    pass\n"
            "import dashboard.warmup as app_side\n"
            "print(len(app_side._started_at))\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, check=True)
    assert done.stdout.strip() == "1", done.stdout + done.stderr


def test_preload_imports_every_module_of_the_dashboard_and_the_analysis_and_freezes_them():
    code = ("import gc, pkgutil, sys\n"
            "from dashboard import warmup\n"
            "warmup.PRELOAD_WAIT_S = 0.0\n"
            "warmup._preload()\n"
            "import dashboard, hevcore.analysis\n"
            "names = [m.name for p in (dashboard, hevcore.analysis)\n"
            "         for m in pkgutil.walk_packages(p.__path__, p.__name__ + '.')]\n"
            "print(len(names), sum(n not in sys.modules for n in names), 'pandas' in sys.modules,\n"
            "      gc.isenabled(), gc.get_freeze_count())\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, check=True)
    found, missing, pandas, collecting, frozen = done.stdout.split()
    assert int(found) > 30 and missing == "0" and pandas == "True"
    # The modules and the results it read are out of later collections (dashboard.heap), which run again.
    assert collecting == "True" and int(frozen) > 100_000


def test_the_warm_up_solves_and_draws_the_trip_explorers_first_view(monkeypatch):
    from tests.test_app_pages import assert_clean, open_page

    import dashboard.controller_views
    import hevcore.control

    warmup._solve_default_view()

    def again(*args, **kwargs):
        raise AssertionError("the Trip explorer's first view was solved or drawn again")

    monkeypatch.setattr(hevcore.control, "solve", again)
    monkeypatch.setattr(dashboard.controller_views, "trace_figure", again)
    at = open_page("Trip_explorer")
    assert_clean(at)
    assert len(at.get("plotly_chart")) == 1
    assert at.metric[0].label == "Fuel consumption" and at.metric[0].value.endswith("L/100 km")
    # The warm-up's own preload (started by the first wait) may still be reading and drawing: a daemon thread left
    # in a library's native code when the interpreter exits can abort or hang it.
    for thread in threading.enumerate():
        if thread.name == "hevcore-preload":
            thread.join(120)
