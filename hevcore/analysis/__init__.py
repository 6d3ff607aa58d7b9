"""The study (Sec. VI): fuel saving by source, the motor-size sweep of a trip and of the library, summaries, and
the recommendation: decision rules, its bootstrap, economics and robustness to the model's estimates.

Names are imported on first use, so that reading and summarising the shipped results does not load the optimiser
(and Numba) until a solve is needed.
"""

from hevcore.lazy_names import lazy_names

_HOMES = {
    "EnergyFlows": "energy_flows",
    "MechanismSplit": "mechanisms", "mechanism_split": "mechanisms",
    "FuelBreakdown": "saving_by_source", "fuel_by_source": "saving_by_source",
    "RESULTS_PATH": "results", "load_results": "results", "results_stamp": "results", "run_study": "study",
    "study_scenario": "study",
    "average_bsfc": "summaries", "regen_vs_deceleration": "summaries",
    "saving_by_driver": "summaries", "saving_by_motor": "summaries", "smoothing_saving_by_driver": "summaries",
    "source_split": "summaries", "combined_saving": "summaries", "driver_marks": "summaries",
    "relative_saving_pct": "summaries", "recommend_for_trip": "summaries", "TripRecommendation": "summaries",
    "MIN_TRIPS_PER_DRIVER": "summaries", "trip_accelerations": "acceleration",
    "controller_gap": "summaries", "corrected_savings": "summaries",
    "AbsoluteMargin": "decision_rules", "DEFAULT_RULE": "decision_rules", "NetPresentValue": "decision_rules",
    "RelativeShare": "decision_rules", "parse_rule": "decision_rules",
    "resample_counts": "bootstrap", "Economics": "economics", "load_economics": "economics",
    "decision_curve": "recommendation", "recommend": "recommendation", "recommended_motor": "recommendation",
    "recommended_by_controller": "recommendation",
    "recommendations_by_driver": "recommendation",
    "load_sensitivity": "model_robustness", "load_variants": "model_robustness", "source_changes": "model_robustness",
    "recommendation_changes": "model_robustness", "tornado": "model_robustness",
    "variant_pairs": "model_robustness", "PAIR_COLUMNS": "model_robustness",
    "COLUMNS": "trip_sweep", "CONTROLLER_COLUMNS": "trip_sweep", "DRIVINGS": "trip_sweep",
    "STUDY_MOTORS_KW": "trip_sweep", "controller_rows": "trip_sweep", "sweep_trip": "trip_sweep",
}

__all__ = sorted(_HOMES)


__getattr__ = lazy_names(__name__, _HOMES, globals())
