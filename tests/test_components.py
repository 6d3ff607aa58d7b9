"""Component models: maps reproduce their tables, efficiencies stay physical, bad files give clear errors."""

from __future__ import annotations

import numpy as np
import pytest

from hevcore.components import (RPM, ParameterFile, default_machines, load_battery, load_engine, load_gearbox,
                                load_torque_converter, load_vehicle)
from hevcore.components.parameter_file import DATA_DIR
from hevcore.errors import ComponentError


@pytest.fixture(scope="module")
def engine():
    return load_engine()


def test_every_shipped_parameter_names_its_source():
    for path in DATA_DIR.glob("*.toml"):
        for name, parameter in ParameterFile(path).sources().items():
            assert parameter.source.strip(), f"{path.name}: {name}"


def test_fuel_map_returns_the_published_bsfc_at_grid_points(engine):
    speed, torque = np.meshgrid(engine.bsfc_speed_radps, engine.bsfc_torque_nm, indexing="ij")
    measured = ~np.isnan(engine.bsfc_g_per_kwh)
    bsfc = engine.bsfc_g_per_kwh_at(speed[measured], torque[measured])
    np.testing.assert_allclose(bsfc, engine.bsfc_g_per_kwh[measured], rtol=1e-12)


def test_fuel_rate_is_floored_while_running(engine):
    idle = engine.idle_speed_radps
    assert engine.fuel_rate_gps(idle, 0.0) == pytest.approx(1.0 / 3.6)
    assert np.all(engine.fuel_rate_gps(np.full(50, 3000 * RPM), np.linspace(-25, 243, 50)) >= 1.0 / 3.6)


def test_willans_extension_matches_the_near_no_load_point(engine):
    # EPA measured 0.145 g/s at 1001 rpm and 3.8 N m, below the lowest grid torque of 20 N m.
    assert engine.map_fuel_rate_gps(1001 * RPM, 3.8) == pytest.approx(0.145, rel=0.10)


def test_fuel_rate_rises_with_torque_and_speed(engine):
    torque = np.linspace(-20, 240, 200)
    for rpm in (800, 1500, 2500, 4000, 5500):
        rate = engine.map_fuel_rate_gps(rpm * RPM, torque)
        assert np.all(np.diff(rate) >= -1e-12), rpm
    speeds = np.linspace(700, 6000, 100) * RPM
    assert np.all(np.diff(engine.map_fuel_rate_gps(speeds, 100.0)) > 0)


def test_engine_limits(engine):
    assert engine.max_torque_nm(2500 * RPM) == pytest.approx(243.0)
    assert engine.max_torque_nm(1001 * RPM) == pytest.approx(129.0)
    assert np.all(engine.min_torque_nm(np.linspace(700, 6000, 30) * RPM) < 0)


@pytest.mark.parametrize("kw", [5, 8, 12, 20, 30, 40])
def test_motor_efficiency_is_physical_and_peaks_at_the_published_value(kw):
    motor = default_machines().machine(kw)
    speed = np.linspace(1.0, motor.max_speed_radps, 300)
    torque = np.linspace(-1.0, 1.0, 301) * motor.peak_torque_nm
    w, t = np.meshgrid(speed, torque, indexing="ij")
    inside = np.abs(t) <= motor.max_torque_nm(w)
    eta = motor.efficiency(w, t)
    assert np.nanmax(eta) <= 1.0 and np.nanmin(eta) >= 0.0
    target = 0.82 if kw in (5, 8) else 0.92
    assert np.nanmax(np.where(inside & (t > 0), eta, np.nan)) == pytest.approx(target, abs=2e-3)


def test_motor_torque_curve_and_power():
    motor = default_machines().machine(12)
    assert motor.max_torque_nm(500 * RPM) == pytest.approx(136.0)
    assert motor.max_torque_nm(3000 * RPM) == pytest.approx(12000 / (3000 * RPM))
    assert motor.max_torque_nm(motor.max_speed_radps * 1.01) == 0.0
    assert motor.electric_power_w(300.0, 0.0) == 0.0
    # Motoring draws more than the shaft delivers; generating returns less than the shaft takes.
    assert motor.electric_power_w(300.0, 50.0) > 300.0 * 50.0
    assert -300.0 * 50.0 < motor.electric_power_w(300.0, -50.0) < 0.0


def test_scaled_motors_follow_the_study_rule():
    machines = default_machines()
    small, base = machines.machine(5), machines.machine(8)
    assert small.reference_kw == 8 and machines.machine(20).reference_kw == 12
    assert machines.machine(25).reference_kw == 12 and machines.machine(50).reference_kw == 40
    assert small.peak_torque_nm == pytest.approx(base.peak_torque_nm * 5 / 8)
    assert small.max_speed_radps == base.max_speed_radps
    w, fraction = 400.0, 0.4
    assert small.efficiency(w, fraction * small.peak_torque_nm) == pytest.approx(
        base.efficiency(w, fraction * base.peak_torque_nm))
    with pytest.raises(ComponentError, match="positive"):
        machines.machine(-3)


def test_battery_model_balances_energy():
    battery = load_battery()
    assert battery.energy_kwh == pytest.approx(1.2)
    soc = np.linspace(0.3, 0.9, 7)
    for power in (-20e3, -1e3, 500.0, 15e3):
        current = battery.current_a(power, soc)
        r = battery.resistance_ohm(soc, power < 0)
        terminal = battery.open_circuit_voltage_v(soc) - current * r
        np.testing.assert_allclose(terminal * current, power, rtol=1e-10)
    assert battery.current_a(0.0, 0.5) == 0.0
    assert np.isnan(battery.current_a(1e6, 0.5))
    np.testing.assert_allclose(battery.open_circuit_voltage_v(battery.soc), battery.ocv_v)


