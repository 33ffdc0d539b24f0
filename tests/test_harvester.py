# SPDX-License-Identifier: MIT
"""octofuzz.harvester.model: equations 1-2 on hand-worked cases, geometry, budget, spec errors,
CLI."""

import json
import math
from dataclasses import replace

import pytest

from octofuzz import cli
from octofuzz.golden.errors import SpecError, UserError
from octofuzz.golden.spec_source import KIND_DIRS
from octofuzz.harvester import model as h

PAPER_TOML = KIND_DIRS["harvester"] / "harvester-paper.toml"


@pytest.fixture(scope="module")
def paper():
    return h.load_harvester_spec("harvester-paper")


# ------------------------------------------------------------------ equation 1


def test_eq1_hand_case():
    # N = 1000, f = 50 Hz -> omega = 100 pi, A = 1e-4 m^2, B = 10 uT, mu_r = 1000:
    # 1000 * 1e-4 = 0.1; * 1e-5 = 1e-6; * 1000 = 1e-3; * 100 pi = 0.1 pi = 0.3141593 V.
    v = h.induced_voltage_V(
        turns=1000,
        omega_rad_s=h.angular_frequency_rad_s(50.0),
        cross_section_m2=1e-4,
        flux_density_T=1e-5,
        relative_permeability=1000.0,
    )
    assert float(v) == pytest.approx(0.1 * math.pi, rel=1e-12)


def test_eq1_paper_case_gives_481_8_mV(paper):
    # 40000 * 5e-6 = 0.2; * 2300 = 460; * 3.334e-6 = 1.53364e-3; * 314.159265 = 0.4818074 V.
    rep = h.evaluate(paper)
    assert rep.voltage_V == pytest.approx(0.4818074, rel=1e-6)
    assert round(rep.voltage_V * 1e3, 1) == 481.8


def test_eq1_solved_for_area():
    # 0.4818 / (40000 * 100 pi * 5e-6 * 2300) = 0.4818 / 144513.26 = 3.33395e-6 m^2 (50 Hz);
    # 0.4818 / (40000 * 120 pi * 5e-6 * 2300) = 0.4818 / 173415.91 = 2.77829e-6 m^2 (60 Hz).
    a50 = h.cross_section_for_voltage_m2(
        0.4818,
        turns=40000,
        omega_rad_s=100 * math.pi,
        flux_density_T=5e-6,
        relative_permeability=2300,
    )
    a60 = h.cross_section_for_voltage_m2(
        0.4818,
        turns=40000,
        omega_rad_s=120 * math.pi,
        flux_density_T=5e-6,
        relative_permeability=2300,
    )
    assert a50 == pytest.approx(3.33395e-6, rel=1e-5)
    assert a60 == pytest.approx(2.77829e-6, rel=1e-5)


# ------------------------------------------------------------------ equation 2


def test_eq2_hand_case():
    # V = 2 V, R = 100 ohm: P = 4 / 400 = 0.01 W; Vol = 1 cm^3 = 1e-6 m^3 -> D = 1e4 W/m^3
    # (= 10 mW/cm^3).
    assert float(h.matched_load_power_W(2.0, 100.0)) == pytest.approx(0.01, rel=1e-12)
    assert float(h.power_density_W_per_m3(2.0, 100.0, 1e-6)) == pytest.approx(1e4, rel=1e-12)


def test_paper_case_resistance_power_density(paper):
    # A = 3.334e-6 m^2, circle: perimeter = sqrt(4 pi A) = sqrt(4.18965e-5) = 6.47275e-3 m;
    # wire = 40000 * 6.47275e-3 = 258.910 m; R = 1.11 * 258.910 = 287.390 ohm.
    # P = 0.4818074^2 / (4 * 287.390) = 0.2321383 / 1149.56 = 2.01937e-4 W.
    # Vol = 3.334e-6 * 0.4 = 1.3336e-6 m^3 -> D = 151.42 W/m^3 = 0.15142 mW/cm^3, not 0.34.
    rep = h.evaluate(paper)
    assert rep.winding.wire_length_m == pytest.approx(258.910, rel=1e-5)
    assert rep.winding.resistance_ohm == pytest.approx(287.390, rel=1e-5)
    assert rep.power_W == pytest.approx(2.01937e-4, rel=1e-5)
    assert rep.winding.volume_m3 == pytest.approx(1.3336e-6, rel=1e-9)
    assert rep.density_W_per_m3 * 1e-3 == pytest.approx(0.15142, rel=1e-4)


