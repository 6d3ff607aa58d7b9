"""Drive cycles: the ``DriveCycle`` type, its statistics, the built-in library and the import of users' logs."""

from hevcore.cycles.cycle_csv import export_csv
from hevcore.cycles.drive_cycle import STEP_S, DriveCycle
from hevcore.cycles.library import driver_records, drivers, get_cycle, list_cycles
from hevcore.cycles.log_import import ImportResult, import_log
from hevcore.cycles.statistics import CycleStatistics, cycle_statistics, pooled_statistics
from hevcore.cycles.urban import is_urban

__all__ = ["STEP_S", "DriveCycle", "CycleStatistics", "cycle_statistics", "pooled_statistics", "is_urban",
           "get_cycle", "list_cycles", "drivers", "driver_records", "export_csv", "import_log", "ImportResult"]
