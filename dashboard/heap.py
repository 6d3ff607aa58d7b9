"""The server's long-lived objects, kept out of Python's garbage collections.

Most of a server's heap is made once and kept until it stops: the modules (pandas, plotly, Numba and the
dashboard's own), the shipped results in the pages' caches and the loaded kernels, about 125,000 objects after
a results page and 175,000 with the optimiser. A full collection walks all of them, and two happen more than once
a run: Python's own as the heap grows while a first run imports, and Streamlit's after every run
(``runner.postScriptGC``), 0.06-0.1 s each on the machine of ``benchmarks/``. ``long_lived()`` is put around the
work that builds that heap, a process's first page run (``app.py``) and the warm-up's preload
(``dashboard.warmup``): Python collects nothing automatically meanwhile, and at its end everything then tracked
moves to the permanent generation (``gc.freeze``), which later collections skip, so that each walks only what
was made since. What those runs left as cyclic garbage stays in memory: one run's temporaries, once per process.
"""

from __future__ import annotations

import gc
import threading
from collections.abc import Iterator
from contextlib import AbstractContextManager, contextmanager, nullcontext

_lock = threading.Lock()
_inside = [0]  # how many long_lived() blocks are running, in any thread
_first_run: list[bool] = []  # whether the process's first page run has begun


@contextmanager
def long_lived() -> Iterator[None]:
    """Run the block with Python's automatic collections paused, then freeze what the heap holds; blocks in several
    threads at once share one pause, which ends with the last of them."""
    with _lock:
        if _inside[0] == 0:
            gc.disable()
        _inside[0] += 1
    try:
        yield
    finally:
        with _lock:
            _inside[0] -= 1
            if _inside[0] == 0:
                gc.freeze()
                gc.enable()


def first_run() -> AbstractContextManager[None]:
    """``long_lived()`` for the process's first page run, which imports the page's modules and fills its caches;
    nothing for every later run."""
    with _lock:
        first = not _first_run
        if first:
            _first_run.append(True)
    return long_lived() if first else nullcontext()
