# SPDX-License-Identifier: MIT
"""Controllers for the closed loop: the paper's fuzzy controller (float and fixed point), a PID.

Each controller is called with a :class:`octofuzz.flight.closed_loop.Measurement` and returns
rotor speed changes ``dw_rpm`` of shape (batch, 8) in the order of
:data:`octofuzz.flight.plant.ROTOR_NAMES`; the plant clips them to ±1050 rpm and slews the rotors
at ≤ 12 rad/s².

Fuzzy spec inputs are fed by name (:data:`INPUT_SIGNALS`): ``dtheta``/``dphi`` are the
paper's errors (equations 3, 4, references 0), ``s_theta``/``s_phi`` the damped
errors ``G_e · (e + T_d · ė) = G_e · (e - T_d · rate)`` of the ``paper-rate`` variant (``T_d`` =
``rate_gain_s``, ``G_e`` = ``input_gain``, the input scaling factor of a fuzzy PD),
``dtheta_rate``/``dphi_rate`` the rate errors in deg/s.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from octofuzz.flight.plant import ROTOR_ANGLES_DEG, ROTOR_NAMES
from octofuzz.golden.errors import UserError

__all__ = [
    "INPUT_SIGNALS",
    "PidGains",
    "PID_PAPER_TUNED",
    "PD_STEP_TUNED",
    "PidController",
    "FuzzyFloatController",
    "FuzzyFixedController",
    "rotor_output_order",
    "mixer_matrix",
]


def _signal(name: str, m, rate_gain_s, input_gain) -> np.ndarray:
    e_theta, e_phi = -m.theta_deg, -m.phi_deg  # reference 0: error = ref - measured
    table = {
        "dtheta": lambda: e_theta,
        "dphi": lambda: e_phi,
        "s_theta": lambda: input_gain * (e_theta - rate_gain_s * m.q_deg_s),
        "s_phi": lambda: input_gain * (e_phi - rate_gain_s * m.p_deg_s),
        "dtheta_rate": lambda: -m.q_deg_s,
        "dphi_rate": lambda: -m.p_deg_s,
    }
    return table[name]()


def _inputs(ctrl, m) -> np.ndarray:
    sig = [_signal(n, m, ctrl.rate_gain_s, ctrl.input_gain) for n in ctrl.spec.input_names]
    return np.stack(sig, axis=1)


#: Spec input names the loop knows how to feed.
INPUT_SIGNALS = ("dtheta", "dphi", "s_theta", "s_phi", "dtheta_rate", "dphi_rate")


def rotor_output_order(spec) -> list[int]:
    """Index of each rotor (ROTOR_NAMES order) in the spec's outputs, matched by ``[1-4][RL]``."""
    where = {}
    for i, name in enumerate(spec.output_names):
        m = re.search(r"([1-4])([RL])$", name)
        if m:
            where[m.group(1) + m.group(2)] = i
    missing = [r for r in ROTOR_NAMES if r not in where]
    if missing:
        raise UserError(
            f"{spec.source}: outputs: no output for rotor(s) {', '.join(missing)} "
            "(closed loop needs outputs named ...1R ... 4L)"
        )
    return [where[r] for r in ROTOR_NAMES]


def _check_inputs(spec):
    for name in spec.input_names:
        if name not in INPUT_SIGNALS:
            raise UserError(
                f"{spec.source}: inputs: {name}: the closed loop can feed only "
                f"{', '.join(INPUT_SIGNALS)}"
            )


def mixer_matrix() -> np.ndarray:
    """(8, 2) map from (u_phi, u_theta) in rpm to rotor changes: lever-arm proportional.

    A positive pitch command (error > 0: nose above its reference, push it down) slows
    the rotors in front (x > 0); a positive roll command slows the rotors on the right.
    """
    a = np.deg2rad(np.asarray(ROTOR_ANGLES_DEG))
    return -np.stack([np.sin(a), np.cos(a)], axis=1)


