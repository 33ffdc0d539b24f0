# SPDX-License-Identifier: MIT
"""Closed loop: plant + disturbance + sampled controller, metrics and outputs.

The loop is a stepper (:class:`ClosedLoop`) so that the same code runs with a
Python controller (:func:`run_closed_loop`) and with the RTL as a cocotb DUT
(:mod:`octofuzz.flight.rtl`): ``measure()`` gives the sensor reading at the
current control instant, ``apply(dw_rpm)`` holds the command for one control
period (zero-order hold) while the plant integrates with RK4.

Units: angles in degrees at the controller interface, SI inside the plant;
``theta`` > 0 nose down, ``phi`` > 0 right side down (see :mod:`octofuzz.flight.plant`).
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import asdict, dataclass, field, fields, replace
from pathlib import Path

import numpy as np

from octofuzz.flight.plant import ROTOR_NAMES, G, Plant, PlantParams, rad_s_to_rpm
from octofuzz.golden.errors import ConfigError, UserError

__all__ = [
    "DISTURBANCES",
    "SETTLE_BAND_DEG",
    "DisturbanceParams",
    "ClosedLoopConfig",
    "load_closed_loop_config",
    "config_to_dict",
    "config_from_dict",
    "Measurement",
    "ClosedLoop",
    "Trace",
    "run_closed_loop",
    "metrics",
    "settling_time",
    "band_2pct_deg",
]

DISTURBANCES = ("step", "arm", "slosh")
#: Settling band of the issue: |angle| < 0.1° and staying there.
SETTLE_BAND_DEG = 0.1
#: The standard settling band, per axis: 2 % of the disturbance's size on that axis.
SETTLE_FRACTION = 0.02


@dataclass(frozen=True)
class DisturbanceParams:
    """Scenario parameters; the paper gives only the step (Table 4)."""

    step_dtheta_deg: float = -3.2  # Table 4: dtheta = theta_ref - theta = -3.2° -> theta0 = +3.2°
    step_dphi_deg: float = 1.7  # Table 4: dphi = +1.7° -> phi0 = -1.7°
    arm_kg: float = 2.2  # Table 1: robot arm 2200 g
    arm_reach_m: float = 0.5  # assumption: arm CG moves 0.5 m off-centre (1 m arm, CG mid-way)
    arm_direction_deg: float = 45.0  # assumption: toward front-right (excites roll and pitch)
    arm_start_s: float = 0.5  # assumption: the move starts 0.5 s into the run ...
    arm_move_s: float = 1.0  # ... and lasts 1 s, cosine (zero-velocity) profile
    slosh_eta0_deg: float = 10.0  # assumption: a prior manoeuvre left the liquid swinging 10°
    slosh_direction_deg: float = 45.0  # assumption: swinging toward front-right


@dataclass(frozen=True)
class ClosedLoopConfig:
    """Everything a run needs besides the controller; overridable from a TOML file."""

    plant: PlantParams = field(default_factory=PlantParams)
    disturbance: DisturbanceParams = field(default_factory=DisturbanceParams)
    control_period_s: float = 0.005  # assumption: 200 Hz, the Ellipse-2D IMU's output rate
    t_end_s: float = 10.0  # run length (settling must hold until the end)
    angle_noise_deg: float = 0.0  # optional sensor noise, 1 sigma (Ellipse 2D: ~0.1° roll/pitch)
    rate_noise_deg_s: float = 0.0  # optional gyro noise, 1 sigma
    rate_gain_s: float = 0.3688  # s, T_d of the damped variant (spec paper-rate): closed_loop_tune
    input_gain: float = 0.3162  # G_e of the damped variant (input scaling), same grid search
    diverged_deg: float = 45.0  # a run whose |angle| exceeds this is stopped (small-angle model)
    source: str = "defaults"

    @property
    def substeps(self) -> int:
        return int(round(self.control_period_s / self.plant.dt_s))


#: Ranges of the config's numbers: ``(lo, hi, lo_open)``; any other float of [plant] must be
#: finite and >= 0 (masses, lengths, limits), any other of [disturbance] finite.
_RANGES = {
    "loop.control_period_s": (0.0, 1.0, True),
    "loop.t_end_s": (0.0, 3600.0, True),
    "loop.angle_noise_deg": (0.0, 45.0, False),
    "loop.rate_noise_deg_s": (0.0, 1000.0, False),
    "loop.rate_gain_s": (0.0, 10.0, False),
    "loop.input_gain": (0.0, 100.0, True),
    "loop.diverged_deg": (0.0, 90.0, True),
    "plant.dt_s": (0.0, 0.1, True),
    "plant.rotor_kv_rpm_v": (0.0, math.inf, True),
    "plant.battery_v": (0.0, math.inf, True),
    "plant.rotor_thrust_kgf": (0.0, math.inf, True),
    "plant.arm_radius_m": (0.0, math.inf, True),
    "plant.rotor_time_constant_s": (0.0, math.inf, True),
    "plant.liquid_density_kg_l": (0.0, math.inf, True),
    "disturbance.step_dtheta_deg": (-45.0, 45.0, False),
    "disturbance.step_dphi_deg": (-45.0, 45.0, False),
    "disturbance.arm_kg": (0.0, math.inf, False),
    "disturbance.arm_reach_m": (0.0, math.inf, False),
    "disturbance.arm_start_s": (0.0, 3600.0, False),
    "disturbance.arm_move_s": (0.0, 3600.0, True),
    "disturbance.slosh_eta0_deg": (-90.0, 90.0, False),
}


def _check_value(name: str, value) -> None:
    """ConfigError ``NAME: reason`` unless ``value`` is finite and within its range."""
    if isinstance(value, bool):
        return
    if not math.isfinite(value):
        raise ConfigError(f"{name}: must be a finite number, got {value}")
    lo, hi, lo_open = _RANGES.get(
        name, (0.0 if name.startswith("plant.") else -math.inf, math.inf, False)
    )
    if (value <= lo if lo_open else value < lo) or value > hi:
        low = f"{'(' if lo_open else '['}{lo:g}"
        raise ConfigError(f"{name}: {value:g} is outside {low}, {hi:g}]")


def _apply_section(obj, values: dict, where: str):
    known = {f.name: f for f in fields(obj)}
    out = {}
    for key, value in values.items():
        if key not in known or isinstance(getattr(obj, key), PlantParams | DisturbanceParams):
            raise ConfigError(f"{where}.{key}: unknown key")
        cur = getattr(obj, key)
        if isinstance(cur, bool) != isinstance(value, bool) or not isinstance(
            value, int | float | bool
        ):
            raise ConfigError(f"{where}.{key}: expected a {type(cur).__name__}")
        _check_value(f"{where}.{key}", value)
        out[key] = type(cur)(value)
    return replace(obj, **out)


def load_closed_loop_config(path: str | Path | None) -> ClosedLoopConfig:
    """Defaults, overridden by a TOML file with ``[loop]``, ``[plant]`` and ``[disturbance]``."""
    cfg = ClosedLoopConfig()
    if path is None:
        return cfg
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ConfigError(f"{path}: file not found") from None
    except IsADirectoryError:
        raise ConfigError(f"{path}: is a folder, not a config file") from None
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read: {exc.strerror or exc}") from None
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{path}: not UTF-8 text (byte {exc.start})") from None
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{path}: not valid TOML: {exc}") from None
    for key in data:
        if key not in ("loop", "plant", "disturbance"):
            raise ConfigError(f"{path}: {key}: unknown section (loop, plant, disturbance)")
        if not isinstance(data[key], dict):
            raise ConfigError(f"{path}: {key}: expected a [{key}] table")
    try:
        plant = _apply_section(cfg.plant, data.get("plant", {}), "plant")
        dist = _apply_section(cfg.disturbance, data.get("disturbance", {}), "disturbance")
        cfg = _apply_section(cfg, data.get("loop", {}), "loop")
    except ConfigError as exc:
        raise ConfigError(f"{path}: {exc}") from None
    cfg = replace(cfg, plant=plant, disturbance=dist, source=str(path))
    ratio = cfg.control_period_s / cfg.plant.dt_s
    if cfg.plant.dt_s <= 0 or abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
        raise ConfigError(f"{path}: loop.control_period_s: must be a whole multiple of plant.dt_s")
    if cfg.t_end_s <= 0:
        raise ConfigError(f"{path}: loop.t_end_s: must be > 0")
    return cfg


def config_to_dict(cfg: ClosedLoopConfig) -> dict:
    """Plain dict (JSON-able) of a config, for handing it to another process."""
    return asdict(cfg)


def config_from_dict(d: dict) -> ClosedLoopConfig:
    d = dict(d)
    plant = PlantParams(**d.pop("plant"))
    dist = DisturbanceParams(**d.pop("disturbance"))
    return ClosedLoopConfig(plant=plant, disturbance=dist, **d)


@dataclass
class Measurement:
    """Sensor reading at a control instant, degrees and degrees/s, shape (batch,)."""

    t_s: float
    theta_deg: np.ndarray
    phi_deg: np.ndarray
    q_deg_s: np.ndarray
    p_deg_s: np.ndarray


def _cosine_ramp(t: float, start: float, duration: float) -> float:
    if t <= start:
        return 0.0
    if t >= start + duration:
        return 1.0
    return 0.5 - 0.5 * math.cos(math.pi * (t - start) / duration)


class ClosedLoop:
    """Plant + disturbance, advanced one control period per :meth:`apply`."""

    def __init__(self, cfg: ClosedLoopConfig, disturbance: str, *, seed: int = 0, batch=1):
        if disturbance not in DISTURBANCES:
            choices = ", ".join(DISTURBANCES)
            raise UserError(f"--disturbance {disturbance}: expected one of {choices}")
        self.cfg = cfg
        self.disturbance = disturbance
        self.plant = Plant(cfg.plant)
        self.rng = np.random.default_rng(seed)
        self.batch = batch
        self.x = self.plant.initial_state((batch,))
        d = cfg.disturbance
        if disturbance == "step":
            self.x[:, 1] = math.radians(-d.step_dtheta_deg)
            self.x[:, 0] = math.radians(-d.step_dphi_deg)
        elif disturbance == "slosh":
            if not cfg.plant.slosh_enabled:
                raise UserError("--disturbance slosh: plant.slosh_enabled is false in the config")
            eta0 = math.radians(d.slosh_eta0_deg)
            ang = math.radians(d.slosh_direction_deg)
            self.x[:, 4] = eta0 * math.sin(ang)  # roll-plane component (toward +y)
            self.x[:, 5] = eta0 * math.cos(ang)  # pitch-plane component (toward +x)
        self.t = 0.0
        self.k = 0
        self.n_steps = int(round(cfg.t_end_s / cfg.control_period_s))
        self._log_t = [0.0]
        self._log_x = [self.x.copy()]
        self._log_cmd = []
        self.dead = np.zeros(batch, dtype=bool)
        self.diverged_at = None

    @property
    def onset_s(self) -> float:
        """When the disturbance starts (settling time is measured from here)."""
        return self.cfg.disturbance.arm_start_s if self.disturbance == "arm" else 0.0

    @property
    def done(self) -> bool:
        return self.k >= self.n_steps

    def tau_dist(self, t: float) -> np.ndarray:
        """Disturbance torque (roll, pitch) in N m at time t, shape (2,)."""
        if self.disturbance != "arm":
            return np.zeros(2)
        d = self.cfg.disturbance
        r = d.arm_reach_m * _cosine_ramp(t, d.arm_start_s, d.arm_move_s)
        ang = math.radians(d.arm_direction_deg)
        # weight m g of the arm at (x, y) = r (cos, sin): roll torque m g y, pitch (nose down) m g x
        return d.arm_kg * G * r * np.array([math.sin(ang), math.cos(ang)])

    def measure(self) -> Measurement:
        c = self.cfg
        x = self.x
        noise_a = self.rng.standard_normal((2, self.batch)) * c.angle_noise_deg
        noise_r = self.rng.standard_normal((2, self.batch)) * c.rate_noise_deg_s
        return Measurement(
            t_s=self.t,
            theta_deg=np.degrees(x[:, 1]) + noise_a[0],
            phi_deg=np.degrees(x[:, 0]) + noise_a[1],
            q_deg_s=np.degrees(x[:, 3]) + noise_r[0],
            p_deg_s=np.degrees(x[:, 2]) + noise_r[1],
        )

    def apply(self, dw_rpm) -> None:
        """Hold rotor speed changes ``dw_rpm`` (batch, 8) for one control period."""
        dw_rpm = np.broadcast_to(np.asarray(dw_rpm, dtype=float), (self.batch, 8))
        w_cmd = self.plant.command_from_delta_rpm(dw_rpm)
        self._log_cmd.append(rad_s_to_rpm(w_cmd - self.plant.w_hover))
        h = self.cfg.plant.dt_s
        limit = math.radians(self.cfg.diverged_deg)
        for _ in range(self.cfg.substeps):
            x_new = self.plant.step(self.x, w_cmd, self.tau_dist, self.t)
            # rows that left the small-angle domain are frozen (logged as NaN from here on)
            self.dead |= np.max(np.abs(x_new[:, :2]), axis=1) > limit
            self.x = np.where(self.dead[:, None], self.x, x_new)
            if self.diverged_at is None and np.any(self.dead):
                self.diverged_at = self.t + h
            self.t += h
            self._log_t.append(self.t)
            logged = self.x.copy()
            logged[self.dead] = np.nan
            self._log_x.append(logged)
        self.k += 1

    def trace(self) -> Trace:
        x = np.stack(self._log_x, axis=0)  # (T, batch, 16)
        cmd = np.stack(self._log_cmd, axis=0) if self._log_cmd else np.zeros((0, self.batch, 8))
        return Trace(
            t_s=np.asarray(self._log_t),
            theta_deg=np.degrees(x[:, :, 1]),
            phi_deg=np.degrees(x[:, :, 0]),
            q_deg_s=np.degrees(x[:, :, 3]),
            p_deg_s=np.degrees(x[:, :, 2]),
            eta_theta_deg=np.degrees(x[:, :, 5]),
            eta_phi_deg=np.degrees(x[:, :, 4]),
            drpm=rad_s_to_rpm(x[:, :, 8:] - self.plant.w_hover),
            cmd_drpm=cmd,
            control_period_s=self.cfg.control_period_s,
            onset_s=self.onset_s,
            disturbance=self.disturbance,
        )


@dataclass
class Trace:
    """Time series of a run: per plant step (T,) / (T, batch[, 8]); commands per control step."""

    t_s: np.ndarray
    theta_deg: np.ndarray
    phi_deg: np.ndarray
    q_deg_s: np.ndarray
    p_deg_s: np.ndarray
    eta_theta_deg: np.ndarray
    eta_phi_deg: np.ndarray
    drpm: np.ndarray
    cmd_drpm: np.ndarray
    control_period_s: float
    onset_s: float
    disturbance: str
    controller_log: dict = field(default_factory=dict)


def settling_time(t_s, angle_abs_deg, *, onset_s=0.0, band_deg=SETTLE_BAND_DEG):
    """Time from ``onset_s`` after which ``angle_abs_deg`` stays below ``band_deg``; NaN if never.

    ``angle_abs_deg`` is (T, batch) (the larger of |theta|, |phi|); returns (batch,).
    A run whose last sample is outside the band (or that diverged) has not settled (NaN).
    """
    outside = ~(angle_abs_deg < band_deg)  # NaN (diverged, stopped) counts as outside
    out = np.full(angle_abs_deg.shape[1], np.nan)
    for b in range(angle_abs_deg.shape[1]):
        idx = np.flatnonzero(outside[:, b])
        if idx.size == 0:
            out[b] = 0.0
        elif idx[-1] < len(t_s) - 1:
            out[b] = max(t_s[idx[-1] + 1] - onset_s, 0.0)
    return out


def band_2pct_deg(trace: Trace) -> tuple[np.ndarray, np.ndarray]:
    """Per-axis 2 % bands (theta, phi), degrees, each (batch,).

    Step: 2 % of that axis's initial error (the step size: 3.2° -> 0.064° on theta,
    1.7° -> 0.034° on phi). ``arm`` / ``slosh`` (no initial error): 2 % of that axis's
    peak |angle| after the onset in the same run (up to divergence).
    """
    bands = []
    for series in (trace.theta_deg, trace.phi_deg):
        if trace.disturbance == "step":
            size = np.abs(series[0])
        else:
            after = np.abs(series[trace.t_s >= trace.onset_s])
            with np.errstate(invalid="ignore"):
                size = np.where(np.all(np.isnan(after), axis=0), np.nan, np.nanmax(after, axis=0))
        bands.append(SETTLE_FRACTION * size)
    return bands[0], bands[1]


def _settling_per_band(t_s, angle_abs_deg, band_deg, onset_s) -> np.ndarray:
    """:func:`settling_time` with one band per batch entry (band 0 or NaN: never settles)."""
    out = np.full(angle_abs_deg.shape[1], np.nan)
    for b, band in enumerate(band_deg):
        if band > 0:
            col = angle_abs_deg[:, b : b + 1]
            out[b] = settling_time(t_s, col, onset_s=onset_s, band_deg=band)[0]
    return out


def metrics(trace: Trace) -> dict[str, np.ndarray]:
    """``settling_s`` (NaN = not settled), ``overshoot_deg`` and ``peak_drpm`` per batch entry.

    ``settling_2pct_theta_s`` / ``settling_2pct_phi_s``: the same criterion per axis with
    the standard 2 % band of :func:`band_2pct_deg` (``band_2pct_theta_deg``,
    ``band_2pct_phi_deg``) instead of 0.1°.

    A diverged run (|angle| > ``diverged_deg``, stopped there) gets the values up to that
    point and ``settling_s`` NaN; ``diverged_s`` is when it left (NaN if it never did).
    Overshoot: for the step, the largest excursion past the reference on the far side
    of the initial error (max over both axes); for ``arm`` and ``slosh`` (no initial
    error), the peak |angle| after the onset. ``peak_drpm``: largest |rotor speed -
    hover| of the actual rotor speeds.
    """
    worst = np.maximum(np.abs(trace.theta_deg), np.abs(trace.phi_deg))
    settle = settling_time(trace.t_s, worst, onset_s=trace.onset_s)
    if trace.disturbance == "step":
        over = np.zeros(worst.shape[1])
        for series in (trace.theta_deg, trace.phi_deg):
            sign = np.sign(series[0])
            over = np.maximum(over, np.nanmax(-sign * series, axis=0).clip(min=0.0))
    else:
        over = np.nanmax(worst[trace.t_s >= trace.onset_s], axis=0)
    peak = np.nanmax(np.abs(trace.drpm), axis=(0, 2))
    dead = np.isnan(worst)
    diverged = np.where(dead.any(axis=0), trace.t_s[np.argmax(dead, axis=0)], np.nan)
    band_theta, band_phi = band_2pct_deg(trace)
    onset = trace.onset_s
    return {
        "settling_s": settle,
        "overshoot_deg": over,
        "peak_drpm": peak,
        "diverged_s": diverged,
        "settling_2pct_theta_s": _settling_per_band(
            trace.t_s, np.abs(trace.theta_deg), band_theta, onset
        ),
        "settling_2pct_phi_s": _settling_per_band(
            trace.t_s, np.abs(trace.phi_deg), band_phi, onset
        ),
        "band_2pct_theta_deg": band_theta,
        "band_2pct_phi_deg": band_phi,
    }


def run_closed_loop(controller, cfg: ClosedLoopConfig, disturbance: str, *, seed=0, batch=1):
    """Run ``controller(measurement) -> dw_rpm (batch, 8)`` in the loop; returns a Trace."""
    loop = ClosedLoop(cfg, disturbance, seed=seed, batch=batch)
    if hasattr(controller, "reset"):
        controller.reset(batch=batch, period_s=cfg.control_period_s)
    while not loop.done:
        loop.apply(controller(loop.measure()))
    tr = loop.trace()
    tr.controller_log = getattr(controller, "log", lambda: {})()
    return tr


ROTOR_COLUMNS = tuple(f"dW{n}" for n in ROTOR_NAMES)
