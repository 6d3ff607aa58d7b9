"""A complete powertrain: the baseline car (ICEV) or a P2 parallel hybrid with a given motor and battery."""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import lru_cache

from hevcore.components import (Accessories, Battery, ElectricMachine, Engine, Gearbox, TorqueConverter, Vehicle,
                                default_machines, load_accessories, load_battery, load_engine, load_gearbox,
                                load_torque_converter, load_vehicle)
from hevcore.errors import ComponentError


@dataclass(frozen=True)
class Powertrain:
    """Everything the backward simulation and the optimiser need to know about one car.

    A hybrid has a motor and a battery and feeds its accessories from the battery; the baseline car has neither
    and feeds them through the alternator. Both share chassis, engine, converter and gearbox.
    """

    vehicle: Vehicle
    gearbox: Gearbox
    converter: TorqueConverter
    engine: Engine
    accessories: Accessories
    motor: ElectricMachine | None = None
    battery: Battery | None = None

    def __post_init__(self) -> None:
        if (self.motor is None) != (self.battery is None):
            raise ValueError("a hybrid needs both a motor and a battery; the baseline car neither")

    @property
    def is_hybrid(self) -> bool:
        return self.motor is not None

    @property
    def kind(self) -> str:
        """``"hev"`` or ``"icev"``, as on the command line."""
        return "hev" if self.is_hybrid else "icev"

    @property
    def motor_kw(self) -> float:
        """Motor peak power, kW; 0 for the baseline car."""
        return self.motor.power_kw if self.motor is not None else 0.0

    @property
    def label(self) -> str:
        return f"HEV {self.motor_kw:g} kW" if self.is_hybrid else "ICEV"

    @property
    def powertrain_inertia_kgm2(self) -> float:
        """J_p of eq. 1c: everything turning at gearbox-input speed when locked (engine, motor, converter)."""
        rotor = self.motor.rotor_inertia_kgm2 if self.motor is not None else 0.0
        return (self.engine.inertia_kgm2 + self.converter.impeller_inertia_kgm2
                + self.gearbox.turbine_inertia_kgm2 + rotor)


@lru_cache(maxsize=None)
def baseline_car() -> Powertrain:
    """The 2015 Ford Escape 1.6L EcoBoost as built, from the shipped component files."""
    return Powertrain(load_vehicle(), load_gearbox(), load_torque_converter(), load_engine(), load_accessories())


@lru_cache(maxsize=None)
def _default_battery() -> Battery:
    return load_battery()


def hybrid(motor_kw: float, battery_kwh: float | None = None) -> Powertrain:
    """The baseline car retrofitted as a P2 hybrid with a ``motor_kw`` machine and the study's battery.

    ``battery_kwh`` rescales the pack (default 1.2 kWh).
    """
    base = baseline_car()
    battery = _default_battery() if battery_kwh is None else _default_battery().scaled(battery_kwh)
    return Powertrain(base.vehicle, base.gearbox, base.converter, base.engine, base.accessories,
                      motor=default_machines().machine(motor_kw), battery=battery)


def configure(motor_kw: float | None = None, *, battery_kwh: float | None = None,
              accessory_w: float | None = None) -> Powertrain:
    """The baseline car (``motor_kw`` None or 0) or a hybrid, with optional what-if changes.

    Parameters
    ----------
    motor_kw : float, optional
        Motor peak power, kW; none or zero gives the baseline car.
    battery_kwh : float, optional
        Battery energy of a hybrid, kWh (default 1.2).
    accessory_w : float, optional
        Electrical accessory load, W (default 300).
    """
    car = hybrid(motor_kw, battery_kwh) if motor_kw else baseline_car()
    if accessory_w is not None:
        if not accessory_w >= 0:
            raise ComponentError(f"accessory power must be zero or more watts, got {accessory_w!r}")
        car = replace(car, accessories=replace(car.accessories, power_w=float(accessory_w)))
    return car
