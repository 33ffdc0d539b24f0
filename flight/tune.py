# SPDX-License-Identifier: MIT
"""Reproducible tuning of the baselines: a deterministic grid search, batched.

Method (the same for the PID and for the rate gain of the damped fuzzy variant):
run the Table 4 step and the robot-arm shift (default config, no noise) for every
point of a fixed logarithmic grid, all in one batched simulation per disturbance,
under the same actuator limits as the fuzzy controller (±1050 rpm, ±12 rad/s²), and
keep the point with the smallest sum of ITAE = ∫ t · (|theta| + |phi|) dt over the two
runs (the arm's steady torque is what asks for integral action). Settling time is
reported afterwards, not optimised (it is a knife-edge criterion). Run with
``python -m octofuzz.flight.tune [pid|fuzzy-rate]``; the winners are pasted into
:data:`octofuzz.flight.controllers.PID_PAPER_TUNED` (``--step-only``: ``PD_STEP_TUNED``) and
the closed-loop config defaults (``rate_gain_s``, ``input_gain``).
"""

from __future__ import annotations

import sys

import numpy as np

from octofuzz.flight.closed_loop import ClosedLoopConfig, metrics, run_closed_loop
from octofuzz.flight.controllers import FuzzyFloatController, PidController, PidGains

__all__ = ["itae", "PID_GRID", "RATE_GRID_S", "INPUT_GAIN_GRID", "tune_pid", "tune_fuzzy_rate"]

#: Grid of the PID search (rpm/deg, rpm/(deg s), rpm s/deg).
PID_GRID = {
    "kp": np.geomspace(2.0, 80.0, 12),
    "ki": np.array([0.0, 2.0, 5.0, 10.0, 20.0, 40.0, 80.0, 160.0]),
    "kd": np.geomspace(1.0, 40.0, 12),
}
#: Grid of the damped fuzzy variant's rate gain T_d (s).
RATE_GRID_S = np.round(np.geomspace(0.05, 2.0, 25), 4)
#: Grid of its input scaling factor G_e (dimensionless).
INPUT_GAIN_GRID = np.round(np.geomspace(0.1, 1.0, 11), 4)


def itae(trace) -> np.ndarray:
    """∫ t (|theta| + |phi|) dt, deg s², per batch entry (rectangle rule on plant steps)."""
    t = trace.t_s[:, None]
    err = np.abs(trace.theta_deg) + np.abs(trace.phi_deg)
    err = np.where(np.isfinite(err), err, 1e9)
    dt = np.diff(trace.t_s, prepend=trace.t_s[0])[:, None]
    return np.sum(t * err * dt, axis=0)


def _cost(make_controller, cfg, batch, disturbances=("step", "arm")):
    """Sum of ITAE over the disturbances; metrics of the step run."""
    total = np.zeros(batch)
    met = None
    for disturbance in disturbances:
        with np.errstate(all="ignore"):
            tr = run_closed_loop(make_controller(), cfg, disturbance, batch=batch)
        total += itae(tr)
        if disturbance == "step":
            met = metrics(tr)
    return total, met


def tune_pid(cfg: ClosedLoopConfig | None = None, disturbances=("step", "arm")):
    cfg = cfg or ClosedLoopConfig()
    kp, ki, kd = np.meshgrid(PID_GRID["kp"], PID_GRID["ki"], PID_GRID["kd"], indexing="ij")
    kp, ki, kd = kp.ravel(), ki.ravel(), kd.ravel()
    cost, met = _cost(lambda: PidController(PidGains(kp, ki, kd)), cfg, kp.size, disturbances)
    best = int(np.argmin(cost))
    return PidGains(float(kp[best]), float(ki[best]), float(kd[best])), {
        "itae_sum": float(cost[best]),
        **{k: float(v[best]) for k, v in met.items()},
        "grid_points": int(kp.size),
    }


def tune_fuzzy_rate(spec, cfg: ClosedLoopConfig | None = None, disturbances=("step", "arm")):
    cfg = cfg or ClosedLoopConfig()
    td, ge = np.meshgrid(RATE_GRID_S, INPUT_GAIN_GRID, indexing="ij")
    td, ge = td.ravel(), ge.ravel()
    cost, met = _cost(
        lambda: FuzzyFloatController(spec, rate_gain_s=td, input_gain=ge),
        cfg,
        td.size,
        disturbances,
    )
    best = int(np.argmin(cost))
    return (float(td[best]), float(ge[best])), {
        "itae_sum": float(cost[best]),
        **{k: float(v[best]) for k, v in met.items()},
        "grid_points": int(td.size),
    }


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    dist = ("step",) if "--step-only" in argv else ("step", "arm")
    argv = [a for a in argv if a != "--step-only"]
    what = argv[0] if argv else "pid"
    if what == "pid":
        gains, info = tune_pid(disturbances=dist)
        print(gains, info)
    elif what == "fuzzy-rate":
        from octofuzz.golden.spec_loader import load_spec

        (td, ge), info = tune_fuzzy_rate(
            load_spec(argv[1] if len(argv) > 1 else "paper-rate"), disturbances=dist
        )
        print(f"rate_gain_s = {td}, input_gain = {ge}", info)
    else:
        usage = "usage: python -m octofuzz.flight.tune [--step-only] [pid|fuzzy-rate [SPEC]]"
        print(usage, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
