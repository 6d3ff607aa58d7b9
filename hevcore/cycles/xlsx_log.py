"""Reading a user's Excel workbook (.xlsx) as a table: the first sheet with a header naming a time column, its
cells as text (numbers as written, dates and times in ISO 8601); ``log_table`` decides what the columns hold.

Row numbers are the sheet's, which messages call lines as for CSV files (the header is usually line 1).
"""

from __future__ import annotations

import datetime
import io

import numpy as np

from hevcore.cycles.log_table import LogTable, find_header, unique_columns
from hevcore.errors import CycleError

HEADER_SEARCH_ROWS = 100
"""The header is looked for among this many first rows with content."""

XLSX_MAGIC = b"PK\x03\x04"
"""The first bytes of a zip archive, which an .xlsx workbook is."""


def cell_text(value: object) -> str:
    """A cell's value as the text a CSV export would hold: ``""`` for empty, ISO 8601 for dates and times."""
    if value is None:
        return ""
    if isinstance(value, datetime.datetime):
        return value.isoformat(sep=" ")
    if isinstance(value, (datetime.date, datetime.time)):
        return value.isoformat()
    if isinstance(value, datetime.timedelta):
        return repr(value.total_seconds())
    return repr(value) if isinstance(value, float) else str(value)


def _rows(sheet) -> list[tuple[int, list[str]]]:
    return [(number, [cell_text(v) for v in row]) for number, row in enumerate(sheet.iter_rows(values_only=True), 1)
            if any(v is not None and str(v).strip() for v in row)]


def xlsx_table(data: bytes) -> LogTable:
    """The table of a workbook's first sheet that has a header naming a time column (else of its first sheet).

    Parameters
    ----------
    data : bytes
        The .xlsx file.

    Returns
    -------
    LogTable

    Raises
    ------
    CycleError
        When the file is not a readable workbook or its sheet has no data rows.
    """
    import openpyxl  # here, not at the top: it takes a few tenths of a second to import, and only Excel logs need it

    try:
        workbook = openpyxl.load_workbook(io.BytesIO(data), read_only=True, data_only=True)
        try:
            sheets = [(sheet.title, _rows(sheet)) for sheet in workbook.worksheets]
        finally:
            workbook.close()
    except Exception as exc:  # noqa: BLE001 - a damaged workbook can make openpyxl or zipfile raise almost anything
        raise CycleError("not a readable Excel workbook (.xlsx); open it in a spreadsheet program and save it "
                         "again, or save the sheet as CSV") from exc
    found = []
    for title, rows in sheets:
        head = rows[:HEADER_SEARCH_ROWS + 1]
        pairs = [(cells, head[k + 1][1] if k + 1 < len(head) else None) for k, (_, cells) in enumerate(head)]
        if rows:
            found.append((title, rows, *find_header(pairs[:HEADER_SEARCH_ROWS])))
    if not found:
        raise CycleError("the workbook's sheets are empty")
    title, rows, header, _ = next((sheet for sheet in found if sheet[3]), found[0])
    header_number, header_cells = rows[header]
    data_rows = rows[header + 1:]
    if not data_rows:
        raise CycleError(f"sheet {title!r}: no data rows below the header (row {header_number})")
    notes = [f"read sheet {title!r}" + (f" of {len(sheets)}" if len(sheets) > 1 else "")]
    if header:
        notes.append(f"{header} row{'s' if header > 1 else ''} above the header (row {header_number}) skipped")
    numbers = np.array([number for number, _ in data_rows])

    def read(indices: list[int]) -> tuple[list[list[str]], np.ndarray]:
        return [[cells[i] if i < len(cells) else "" for _, cells in data_rows] for i in indices], numbers

    return LogTable(columns=unique_columns(header_cells), read=read, decimal_comma=False, notes=tuple(notes))

