"""Shared fixtures: the built-in cycles and the shipped powertrains, loaded once per test session."""

from __future__ import annotations

import pytest

from hevcore.cycles import get_cycle
from hevcore.dp import default_settings, solve
from hevcore.powertrain import baseline_car, hybrid


@pytest.fixture(scope="session")
def udds():
    return get_cycle("udds")


@pytest.fixture(scope="session")
def hwfet():
    return get_cycle("hwfet")


@pytest.fixture(scope="session")
def icev():
    return baseline_car()


@pytest.fixture(scope="session")
def settings():
    return default_settings()


@pytest.fixture(scope="session")
def icev_udds(udds, icev):
    return solve(udds.speed_mps, icev)


@pytest.fixture(scope="session")
def hev12_udds(udds):
    return solve(udds.speed_mps, hybrid(12))
