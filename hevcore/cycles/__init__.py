"""Drive cycles: the ``DriveCycle`` type, its statistics, the built-in library and the import of users' logs."""

from hevcore.cycles.drive_cycle import STEP_S, DriveCycle
from hevcore.cycles.statistics import CycleStatistics, cycle_statistics

__all__ = ["STEP_S", "DriveCycle", "CycleStatistics", "cycle_statistics"]
