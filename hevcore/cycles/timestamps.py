"""Timestamps in users' logs: ISO 8601 text to seconds."""

from __future__ import annotations

import numpy as np
import pandas as pd

_EPOCH = pd.Timestamp(0, tz="UTC")


def timestamp_seconds(values: pd.Series) -> np.ndarray:
    """Seconds since 1970-01-01 UTC of ISO 8601 timestamps (``2007-05-21 06:35:46``, ``...T10:00:00.5Z``,
    ``...+02:00``); those without a zone are taken as UTC.

    Parameters
    ----------
    values : pandas.Series of str

    Returns
    -------
    ndarray
        Seconds, NaN where a value is not such a timestamp.
    """
    parsed = pd.to_datetime(values, format="ISO8601", utc=True, errors="coerce")
    return (parsed - _EPOCH).dt.total_seconds().to_numpy(dtype=float)


def iso_text(seconds: float) -> str:
    """The ISO 8601 text (UTC) of seconds since 1970-01-01 UTC."""
    return pd.Timestamp(seconds, unit="s", tz="UTC").isoformat()
