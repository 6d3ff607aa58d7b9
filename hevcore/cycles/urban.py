"""The study's definition of an urban trip."""

from __future__ import annotations

from hevcore.cycles.drive_cycle import DriveCycle

URBAN_MAX_MEAN_SPEED_KMH = 50.0
"""Urban trips average less than this, stops included, km/h."""

URBAN_MIN_DURATION_S = 3 * 60.0
URBAN_MAX_DURATION_S = 40 * 60.0
"""Urban trips last from 3 to 40 min, both included, s."""


def is_urban(cycle: DriveCycle) -> bool:
    """Whether a cycle is an urban trip: mean speed below 50 km/h and 3 to 40 min long.

    The test looks only at the trace, so reference cycles qualify too (UDDS, FTP-75 and WLTC 3b do).

    Parameters
    ----------
    cycle : DriveCycle

    Returns
    -------
    bool
    """
    stats = cycle.stats
    return (stats.mean_speed_kmh < URBAN_MAX_MEAN_SPEED_KMH
            and URBAN_MIN_DURATION_S <= stats.duration_s <= URBAN_MAX_DURATION_S)
