"""The torque converter: K-factor and torque ratio over speed ratio (study appendix, eq. 6-7)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hevcore.components.grid_lookup import curve
from hevcore.components.parameter_file import ParameterFile
from hevcore.errors import ComponentError

RPM = np.pi / 30.0
"""One rpm in rad/s."""


@dataclass(frozen=True, eq=False)
class TorqueConverter:
    """Converter characteristics.

    Attributes
    ----------
    speed_ratio : ndarray
        Turbine over pump speed, SR, increasing from 0 to 1.
    torque_ratio : ndarray
        Turbine over pump torque, TR, at each SR.
    k_factor : ndarray
        Capacity factor K = omega_pump / sqrt(tau_pump) at each SR, (rad/s) / sqrt(N m).
    impeller_inertia_kgm2 : float
        Pump (impeller) inertia, kg m^2.
    """

    speed_ratio: np.ndarray
    torque_ratio: np.ndarray
    k_factor: np.ndarray
    impeller_inertia_kgm2: float

    def pump_torque_nm(self, pump_speed_radps, speed_ratio):
        """Torque the pump absorbs, tau_tcp = (omega_pump / K(SR))^2 (eq. 6b), N m."""
        k = curve(self.speed_ratio, self.k_factor, speed_ratio)
        return (np.asarray(pump_speed_radps, dtype=float) / k) ** 2

    def turbine_torque_nm(self, pump_speed_radps, speed_ratio):
        """Torque the turbine delivers, tau_tct = tau_tcp TR(SR) (eq. 6c), N m."""
        return self.pump_torque_nm(pump_speed_radps, speed_ratio) * curve(self.speed_ratio, self.torque_ratio,
                                                                         speed_ratio)


def load_torque_converter(path: str | Path = "torque_converter") -> TorqueConverter:
    """Read a ``TorqueConverter`` (default ``data/components/torque_converter.toml``); K is stored in rpm/sqrt(N m)."""
    f = ParameterFile(path)
    sr = f.increasing("speed_ratio")
    tr = f.array("torque_ratio")
    k_rpm = f.array("k_factor_rpm_per_sqrt_nm")
    if sr[0] != 0.0 or sr[-1] != 1.0:
        raise ComponentError(f"{f.path}: 'speed_ratio' must run from 0 to 1")
    if tr.shape != sr.shape or k_rpm.shape != sr.shape:
        raise ComponentError(f"{f.path}: 'torque_ratio' and 'k_factor_rpm_per_sqrt_nm' need one value per speed ratio")
    if np.any(tr <= 0) or np.any(k_rpm <= 0):
        raise ComponentError(f"{f.path}: torque ratios and K-factors must be positive")
    if np.any(tr * sr > 1.0 + 1e-12):
        raise ComponentError(f"{f.path}: torque ratio x speed ratio exceeds 1: the converter would create energy")
    return TorqueConverter(sr, tr, k_rpm * RPM, f.number("impeller_inertia_kgm2", low=0.0))
