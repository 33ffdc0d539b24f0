# SPDX-License-Identifier: MIT
"""Closed loop: metrics by hand, config errors, the paper's controller vs the damped variant."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from golden.errors import ConfigError
from golden.spec_loader import load_spec
from octofuzz.cli import main
from sim.closed_loop import (
    ClosedLoopConfig,
    load_closed_loop_config,
    metrics,
    run_closed_loop,
    settling_time,
)
from sim.closed_loop_controllers import PID_PAPER_TUNED, FuzzyFloatController, PidController


def test_settling_time_by_hand():
    t = np.arange(10.0)
    a = np.array([5, 3, 0.2, 0.05, 0.2, 0.05, 0.01, 0, 0, 0])[:, None]
    assert settling_time(t, a)[0] == 5.0  # last sample >= 0.1 deg is t = 4
    assert settling_time(t, a, onset_s=2.0)[0] == 3.0
    assert np.isnan(settling_time(t, a[::-1])[0])  # outside at the end: not settled
    b = a.copy()
    b[-1] = np.nan  # diverged and stopped
    assert np.isnan(settling_time(t, b)[0])


def test_config_file_overrides_and_errors(tmp_path):
    good = tmp_path / "cl.toml"
    good.write_text("[loop]\nt_end_s = 2.5\n[plant]\ndt_s = 0.0005\n")
    cfg = load_closed_loop_config(good)
    assert cfg.t_end_s == 2.5 and cfg.plant.dt_s == 0.0005 and cfg.substeps == 10
    bad = tmp_path / "bad.toml"
    bad.write_text("[plant]\nrotor_mass = 1.0\n")
    with pytest.raises(ConfigError, match=r"bad.toml: plant.rotor_mass: unknown key"):
        load_closed_loop_config(bad)
    bad.write_text("[loop]\ncontrol_period_s = 0.0033\n")
    with pytest.raises(ConfigError, match=r"loop.control_period_s: must be a whole multiple"):
        load_closed_loop_config(bad)


SHORT = dataclasses.replace(ClosedLoopConfig(), t_end_s=4.0)


def test_paper_controller_without_rate_term_diverges_on_table4_step():
    ctrl = FuzzyFloatController(load_spec("paper"))
    met = metrics(run_closed_loop(ctrl, SHORT, "step"))
    assert np.isnan(met["settling_s"][0])
    assert met["diverged_s"][0] < SHORT.t_end_s  # left the +-45 deg small-angle domain


def test_damped_variant_and_pid_settle_table4_step():
    ctrl = FuzzyFloatController(
        load_spec("paper-rate"), rate_gain_s=SHORT.rate_gain_s, input_gain=SHORT.input_gain
    )
    met = metrics(run_closed_loop(ctrl, SHORT, "step"))
    assert 0.0 < met["settling_s"][0] < 2.0
    met = metrics(run_closed_loop(PidController(PID_PAPER_TUNED), SHORT, "step"))
    assert 0.0 < met["settling_s"][0] < SHORT.t_end_s


def test_pid_integral_rejects_the_arm_but_damped_fuzzy_keeps_an_offset():
    cfg = dataclasses.replace(ClosedLoopConfig(), t_end_s=6.0)
    pid = run_closed_loop(PidController(PID_PAPER_TUNED), cfg, "arm")
    assert max(abs(pid.theta_deg[-1, 0]), abs(pid.phi_deg[-1, 0])) < 0.1
    fz = run_closed_loop(
        FuzzyFloatController(
            load_spec("paper-rate"), rate_gain_s=cfg.rate_gain_s, input_gain=cfg.input_gain
        ),
        cfg,
        "arm",
    )
    # no integral action: a steady torque needs a steady error (front-right arm: theta, phi > 0)
    assert fz.theta_deg[-1, 0] > 0.5 and fz.phi_deg[-1, 0] > 0.5


def test_cli_json_has_the_three_keys(capsys, tmp_path):
    code = main(
        [
            "sim",
            "closed-loop",
            "--controller",
            "pid",
            "--disturbance",
            "step",
            "--t-end",
            "2",
            "--json",
            "--out",
            str(tmp_path / "o"),
        ]
    )
    assert code == 0
    obj = json.loads(capsys.readouterr().out)
    assert set(obj) == {"settling_s", "overshoot_deg", "peak_drpm"}
    assert {p.name for p in (tmp_path / "o").iterdir()} == {
        ".octofuzz-output",  # golden.atomic_write.FOLDER_MARKER: the folder is one whole run
        "timeseries.csv",
        "plot.png",
        "metrics.json",
    }


def test_cli_bad_config_is_one_line_exit_2(capsys, tmp_path):
    bad = tmp_path / "x.toml"
    bad.write_text("[nope]\n")
    code = main(
        ["sim", "closed-loop", "--controller", "pid", "--disturbance", "step", "--config", str(bad)]
    )
    err = capsys.readouterr().err
    assert code == 2 and err.startswith("octofuzz: error: ") and err.count("\n") == 1
