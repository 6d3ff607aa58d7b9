"""Vehicle and powertrain components: plain parameters loaded from data/components, and pure functions on them."""

from hevcore.components.accessories import Accessories, load_accessories
from hevcore.components.battery import Battery, load_battery
from hevcore.components.engine import Engine, load_engine
from hevcore.components.fuel import Gasoline, gasoline, load_gasoline, mpg_from_l_per_100km
from hevcore.components.gearbox import Gearbox, load_gearbox
from hevcore.components.motor import ElectricMachine, MachineLibrary, default_machines, load_machines
from hevcore.components.parameter_file import DATA_DIR, ParameterFile
from hevcore.components.torque_converter import RPM, TorqueConverter, load_torque_converter
from hevcore.components.vehicle import Vehicle, load_vehicle

__all__ = [
    "Accessories", "Battery", "DATA_DIR", "ElectricMachine", "Engine", "Gasoline", "Gearbox", "MachineLibrary",
    "ParameterFile", "RPM", "TorqueConverter", "Vehicle", "default_machines", "gasoline", "load_accessories",
    "load_battery", "load_engine", "load_gasoline", "load_gearbox", "load_machines", "load_torque_converter",
    "load_vehicle", "mpg_from_l_per_100km",
]
