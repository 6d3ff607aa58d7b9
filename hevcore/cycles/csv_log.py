"""Reading a user's CSV log: find the time and speed columns, read numbers or timestamps, say where they fail.

Line numbers in messages are those of the file (the header is line 1), which is also the row a spreadsheet
shows.
"""

from __future__ import annotations

import io
import re

import numpy as np
import pandas as pd

from hevcore.cycles.raw_log import RawLog
from hevcore.cycles.speed_units import canonical_unit, to_mps, unit_from_name
from hevcore.cycles.timestamps import timestamp_seconds
from hevcore.errors import CycleError

_FIRST_DATA_LINE = 2
_MISSING = {"", "nan", "na", "n/a", "null", "none"}
_TIME_WORDS = ({"time", "timestamp", "datetime"}, {"t", "s", "sec", "secs", "seconds", "elapsed", "cycsecs"})
_SPEED_WORDS = {"speed", "velocity", "spd", "vel", "v"}
_NOT_SPEED_WORDS = {"accel", "acceleration", "acc", "time", "timestamp"}
"""Columns named with these words are never the speed, whatever unit their name suggests."""


def _words(column: str) -> set[str]:
    """The lower-case words of a column name: ``cycMps`` -> {cyc, mps}, ``Speed (km/h)`` -> {speed, km, h}."""
    return set(re.findall(r"[a-z]+", re.sub(r"([a-z])([A-Z])", r"\1 \2", column).lower()))


def _delimiter(header: str) -> str:
    """The delimiter the header line uses most among comma, semicolon and tab."""
    return max((",", ";", "\t"), key=header.count)


def speed_column(columns: list[str]) -> tuple[str, list[str]]:
    """The column holding the speed: one named speed or velocity, else one whose name carries a speed unit.

    Parameters
    ----------
    columns : list of str

    Returns
    -------
    str
        The chosen column.
    list of str
        Warnings (when several columns qualify).

    Raises
    ------
    CycleError
        When none does.
    """
    usable = [c for c in columns if not _words(c) & _NOT_SPEED_WORDS]
    named = [c for c in usable if _words(c) & _SPEED_WORDS]
    candidates = named or [c for c in usable if unit_from_name(c)]
    if not candidates:
        raise CycleError(f"no speed column among {_listing(columns)}; name one 'speed' "
                         "(with its unit, e.g. speed_kmh)")
    warnings = [f"several speed columns ({_listing(candidates)}); using {candidates[0]!r}"] if candidates[1:] else []
    return candidates[0], warnings


def time_column(columns: list[str]) -> str:
    """The column holding the time: one named time, timestamp or datetime, else one named for seconds.

    Parameters
    ----------
    columns : list of str
        Columns other than the speed's.

    Returns
    -------
    str

    Raises
    ------
    CycleError
        When none qualifies.
    """
    for words in _TIME_WORDS:
        for column in columns:
            if _words(column) & words:
                return column
    raise CycleError(f"no time column among {_listing(columns)}; name one 'time' (seconds or timestamps)")


def _listing(columns: list[str]) -> str:
    return ", ".join(repr(c) for c in columns) if columns else "no columns"


def speed_unit(column: str, unit: str | None) -> tuple[str, list[str]]:
    """The unit of the speed column: as given, else as its name suggests (with a warning).

    Parameters
    ----------
    column : str
        The speed column's name.
    unit : str or None
        The unit the user gave.

    Returns
    -------
    str
        Canonical unit.
    list of str
        Warnings.

    Raises
    ------
    CycleError
        When no unit is given and the name suggests none.
    """
    hinted = unit_from_name(column)
    if unit is None:
        if hinted is None:
            raise CycleError(f"column {column!r}: its unit is unknown; give it (--unit kmh, mph or mps)")
        return hinted, [f"speed unit not given; column name {column!r} suggests {hinted}, which is used"]
    given = canonical_unit(unit)
    if hinted not in (None, given):
        return given, [f"column name {column!r} suggests {hinted}, but the unit given is {given}, which is used"]
    return given, []


def _numbers(values: pd.Series, column: str, decimal_comma: bool) -> np.ndarray:
    """Finite numbers of a text column, NaN where missing; a CycleError names the first other value."""
    text = values.str.strip()
    if decimal_comma:
        text = text.str.replace(",", ".", regex=False)
    numbers = pd.to_numeric(text, errors="coerce").to_numpy(dtype=float)
    bad = ~np.isfinite(numbers) & ~_missing(values)
    if bad.any():
        row = int(np.argmax(bad))
        raise CycleError(f"line {row + _FIRST_DATA_LINE}, column {column!r}: {values.iloc[row]!r} is not a number")
    return numbers


