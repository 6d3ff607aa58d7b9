"""Regenerate the figures in README.md from the project's own computations.

Each figure block sits between ``<!-- BEGIN name -->`` and ``<!-- END name -->``; this script rewrites the blocks
in place and ``tests/test_readme.py`` fails when a block no longer matches what the code computes.

    python scripts/update_readme.py
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from hevcore.atomic_write import write_atomic  # noqa: E402
from hevcore.components import mpg_from_l_per_100km  # noqa: E402
from hevcore.cycles import get_cycle  # noqa: E402
from hevcore.dp import solve  # noqa: E402
from hevcore.powertrain import baseline_car  # noqa: E402

README = ROOT / "README.md"

# EPA Test Car List MY2015, Escape FWD 1.6L (test group DFMXT01.62E9), unadjusted results.
EPA_TESTS = (
    ("udds", "hot UDDS (FTP bags 2 + 3)", 29.6),
    ("hwfet", "HWFET", 44.7),
)


def validation_block() -> str:
    """The baseline car on EPA's cycles beside EPA's own tests of the car."""
    rows = ["| cycle | model L/100 km | EPA L/100 km | model mpg | EPA mpg | difference |", "|---|---|---|---|---|---|"]
    for cycle_id, label, epa_mpg in EPA_TESTS:
        model = solve(get_cycle(cycle_id).speed_mps, baseline_car()).totals.fc_l_per_100km
        epa = mpg_from_l_per_100km(epa_mpg)
        rows.append(f"| {label} | {model:.2f} | {epa:.2f} | {mpg_from_l_per_100km(model):.1f} | {epa_mpg:.1f} | "
                    f"{100 * (model - epa) / epa:+.1f} % |")
    return "\n".join(rows)


BLOCKS = {"validation": validation_block}


def render(text: str) -> str:
    """README text with every block regenerated."""
    for name, build in BLOCKS.items():
        pattern = re.compile(rf"(<!-- BEGIN {name} -->\n).*?(<!-- END {name} -->)", re.S)
        if not pattern.search(text):
            raise SystemExit(f"README.md has no block '{name}'")
        text = pattern.sub(lambda m: m.group(1) + build() + "\n" + m.group(2), text)
    return text


if __name__ == "__main__":
    write_atomic(README, render(README.read_text(encoding="utf-8")))
