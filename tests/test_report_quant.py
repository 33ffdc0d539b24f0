# SPDX-License-Identifier: MIT
"""octofuzz.explore.quant_report + ``octofuzz report quant`` + octofuzz.hw.estimate's cache
(synthesis faked).

Small grids only; the 601 x 601 numbers themselves are octofuzz quant's (tests/test_fixed_quant).
"""

import json
import re
from types import SimpleNamespace

import numpy as np
import pytest

import octofuzz.explore.quant_report.hopfield_check as hc
from octofuzz.cli import main
from octofuzz.explore.quant_report import build_quant_report, write_quant_report
from octofuzz.explore.quant_report.field import error_field
from octofuzz.golden.fixed import evaluate_fixed, load_fixed_config
from octofuzz.golden.fixed.quant import quant_errors
from octofuzz.golden.hopfield_spec import load_hopfield_spec
from octofuzz.golden.reference import infer
from octofuzz.golden.spec_loader import load_spec

SPEC = load_spec("paper")
PNG = b"\x89PNG\r\n\x1a\n"
FAKE_RES = {
    "lut": 1234,
    "ff": 567,
    "dsp48e1": 3,
    "ramb18": 1,
    "ramb36": 0,
    "carry4": 40,
    "lutram": 0,
    "logic_levels": 7,
    "fmax_mhz_est": 180.0,
    "latency": 30,
    "ii": 16,
}


def test_field_orientation_and_values():
    f = error_field(SPEC, "paper-q8", 7)
    assert f.x_name == "dtheta" and f.y_name == "dphi"
    i, j = 1, 5  # x = dtheta = -20, y = dphi = 20
    x = np.array([[f.x[i], f.y[j]]])
    assert (f.x[i], f.y[j]) == (-20.0, 20.0)
    o = SPEC.output_names.index("dW2R")
    assert f.ref[o, j, i] == pytest.approx(infer(SPEC, x).outputs[0, o])
    assert f.fixed[o, j, i] == evaluate_fixed(SPEC, "paper-q8", x)["dW2R"][0]


def test_field_maximum_equals_the_quant_table():
    # a two-input spec: the field is the same grid as octofuzz quant's
    f = error_field(SPEC, "paper-q8-wavg", 13)
    q = quant_errors(SPEC, "paper-q8-wavg", points_per_input=13)
    for k, o in enumerate(q.outputs):
        assert f.abs_error[k].max() == pytest.approx(o.max_abs)


def test_hopfield_paper_network_agrees_on_every_input():
    results = hc.check_hopfield(load_hopfield_spec("hopfield-paper"))
    assert [(a.mode, a.vectors, a.agree) for a in results] == [("sync", 27, 27), ("async", 27, 27)]
    d = {r.vector: r for r in results[0].decisions}
    # Figure 10: a partial vector settles on the nearest memory and the gap is painted
    assert d[(0, -1, 1)].state == (1, -1, 1) and d[(0, -1, 1)].repaint == ((0, "white"),)
    assert d[(1, -1, 1)].iterations == 1 and d[(1, -1, 1)].repaint == ()


def test_hopfield_check_reports_a_disagreement(monkeypatch):
    real = hc.recall_float

    def wrong(spec, vector, *, mode="sync"):
        r = real(spec, vector, mode=mode)
        if tuple(vector) == (1, 0, 1):
            return SimpleNamespace(
                state=r.state, iterations=r.iterations + 1, converged=r.converged, repaint=r.repaint
            )
        return r

    monkeypatch.setattr(hc, "recall_float", wrong)
    results = hc.check_hopfield(load_hopfield_spec("hopfield-paper"))
    assert results[0].agree == 26 and results[0].first_mismatch.vector == (1, 0, 1)


