"""Where the study table lives, and reading it (without loading the optimiser)."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from hevcore.errors import ResultsError
from hevcore.paths import RESULTS_DIR

RESULTS_PATH = RESULTS_DIR / "study"
"""The study's results folder (a Parquet dataset; see hevcore.sweep.store)."""


def load_results(path: Path = RESULTS_PATH, controller: str | None = "dp") -> pd.DataFrame:
    """The study table: the rows of a results folder (shipped in data/results/study, written by ``python -m hevcore
    study`` or ``sweep``) or of one Parquet file.

    Parameters
    ----------
    path : Path
    controller : str or None
        Keep the hybrids driven by this controller (``hevcore.control.CONTROLLERS``), with the baseline car's rows,
        so that every trip, driving and motor has one row (default: the optimum, ``"dp"``); None keeps all rows.
    """
    path = Path(path)
    if not path.exists():
        raise ResultsError(f"no study results at {path}: run python -m hevcore study")
    rows = pd.read_parquet(path)
    if controller is None or "controller" not in rows:
        return rows
    if controller not in set(rows["controller"].unique()):
        raise ResultsError(f"the results at {path} have no rows driven by {controller!r}")
    keep = (rows["controller"] == controller) | (rows["powertrain"] == "icev")
    return rows[keep].reset_index(drop=True)


def results_stamp(path: Path = RESULTS_PATH) -> float:
    """When the results were last written (the newest Parquet file's modification time), so that caches of them
    can refresh when a study or sweep is re-run."""
    path = Path(path)
    files = sorted(path.glob("*.parquet")) if path.is_dir() else [path] if path.is_file() else []
    if not files:
        raise ResultsError(f"no study results at {path}: run python -m hevcore study")
    return max(f.stat().st_mtime for f in files)
