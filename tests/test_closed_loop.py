# SPDX-License-Identifier: MIT
"""Closed loop: metrics by hand, config errors, the paper's controller vs the damped variant."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from octofuzz.cli import main
from octofuzz.flight.closed_loop import (
    ClosedLoopConfig,
    Measurement,
    Trace,
    load_closed_loop_config,
    metrics,
    run_closed_loop,
    settling_time,
)
from octofuzz.flight.controllers import (
    PID_PAPER_TUNED,
    FuzzyFloatController,
    PidController,
    PidGains,
)
from octofuzz.golden.errors import ConfigError
from octofuzz.golden.spec_loader import load_spec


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


@pytest.mark.slow
def test_paper_controller_without_rate_term_diverges_on_table4_step():
    ctrl = FuzzyFloatController(load_spec("paper"))
    met = metrics(run_closed_loop(ctrl, SHORT, "step"))
    assert np.isnan(met["settling_s"][0])
    assert met["diverged_s"][0] < SHORT.t_end_s  # left the +-45 deg small-angle domain


@pytest.mark.slow
def test_damped_variant_and_pid_settle_table4_step():
    ctrl = FuzzyFloatController(
        load_spec("paper-rate"), rate_gain_s=SHORT.rate_gain_s, input_gain=SHORT.input_gain
    )
    met = metrics(run_closed_loop(ctrl, SHORT, "step"))
    assert 0.0 < met["settling_s"][0] < 2.0
    met = metrics(run_closed_loop(PidController(PID_PAPER_TUNED), SHORT, "step"))
    assert 0.0 < met["settling_s"][0] < SHORT.t_end_s


@pytest.mark.slow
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


def _measurement(theta, phi, q, p):
    arr = lambda v: np.array([float(v)])  # noqa: E731
    return Measurement(
        t_s=0.0, theta_deg=arr(theta), phi_deg=arr(phi), q_deg_s=arr(q), p_deg_s=arr(p)
    )


def test_damped_error_is_e_plus_td_times_edot_by_hand():
    # theta = 2 deg, q = 10 deg/s: e = -2, de/dt = -10; T_d = 0.5 s, G_e = 0.3
    # s = G_e (e + T_d de/dt) = 0.3 (-2 - 5) = -2.1 (e - T_d de/dt would give +0.9)
    # phi = -1 deg, p = -4 deg/s: e = 1, de/dt = 4: s = 0.3 (1 + 2) = 0.9
    ctrl = FuzzyFloatController(load_spec("paper-rate"), rate_gain_s=0.5, input_gain=0.3)
    s = ctrl.inputs(_measurement(theta=2.0, phi=-1.0, q=10.0, p=-4.0))
    assert ctrl.spec.input_names == ("s_theta", "s_phi")
    np.testing.assert_allclose(s[0], [-2.1, 0.9], rtol=0, atol=1e-12)


def _trace(t, theta, phi, disturbance, onset=0.0):
    n = len(t)
    col = lambda v: np.asarray(v, dtype=float)[:, None]  # noqa: E731
    zeros = np.zeros((n, 1))
    return Trace(
        t_s=np.asarray(t, dtype=float),
        theta_deg=col(theta),
        phi_deg=col(phi),
        q_deg_s=zeros,
        p_deg_s=zeros,
        eta_theta_deg=zeros,
        eta_phi_deg=zeros,
        drpm=np.zeros((n, 1, 8)),
        cmd_drpm=np.zeros((0, 1, 8)),
        control_period_s=0.005,
        onset_s=onset,
        disturbance=disturbance,
    )


def test_two_percent_band_on_exponential_decays():
    # theta = 3.2 e^(-t/1 s), phi = -1.7 e^(-t/0.5 s): |x| < 2 % of the step from t = tau ln 50
    t = np.arange(0, 8.0 + 1e-9, 0.001)
    met = metrics(_trace(t, 3.2 * np.exp(-t), -1.7 * np.exp(-t / 0.5), "step"))
    assert met["band_2pct_theta_deg"][0] == pytest.approx(0.064)
    assert met["band_2pct_phi_deg"][0] == pytest.approx(0.034)
    assert met["settling_2pct_theta_s"][0] == pytest.approx(np.log(50.0), abs=0.0011)
    assert met["settling_2pct_phi_s"][0] == pytest.approx(0.5 * np.log(50.0), abs=0.0011)
    # the 0.1 deg band on the larger of the two: 3.2 e^-t < 0.1 from t = ln 32
    assert met["settling_s"][0] == pytest.approx(np.log(32.0), abs=0.0011)


def test_two_percent_band_of_the_peak_after_an_onset():
    # theta: 0 until the onset (0.5 s), up to 2 deg 1 s later, linear back to 0 at +3 s:
    # band 0.04 deg, reached for good at 1 + 2 (1 - 0.02) = 2.96 s after the onset
    t = np.arange(0, 6.0 + 1e-9, 0.001)
    s = t - 0.5
    theta = np.where(s < 0, 0.0, np.where(s < 1, 2 * s, np.clip(2 - (s - 1), 0, None)))
    met = metrics(_trace(t, theta, 0.5 * theta, "arm", onset=0.5))
    assert met["band_2pct_theta_deg"][0] == pytest.approx(0.04)
    assert met["band_2pct_phi_deg"][0] == pytest.approx(0.02)
    assert met["settling_2pct_theta_s"][0] == pytest.approx(2.96, abs=0.0011)
    assert met["settling_2pct_phi_s"][0] == pytest.approx(2.96, abs=0.0011)


def _run_json(capsys, *argv):
    code = main(["sim", "closed-loop", *argv, "--json"])
    assert code == 0
    return json.loads(capsys.readouterr().out)


@pytest.mark.slow
def test_cli_json_gives_diverged_s_of_a_diverging_run(capsys):
    obj = _run_json(capsys, "--controller", "fuzzy", "--disturbance", "step", "--t-end", "4")
    assert obj["settling_s"] is None and obj["settling_2pct_theta_s"] is None
    # independently: the same run with the limit at 90 deg passes 45 deg at the same time
    cfg = dataclasses.replace(SHORT, diverged_deg=90.0)
    tr = run_closed_loop(FuzzyFloatController(load_spec("paper")), cfg, "step")
    worst = np.maximum(np.abs(tr.theta_deg[:, 0]), np.abs(tr.phi_deg[:, 0]))
    first = tr.t_s[np.argmax(worst > 45.0)]
    assert obj["diverged_s"] == pytest.approx(first, abs=1e-9)
    assert 0.0 < obj["diverged_s"] < 4.0


def _constant_error_pid(kp, ki, *, anti_windup, steps, theta_deg=-3.0):
    pid = PidController(PidGains(kp, ki, 0.0), anti_windup=anti_windup)
    pid.reset(batch=1, period_s=0.005)
    integral = []
    for _ in range(steps):
        pid(_measurement(theta=theta_deg, phi=0.0, q=0.0, p=0.0))
        integral.append(pid.integral[0, 1])  # pitch axis
    return np.array(integral)


def test_anti_windup_stops_the_integral_while_the_rotors_slew():
    # e = +3 deg held, kp e = 60 rpm: rotors 1R/1L get 60 cos 22.5° = 55.43 rpm, reached
    # at 12 rad/s^2 = 0.5730 rpm per 5 ms only after 55.43 / 0.5730 = 96.75 -> 97 steps
    plain = _constant_error_pid(20.0, 40.0, anti_windup=False, steps=400)
    np.testing.assert_allclose(plain, 3.0 * 0.005 * np.arange(1, 401))  # e T per step
    held = _constant_error_pid(20.0, 40.0, anti_windup=True, steps=400)
    assert np.all(held[:97] == 0.0)
    # caught up: the integral adds 40 x 0.015 x 0.924 = 0.55 rpm per step to the rotors,
    # less than their slew, so from here it integrates every step
    np.testing.assert_allclose(held[97:], 3.0 * 0.005 * np.arange(1, 304))


def test_anti_windup_holds_the_integral_at_the_1050_rpm_clip():
    # kp e = 3000 rpm > 1050 rpm: the rotors never deliver it, the integral never grows
    held = _constant_error_pid(1000.0, 40.0, anti_windup=True, steps=2500)
    assert np.all(held == 0.0)


@pytest.mark.slow
def test_cli_json_keys_and_out_files(capsys, tmp_path):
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
    assert set(obj) == {
        "settling_s",
        "overshoot_deg",
        "peak_drpm",
        "diverged_s",
        "settling_2pct_theta_s",
        "settling_2pct_phi_s",
        "band_2pct_theta_deg",
        "band_2pct_phi_deg",
    }
    assert obj["diverged_s"] is None
    from octofuzz.golden.atomic_write import FOLDER_MARKER  # marks a folder a later run may replace

    assert {p.name for p in (tmp_path / "o").iterdir()} == {
        # octofuzz.golden.atomic_write.FOLDER_MARKER: the folder is one whole run
        ".octofuzz-output",
        "timeseries.csv",
        "plot.png",
        "metrics.json",
        FOLDER_MARKER,
    }


def test_cli_bad_config_is_one_line_exit_2(capsys, tmp_path):
    bad = tmp_path / "x.toml"
    bad.write_text("[nope]\n")
    code = main(
        ["sim", "closed-loop", "--controller", "pid", "--disturbance", "step", "--config", str(bad)]
    )
    err = capsys.readouterr().err
    assert code == 2 and err.startswith("octofuzz: error: ") and err.count("\n") == 1


@pytest.mark.slow
def test_report_has_the_2pct_column_and_names_the_like_for_like_pair(tmp_path, monkeypatch):
    import octofuzz.flight.report as report

    rows = tuple(r for r in report.ROWS if r[1] in ("pid", "pd"))
    monkeypatch.setattr(report, "ROWS", rows)
    cfg = dataclasses.replace(ClosedLoopConfig(), t_end_s=1.5)
    text, results = report.build_report(cfg, tmp_path, include_rtl=False)
    assert "| settling 0.1° (s) | settling 2 % θ / φ (s) |" in text
    assert "Like for like: *PD (tuned on step)* against *fuzzy float, paper-rate*" in text
    assert "a hypothesis" in text
    pd_step = next(r for r in results if r["controller"] == "pd" and r["disturbance"] == "step")
    assert pd_step["band_2pct_theta_deg"] == pytest.approx(0.064)
    line = next(ln for ln in text.splitlines() if ln.startswith("| PD (tuned on step) | step |"))
    s = pd_step
    assert f"| {s['settling_2pct_theta_s']:.3f} / {s['settling_2pct_phi_s']:.3f} |" in line
    saved = json.loads((tmp_path / "summary.json").read_text())
    assert {r["controller"] for r in saved} == {"pid", "pd"}