def test_no_consistent_reading_reaches_0_34(paper):
    # Best reading, 60 Hz: A = 2.77829e-6, perimeter = sqrt(4 pi A) = 5.90874e-3 m,
    # R = 1.11 * 40000 * 5.90874e-3 = 262.348 ohm, Vol = 1.111316e-6 m^3,
    # D = (0.4818^2 / 4) / (262.348 * 1.111316e-6) = 0.0580328 / 2.91551e-4 = 199.05 W/m^3.
    cands = h.paper_candidates(paper)
    assert len(cands) == 2 * 2 * 2 * 2 * 2
    best = cands[0]
    assert (best.frequency_Hz, best.permeability, best.shape) == (60.0, "relative", "circle")
    assert (best.turn_length, best.volume) == ("core_perimeter", "core")
    assert best.density_mW_per_cm3 == pytest.approx(0.19905, rel=1e-4)
    assert all(abs(c.density_mW_per_cm3 - 0.34) > 0.1 for c in cands)


# -------------------------------------------------------------------- geometry


def _core(**kw):
    base = dict(
        material="x",
        relative_permeability=1000.0,
        conductivity_S_per_m=0.0,
        saturation_flux_density_T=0.5,
        density_kg_per_m3=5000.0,
        shape="circle",
        cross_section_m2=math.pi * 1e-6,
        length_m=0.4,
        air_gap_mm=0.0,
    )
    base.update(kw)
    return h.CoreSpec(**base)


def _coil(**kw):
    base = dict(
        turns=1000,
        wire_diameter_mm=0.1,
        wire_resistance_ohm_per_m=1.11,
        wire_density_kg_per_m3=8000.0,
        turn_length="core_perimeter",
        volume="core",
    )
    base.update(kw)
    return h.CoilSpec(**base)


def test_single_layer_wire_length_circle_and_square():
    # circle of radius 1 mm: perimeter 2 pi mm; 1000 turns -> 6.28319 m; R = 6.97434 ohm.
    w = h.winding(_core(), _coil())
    assert w.core_width_m == pytest.approx(2e-3, rel=1e-12)
    assert w.wire_length_m == pytest.approx(2 * math.pi, rel=1e-12)
    assert w.resistance_ohm == pytest.approx(1.11 * 2 * math.pi, rel=1e-12)
    assert w.volume_m3 == pytest.approx(math.pi * 1e-6 * 0.4, rel=1e-12)
    # square 2 mm x 2 mm: perimeter 8 mm; 100 turns -> 0.8 m; R = 0.888 ohm.
    w = h.winding(_core(shape="square", cross_section_m2=4e-6), _coil(turns=100))
    assert w.wire_length_m == pytest.approx(0.8, rel=1e-12)
    assert w.resistance_ohm == pytest.approx(0.888, rel=1e-12)


def test_layered_winding_by_hand():
    # core radius 1 mm, 1 mm long, wire 0.5 mm: 2 turns per layer; 5 turns -> layers 2, 2, 1,
    # build 1.5 mm. Turn radii 1.25, 1.75, 2.25 mm: wire = 2 pi (2*1.25 + 2*1.75 + 2.25) mm
    # = 2 pi * 8.25 mm = 51.8363 mm. Envelope radius 2.5 mm: pi * 6.25e-6 * 1e-3 m^3.
    # Copper: 51.8363e-3 m * pi * (0.25e-3)^2 m^2 = 51.8363e-3 * 1.963495e-7 = 1.017803e-8 m^3,
    # * 8000 kg/m^3 = 8.14242e-5 kg.
    core = _core(length_m=1e-3)
    coil = _coil(turns=5, wire_diameter_mm=0.5, turn_length="layered_mean", volume="coil_envelope")
    w = h.winding(core, coil)
    assert (w.turns_per_layer, w.layers) == (2, 3)
    assert w.build_m == pytest.approx(1.5e-3, rel=1e-12)
    assert w.wire_length_m == pytest.approx(2 * math.pi * 8.25e-3, rel=1e-12)
    assert w.volume_m3 == pytest.approx(math.pi * 6.25e-6 * 1e-3, rel=1e-12)
    assert w.copper_mass_kg == pytest.approx(8.14242e-5, rel=1e-5)


def test_inductance_hand_case():
    # mu_0 * 1000 * 100^2 * 1e-4 / 0.1 = 1.2566371e-3 * 1e4 * 1e-3 = 1.2566371e-2 H.
    core = _core(cross_section_m2=1e-4, length_m=0.1)
    assert h.coil_inductance_H(core, _coil(turns=100)) == pytest.approx(1.2566371e-2, rel=1e-7)


# ---------------------------------------------------------------- line field


