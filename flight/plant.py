# SPDX-License-Identifier: MIT
"""Roll/pitch plant of the paper's octocopter (Table 1, Figure 2, equation 5).

Rigid-body roll ``phi`` and pitch ``theta`` of an eight-rotor vehicle, eight rotor
speeds with the paper's ±12 rad/s² acceleration limit, the liquid payload's first
slosh mode as an equivalent pendulum, integrated with fixed-step RK4. Every
number the paper does not give is an assumption written next to it in
:class:`PlantParams`.

Conventions (the ones under which Table 2 is a *corrective* rule base):

* body axes: x forward (side 1, "Front"), y right (side 4), z down;
* ``phi`` > 0: right side down (standard roll). Table 2 row ``dtheta=Z, dphi=NS``
  (phi above its reference) speeds up side 4 (right) and slows side 2: corrective.
* ``theta`` > 0: **nose down**. Table 2 row ``dtheta=NS, dphi=Z`` (theta above its
  reference) speeds up side 1 (front) and slows side 3: corrective only if a
  positive theta is nose-down (with the aerospace nose-up sign Table 2 would push
  the nose further up). So ``theta`` here = minus the aerospace pitch angle.
* rotors of a side are named as seen by an observer at the centre looking out
  through that side (Figure 2): 1R/1L at ±22.5° from the nose, 2R (left side,
  nearer the nose) at -67.5°, 2L at -112.5°, 3R at -157.5°, 3L at +157.5°,
  4R (right side, nearer the tail) at +112.5°, 4L at +67.5° (angles from +x
  toward +y). With this placement Table 4's strongest rotors (1L, 2R up; 3L, 4R
  down) are the ones nearest the front-left and back-right diagonals, which is
  what Δθ < 0, Δφ > 0 asks for.

State vector (last axis, any leading batch shape), SI units:
``[phi, theta, p, q, eta_phi, eta_theta, deta_phi, deta_theta, w_1R … w_4L]``
where ``p = dphi/dt``, ``q = dtheta/dt`` (small-angle kinematics), ``eta_*`` the
slosh pendulum angle relative to the body, ``w_*`` rotor speeds in rad/s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace

import numpy as np

__all__ = [
    "G",
    "ROTOR_NAMES",
    "ROTOR_ANGLES_DEG",
    "N_STATE",
    "PlantParams",
    "Plant",
    "slosh_pendulum",
    "rpm_to_rad_s",
    "rad_s_to_rpm",
]

#: Standard gravity, m/s².
G = 9.80665
#: Rotor order used everywhere (the paper's output order, Table 2).
ROTOR_NAMES = ("1R", "1L", "2R", "2L", "3R", "3L", "4R", "4L")
#: Rotor azimuth from the nose toward the right side, degrees (see module docstring).
ROTOR_ANGLES_DEG = (22.5, -22.5, -67.5, -112.5, -157.5, 157.5, 112.5, 67.5)
#: Length of the state vector.
N_STATE = 16

# Bessel root of J1'(x) = 0, first mode of a cylindrical tank (Abramson 1966).
_XI1 = 1.8411837813


def rpm_to_rad_s(rpm):
    return np.asarray(rpm, dtype=float) * (2.0 * math.pi / 60.0)


def rad_s_to_rpm(w):
    return np.asarray(w, dtype=float) * (60.0 / (2.0 * math.pi))


@dataclass(frozen=True)
class PlantParams:
    """Physical parameters; the comment beside each says where the number comes from."""

    # --- masses (Table 1, grams -> kg) ------------------------------------------
    camera_kg: float = 0.116  # Table 1: HD camera, 1 piece
    rotor_kg: float = 1.038  # Table 1: rotor (motor + prop), per piece, 8 pieces
    frame_kg: float = 4.200  # Table 1 / section 3.1: carbon-fibre frame
    robot_arm_kg: float = 2.200  # Table 1: robot arm
    fpga_kg: float = 0.263  # Table 1: Zynq-7000 embedded system
    battery_kg: float = 0.688  # Table 1: LiPo 10000 mAh, per piece, 2 pieces
    sensor_kg: float = 0.100  # Table 1: altimeter + force meter, per piece, 8 pieces
    imu_kg: float = 0.180  # Table 1: Ellipse 2D IMU + GPS
    # Table 1 lists 23 pieces whose masses sum to 17439 g; its "total" row says
    # 16751 g = the sum with ONE battery. We take the itemised sum (two batteries).
    liquid_l: float = 10.0  # section 3.1: 10 litres of liquid transported
    liquid_density_kg_l: float = 1.0  # assumption: water-like liquid (paint/pesticide ~1.0-1.3)
    # assumption: reservoir shell mass not in Table 1 -> 0 kg (not counted).

    # --- geometry (not in the paper) ---------------------------------------------
    arm_radius_m: float = 1.0  # assumption: rotor axis to centre. 21.6 kgf, 100 Kv units fly
    # 30-32 inch props; 8 props on a circle need 2 R sin(22.5°) >= D -> R >= 1.0 m for D = 0.76 m.
    frame_arm_fraction: float = 0.5  # assumption: half the frame mass in the 8 arm tubes,
    hub_radius_m: float = 0.15  # ... half in a central hub disc of this radius (assumption)
    core_box_m: float = 0.30  # assumption: camera, FPGA, batteries, IMU in a 0.3 m cube at centre
    robot_arm_stowed_below_m: float = 0.15  # assumption: stowed arm CG 0.15 m below the CG
    tank_radius_m: float = 0.15  # assumption: cylindrical reservoir, radius 0.15 m
    tank_below_m: float = 0.25  # assumption: liquid CG 0.25 m below the vehicle CG

    # --- propulsion (Table 1, equation 5) -----------------------------------------
    rotor_kv_rpm_v: float = 100.0  # Table 1: "100Kv"
    battery_v: float = 44.4  # assumption: 12S LiPo nominal (100 Kv agricultural units run 12S-14S)
    rotor_thrust_kgf: float = 21.6  # Table 1: "Thrust (21600 g)" per rotor
    # k of equation (5): rated thrust reached at the no-load speed Kv*V (assumption; a real
    # loaded motor is ~10-20% slower, which would make k larger and the plant faster).
    rotor_accel_limit_rad_s2: float = 12.0  # section 3.3: "around ±12 rad/s²"
    rotor_delta_limit_rpm: float = 1050.0  # section 3.3: speed change within ±1050 rpm
    rotor_time_constant_s: float = 0.05  # assumption: motor+ESC lag below the slew limit
    angular_damping_nm_s: float = 0.0  # assumption: no aerodynamic rotational damping

    # --- slosh (equivalent pendulum, Abramson 1966 / Ibrahim 2005) -----------------
    slosh_enabled: bool = True
    slosh_damping_ratio: float = 0.02  # assumption: smooth tank without baffles, zeta ~ 0.01-0.05

    # --- integration ----------------------------------------------------------------
    dt_s: float = 0.001  # RK4 step (fixed)

    # ---------------------------------------------------------------- derived values
    @property
    def liquid_kg(self) -> float:
        return self.liquid_l * self.liquid_density_kg_l

    @property
    def dry_kg(self) -> float:
        """Table 1 itemised: 17.439 kg."""
        return (
            self.camera_kg
            + 8 * self.rotor_kg
            + self.frame_kg
            + self.robot_arm_kg
            + self.fpga_kg
            + 2 * self.battery_kg
            + 8 * self.sensor_kg
            + self.imu_kg
        )

    @property
    def mass_kg(self) -> float:
        return self.dry_kg + self.liquid_kg

    @property
    def rotor_max_rad_s(self) -> float:
        return self.rotor_kv_rpm_v * self.battery_v * 2.0 * math.pi / 60.0

    @property
    def k_lift(self) -> float:
        """Equation (5) constant k, N/(rad/s)²."""
        return self.rotor_thrust_kgf * G / self.rotor_max_rad_s**2

    @property
    def hover_rad_s(self) -> float:
        return math.sqrt(self.mass_kg * G / (8.0 * self.k_lift))

    @property
    def rotor_xy_m(self) -> np.ndarray:
        """(8, 2) rotor positions (x forward, y right)."""
        a = np.deg2rad(np.asarray(ROTOR_ANGLES_DEG))
        return self.arm_radius_m * np.stack([np.cos(a), np.sin(a)], axis=1)

    @property
    def slosh(self) -> dict[str, float]:
        return slosh_pendulum(
            liquid_kg=self.liquid_kg,
            radius_m=self.tank_radius_m,
            depth_m=self.liquid_l * 1e-3 / (math.pi * self.tank_radius_m**2),
        )

    @property
    def inertia_kg_m2(self) -> tuple[float, float]:
        """(Ixx, Iyy) about the CG of everything except the slosh pendulum mass."""
        a = np.deg2rad(np.asarray(ROTOR_ANGLES_DEG))
        r = self.arm_radius_m
        # rotors + their sensors: point masses on the rotor circle
        m_tip = self.rotor_kg + self.sensor_kg
        ixx = m_tip * r**2 * np.sum(np.sin(a) ** 2)
        iyy = m_tip * r**2 * np.sum(np.cos(a) ** 2)
        # arm tubes: 8 uniform rods from hub radius to r
        m_rod = self.frame_kg * self.frame_arm_fraction / 8.0
        r0 = self.hub_radius_m
        rod_r2 = (r**3 - r0**3) / (3.0 * (r - r0))  # mean of s² along the rod
        ixx += m_rod * rod_r2 * np.sum(np.sin(a) ** 2)
        iyy += m_rod * rod_r2 * np.sum(np.cos(a) ** 2)
        # hub disc (thin): I about a diameter = m r0² / 4
        hub = self.frame_kg * (1.0 - self.frame_arm_fraction) * r0**2 / 4.0
        # central electronics in a cube of side b: m (b² + b²) / 12
        m_core = self.camera_kg + self.fpga_kg + 2 * self.battery_kg + self.imu_kg
        core = m_core * 2.0 * self.core_box_m**2 / 12.0
        # stowed robot arm as a point mass below the CG
        arm = self.robot_arm_kg * self.robot_arm_stowed_below_m**2
        # rigid part of the liquid (all of it if slosh is off) as a point mass below the CG
        m_fixed = self.liquid_kg - (self.slosh["m1_kg"] if self.slosh_enabled else 0.0)
        liq = m_fixed * self.tank_below_m**2
        common = hub + core + arm + liq
        return float(ixx + common), float(iyy + common)

    def summary(self) -> dict[str, float]:
        ixx, iyy = self.inertia_kg_m2
        s = self.slosh
        return {
            "mass_kg": self.mass_kg,
            "dry_kg": self.dry_kg,
            "k_lift_n_s2": self.k_lift,
            "hover_rpm": float(rad_s_to_rpm(self.hover_rad_s)),
            "rotor_max_rpm": float(rad_s_to_rpm(self.rotor_max_rad_s)),
            "ixx_kg_m2": ixx,
            "iyy_kg_m2": iyy,
            "slosh_m1_kg": s["m1_kg"] if self.slosh_enabled else 0.0,
            "slosh_l1_m": s["l1_m"],
            "slosh_f_hz": s["omega_rad_s"] / (2 * math.pi),
        }

    def with_overrides(self, values: dict) -> PlantParams:
        known = {f.name for f in fields(self)}
        return replace(self, **{k: v for k, v in values.items() if k in known})


def slosh_pendulum(*, liquid_kg: float, radius_m: float, depth_m: float) -> dict[str, float]:
    """First lateral slosh mode of a liquid in an upright circular cylinder.

    Equivalent pendulum of H. N. Abramson (ed.), *The Dynamic Behavior of Liquids
    in Moving Containers*, NASA SP-106 (1966), ch. 6, and R. A. Ibrahim, *Liquid
    Sloshing Dynamics*, Cambridge (2005), §1.3: with ``xi1 = 1.8412``,
    ``omega1² = g xi1/a tanh(xi1 h/a)``, pendulum length ``l1 = g/omega1²`` and mass
    ``m1 = m_liquid · 2 a tanh(xi1 h/a) / (xi1 (xi1² - 1) h)``.
    """
    a, h = radius_m, depth_m
    th = math.tanh(_XI1 * h / a)
    omega2 = G * _XI1 / a * th
    m1 = liquid_kg * 2.0 * a * th / (_XI1 * (_XI1**2 - 1.0) * h)
    return {"m1_kg": m1, "l1_m": G / omega2, "omega_rad_s": math.sqrt(omega2), "depth_m": h}


class Plant:
    """Derivative and RK4 step of the roll/pitch plant; vectorised over leading batch axes.

    Slosh coupling (derived by Lagrange for a hovering vehicle whose thrust is along
    body z, linearised): with ``eta`` the pendulum angle relative to the body,
    ``J beta'' = tau + m1 g l eta + (l c / l1) eta'`` and
    ``eta'' = -wf² eta - 2 zeta wf eta' - (1 + l/l1) beta''``, ``wf² = (1 + m1/M) g/l1``,
    ``l`` = pivot depth below the CG. The tilt itself does not excite the liquid (the
    apparent gravity stays along body z); angular acceleration does.
    """

    def __init__(self, params: PlantParams):
        self.p = params
        self.k = params.k_lift
        self.w_hover = params.hover_rad_s
        ixx, iyy = params.inertia_kg_m2
        self.inertia = np.array([ixx, iyy])
        xy = params.rotor_xy_m
        # torque per unit thrust: tau_phi = -sum y f, tau_theta(nose down) = -sum x f
        self.torque_matrix = -np.stack([xy[:, 1], xy[:, 0]], axis=0)  # (2, 8)
        self.dw_limit = float(rpm_to_rad_s(params.rotor_delta_limit_rpm))
        s = params.slosh
        if params.slosh_enabled:
            m1 = s["m1_kg"]
            l1 = s["l1_m"]
            big_m = params.mass_kg - m1
            self.wf = math.sqrt((1.0 + m1 / big_m) * G / l1)
            lever = params.tank_below_m - s["depth_m"] / 2.0  # pivot at the free surface
            c = 2.0 * params.slosh_damping_ratio * self.wf * m1 * l1**2 / (1.0 + m1 / big_m)
            self.slosh_k = m1 * G * lever  # N m per rad of eta
            self.slosh_c = lever * c / l1  # N m s per rad
            self.slosh_gain = 1.0 + lever / l1
        else:
            self.wf = 0.0
            self.slosh_k = self.slosh_c = self.slosh_gain = 0.0

    def initial_state(self, batch: tuple[int, ...] = ()) -> np.ndarray:
        x = np.zeros(batch + (N_STATE,))
        x[..., 8:] = self.w_hover
        return x

    def command_from_delta_rpm(self, dw_rpm: np.ndarray) -> np.ndarray:
        """Rotor speed commands, rad/s, from speed changes in rpm clipped to ±limit."""
        dw = np.clip(rpm_to_rad_s(dw_rpm), -self.dw_limit, self.dw_limit)
        return self.w_hover + dw

    def derivative(self, x: np.ndarray, w_cmd: np.ndarray, tau_dist: np.ndarray) -> np.ndarray:
        """dx/dt for state ``x`` (..., 16), commands (..., 8) rad/s, torques (..., 2) N m."""
        p = self.p
        w = x[..., 8:]
        rates = x[..., 2:4]
        eta = x[..., 4:6]
        deta = x[..., 6:8]
        thrust = self.k * w * w
        tau = thrust @ self.torque_matrix.T + tau_dist - p.angular_damping_nm_s * rates
        tau = tau + self.slosh_k * eta + self.slosh_c * deta
        acc = tau / self.inertia
        ddeta = -(self.wf**2) * eta - 2.0 * p.slosh_damping_ratio * self.wf * deta
        ddeta = ddeta - self.slosh_gain * acc
        a_max = p.rotor_accel_limit_rad_s2
        dw = np.clip((w_cmd - w) / p.rotor_time_constant_s, -a_max, a_max)
        return np.concatenate([rates, acc, deta, ddeta, dw], axis=-1)

    def step(self, x: np.ndarray, w_cmd: np.ndarray, tau_fn, t: float) -> np.ndarray:
        """One RK4 step of ``dt_s``; ``tau_fn(t)`` gives the disturbance torque (..., 2)."""
        h = self.p.dt_s
        t_mid = t + 0.5 * h
        tau0, tau_mid, tau1 = tau_fn(t), tau_fn(t_mid), tau_fn(t + h)
        k1 = self.derivative(x, w_cmd, tau0)
        k2 = self.derivative(x + 0.5 * h * k1, w_cmd, tau_mid)
        k3 = self.derivative(x + 0.5 * h * k2, w_cmd, tau_mid)
        k4 = self.derivative(x + h * k3, w_cmd, tau1)
        return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