@pytest.mark.slow
def test_report_files(tmp_path):
    configs = [(n, load_fixed_config(n, SPEC)) for n in ("paper-q8", "paper-q8-wavg")]
    data = build_quant_report(
        SPEC,
        configs,
        grid=11,
        surface_points=6,
        resources={"paper-q8": FAKE_RES},
        hopfield_specs=[load_hopfield_spec("hopfield-paper")],
        command="octofuzz report quant --test",
    )
    paths = write_quant_report(data, tmp_path)
    pngs = sorted(p.name for p in tmp_path.glob("*.png"))
    assert pngs == [
        "heatmap-paper-q8-wavg.png",
        "heatmap-paper-q8.png",
        "histogram-paper-q8-wavg.png",
        "histogram-paper-q8.png",
        "surfaces-paper-q8-wavg.png",
        "surfaces-paper-q8.png",
    ]
    assert all((tmp_path / p).read_bytes()[:8] == PNG for p in pngs)
    page = paths["html"].read_text()
    srcs = re.findall(r'src="([^"]*)"', page)
    assert len(srcs) == 6 and all(s.startswith("data:image/png;base64,") for s in srcs)
    assert "1234" in page and "not estimated" in page  # wavg got no estimate here
    assert '27</td><td>27</td><td class="good">all agree' in page
    assert "2101 output samples" in page and "11^2 points" in page
    md = paths["markdown"].read_text()
    assert "![heatmap](heatmap-paper-q8.png)" in md
    assert "| worst max \\|error\\| % |" in md  # a bare | would split the Markdown cell
    doc = json.loads(paths["json"].read_text())
    q = quant_errors(SPEC, "paper-q8", points_per_input=11)
    got = doc["configs"][0]["outputs"]
    assert [o["max_abs"] for o in got] == pytest.approx([o.max_abs for o in q.outputs])
    assert [o["point_error"] for o in got] == pytest.approx([o.point_error for o in q.outputs])
    assert doc["configs"][0]["worst_output"] == max(q.outputs, key=lambda o: o.max_abs).name


@pytest.mark.slow
def test_cli_report_each_output(tmp_path, capsys):
    assert (
        main(
            [
                "report",
                "quant",
                "--spec",
                "paper",
                "--fixed",
                "paper-q8-wavg",
                "--grid",
                "9",
                "--no-synth",
                "--each-output",
                "--out",
                str(tmp_path),
            ]
        )
        == 0
    )
    out = capsys.readouterr().out
    assert "hopfield hopfield-paper sync: 27/27 integer == float" in out
    assert (tmp_path / "heatmaps-paper-q8-wavg.png").read_bytes()[:8] == PNG
    assert len(list(tmp_path.glob("surfaces-paper-q8-wavg-*.png"))) == 7  # + the worst one


def test_cli_report_user_errors(tmp_path, capsys):
    assert (
        main(
            [
                "report",
                "quant",
                "--spec",
                "paper",
                "--fixed",
                "paper-q8",
                "--fixed",
                "paper-q8",
                "--no-synth",
                "--out",
                str(tmp_path),
            ]
        )
        == 2
    )
    assert capsys.readouterr().err.strip() == (
        "octofuzz: error: --fixed: two configs have the same [fixed] name; the report keys "
        "figures by name"
    )
    assert (
        main(
            [
                "report",
                "quant",
                "--spec",
                "paper",
                "--fixed",
                "paper-q8",
                "--grid",
                "1",
                "--no-synth",
                "--out",
                str(tmp_path),
            ]
        )
        == 2
    )
    assert "--grid: 1: grid must be in [2, 100000]" in capsys.readouterr().err
    assert not list(tmp_path.iterdir())  # nothing written before validation


@pytest.mark.sim
def test_estimate_cache(tmp_path):
    from octofuzz.hw.estimate import estimate_core, estimate_key

    calls = []

    def fake_synth(paths, *, top):
        calls.append(top)
        assert paths[0].read_text().lstrip().startswith(("/*", "module", "(*", "//"))
        return SimpleNamespace(
            lut=10,
            ff=20,
            dsp48e1=1,
            ramb18=0,
            ramb36=0,
            carry4=2,
            lutram=0,
            srl=4,
            logic_levels=3,
            fmax_mhz_est=123.456,
            top_fanout=[("en", 7), ("rst", 5)],
        )

    q8 = load_fixed_config("paper-q8-wavg", SPEC)
    first = estimate_core(SPEC, q8, cache_dir=tmp_path, synth=fake_synth)
    again = estimate_core(SPEC, q8, cache_dir=tmp_path, synth=fake_synth)
    assert calls == ["octofuzz_estimate"]
    assert (first["cached"], again["cached"]) == (False, True)
    assert again["lut"] == 10 and again["fmax_mhz_est"] == 123.5 and again["ii"] == 1
    assert again["srl"] == 4 and again["top_fanout"] == [["en", 7], ["rst", 5]]
    from dataclasses import replace

    renamed = replace(q8, name="other", source="elsewhere.toml", source_sha256="0" * 64)
    assert estimate_key(SPEC, renamed) == estimate_key(SPEC, q8)  # name/file do not matter
    wider = load_fixed_config("paper-q-wavg", SPEC)
    assert estimate_key(SPEC, wider) != estimate_key(SPEC, q8)