@dataclass(frozen=True)
class PidGains:
    """Per-axis PID on the angle error (deg) -> rpm: ``u = kp e + ki ∫e dt - kd rate``."""

    kp_rpm_deg: float
    ki_rpm_deg_s: float
    kd_rpm_s_deg: float


#: Gains from ``python -m octofuzz.flight.tune pid`` (grid search on step + arm, with the
#: anti-windup of :class:`PidController`); pasted here so a run does not re-tune.
PID_PAPER_TUNED = PidGains(
    kp_rpm_deg=20.918123244092463, ki_rpm_deg_s=40.0, kd_rpm_s_deg=5.34821782309526
)
#: Gains from ``python -m octofuzz.flight.tune --step-only pid``: on the step alone the
#: search sets Ki = 0, a PD (tuned like ``paper-rate``, the like-for-like baseline).
PD_STEP_TUNED = PidGains(
    kp_rpm_deg=14.958253879364296, ki_rpm_deg_s=0.0, kd_rpm_s_deg=5.34821782309526
)


class PidController:
    """Discrete PID per axis, derivative on the measured rate, lever-arm mixer.

    Anti-windup by conditional integration: the controller keeps a model of the
    actuator it drives (each rotor's change clipped to ±``limit_rpm`` and slewed at
    most ``accel_rad_s2`` per control period: the plant's limits without its lag), and
    an axis does not integrate while the modelled rotors fall short of its command in
    the direction of its error (integrating would only drive it further into
    saturation). Here the slew limit is what saturates: the step's commands stay far
    below ±1050 rpm. The integral term is also clamped to ±``limit_rpm``.
    """

    name = "pid"

    def __init__(
        self,
        gains: PidGains = PID_PAPER_TUNED,
        *,
        limit_rpm: float = 1050.0,
        accel_rad_s2: float = 12.0,
        anti_windup: bool = True,
    ):
        self.gains = gains
        self.limit = limit_rpm
        self.accel_rpm_s = accel_rad_s2 * 60.0 / (2.0 * np.pi)
        self.anti_windup = anti_windup
        self.mix = mixer_matrix()
        self.unmix = np.linalg.pinv(self.mix.T)  # (8, 2): rotor changes -> axis commands

    def reset(self, *, batch: int, period_s: float):
        self.integral = np.zeros((batch, 2))
        self.rotors_rpm = np.zeros((batch, 8))  # the actuator model's rotor changes
        self.integrating = np.zeros((batch, 2), dtype=bool)  # last step, per axis
        self.period = period_s

    def _actuator(self, request_rpm: np.ndarray) -> np.ndarray:
        """The modelled rotor changes after one period of following ``request_rpm``."""
        target = np.clip(request_rpm, -self.limit, self.limit)
        step = self.accel_rpm_s * self.period
        return self.rotors_rpm + np.clip(target - self.rotors_rpm, -step, step)

    def __call__(self, m) -> np.ndarray:
        g = self.gains
        col = lambda v: np.reshape(np.asarray(v, dtype=float), (-1, 1))  # noqa: E731
        kp, ki, kd = col(g.kp_rpm_deg), col(g.ki_rpm_deg_s), col(g.kd_rpm_s_deg)
        e = np.stack([-m.phi_deg, -m.theta_deg], axis=1)
        rate = np.stack([m.p_deg_s, m.q_deg_s], axis=1)
        cap = self.limit / np.where(ki == 0, 1.0, np.abs(ki))
        trial = np.where(ki == 0, 0.0, np.clip(self.integral + e * self.period, -cap, cap))
        u = kp * e + ki * trial - kd * rate
        integrate = np.ones_like(e, dtype=bool)
        if self.anti_windup:
            shortfall = u - self._actuator(u @ self.mix.T) @ self.unmix
            saturated = np.abs(shortfall) > 1e-9 * self.limit
            integrate = ~(saturated & (np.sign(shortfall) == np.sign(e)))
        self.integrating = integrate
        self.integral = np.where(integrate, trial, self.integral)
        u = kp * e + ki * self.integral - kd * rate
        dw = u @ self.mix.T
        self.rotors_rpm = self._actuator(dw)
        return dw


