# SPDX-License-Identifier: MIT
"""octofuzz.explore.sweep + ``octofuzz explore``: parameters, configs, resumable sweeps, Pareto,
budget.

Synthesis is replaced by a fake estimator (a fixed formula of the widths); grids are tiny."""

import csv
import os
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from octofuzz.cli import main
from octofuzz.explore import sweep as ex
from octofuzz.golden.errors import ConfigError, UserError
from octofuzz.golden.fixed import load_fixed_config
from octofuzz.golden.fixed.quant import quant_errors
from octofuzz.golden.spec_loader import load_spec

SPEC = load_spec("paper")
BASE, _ = ex.load_base_doc("paper-q")


def fake_estimate(calls=None):
    def estimate(config):
        if calls is not None:
            calls.append(config.name)
        w = sum(f.width for f in config.input_formats) + config.membership_format.width
        lut = 100 * w + config.samples + 10 * config.output_formats[0].width
        return {
            "lut": lut,
            "ff": lut // 2,
            "dsp48e1": w // 10,
            "ramb18": 0,
            "ramb36": 0,
            "carry4": 1,
            "fmax_mhz_est": 150.0,
            "latency": 20,
            "ii": 8,
            "lutram": 0,
            "logic_levels": 5,
        }

    return estimate


# ------------------------------------------------------------------ parameters and configs


def test_parse_vary_ranges_lists_and_steps():
    assert ex.parse_vary("input.width=8:11") == ex.Axis("input.width", (8, 9, 10, 11))
    assert ex.parse_vary("samples=16,32,64").values == (16, 32, 64)
    assert ex.parse_vary("membership.width=6:12:3").values == (6, 9, 12)
    assert ex.parse_vary("architecture=centroid,wavg").values == ("centroid", "wavg")


@pytest.mark.parametrize(
    "text, message",
    [
        ("input.wdth=8:9", "--vary input.wdth=8:9: unknown parameter 'input.wdth'"),
        ("input.width=9:8", "--vary input.width=9:8: expected LO:HI[:STEP] (inclusive)"),
        ("samples=16,x", "--vary samples=16,x: expected LO:HI[:STEP] (inclusive)"),
        ("rounding=half-down", "--vary rounding=half-down: 'half-down' is not one of"),
        ("samples", "--vary samples: expected NAME=VALUES"),
        ("samples=16,16", "--vary samples=16,16: a value is repeated"),
    ],
)
def test_parse_vary_refusals(text, message):
    with pytest.raises(UserError) as exc:
        ex.parse_vary(text)
    assert str(exc.value).startswith(message)


def test_parse_budget_units():
    assert ex.parse_budget("1rpm", SPEC) == ex.Budget(1.0, "rpm", "1rpm")
    b = ex.parse_budget("0.1%", SPEC)
    assert (b.value, b.unit) == (0.1, "%")
    assert b.limit(2100) == pytest.approx(2.1)  # 0.1 % of the paper's 2100 rpm range
    with pytest.raises(UserError, match=r"--budget 1krpm: unit 'krpm' is not the outputs' unit"):
        ex.parse_budget("1krpm", SPEC)
    with pytest.raises(UserError, match="expected a positive number and a unit"):
        ex.parse_budget("-1rpm", SPEC)
    with pytest.raises(UserError, match="expected a positive number and a unit"):
        ex.parse_budget("1", SPEC)


def test_variant_formats_follow_the_ranges():
    doc = ex.variant_doc(
        BASE, SPEC, {"input.width": 8, "membership.width": 7, "output.width": 14, "samples": 64}
    )
    # +-30 deg needs 5 integer bits -> 8 = 1 + 5 + 2; +-1050 rpm needs 11 -> 14 = 1 + 11 + 2
    assert doc["formats"]["input"] == "sQ5.2"
    assert doc["formats"]["output"] == "sQ11.2"
    assert doc["formats"]["membership"] == doc["formats"]["strength"] == "uQ1.6"
    assert doc["centroid"] == {"samples": 64, "lanes": 4}  # base lanes 4 divides 64
    # 4 does not divide 90: the largest divisor of 90 below it
    assert ex.variant_doc(BASE, SPEC, {"samples": 90})["centroid"]["lanes"] == 3
    assert BASE["formats"]["input"] == "sQ5.6"  # the base document is not modified