def test_battery_scales_with_capacity():
    battery = load_battery()
    double = battery.scaled(2.4)
    assert double.capacity_ah == pytest.approx(2 * battery.capacity_ah)
    np.testing.assert_allclose(double.discharge_resistance_ohm, battery.discharge_resistance_ohm / 2)
    assert double.max_discharge_a == pytest.approx(2 * battery.max_discharge_a)
    with pytest.raises(ComponentError):
        battery.scaled(0.0)


def test_torque_converter_tables_and_stall_torque():
    tc = load_torque_converter()
    np.testing.assert_allclose(tc.turbine_torque_nm(1.0, tc.speed_ratio) / tc.pump_torque_nm(1.0, tc.speed_ratio),
                               tc.torque_ratio)
    # At stall (turbine held) a pump at 700 rpm absorbs (700 / 144.4)^2 N m.
    assert tc.pump_torque_nm(700 * RPM, 0.0) == pytest.approx((700 / 144.4) ** 2)


def test_gearbox_losses_have_the_right_sign():
    box = load_gearbox()
    eta = box.efficiency[2]
    gamma = box.total_ratios[2]
    assert box.input_torque_nm(100.0, 2) == pytest.approx(100.0 / gamma / eta)
    assert box.input_torque_nm(-100.0, 2) == pytest.approx(-100.0 / gamma * eta)


def test_vehicle_road_load():
    car = load_vehicle()
    assert car.road_load_n(0.0) == 0.0
    assert car.road_load_n(20.0) == pytest.approx(97.33 + 4.035 * 20 + 0.4970 * 400)


@pytest.mark.parametrize("text, message", [
    ("mass_kg = 1700", "must be a table with a 'value'"),
    ("mass_kg = { value = 1700 }", "exactly one of 'source' or 'estimate'"),
    ("mass_kg = { value = 'heavy', source = 'x' }", "must be a finite number"),
    ("mass_kg = { value = -5.0, source = 'x' }", "outside"),
    ("mass_kg = { value = 1700", "not valid TOML"),
])
def test_bad_component_files_give_clear_errors(tmp_path, text, message):
    shipped = (DATA_DIR / "vehicle.toml").read_text()
    lines = [line for line in shipped.splitlines() if not line.startswith("mass_kg")]
    path = tmp_path / "vehicle.toml"
    path.write_text(text + "\n" + "\n".join(lines) + "\n")
    with pytest.raises(ComponentError, match=message) as info:
        load_vehicle(path)
    assert "vehicle.toml" in str(info.value)


def test_missing_component_file(tmp_path):
    with pytest.raises(ComponentError, match="not found"):
        load_engine(tmp_path / "engine.toml")


def test_inconsistent_engine_grid(tmp_path):
    text = (DATA_DIR / "engine.toml").read_text().replace("[407, 304, 263, 250, 254, nan, nan, nan],",
                                                          "[407, 304, 263],")
    path = tmp_path / "engine.toml"
    path.write_text(text)
    with pytest.raises(ComponentError, match="rectangular|must be"):
        load_engine(path)


def test_motor_sizes_are_read_without_the_machines_models_and_agree_with_them():
    import subprocess
    import sys

    from hevcore.components.motor_sizes import default_motor_sizes
    sizes = default_motor_sizes()
    machines = default_machines()
    assert sizes.study_kw == machines.study_sizes_kw == (5.0, 8.0, 12.0, 20.0, 30.0, 40.0)
    assert sizes.default_kw == machines.default_kw == 12.0
    # What lists motor sizes, such as a results page, must not pay for loading Numba and SciPy.
    loaded = subprocess.run([sys.executable, "-c", "import sys; from hevcore.components import default_motor_sizes; "
                             "default_motor_sizes(); print('numba' in sys.modules, 'scipy' in sys.modules)"],
                            capture_output=True, text=True, check=True).stdout.split()
    assert loaded == ["False", "False"]


def test_array_lookups_are_the_compiled_lookups_bit_for_bit():
    """The NumPy lookups against the compiled ones, called from compiled code as the kernels call them (Numba's
    inlined functions are not meant to be called from Python)."""
    from numba import njit

    from hevcore.components.array_lookup import curve, surface
    from hevcore.components.grid_lookup import interp1, interp2

    @njit
    def compiled_curve(axis, values, x):
        out = np.empty(x.size)
        for n in range(x.size):
            out[n] = interp1(axis, values, x[n])
        return out

    @njit
    def compiled_surface(x_axis, y_axis, table, x, y):
        out = np.empty(x.size)
        for n in range(x.size):
            out[n] = interp2(x_axis, y_axis, table, x[n], y[n])
        return out

    rng = np.random.default_rng(4)
    axis, other = np.sort(rng.uniform(0.0, 10.0, 12)), np.sort(rng.uniform(-5.0, 5.0, 9))
    values, table = rng.normal(size=12), rng.normal(size=(12, 9))
    x = np.concatenate([rng.uniform(-2.0, 12.0, 200), axis])  # outside the table, inside and on breakpoints
    y = np.concatenate([rng.uniform(-7.0, 7.0, 200), other, other[:3]])
    assert curve(axis, values, x).tolist() == compiled_curve(axis, values, x).tolist()
    # One x at a time takes the scalar path; nan gives nan either way.
    assert [float(curve(axis, values, v)) for v in x] == compiled_curve(axis, values, x).tolist()
    assert np.isnan(curve(axis, values, np.nan)) and np.isnan(curve(axis, values, np.array([np.nan]))[0])
    assert surface(axis, other, table, x, y).tolist() == compiled_surface(axis, other, table, x, y).tolist()