class FuzzyFloatController:
    """The spec's Mamdani controller through the float reference (``octofuzz.golden.reference``)."""

    name = "fuzzy"

    def __init__(self, spec, *, rate_gain_s=0.0, input_gain=1.0):
        from octofuzz.golden.reference import infer

        _check_inputs(spec)
        self.spec = spec
        self.order = rotor_output_order(spec)
        self.rate_gain_s = rate_gain_s
        self.input_gain = input_gain
        self._infer = infer
        self.no_rule_fired = 0
        self.saturated = 0

    def reset(self, *, batch: int, period_s: float):
        self.no_rule_fired = 0
        self.saturated = 0

    def inputs(self, m) -> np.ndarray:
        return _inputs(self, m)

    def __call__(self, m) -> np.ndarray:
        res = self._infer(self.spec, self.inputs(m))
        self.no_rule_fired += int(np.count_nonzero(res.no_rule_fired))
        self.saturated += int(np.count_nonzero(np.any(res.input_saturated, axis=1)))
        return np.asarray(res.outputs)[:, self.order]

    def log(self) -> dict:
        return {"no_rule_fired_steps": self.no_rule_fired, "saturated_steps": self.saturated}


class FuzzyFixedController:
    """The bit-accurate fixed-point model (``octofuzz.golden.fixed``) in the loop.

    Split into :meth:`encode` (measurement -> raw inputs), :meth:`infer_raw`
    (raw in -> raw out + flags) and :meth:`decode` (raw -> rpm) so that the RTL loop
    replaces only :meth:`infer_raw` by the DUT; every step's raw words are logged.
    """

    name = "fixed"

    def __init__(self, spec, fixed_config, *, rate_gain_s=0.0, input_gain=1.0):
        from octofuzz.flight.fixed_codec import FixedCodec

        _check_inputs(spec)
        self.spec = spec
        self.order = rotor_output_order(spec)
        self.rate_gain_s = rate_gain_s
        self.input_gain = input_gain
        self.codec = FixedCodec(spec, fixed_config)
        self.rows: list[np.ndarray] = []

    def reset(self, *, batch: int, period_s: float):
        if batch != 1:
            raise UserError("fixed-point loop runs one trajectory at a time")
        self.rows = []

    def encode(self, m) -> np.ndarray:
        x = _inputs(self, m)
        return self.codec.encode_inputs(x)

    def infer_raw(self, x_raw: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return self.codec.infer_raw(x_raw)

    def decode(self, y_raw: np.ndarray) -> np.ndarray:
        return self.codec.decode_outputs(y_raw)[:, self.order]

    def record(self, t_s: float, x_raw, y_raw, flags) -> None:
        self.rows.append(np.concatenate([[t_s], x_raw[0], y_raw[0], flags[0]]).astype(np.float64))

    def __call__(self, m) -> np.ndarray:
        x_raw = self.encode(m)
        y_raw, flags = self.infer_raw(x_raw)
        self.record(m.t_s, x_raw, y_raw, flags)
        return self.decode(y_raw)

    def raw_columns(self) -> list[str]:
        s = self.spec
        return (
            ["t_s"]
            + [f"{n}_in_raw" for n in s.input_names]
            + [f"{n}_raw" for n in s.output_names]
            + [f"{n}_saturated" for n in s.input_names]
            + ["no_rule_fired"]
        )

    def log(self) -> dict:
        rows = np.array(self.rows) if self.rows else np.zeros((0, len(self.raw_columns())))
        return {"raw_columns": self.raw_columns(), "raw_rows": rows}