def test_variant_accumulators_are_the_exact_minimum():
    # paper-q8.toml (issue 3) has the same formats and hand-checked exact accumulator widths
    q8 = tomllib.loads(open("golden/configs/paper-q8.toml").read())
    doc = ex.variant_doc(
        BASE,
        SPEC,
        {"input.width": 8, "membership.width": 7, "output.width": 14, "samples": 64, "lanes": 4},
    )
    assert doc["accumulators"] == q8["accumulators"]
    for key in ("numerator_bits", "denominator_bits"):
        narrower = {
            **doc,
            "accumulators": {**doc["accumulators"], key: doc["accumulators"][key] - 1},
        }
        with pytest.raises(ConfigError, match=f"accumulators.{key}"):
            from octofuzz.golden.fixed.config import parse_fixed_config
            from octofuzz.golden.fixed.constants import build_constants

            build_constants(SPEC, parse_fixed_config(narrower, SPEC, label="t"))


def test_variant_refusals():
    with pytest.raises(ConfigError, match="strength uQ1.9 is finer than membership uQ1.5"):
        ex.variant_doc(BASE, SPEC, {"membership.width": 6, "strength.width": 10})
    with pytest.raises(ConfigError, match="samples/lanes apply to architecture 'centroid'"):
        ex.variant_doc(BASE, SPEC, {"architecture": "wavg", "samples": 64})
    with pytest.raises(ConfigError, match="4 bits cannot hold the range"):
        ex.variant_doc(BASE, SPEC, {"input.width": 4})


def test_combinations_order_and_count():
    combos = ex.combinations([ex.Axis("input.width", (8, 9)), ex.Axis("samples", (16, 32, 64))])
    assert len(combos) == 6
    assert combos[:2] == [{"input.width": 8, "samples": 16}, {"input.width": 8, "samples": 32}]
    with pytest.raises(UserError, match="given twice"):
        ex.combinations([ex.Axis("samples", (16,)), ex.Axis("samples", (32,))])


# ------------------------------------------------------------------ sweep, resume, selection

AXES = [
    ex.Axis("input.width", (8, 9)),
    ex.Axis("membership.width", (6, 7)),
    ex.Axis("samples", (32,)),
]


def _csv_rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def test_sweep_rows_match_quant_and_survive_an_interrupt(tmp_path):
    path = tmp_path / "sweep.csv"
    combos = ex.combinations(AXES)
    calls = []
    seen = []

    def stop_after_two(k, n, row):
        seen.append(k)
        if k == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        ex.sweep(
            SPEC,
            BASE,
            combos,
            csv_path=path,
            grid=5,
            estimate=fake_estimate(calls),
            progress=stop_after_two,
        )
    assert len(_csv_rows(path)) == 2 and len(calls) == 2  # both finished rows are on disk
    rows = ex.sweep(SPEC, BASE, combos, csv_path=path, grid=5, estimate=fake_estimate(calls))
    assert len(calls) == 4  # resumed: only the two missing points were measured
    on_disk = _csv_rows(path)
    assert [(int(r["input.width"]), int(r["membership.width"])) for r in on_disk] == [
        (8, 6),
        (8, 7),
        (9, 6),
        (9, 7),
    ]
    # each row's error is what octofuzz quant measures for that config
    config, _ = ex.make_config(SPEC, BASE, combos[3])
    q = quant_errors(SPEC, config, points_per_input=5)
    assert rows[3].max_abs["dW3L"] == pytest.approx(q.outputs[5].max_abs)
    assert float(on_disk[3]["dW3L_max"]) == pytest.approx(q.outputs[5].max_abs, rel=1e-5)
    assert rows[3].worst_max_pct == pytest.approx(q.worst_pct)
    assert int(on_disk[0]["lut"]) == 100 * (8 + 8 + 6) + 32 + 10 * 16


