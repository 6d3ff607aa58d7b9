"""Backward simulation of the driveline (study appendix, eq. 1-9): from a speed trace to shaft torques and speeds.

For every 1 s step and every gear it gives what the wheels need and what that asks of the shaft between the motor
and the torque converter, with the engine on (clutch closed, speed held at idle or above by a slipping converter)
and with the engine off (clutch open, converter locked). Over step k the mean speed (v[k] + v[k+1]) / 2 and the
acceleration v[k+1] - v[k] apply. Nothing here depends on the battery's state of charge, so the optimiser builds
its stage tables from this once per trip.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from hevcore.components.grid_lookup import interp1_once
from hevcore.components.torque_converter import slip_torques
from hevcore.cycles.drive_cycle import STEP_S
from hevcore.powertrain.configuration import Powertrain


@dataclass(frozen=True, eq=False)
class DrivelineDemand:
    """Per-step (axis 0, N steps) and per-gear (axis 1, G gears) demand on the powertrain, SI units.

    Attributes
    ----------
    speed_mps, accel_mps2 : ndarray (N,)
        Mean speed and acceleration over each step.
    wheel_speed_radps : ndarray (N,)
        omega_w = v / r_w (eq. 2a).
    wheel_torque_nm : ndarray (N, G)
        tau_w = F_t r_w (eq. 2b); the effective mass, and so the torque, depends on the gear (eq. 1c).
    gearbox_speed_radps, gearbox_torque_nm : ndarray (N, G)
        omega_g and tau_g at the gearbox input (eq. 3).
    engine_speed_radps : ndarray (N, G)
        omega_e = max(omega_g, omega_idle) with the engine on (eq. 4); the motor turns at this speed too (eq. 5).
    converter_locked : ndarray of bool (N, G)
        Whether the converter is locked with the engine on (omega_e <= omega_g).
    crank_torque_nm : ndarray (N, G)
        tau_cp, torque on the converter input shaft with the engine on (eq. 7).
    converter_loss_w : ndarray (N, G)
        Power dissipated in the slipping converter and its clutch with the engine on.
    converter_brake_w : ndarray (N, G)
        Turbine power beyond what the gearbox needs, which the friction brakes absorb (eq. 7, second case).
    engine_speed_ok : ndarray of bool (N, G)
        Whether the engine could run in this gear (omega_e <= omega_e^max).
    """

    speed_mps: np.ndarray
    accel_mps2: np.ndarray
    wheel_speed_radps: np.ndarray
    wheel_torque_nm: np.ndarray
    gearbox_speed_radps: np.ndarray
    gearbox_torque_nm: np.ndarray
    engine_speed_radps: np.ndarray
    converter_locked: np.ndarray
    crank_torque_nm: np.ndarray
    converter_loss_w: np.ndarray
    converter_brake_w: np.ndarray
    engine_speed_ok: np.ndarray

    @property
    def n_steps(self) -> int:
        return self.speed_mps.size

    @property
    def n_gears(self) -> int:
        return self.wheel_torque_nm.shape[1]

    @property
    def wheel_power_w(self) -> np.ndarray:
        """Power at the wheels, P_w = tau_w omega_w, W (N, G); negative when braking."""
        return self.wheel_torque_nm * self.wheel_speed_radps[:, None]

    @property
    def motor_speed_off_radps(self) -> np.ndarray:
        """Motor speed with the engine off: the gearbox input speed (eq. 5), rad/s (N, G)."""
        return self.gearbox_speed_radps

    @property
    def crank_torque_off_nm(self) -> np.ndarray:
        """tau_cp with the engine off: the converter is locked, so the gearbox input torque (eq. 7), N m (N, G)."""
        return self.gearbox_torque_nm


def backward_simulate(speed_mps: np.ndarray, powertrain: Powertrain) -> DrivelineDemand:
    """Propagate a speed trace back through wheels, gearbox and converter (study appendix, eq. 1-9).

    Parameters
    ----------
    speed_mps : ndarray
        Speeds sampled every second, m/s.
    powertrain : Powertrain

    Returns
    -------
    DrivelineDemand
    """
    v = np.asarray(speed_mps, dtype=float)
    return backward_simulate_steps(0.5 * (v[1:] + v[:-1]), np.diff(v) / STEP_S, powertrain)


def backward_simulate_steps(v_mean: np.ndarray, accel: np.ndarray, powertrain: Powertrain) -> DrivelineDemand:
    """``backward_simulate`` for steps given by their mean speed, m/s, and acceleration, m/s^2 (arrays (N,)), which
    need not join up into one trace."""
    veh, box, tc, eng = powertrain.vehicle, powertrain.gearbox, powertrain.converter, powertrain.engine
    gamma = box.total_ratios[None, :]
    force = veh.tractive_force_n(v_mean[:, None], accel[:, None], gamma, powertrain.powertrain_inertia_kgm2)
    wheel_speed = v_mean / veh.wheel_radius_m
    wheel_torque = force * veh.wheel_radius_m
    gear_index = np.arange(box.n_gears)[None, :]
    gearbox_speed = gamma * wheel_speed[:, None]
    gearbox_torque = box.input_torque_nm(wheel_torque, gear_index)

    accessory_w = 0.0 if powertrain.is_hybrid else powertrain.accessories.alternator_shaft_power_w
    engine_speed, crank, turbine = (np.empty(gearbox_speed.shape), np.empty(gearbox_speed.shape),
                                    np.zeros(gearbox_speed.shape))
    _engine_on(engine_speed, crank, turbine,
               gearbox_speed, gearbox_torque, eng.idle_speed_radps, eng.max_speed_radps, accessory_w, tc.speed_ratio,
               tc.torque_ratio, tc.k_factor, eng.full_load_speed_radps, eng.full_load_torque_nm,
               tc.lockup_from_gear - 1, max(tc.lockup_speed_radps, eng.idle_speed_radps))
    locked = engine_speed <= gearbox_speed
    delivered = np.maximum(turbine, gearbox_torque)
    converter_loss = np.where(locked, 0.0, crank * engine_speed - delivered * gearbox_speed)
    converter_brake = np.where(locked, 0.0, (delivered - gearbox_torque) * gearbox_speed)
    return DrivelineDemand(
        speed_mps=v_mean, accel_mps2=accel, wheel_speed_radps=wheel_speed, wheel_torque_nm=wheel_torque,
        gearbox_speed_radps=gearbox_speed, gearbox_torque_nm=gearbox_torque, engine_speed_radps=engine_speed,
        converter_locked=locked, crank_torque_nm=crank, converter_loss_w=converter_loss,
        converter_brake_w=converter_brake, engine_speed_ok=engine_speed <= eng.max_speed_radps,
    )


_ONCE = {"cache": True, "nogil": True, "no_cpython_wrapper": True, "no_cfunc_wrapper": True, "_nrt": False}
"""Helpers called only from compiled code: no Python entry point to compile, and no reference counting (they
allocate nothing; counting made every call from the bisections update the arrays' counts atomically)."""


@njit(cache=True, nogil=True, inline="always")
def _slipping(speed, gearbox_speed, gearbox_torque, sr_axis, tr, k):
    """Shaft and turbine torque with the converter slipping at engine speed ``speed`` (eq. 6-7), N m."""
    pump, turbine = slip_torques(sr_axis, tr, k, speed, min(gearbox_speed / speed, 1.0))
    return pump + max(0.0, gearbox_torque - turbine), turbine


@njit(**_ONCE)
def _shortfall(speed, gearbox_speed, gearbox_torque, accessory_w, sr_axis, tr, k, fl_speed, fl_torque):
    """Shaft torque the engine would need beyond its full load at ``speed`` with the converter slipping, N m."""
    crank, _ = _slipping(speed, gearbox_speed, gearbox_torque, sr_axis, tr, k)
    return crank + accessory_w / speed - interp1_once(fl_speed, fl_torque, speed)


@njit(**_ONCE)
def _balance_speed(start, top, w_g, t_g, sr_axis, tr, k, iterations):
    """Lowest engine speed in [start, top] at which the slipping converter's turbine carries ``t_g`` (bisection;
    ``top`` if none does)."""
    lo, hi = start, top
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        if slip_torques(sr_axis, tr, k, mid, min(w_g / mid, 1.0))[1] < t_g:
            lo = mid
        else:
            hi = mid
    return hi


@njit(cache=True, nogil=True, _nrt=False)
def _engine_on(speed, crank, turbine, gearbox_speed, gearbox_torque, idle, top, accessory_w, sr_axis, tr, k, fl_speed,
               fl_torque, lock_gear, lock_speed, iterations=12):
    """Engine speed, shaft torque tau_cp and turbine torque with the engine on, for every step and gear, into
    ``speed``, ``crank`` and ``turbine`` (allocated by the caller, the turbine torque zeroed).

    The engine turns at max(omega_g, idle) (eq. 4); the converter locks when omega_g reaches idle, else slips at
    idle (eq. 7). On a hard launch the engine then cannot carry the shaft torque, and the study's model has no
    solution; a real converter slips and lets the engine rev up. Up to the speed at which the turbine alone
    carries the gearbox torque, the shaft torque of eq. 7 falls as the engine speed rises, while full-load torque
    grows; so where the engine alone (with the alternator of the baseline car) cannot carry the step at the speed
    of eq. 4, its speed is raised, by bisection on that interval, to the lowest at which it can, the converter
    slipping. Beyond the interval the pump torque only grows: if even its end is short, eq. 4 stands and the
    stage tables rule the step out.

    Where the lock-up clutch stays open above idle (gears below ``lock_gear``, 0-based, or gearbox speeds below
    ``lock_speed``: a model choice, by default never), a driving step turns the engine at the speed at which the
    turbine carries the gearbox torque; coasting and braking steps run locked.
    """
    for r in range(gearbox_speed.shape[0]):
        for c in range(gearbox_speed.shape[1]):
            w_g, t_g = gearbox_speed[r, c], gearbox_torque[r, c]
            start = max(w_g, idle)
            if w_g >= idle and t_g > 0.0 and (c < lock_gear or w_g < lock_speed):
                w = max(_balance_speed(start, top, w_g, t_g, sr_axis, tr, k, iterations),
                        np.nextafter(start, np.inf))
            else:
                if w_g >= idle:
                    short = t_g + accessory_w / start - interp1_once(fl_speed, fl_torque, start)
                else:
                    short = _shortfall(start, w_g, t_g, accessory_w, sr_axis, tr, k, fl_speed, fl_torque)
                w = start
                if short > 0.0:
                    balance = _balance_speed(start, top, w_g, t_g, sr_axis, tr, k, iterations)
                    if _shortfall(balance, w_g, t_g, accessory_w, sr_axis, tr, k, fl_speed, fl_torque) <= 0.0:
                        lo, hi = start, balance
                        for _ in range(iterations):
                            mid = 0.5 * (lo + hi)
                            if _shortfall(mid, w_g, t_g, accessory_w, sr_axis, tr, k, fl_speed, fl_torque) > 0.0:
                                lo = mid
                            else:
                                hi = mid
                        w = max(hi, np.nextafter(start, np.inf))
            speed[r, c] = w
            if w <= w_g:
                crank[r, c] = t_g
            else:
                crank[r, c], turbine[r, c] = _slipping(w, w_g, t_g, sr_axis, tr, k)
