# SPDX-License-Identifier: MIT
"""Plant: Table 1 masses, equation 5 hover, rotor slew limit, torque signs, RK4, slosh."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from octofuzz.flight.plant import ROTOR_NAMES, G, Plant, PlantParams, rpm_to_rad_s, slosh_pendulum


def test_mass_is_table1_itemised_plus_10_litres():
    # Table 1 by hand: 116 + 8*1038 + 4200 + 2200 + 263 + 2*688 + 8*100 + 180 = 17439 g
    p = PlantParams()
    assert p.dry_kg == pytest.approx(17.439, abs=1e-9)
    assert p.mass_kg == pytest.approx(27.439, abs=1e-9)


def test_hover_thrust_balances_weight_and_state_is_an_equilibrium():
    p = PlantParams()
    plant = Plant(p)
    # equation 5 with k from 21.6 kgf at 100 Kv * 44.4 V = 4440 rpm
    k = 21.6 * G / (4440 * 2 * math.pi / 60) ** 2
    assert plant.k == pytest.approx(k, rel=1e-12)
    assert 8 * k * plant.w_hover**2 == pytest.approx(27.439 * G, rel=1e-12)
    x = plant.initial_state((1,))
    dx = plant.derivative(x, np.full((1, 8), plant.w_hover), np.zeros((1, 2)))
    assert np.max(np.abs(dx)) < 1e-12  # torques of the 8 rotors cancel (rounding only)


def test_rotor_slews_at_12_rad_s2():
    p = PlantParams()
    plant = Plant(p)
    x = plant.initial_state((1,))
    cmd = np.full((1, 8), plant.w_hover)
    cmd[0, 1] += 50.0  # rotor 1L: far beyond what 1 s of slewing reaches
    for i in range(1000):
        x = plant.step(x, cmd, lambda t: np.zeros(2), i * p.dt_s)
    assert x[0, 8 + 1] - plant.w_hover == pytest.approx(12.0, abs=1e-9)
    assert np.all(x[0, [8, 10, 11, 12, 13, 14, 15]] == plant.w_hover)


def test_change_limit_is_1050_rpm():
    plant = Plant(PlantParams())
    cmd = plant.command_from_delta_rpm(np.array([[2000, -2000, 0, 0, 0, 0, 0, 0]]))
    assert cmd[0, 0] - plant.w_hover == pytest.approx(float(rpm_to_rad_s(1050)))
    assert cmd[0, 1] - plant.w_hover == pytest.approx(-float(rpm_to_rad_s(1050)))


def test_front_left_rotor_pitches_nose_up_and_rolls_right_down():
    # rotor 1L sits at -22.5 deg (front, left of the nose): more thrust there lifts the nose
    # (theta is nose-down positive: theta'' < 0) and the left side (phi'' > 0)
    p = dataclasses.replace(PlantParams(), slosh_enabled=False)
    plant = Plant(p)
    x = plant.initial_state((1,))
    x[0, 8 + ROTOR_NAMES.index("1L")] += 10.0
    dx = plant.derivative(x, x[:, 8:], np.zeros((1, 2)))
    df = plant.k * ((plant.w_hover + 10.0) ** 2 - plant.w_hover**2)
    ixx, iyy = p.inertia_kg_m2
    assert dx[0, 3] == pytest.approx(-math.cos(math.radians(22.5)) * df / iyy, rel=1e-12)
    assert dx[0, 2] == pytest.approx(math.sin(math.radians(22.5)) * df / ixx, rel=1e-12)


def test_inertia_at_least_rotor_point_masses_and_symmetric():
    p = PlantParams()
    ixx, iyy = p.inertia_kg_m2
    # 8 rotors + sensors (1.138 kg) at R = 1 m: sum of sin^2 over 8 equally spaced = 4
    assert ixx == pytest.approx(iyy, rel=1e-12)
    assert 4 * 1.138 < ixx < 4 * 1.138 + 2.0


def test_rk4_is_exact_for_constant_angular_acceleration():
    p = dataclasses.replace(PlantParams(), slosh_enabled=False)
    plant = Plant(p)
    x = plant.initial_state((1,))
    x[0, 8:] += np.array([3.0, 1.0, -2.0, 0.5, -3.0, -1.0, 2.0, -0.5])
    w = x[:, 8:].copy()
    alpha = plant.derivative(x, w, np.zeros((1, 2)))[0, 2:4]
    for i in range(500):
        x = plant.step(x, w, lambda t: np.zeros(2), i * p.dt_s)
    t = 500 * p.dt_s
    np.testing.assert_allclose(x[0, [0, 1]], 0.5 * alpha * t**2, rtol=1e-10)


def test_slosh_pendulum_deep_tank_limit_abramson():
    # NASA SP-106: deep tank (h/a >= 2): l1 -> a / 1.841, m1/m -> 2 a / (1.841 * 2.39 h)
    s = slosh_pendulum(liquid_kg=1.0, radius_m=1.0, depth_m=4.0)
    assert s["l1_m"] == pytest.approx(1.0 / 1.8412, rel=1e-4)
    assert s["m1_kg"] == pytest.approx(2.0 / (1.8412 * (1.8412**2 - 1.0) * 4.0), rel=1e-4)
    assert s["omega_rad_s"] == pytest.approx(math.sqrt(G * 1.8412), rel=1e-4)


def test_slosh_torque_reacts_on_the_body():
    plant = Plant(PlantParams())
    x = plant.initial_state((1,))
    x[0, 4] = 0.1  # liquid swung toward +y (right): weight on the right rolls right side down
    dx = plant.derivative(x, x[:, 8:], np.zeros((1, 2)))
    assert dx[0, 2] > 0 and abs(dx[0, 3]) < 1e-12