def test_sweep_records_invalid_points(tmp_path):
    rows = ex.sweep(
        SPEC,
        BASE,
        [{"membership.width": 6, "strength.width": 8}],
        csv_path=tmp_path / "s.csv",
        grid=3,
    )
    assert rows[0].status.startswith("invalid: strength uQ1.7 is finer")
    assert _csv_rows(tmp_path / "s.csv")[0]["status"] == rows[0].status


def _row(params, pct, lut=None, ok="yes"):
    r = ex.SweepRow(params=params, max_pct={"y": pct}, budget_ok=ok)
    if lut is not None:
        r.resources = {"lut": lut, "dsp48e1": 0}
    return r


def test_pareto_front_by_hand():
    a, b, c, d = (_row({}, 1.0, 100), _row({}, 0.5, 200), _row({}, 0.7, 300), _row({}, 0.2, 400))
    assert ex.pareto_front([c, d, a, b]) == [a, b, d]  # c costs more than b and is worse


def test_minimal_candidates_by_hand():
    p = [
        _row({"input.width": 8, "samples": 64}, 0),
        _row({"input.width": 9, "samples": 64}, 0),
        _row({"input.width": 10, "samples": 32}, 0),
        _row({"input.width": 8, "samples": 32}, 0, ok="no"),
    ]
    assert ex.minimal_candidates(p) == [p[0], p[2]]  # p[1] is wider than p[0] in every width


def test_device_cost():
    assert ex.device_cost({"lut": 532, "ff": 0, "dsp48e1": 22, "ramb18": 28}) == pytest.approx(
        0.01 + 0.1 + 0.1
    )


def test_budget_config_is_written_loads_and_meets_the_budget(tmp_path):
    budget = ex.parse_budget("1%", SPEC)
    combos = ex.combinations([ex.Axis("input.width", (8, 10)), ex.Axis("samples", (32, 64))])
    rows = ex.sweep(
        SPEC, BASE, combos, csv_path=tmp_path / "s.csv", grid=31, budget=budget, screen=7
    )
    assert {r.budget_ok for r in rows} == {"yes", "no"}  # the space straddles the budget
    cands = ex.minimal_candidates(rows)
    ex.add_estimates(SPEC, BASE, cands, fake_estimate())
    best = min(cands, key=lambda r: ex.device_cost(r.resources))
    _, doc = ex.make_config(SPEC, BASE, best.params)
    loaded = ex.write_config(tmp_path / "b.toml", doc, SPEC, ["test"])
    again = load_fixed_config(tmp_path / "b.toml", SPEC)
    assert again == loaded
    measured = quant_errors(SPEC, again, points_per_input=31)
    assert all(o.pct(o.max_abs) <= 1.0 for o in measured.outputs)
    assert (tmp_path / "b.toml").read_text().startswith("# SPDX-License-Identifier: MIT\n# test")


def test_screen_must_be_a_subgrid(tmp_path):
    with pytest.raises(UserError, match="--screen 8: .* multiple of"):
        ex.sweep(
            SPEC,
            BASE,
            [{}],
            csv_path=tmp_path / "s.csv",
            grid=31,
            budget=ex.parse_budget("1%", SPEC),
            screen=8,
        )


# ------------------------------------------------------------------ CLI (fake synthesis)


@pytest.fixture
def fake_synth(monkeypatch):
    import octofuzz.hw.estimate

    monkeypatch.setattr(octofuzz.hw.estimate, "estimator", lambda spec, **kw: fake_estimate())


