"""Powertrain configurations and the backward simulation that turns a speed trace into shaft demands."""

from hevcore.powertrain.backward import DrivelineDemand, backward_simulate
from hevcore.powertrain.configuration import Powertrain, baseline_car, configure, hybrid

__all__ = ["DrivelineDemand", "Powertrain", "backward_simulate", "baseline_car", "configure", "hybrid"]