def test_three_phase_field_under_middle_phase_by_hand():
    # Point a distance d = 4 m under the middle of a flat line, spacing s = 3 m, 1 A per phase:
    # r^2 = s^2 + d^2 = 25. Balanced phasors a0 + a2 = -a1, so
    # |Bx| = mu0/2pi * s^2 / (d r^2) = 2e-7 * 9/100 = 1.8e-8 T,
    # |By| = mu0/2pi * s |a0 - a2| / r^2 = 2e-7 * 3 sqrt(3) / 25 = 4.156922e-8 T,
    # |B| = sqrt(1.8^2 + 4.156922^2) e-8 = sqrt(20.52) e-8 = 4.529901e-8 T per A.
    # Scaled to 45.29901 uT at that point the current must be 1000 A.
    line = h.LineSpec(
        conductor_height_m=10.0,
        phase_spacing_m=3.0,
        reference_height_m=6.0,
        reference_field_uT=45.29901,
    )
    assert h.line_current_for_reference_A(line) == pytest.approx(1000.0, rel=1e-6)
    # 1 m lower (d = 5, r^2 = 34): |Bx| = 2e-7*9/170 = 1.058824e-8, |By| = 2e-7*3sqrt3/34
    # = 3.056560e-8; |B| = 3.234759e-8 T/A -> 32.34759 uT at 1000 A.
    assert float(h.line_field_uT(5.0, line)) == pytest.approx(32.34759, rel=1e-5)


# -------------------------------------------------------------- energy budget


def _airframe(**kw):
    base = dict(
        mass_kg=400.0 / 9.80665,
        payload_kg=0.0,
        rotors=4,
        rotor_max_thrust_kg=50.0,
        propeller_diameter_m=2.0 / math.sqrt(math.pi),
        figure_of_merit=0.8,
        drive_efficiency=0.5,
        air_density_kg_per_m3=2.0,
    )
    base.update(kw)
    return h.AirframeSpec(**base)


def test_hover_power_hand_case():
    # 400 N over 4 rotors = 100 N each; disk 1 m^2, rho 2: sqrt(2*2*1) = 2;
    # ideal 100^1.5 / 2 = 500 W per rotor, 2000 W total; / (0.8 * 0.5) = 5000 W.
    assert h.hover_power_W(_airframe()) == pytest.approx(5000.0, rel=1e-12)


def test_battery_energy_and_flight_time_gain():
    # 2 packs * 10 Ah * 6 cells * 3.7 V * 0.8 = 355.2 Wh = 1 278 720 J.
    bat = h.BatterySpec(
        packs=2, capacity_mAh=10000.0, cells_in_series=6, cell_nominal_V=3.7, usable_fraction=0.8
    )
    assert h.usable_energy_J(bat) == pytest.approx(1_278_720.0, rel=1e-12)
    # E = 3600 J at 100 W: 36 s. With 1 W harvested: 3600/99 = 36.3636 s, gain 36/99 s.
    assert h.flight_time_gain_s(3600.0, 100.0, 1.0) == pytest.approx(36 / 99, rel=1e-12)
    # Same harvest, but the harvesters' mass raises hover to 102 W: 3600/101 - 36 = -36/101 s.
    assert h.flight_time_gain_s(3600.0, 100.0, 1.0, hover_with_harvesters_W=102.0) == pytest.approx(
        -36 / 101, rel=1e-12
    )


def test_paper_budget_gain_is_tiny_and_net_negative(paper):
    rep = h.evaluate(paper)
    # 8 harvesters * 0.2019 mW = 1.615 mW against kilowatts of hover: well under a millisecond.
    assert rep.total_power_W == pytest.approx(8 * 2.01937e-4, rel=1e-5)
    assert 0.0 < rep.flight_time_gain_s < 1e-3
    assert rep.net_flight_time_gain_s < 0.0


# ------------------------------------------------------------- spec and errors


def _write_without(tmp_path, needle):
    text = PAPER_TOML.read_text()
    lines = [ln for ln in text.splitlines() if not ln.startswith(needle)]
    assert len(lines) == len(text.splitlines()) - 1
    path = tmp_path / "h.toml"
    path.write_text("\n".join(lines) + "\n")
    return path


def test_missing_parameter_is_one_line(tmp_path):
    path = _write_without(tmp_path, "turns = 40000 ")  # [coil], not [paper]
    with pytest.raises(SpecError) as exc:
        h.load_harvester_spec(path)
    assert str(exc.value) == f"{path}: coil.turns: missing (number of turns N)"


