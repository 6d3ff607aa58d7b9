"""The study (Sec. VI): fuel saving by source, the motor-size sweep of a trip and of the library, and summaries."""

from hevcore.analysis.fuel_by_source import FuelBreakdown, fuel_by_source
from hevcore.analysis.study import RESULTS_PATH, load_results, run_study, select_cycles, write_results
from hevcore.analysis.summaries import (average_bsfc, recommended_motor, regen_vs_deceleration, saving_by_driver,
                                        saving_by_motor, smoothing_by_driver, source_split)
from hevcore.analysis.trip_sweep import COLUMNS, DRIVINGS, STUDY_MOTORS_KW, sweep_trip

__all__ = [
    "COLUMNS", "DRIVINGS", "FuelBreakdown", "RESULTS_PATH", "STUDY_MOTORS_KW", "average_bsfc", "fuel_by_source",
    "load_results", "recommended_motor", "regen_vs_deceleration", "run_study", "saving_by_driver", "saving_by_motor",
    "select_cycles", "smoothing_by_driver", "source_split", "sweep_trip", "write_results",
]
