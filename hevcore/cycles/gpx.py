"""Reading a GPX track (what phone loggers export): timed positions to speeds.

Speeds come from the great-circle distance between consecutive track points over their time difference and
stand at the middle of each interval; elevation and any logger-computed speed are ignored.
"""

from __future__ import annotations

from dataclasses import dataclass
from xml.parsers import expat

import numpy as np
import pandas as pd

from hevcore.cycles.raw_log import RawLog, require_increasing
from hevcore.cycles.timestamps import timestamp_seconds
from hevcore.errors import CycleError

EARTH_RADIUS_M = 6_371_008.8
"""Mean Earth radius (IUGG), m."""


@dataclass(frozen=True)
class TrackPoint:
    """One ``<trkpt>`` as written: latitude and longitude text, time text (empty when absent), file line."""

    lat: str
    lon: str
    time: str
    line: int


def track_points(data: bytes) -> list[TrackPoint]:
    """Every ``<trkpt>`` of every track and segment, in file order.

    Parameters
    ----------
    data : bytes
        The GPX file.

    Returns
    -------
    list of TrackPoint

    Raises
    ------
    CycleError
        When the file is not well-formed XML.
    """
    points: list[TrackPoint] = []
    current: dict[str, object] = {}
    in_time = False
    parser = expat.ParserCreate()

    def local(name: str) -> str:
        return name.rsplit(":", 1)[-1]

    def start(name: str, attrs: dict[str, str]) -> None:
        nonlocal in_time
        if local(name) == "trkpt":
            current.clear()
            current.update(lat=attrs.get("lat", ""), lon=attrs.get("lon", ""), time="",
                           line=parser.CurrentLineNumber)
        in_time = bool(current) and local(name) == "time"

    def end(name: str) -> None:
        nonlocal in_time
        in_time = False
        if local(name) == "trkpt" and current:
            points.append(TrackPoint(**current))
            current.clear()

    def text(chunk: str) -> None:
        if in_time:
            current["time"] = str(current["time"]) + chunk

    parser.StartElementHandler, parser.EndElementHandler, parser.CharacterDataHandler = start, end, text
    try:
        parser.Parse(data, True)
    except expat.ExpatError as exc:
        raise CycleError(f"not a readable GPX file: line {exc.lineno}: {expat.ErrorString(exc.code)}") from exc
    return points


def _coordinate(points: list[TrackPoint], field: str, limit: float) -> np.ndarray:
    values = pd.to_numeric(pd.Series([getattr(p, field) for p in points], dtype=str), errors="coerce").to_numpy()
    bad = ~(np.abs(values) <= limit)
    if bad.any():
        point = points[int(np.argmax(bad))]
        raise CycleError(f"line {point.line}: track point {field}={getattr(point, field)!r} is not a number "
                         f"within +-{limit:.0f} degrees")
    return values


def great_circle_m(lat_deg: np.ndarray, lon_deg: np.ndarray) -> np.ndarray:
    """Distance between consecutive positions on a spherical Earth (haversine), m.

    Parameters
    ----------
    lat_deg, lon_deg : ndarray
        Latitudes and longitudes, degrees.

    Returns
    -------
    ndarray
        One distance fewer than positions.
    """
    lat, lon = np.radians(lat_deg), np.radians(lon_deg)
    half = np.sin(np.diff(lat) / 2) ** 2 + np.cos(lat[:-1]) * np.cos(lat[1:]) * np.sin(np.diff(lon) / 2) ** 2
    return 2 * EARTH_RADIUS_M * np.arcsin(np.sqrt(np.clip(half, 0.0, 1.0)))


def read_gpx(data: bytes) -> RawLog:
    """Read a GPX track into speeds.

    Parameters
    ----------
    data : bytes
        The GPX file.

    Returns
    -------
    RawLog
        One sample per interval between track points, at its middle, labelled with the later point's line.

    Raises
    ------
    CycleError
        Naming the line: not XML, no track points, a point without a valid time or position, times out of
        order or repeated.
    """
    points = track_points(data)
    if len(points) < 3:
        raise CycleError(f"the GPX file has {len(points)} track points (<trkpt>); at least 3 are needed")
    lat = _coordinate(points, "lat", 90.0)
    lon = _coordinate(points, "lon", 180.0)
    time_s = timestamp_seconds(pd.Series([p.time.strip() for p in points], dtype=str))
    if np.isnan(time_s).any():
        point = points[int(np.argmax(np.isnan(time_s)))]
        raise CycleError(f"line {point.line}: track point has no ISO 8601 <time> ({point.time.strip()!r}); "
                         "every point needs one")
    lines = np.array([p.line for p in points])
    require_increasing(time_s, lines)
    return RawLog(time_s=0.5 * (time_s[1:] + time_s[:-1]), speed_mps=great_circle_m(lat, lon) / np.diff(time_s),
                  lines=lines[1:], unit="positions", timestamps=True, warnings=())