def _missing(values: pd.Series) -> np.ndarray:
    return values.str.strip().str.lower().isin(_MISSING).to_numpy()


def _times(values: pd.Series, column: str, decimal_comma: bool) -> tuple[np.ndarray, bool]:
    """Seconds of the time column, and whether it holds timestamps rather than seconds.

    Whether it holds seconds is decided by its first non-missing value."""
    present = values[~_missing(values)]
    if present.empty or not np.isnan(pd.to_numeric(present.iloc[:1], errors="coerce").iloc[0]):
        return _numbers(values, column, decimal_comma), False
    seconds = timestamp_seconds(values)
    bad = np.isnan(seconds) & ~_missing(values)
    if bad.any():
        row = int(np.argmax(bad))
        raise CycleError(f"line {row + _FIRST_DATA_LINE}, column {column!r}: {values.iloc[row]!r} is neither "
                         "seconds nor an ISO 8601 timestamp (YYYY-MM-DD hh:mm:ss)")
    return seconds, True


def _drop_missing(time_s: np.ndarray, speed: np.ndarray, max_missing_s: float) -> tuple[np.ndarray, list[str]]:
    """Rows to keep once rows without a time or a speed are dropped, and warnings; a CycleError names a run of
    them inside the log that leaves more than ``max_missing_s`` uncovered."""
    missing = np.isnan(time_s) | np.isnan(speed)
    if missing.all():
        raise CycleError("no line has both a time and a speed")
    present = np.flatnonzero(~missing)
    for before, after in zip(present[:-1], present[1:]):
        if after - before > 1 and time_s[after] - time_s[before] > max_missing_s:
            raise CycleError(f"lines {before + 1 + _FIRST_DATA_LINE}-{after - 1 + _FIRST_DATA_LINE}: no time or "
                             f"speed for {time_s[after] - time_s[before]:.0f} s, more than the "
                             f"{max_missing_s:.0f} s that can be interpolated; fill them in or delete them")
    count = int(np.count_nonzero(missing))
    warnings = [f"{count} lines without a time or a speed were skipped (gaps are interpolated)"] if count else []
    return present, warnings


def read_csv_log(text: str, unit: str | None, max_missing_s: float) -> RawLog:
    """Read a CSV log with a header line.

    Parameters
    ----------
    text : str
        The file's text.
    unit : str or None
        Unit of the speed column (``kmh``, ``mph``, ``mps``); ``None`` to take it from the column's name.
    max_missing_s : float
        Longest time, s, that a run of lines without values may leave uncovered inside the log.

    Returns
    -------
    RawLog
        Samples in file order, not yet checked for order, range or gaps.

    Raises
    ------
    CycleError
        Naming the line or column: malformed CSV, missing time or speed column, unknown unit, values that
        are not numbers or timestamps, long runs of missing values.
    """
    text = text.lstrip("\ufeff")
    separator = _delimiter(text.split("\n", 1)[0])
    try:
        table = pd.read_csv(io.StringIO(text), sep=separator, dtype=str, keep_default_na=False,
                            skip_blank_lines=False, engine="c").fillna("")
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeError) as exc:
        raise CycleError(f"not a readable CSV file: {str(exc).strip().splitlines()[-1]}") from exc
    columns = [str(c).strip() for c in table.columns]
    table.columns = columns
    if table.empty:
        raise CycleError("no data lines below the header")
    speed_name, warnings = speed_column(columns)
    time_name = time_column([c for c in columns if c != speed_name])
    canonical, unit_warnings = speed_unit(speed_name, unit)
    decimal_comma = separator == ";"
    time_s, timestamps = _times(table[time_name], time_name, decimal_comma)
    speed = to_mps(_numbers(table[speed_name], speed_name, decimal_comma), canonical)
    keep, missing_warnings = _drop_missing(time_s, speed, max_missing_s)
    return RawLog(time_s=time_s[keep], speed_mps=speed[keep], lines=keep + _FIRST_DATA_LINE, unit=canonical,
                  timestamps=timestamps, warnings=tuple(warnings + unit_warnings + missing_warnings))
