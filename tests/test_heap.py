"""The server's long-lived heap: no automatic collection while it is built, frozen afterwards, however many threads
build it at once."""

from __future__ import annotations

import gc
import threading

import pytest

from dashboard import heap


@pytest.fixture(autouse=True)
def _collector_as_found(monkeypatch):
    monkeypatch.setattr(heap, "_first_run", [])
    monkeypatch.setattr(heap, "_inside", [0])
    gc.unfreeze()
    yield
    gc.enable()
    gc.unfreeze()


def test_long_lived_pauses_collection_then_freezes_what_it_made():
    assert gc.isenabled()
    with heap.long_lived():
        assert not gc.isenabled()
        made = [{"n": [i]} for i in range(20_000)]  # 40,000 tracked containers
    assert gc.isenabled()
    assert gc.get_freeze_count() >= 2 * len(made)
    later = [{"n": [i]} for i in range(1_000)]
    frozen = gc.get_freeze_count()
    gc.collect(2)
    assert gc.get_freeze_count() == frozen  # what came after stays collectable
    assert later[0]["n"] == [0]


def test_an_error_inside_still_resumes_collection():
    with pytest.raises(ValueError), heap.long_lived():
        raise ValueError("a page failed")
    assert gc.isenabled() and heap._inside == [0]


def test_threads_share_one_pause_which_ends_with_the_last():
    inside, leave = threading.Event(), threading.Event()

    def other() -> None:
        with heap.long_lived():
            inside.set()
            leave.wait(10)

    thread = threading.Thread(target=other)
    thread.start()
    assert inside.wait(10)
    with heap.long_lived():
        assert not gc.isenabled()
    assert not gc.isenabled() and gc.get_freeze_count() == 0  # the other thread is still building
    leave.set()
    thread.join(10)
    assert gc.isenabled() and gc.get_freeze_count() > 0


def test_only_the_processs_first_run_is_long_lived():
    with heap.first_run():
        assert not gc.isenabled()
    for _ in range(2):
        with heap.first_run():
            assert gc.isenabled()
