"""The study runner: every selected trip through ``sweep_trip`` in a process pool, resumable, written atomically.

Each trip is one job. A finished job's rows are kept in a cache file named by a hash of everything that shapes
them (model version, component files, the trip's trace, the automated-vehicle settings, motors and problem
settings), so an interrupted or repeated study only solves what changed.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Sequence

import pandas as pd

from hevcore import MODEL_VERSION
from hevcore.analysis.results import CACHE_DIR, RESULTS_PATH
from hevcore.analysis.trip_sweep import COLUMNS, STUDY_MOTORS_KW, sweep_trip
from hevcore.atomic_write import replacing, write_atomic
from hevcore.components.parameter_file import DATA_DIR
from hevcore.cycles import get_cycle, list_cycles
from hevcore.dp.settings import ControlSettings, default_settings
from hevcore.errors import HevcoreError



def select_cycles(spec: str = "urban") -> list[str]:
    """Trip ids for a selection: ``urban`` (the real-world urban trips, the study's set), ``all`` (every built-in
    cycle) or a comma-separated list of ids."""
    if spec == "urban":
        return [c.id for c in list_cycles(source="cmap2007", urban=True)]
    if spec == "all":
        return [c.id for c in list_cycles()]
    ids = [part.strip() for part in spec.split(",") if part.strip()]
    if not ids:
        raise HevcoreError("--cycles needs 'urban', 'all' or a comma-separated list of cycle ids")
    for cycle_id in ids:
        get_cycle(cycle_id)
    return ids


def _components_digest() -> str:
    digest = hashlib.sha256()
    for path in sorted(DATA_DIR.glob("*.toml")):
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


def job_key(cycle_id: str, motors: Sequence[float], settings: ControlSettings, components: str | None = None) -> str:
    """Hash of everything a trip's rows depend on; ``components`` is ``_components_digest()`` if already known."""
    from hevcore.av import AVSettings

    payload = {
        "model": MODEL_VERSION, "components": components or _components_digest(), "trace": get_cycle(cycle_id).digest,
        "cycle": cycle_id, "av": AVSettings().as_dict(), "motors": [float(m) for m in motors],
        "settings": dataclasses.asdict(settings),
    }
    return hashlib.sha256(json.dumps(payload, sort_keys=True, default=str).encode()).hexdigest()[:24]


def _solve_job(cycle_id: str, motors: tuple[float, ...], settings: ControlSettings) -> list[dict]:
    return sweep_trip(get_cycle(cycle_id), motors, settings).to_dict("records")


def run_study(cycle_ids: Sequence[str], motors: Sequence[float] = STUDY_MOTORS_KW,
              settings: ControlSettings | None = None, workers: int | None = None,
              cache_dir: Path = CACHE_DIR, progress: bool = True) -> pd.DataFrame:
    """Sweep every trip (human and AV, baseline car and each motor), reusing cached jobs; returns the table.

    Parameters
    ----------
    cycle_ids : sequence of str
    motors : sequence of float
        Motor sizes, kW.
    settings : ControlSettings, optional
    workers : int, optional
        Processes (default: the number of cores).
    cache_dir : Path
        Where finished jobs are kept.
    progress : bool
        Show a progress bar on stderr.
    """
    from tqdm import tqdm

    settings = settings or default_settings()
    motors = tuple(float(m) for m in motors)
    cache_dir.mkdir(parents=True, exist_ok=True)
    components = _components_digest()
    keys = {cycle_id: job_key(cycle_id, motors, settings, components) for cycle_id in cycle_ids}
    rows: dict[str, list[dict]] = {}
    for cycle_id, key in keys.items():
        cached = cache_dir / f"{key}.json"
        if cached.exists():
            rows[cycle_id] = json.loads(cached.read_text())
    pending = [c for c in cycle_ids if c not in rows]
    bar = tqdm(total=len(cycle_ids), initial=len(rows), unit="trip", desc="study", disable=not progress)
    with ProcessPoolExecutor(max_workers=workers or os.cpu_count() or 1) as pool:
        futures = {pool.submit(_solve_job, cycle_id, motors, settings): cycle_id for cycle_id in pending}
        for future in as_completed(futures):
            cycle_id = futures[future]
            rows[cycle_id] = future.result()
            write_atomic(cache_dir / f"{keys[cycle_id]}.json", json.dumps(rows[cycle_id]))
            bar.update(1)
    bar.close()
    table = pd.DataFrame([row for cycle_id in cycle_ids for row in rows[cycle_id]], columns=list(COLUMNS))
    return table.sort_values(["cycle", "driving", "motor_kw"], kind="stable").reset_index(drop=True)


def write_results(table: pd.DataFrame, path: Path = RESULTS_PATH) -> Path:
    """Write the study table as Parquet and its summary as CSV beside it, both atomically; returns the CSV path."""
    from hevcore.analysis.summaries import saving_by_motor, source_split

    path = Path(path)
    if not path.parent.is_dir():
        raise HevcoreError(f"cannot write the results: directory {path.parent} does not exist")
    with replacing(path) as temporary:
        table.to_parquet(temporary, index=False)
    summary = saving_by_motor(table).merge(source_split(table), on=["driving", "motor_kw"])
    summary_path = path.with_name(path.stem + "_summary.csv")
    write_atomic(summary_path, summary.to_csv(index=False, float_format="%.4f"))
    return summary_path
