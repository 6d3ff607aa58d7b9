"""A sweep's results folder: finished tasks kept as they arrive, and the dataset assembled from them.

Layout of ``DIR``::

    DIR/<variant>.parquet   the rows of one variant (together a Parquet dataset: pandas.read_parquet(DIR))
    DIR/_variants.csv       variant, parameter, level, value, why, overrides (JSON)
    DIR/_summary.csv        mean saving per variant, driving, battery and motor, and its split by source
    DIR/_scenario.toml      the scenario file the folder was made from
    DIR/.tasks/<key>.parquet  one finished task each, written atomically; a rerun reuses them

Every file is written to a temporary name and renamed, so an interrupted sweep never leaves half a file; pyarrow
skips names starting with ``_`` or ``.`` when it reads the dataset.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import pandas as pd

from hevcore.atomic_write import replacing, write_atomic
from hevcore.errors import ScenarioError
from hevcore.sweep.scenario import Scenario
from hevcore.sweep.task import Task

SORT = ["cycle", "driving", "motor_kw", "battery_kwh", "controller"]
"""Row order within a variant's file."""


class ResultStore:
    """The results folder ``out`` of a sweep (created if missing).

    Raises
    ------
    ScenarioError
        If ``out`` exists, is not empty and is not a sweep's results folder, or cannot be made or written to
        (nothing is then written).
    """

    def __init__(self, out: str | Path) -> None:
        self.out = Path(out)
        if self.out.exists() and not self.out.is_dir():
            raise ScenarioError(f"--out {self.out} is a file, not a folder")
        if self.out.is_dir() and any(self.out.iterdir()) and not (
                (self.out / "_scenario.toml").exists() or (self.out / ".tasks").is_dir()):
            raise ScenarioError(f"--out {self.out} holds other files; give an empty or new folder, or a sweep's "
                                "results folder")
        self.tasks = self.out / ".tasks"
        # Made now, so that a folder that cannot be written is said before the first task is solved.
        try:
            self.tasks.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise ScenarioError(f"--out {self.out}: cannot make the results folder ({exc.strerror})") from None
        if not os.access(self.tasks, os.W_OK):
            raise ScenarioError(f"--out {self.out}: the results folder is not writable")

    def _path(self, key: str) -> Path:
        return self.tasks / f"{key}.parquet"

    def finished(self, key: str) -> bool:
        """Whether the task with this key has its rows stored."""
        return self._path(key).exists()

    def read(self, key: str) -> pd.DataFrame:
        return pd.read_parquet(self._path(key))

    def write(self, key: str, rows: pd.DataFrame) -> None:
        """Keep one finished task's rows (atomically; writing the same key twice leaves one copy)."""
        with replacing(self._path(key)) as temporary:
            rows.to_parquet(temporary, index=False)

    def assemble(self, scenario: Scenario, tasks: list[Task]) -> pd.DataFrame:
        """Gather every task's rows into one file per variant, with the variants table, a summary and the
        scenario beside them; return all rows, variants in name order as ``pandas.read_parquet(out)`` reads them.
        Files of variants no longer in the scenario are removed."""
        from hevcore.analysis.summaries import saving_by_motor, source_split

        order = {cycle_id: i for i, cycle_id in enumerate(scenario.cycle_ids)}
        frames = []
        for variant in sorted(scenario.variants, key=lambda v: v.name):
            mine = sorted((t for t in tasks if t.variant == variant.name), key=lambda t: order[t.cycle_id])
            rows = pd.concat([self.read(t.key) for t in mine], ignore_index=True)
            rows = rows.sort_values(SORT, kind="stable").reset_index(drop=True)
            with replacing(self.out / f"{variant.name}.parquet") as temporary:
                rows.to_parquet(temporary, index=False)
            frames.append(rows)
        names = {v.name for v in scenario.variants}
        for stale in self.out.glob("*.parquet"):
            if stale.stem not in names:
                stale.unlink()
        table = pd.DataFrame([{
            "variant": v.name, "parameter": v.parameter, "level": v.level,
            "value": json.dumps(v.overrides[v.parameter]) if v.parameter in v.overrides else "", "why": v.why,
            "overrides": json.dumps(v.overrides.as_dict(), sort_keys=True)} for v in scenario.variants])
        write_atomic(self.out / "_variants.csv", table.to_csv(index=False))
        rows = pd.concat(frames, ignore_index=True)
        summaries = []
        for (variant, battery), group in rows[rows["powertrain"] == "hev"].groupby(["variant", "battery_kwh"],
                                                                                   sort=False):
            pair = saving_by_motor(group).merge(source_split(group), on=["driving", "motor_kw"])
            summaries.append(pair.assign(variant=variant, battery_kwh=battery))
        if summaries:
            summary = pd.concat(summaries, ignore_index=True)
            columns = ["variant", "battery_kwh"] + [c for c in summary.columns if c not in ("variant", "battery_kwh")]
            write_atomic(self.out / "_summary.csv", summary[columns].to_csv(index=False, float_format="%.4f"))
        write_atomic(self.out / "_scenario.toml", scenario.source)
        return rows