def test_cli_sweep_writes_table_csv_and_pareto(tmp_path, fake_synth, capsys, monkeypatch):
    monkeypatch.setenv("OCTOFUZZ_PROGRESS", "1")  # stderr is no terminal here
    out = tmp_path / "ex"
    assert (
        main(
            [
                "explore",
                "--spec",
                "paper",
                "--vary",
                "input.width=8:9",
                "--vary",
                "samples=16,32",
                "--grid",
                "5",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    assert len(_csv_rows(out / "sweep.csv")) == 4
    assert (out / "pareto.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "| input.width | samples | config |" in (out / "sweep.md").read_text()
    assert "sweep [" in capsys.readouterr().err  # the progress bar


@pytest.mark.slow
def test_cli_budget_writes_a_loadable_config(tmp_path, fake_synth, capsys):
    out = tmp_path / "ex"
    assert (
        main(
            [
                "explore",
                "--spec",
                "paper",
                "--vary",
                "input.width=8,10",
                "--vary",
                "samples=32,64",
                "--budget",
                "1%",
                "--grid",
                "31",
                "--screen",
                "7",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    text = capsys.readouterr().out
    assert "cheapest within 1%" in text
    config = load_fixed_config(out / "budget.toml", SPEC)
    assert config.name == "paper-budget-1pct"
    assert quant_errors(SPEC, config, points_per_input=31).worst_pct <= 1.0


def test_cli_budget_nothing_meets(tmp_path, fake_synth, capsys):
    assert (
        main(
            [
                "explore",
                "--spec",
                "paper",
                "--vary",
                "input.width=8",
                "--budget",
                "0.001rpm",
                "--grid",
                "7",
                "--screen",
                "0",
                "--out",
                str(tmp_path),
            ]
        )
        == 1
    )
    assert "no config of the 1 swept meets --budget 0.001rpm" in capsys.readouterr().err


def test_cli_user_errors(tmp_path, capsys):
    assert main(["explore", "--spec", "paper", "--out", str(tmp_path)]) == 2
    assert capsys.readouterr().err.strip() == (
        "octofuzz: error: --vary: give at least one parameter to sweep (or --budget)"
    )
    assert (
        main(
            ["explore", "--spec", "paper", "--budget", "1rpm", "--no-synth", "--out", str(tmp_path)]
        )
        == 2
    )
    assert "drop --no-synth" in capsys.readouterr().err


def test_budget_sweep_prunes_points_wider_than_a_passing_one(tmp_path):
    budget = ex.parse_budget("1%", SPEC)
    combos = ex.combinations([ex.Axis("input.width", (10, 8)), ex.Axis("samples", (64, 32))])
    rows = ex.sweep(
        SPEC, BASE, combos, csv_path=tmp_path / "s.csv", grid=31, budget=budget, prune=True
    )
    by = {(r.params["input.width"], r.params["samples"]): r for r in rows}
    assert [tuple(r.params.values()) for r in rows][0] == (8, 32)  # narrowest first
    # at grid 31 (2-degree steps, exact in every input format) M = 32 misses 1 %, M = 64 meets
    assert (by[8, 32].budget_ok, by[8, 64].budget_ok, by[10, 32].budget_ok) == ("no", "yes", "no")
    assert by[10, 64].status.startswith("skipped: as wide as paper-i8-M64")
    assert ex.minimal_candidates(rows) == [by[8, 64]]


def test_device_overflows():
    assert ex.device_overflows({"lut": 53_200, "ff": 1, "dsp48e1": 220, "ramb36": 140}) == []
    assert ex.device_overflows({"lut": 53_201, "ramb36": 139, "ramb18": 4}) == [
        "LUT 53201 > 53200",
        "RAMB36 (equivalent) 141 > 140",
    ]


def _device_synth(monkeypatch, too_big):
    """An estimator where configs with ``too_big(config)`` need 53,300 LUT (100 more than the
    xc7z020 has) and nothing else, the others 50,000 LUT and 130 RAMB36: the too-big ones are
    the cheaper by summed device fraction (1.00 against 1.87)."""
    import octofuzz.hw.estimate

    base = fake_estimate()

    def estimate(config):
        est = dict(base(config))
        est.update(lut=53_300, ff=0, dsp48e1=0, ramb36=0) if too_big(config) else est.update(
            lut=50_000, ff=0, dsp48e1=0, ramb36=130
        )
        return est

    monkeypatch.setattr(octofuzz.hw.estimate, "estimator", lambda spec, **kw: estimate)


# two minimal candidates: lanes is not a width, so M = 64 with 1 and with 2 lanes both stay
BUDGET_ARGS = [
    "explore",
    "--spec",
    "paper",
    "--vary",
    "input.width=8",
    "--vary",
    "samples=64",
    "--vary",
    "lanes=1,2",
    "--budget",
    "1%",
    "--grid",
    "31",
    "--screen",
    "7",
]


@pytest.mark.slow
def test_cli_budget_skips_a_cheaper_config_that_does_not_fit(tmp_path, monkeypatch, capsys):
    _device_synth(monkeypatch, lambda config: config.lanes == 1)
    assert main([*BUDGET_ARGS, "--out", str(tmp_path)]) == 0
    assert "warning" not in capsys.readouterr().err
    assert load_fixed_config(tmp_path / "budget.toml", SPEC).lanes == 2


@pytest.mark.slow
def test_cli_budget_picks_the_cheapest_when_both_fit(tmp_path, monkeypatch, capsys):
    import octofuzz.hw.estimate

    base = fake_estimate()  # plus 100 LUT per lane: 1 lane is the cheaper
    monkeypatch.setattr(
        octofuzz.hw.estimate,
        "estimator",
        lambda spec, **kw: (
            lambda config: {**base(config), "lut": base(config)["lut"] + 100 * config.lanes}
        ),
    )
    assert main([*BUDGET_ARGS, "--out", str(tmp_path)]) == 0
    assert load_fixed_config(tmp_path / "budget.toml", SPEC).lanes == 1


def test_cli_budget_warns_when_nothing_fits(tmp_path, monkeypatch, capsys):
    _device_synth(monkeypatch, lambda config: True)
    assert main([*BUDGET_ARGS, "--out", str(tmp_path)]) == 0
    err = capsys.readouterr().err
    assert "warning: no config meeting 1% fits the xc7z020 (LUT 53300 > 53200)" in err
    assert "# WARNING: no candidate fits the xc7z020" in (tmp_path / "budget.toml").read_text()


def test_resume_reuses_only_rows_of_the_same_setup(tmp_path):
    """A row measured with another RTL generator (``setup_extra``) or another golden/ code is
    measured again, not reused; the same setup is reused."""
    path = tmp_path / "sweep.csv"
    combos = ex.combinations([ex.Axis("input.width", (8,))])
    calls = []
    ex.sweep(
        SPEC,
        BASE,
        combos,
        csv_path=path,
        grid=5,
        estimate=fake_estimate(calls),
        setup_extra="rtl aaaa",
    )
    ex.sweep(
        SPEC,
        BASE,
        combos,
        csv_path=path,
        grid=5,
        estimate=fake_estimate(calls),
        setup_extra="rtl aaaa",
    )
    assert len(calls) == 1  # same setup: resumed
    ex.sweep(
        SPEC,
        BASE,
        combos,
        csv_path=path,
        grid=5,
        estimate=fake_estimate(calls),
        setup_extra="rtl bbbb",
    )
    assert len(calls) == 2  # another RTL generator: measured again


_SETUP_HASH_OF_COPY = """
import sys
from octofuzz.explore import sweep as explore
from octofuzz.golden.spec_loader import load_spec
assert explore.__file__.startswith(sys.argv[1]), explore.__file__
base, _ = explore.load_base_doc("paper-q")
print(explore._setup_hash(load_spec("paper"), base, 5, None, None))
"""


def test_setup_hash_covers_the_golden_sources(tmp_path):
    # a copy of the octofuzz package (golden/, explore/ and what they import) imported by a
    # fresh interpreter from its cwd: its own sources are edited for real
    rooms = Path(ex.__file__).resolve().parents[1]
    package = tmp_path / "octofuzz"
    package.mkdir()
    shutil.copy(rooms / "octofuzz" / "__init__.py", package / "__init__.py")
    for room in ("golden", "explore", "hw"):
        shutil.copytree(rooms / room, package / room, ignore=shutil.ignore_patterns("__pycache__"))

    def setup_hash():
        argv = [sys.executable, "-c", _SETUP_HASH_OF_COPY, str(tmp_path)]
        return subprocess.run(argv, cwd=tmp_path, capture_output=True, text=True, check=True).stdout

    before = setup_hash().strip()
    # the copy's key is this tree's: only golden/'s file names and bytes count, not its place
    assert before == ex._setup_hash(SPEC, BASE, 5, None, None)
    with (package / "golden" / "qformat.py").open("a") as fh:
        fh.write("# one more byte of golden/ code\n")
    assert setup_hash().strip() not in (before, "")  # other code: measured again


class WidthEstimate:
    """A fake estimator that pickles (a module-level class) and records the worker's pid."""

    setup_key = "fake"

    def __call__(self, config):
        est = fake_estimate()(config)
        return {**est, "latency": os.getpid()}


@pytest.mark.slow
def test_sweep_on_a_local_pool_matches_the_serial_sweep_and_resumes(tmp_path):
    from octofuzz.sim.backends import LocalPool

    combos = ex.combinations(AXES)
    serial = ex.sweep(SPEC, BASE, combos, csv_path=tmp_path / "serial.csv", grid=5)
    path = tmp_path / "pool.csv"
    seen = []

    def stop_after_one(k, n, row):
        seen.append(k)
        if k == 1:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        ex.sweep(SPEC, BASE, combos, csv_path=path, grid=5, progress=stop_after_one)
    first = _csv_rows(path)
    assert len(first) == 1
    with LocalPool(2) as pool:
        rows = ex.sweep(
            SPEC, BASE, combos, csv_path=path, grid=5, estimate=WidthEstimate(), backend=pool
        )
    # the estimator changes the setup key: every point is measured again, on the workers
    assert [r.params for r in rows] == combos
    assert [r.max_abs for r in rows] == [r.max_abs for r in serial]
    assert all(r.resources["latency"] != os.getpid() for r in rows)  # measured in the workers
    # resumed with the same setup: nothing is measured again
    on_disk = _csv_rows(path)
    with LocalPool(2) as pool:
        again = ex.sweep(
            SPEC, BASE, combos, csv_path=path, grid=5, estimate=WidthEstimate(), backend=pool
        )
    assert _csv_rows(path) == on_disk
    for a, b in zip(again, serial, strict=True):  # the CSV holds 6 significant digits
        assert a.max_abs == pytest.approx(b.max_abs, rel=1e-5)


@pytest.mark.slow
def test_cli_sweep_on_local_2_writes_every_row(tmp_path, capsys):
    out = tmp_path / "ex"
    args = ["explore", "--spec", "paper", "--vary", "input.width=8:10", "--grid", "5"]
    assert main([*args, "--no-synth", "--cluster", "local:2", "--out", str(out)]) == 0
    rows = _csv_rows(out / "sweep.csv")
    assert sorted(int(r["input.width"]) for r in rows) == [8, 9, 10]
    config, _ = ex.make_config(SPEC, BASE, {"input.width": 9})
    q = quant_errors(SPEC, config, points_per_input=5)
    nine = next(r for r in rows if r["input.width"] == "9")
    assert float(nine["worst_max_pct"]) == pytest.approx(q.worst_pct, rel=1e-5)


def test_cli_sweep_bad_cluster(tmp_path, capsys):
    args = ["explore", "--spec", "paper", "--vary", "input.width=8:9", "--no-synth"]
    assert main([*args, "--cluster", "local:0", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.strip() == "octofuzz: error: --cluster local:0: worker count must be in [1, 64]"


def test_membership_unit_is_a_sweep_dimension(tmp_path):
    axis = ex.parse_vary("membership_unit=rom,pwl")
    assert axis == ex.Axis("membership_unit", ("rom", "pwl"))
    with pytest.raises(UserError, match="'cordic' is not one of rom, pwl"):
        ex.parse_vary("membership_unit=rom,cordic")
    for unit in ("rom", "pwl"):
        doc = ex.variant_doc(BASE, SPEC, {"membership_unit": unit, "input.width": 10})
        assert doc["fixed"]["membership_unit"] == unit
        path = tmp_path / f"{unit}.toml"
        ex.write_config(path, doc, SPEC)
        assert load_fixed_config(path, SPEC).membership_unit == unit
    # not varied: the width decides (rom up to 12 bits, pwl above), as in a hand-written config
    assert "membership_unit" not in ex.variant_doc(BASE, SPEC, {"input.width": 14})["fixed"]