def test_missing_cross_section_is_one_line(tmp_path):
    path = _write_without(tmp_path, "cross_section_m2 =")
    with pytest.raises(SpecError) as exc:
        h.load_harvester_spec(path)
    assert str(exc.value) == f"{path}: core.cross_section_m2: missing (core cross-section A, m^2)"


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ("turns = 40000 ", "turn = 3\nturns = 40000 ", "coil.turn: unknown key (allowed: turns, "),
        ("[line]", "[lines]\nx = 1\n[line]", "lines: unknown table (allowed: core, "),
        ("turns = 40000 ", "turns = 10000000000 ", "coil.turns: must be in [1, 1e+09]"),
        ("length_m = 0.40", "length_m = 1e300", "core.length_m: must be <= 1e+12"),
    ],
)
def test_spec_unknown_keys_and_extreme_numbers_are_refused(tmp_path, old, new, message):
    path = tmp_path / "h.toml"
    text = PAPER_TOML.read_text()
    assert old in text
    path.write_text(text.replace(old, new, 1))
    with pytest.raises(SpecError) as exc:
        h.load_harvester_spec(path)
    assert str(exc.value).startswith(f"{path}: {message}")


def test_spec_field_beyond_saturation_rejected(tmp_path):
    path = tmp_path / "h.toml"
    text = PAPER_TOML.read_text().replace("flux_density_uT = 5.0", "flux_density_uT = 1e4")
    path.write_text(text)
    with pytest.raises(SpecError, match=r"field\.flux_density_uT: 10000 uT would put 23 T"):
        h.load_harvester_spec(path)


@pytest.mark.parametrize(
    "turns, message",
    [
        (0, "--turns: the number of turns must be >= 1, got 0"),
        (-5, "--turns: the number of turns must be >= 1, got -5"),
    ],
)
def test_bad_turns(paper, turns, message):
    with pytest.raises(UserError) as exc:
        h.with_overrides(paper, turns=turns)
    assert str(exc.value) == message


def test_field_limits(paper):
    # 0.45 T / 2300 = 195.65 uT is the largest field the linear eq. 1 covers.
    assert h.max_linear_field_uT(paper) == pytest.approx(195.652, rel=1e-5)
    with pytest.raises(UserError, match="the field must be > 0 uT"):
        h.with_overrides(paper, field_uT=-1.0)
    with pytest.raises(UserError, match="beyond its 0.45 T saturation"):
        h.with_overrides(paper, field_uT=200.0)
    # 10 uT doubles the voltage (eq. 1 is linear in B): 2 * 0.4818074 V.
    assert h.evaluate(h.with_overrides(paper, field_uT=10.0)).voltage_V == pytest.approx(
        0.9636148, rel=1e-6
    )


# ------------------------------------------------------------------------ CLI


def test_cli_prints_paper_case(capsys):
    assert cli.main(["harvester"]) == 0
    out = capsys.readouterr().out
    assert "481.8 mV" in out
    assert "0.151 mW/cm^3" in out


def test_cli_json_keys(capsys):
    assert cli.main(["harvester", "--json", "--turns", "20000"]) == 0
    data = json.loads(capsys.readouterr().out)
    for key in (
        "voltage_mV",
        "resistance_ohm",
        "power_mW",
        "density_mW_per_cm3",
        "flight_time_gain_s",
    ):
        assert key in data
    # Half the turns: half the voltage (240.9 mV) and half the resistance (143.695 ohm).
    assert data["voltage_mV"] == pytest.approx(240.9037, rel=1e-5)
    assert data["resistance_ohm"] == pytest.approx(143.695, rel=1e-5)


@pytest.mark.parametrize(
    "argv, fragment",
    [
        (["--turns", "0"], "--turns: 0: number of turns must be in [1, 10000000]"),
        (["--turns", "-3"], "--turns: -3: number of turns must be in [1, 10000000]"),
        (["--turns", "4.5"], "--turns: '4.5' is not a whole number"),
        (["--field-uT", "1e6"], "--field-uT: 1e+06 uT would put 2.3e+03 T in the core"),
        (["--field-uT", "abc"], "--field-uT: 'abc' is not a number"),
        (["--field-uT", "nan"], "--field-uT: 'nan': must be a finite number"),
    ],
)
def test_cli_errors_one_line_exit_2(capsys, argv, fragment):
    assert cli.main(["harvester", *argv]) == 2
    err = capsys.readouterr().err
    assert err.startswith("octofuzz: error: " + fragment)
    assert err.count("\n") == 1


@pytest.mark.slow
def test_cli_writes_plots(tmp_path, capsys):
    assert cli.main(["harvester", "--plot", str(tmp_path)]) == 0
    for name in ("fig3_voltage_vs_turns.png", "voltage_vs_field.png"):
        assert (tmp_path / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_with_overrides_keeps_other_fields(paper):
    spec = h.with_overrides(paper, turns=123)
    assert spec.coil.turns == 123
    assert replace(spec, coil=paper.coil) == paper
