# SPDX-License-Identifier: MIT
"""Vector export (octofuzz.golden.vectors): file formats parsed by hand here and compared with the
golden models called directly; the paper's numbers (Table 4 input, Figure 10 decisions)."""

from __future__ import annotations

import hashlib
import io
import json
import shutil
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest

from octofuzz.golden.fixed import FixedModel, build_constants, load_fixed_config
from octofuzz.golden.spec_loader import load_spec
from octofuzz.golden.vectors import VectorParams, generate, write_vector_set

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "golden" / "configs" / "paper-q.toml"


@pytest.fixture(scope="module")
def fuzzy_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("fuzzy")
    write_vector_set(generate(VectorParams("fuzzy", "paper", str(CONFIG), "random", 200, 7)), out)
    return out


@pytest.fixture(scope="module")
def hopfield_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("hopfield")
    write_vector_set(generate(VectorParams("hopfield", "hopfield-paper", "", "exhaustive")), out)
    return out


def _words(path: Path) -> list[int]:
    lines = path.read_text().splitlines()
    assert lines[0].startswith("// octofuzz vectors")
    return [int(line, 16) for line in lines[1:]]


def _sext(value: int, width: int) -> int:
    return value - (1 << width) if value >> (width - 1) & 1 else value


def test_mem_words_hold_the_fixed_model_outputs_bit_for_bit(fuzzy_dir):
    # paper-q: inputs sQ5.6 (12 bits each), outputs sQ11.4 (16 bits each), then the flags
    spec = load_spec("paper")
    model = FixedModel(build_constants(spec, load_fixed_config(CONFIG, spec)))
    x_words = _words(fuzzy_dir / "inputs.mem")
    e_words = _words(fuzzy_dir / "expected.mem")
    assert len(x_words) == len(e_words) == 200
    assert all(len(line) == 6 for line in (fuzzy_dir / "inputs.mem").read_text().splitlines()[1:])
    x = np.array([[_sext(w & 0xFFF, 12), _sext(w >> 12 & 0xFFF, 12)] for w in x_words])
    assert all(w >> 24 == 0 for w in x_words)
    res = model.infer_raw(x)
    for r, word in enumerate(e_words):
        outs = [_sext(word >> (16 * o) & 0xFFFF, 16) for o in range(8)]
        assert outs == res.outputs_raw[r].tolist(), r
        assert [word >> 128 & 1, word >> 129 & 1] == res.input_saturated[r].astype(int).tolist()
        assert word >> 130 == int(res.no_rule_fired[r])


def test_first_vectors_are_zero_and_table4(fuzzy_dir):
    x_words = _words(fuzzy_dir / "inputs.mem")
    assert x_words[0] == 0
    # Table 4: dtheta = -3.2 deg -> -204.8 LSB of 1/64 deg -> -205 (half-up on the magnitude),
    # dphi = 1.7 deg -> 108.8 -> 109
    assert [_sext(x_words[1] & 0xFFF, 12), _sext(x_words[1] >> 12, 12)] == [-205, 109]
    # the range ends (+-30 deg = +-1920 LSB) and the format ends (-2048, 2047) come next
    firsts = {(_sext(w & 0xFFF, 12), _sext(w >> 12, 12)) for w in x_words[2:18]}
    assert {(-1920, 1920), (1920, -1920), (-2048, 2047), (2047, 2047)} <= firsts


def test_coe_holds_the_same_words_in_block_memory_generator_syntax(fuzzy_dir):
    for stream in ("inputs", "expected"):
        lines = (fuzzy_dir / f"{stream}.coe").read_text().splitlines()
        assert lines[0].startswith("; octofuzz vectors")
        assert lines[1] == "memory_initialization_radix=16;"
        assert lines[2] == "memory_initialization_vector="
        body = lines[3:]
        assert all(line.endswith(",") for line in body[:-1]) and body[-1].endswith(";")
        assert [int(line[:-1], 16) for line in body] == _words(fuzzy_dir / f"{stream}.mem")


def test_npz_and_csv_agree_with_mem(fuzzy_dir):
    with np.load(fuzzy_dir / "vectors.npz") as f:
        inputs, expected = f["inputs"], f["expected"]
        assert f["input_fields"].tolist() == ["dtheta", "dphi"]
        assert f["expected_fields"].tolist()[-3:] == [
            "dtheta_saturated",
            "dphi_saturated",
            "no_rule_fired",
        ]
    x_words = _words(fuzzy_dir / "inputs.mem")
    assert inputs[:, 0].tolist() == [_sext(w & 0xFFF, 12) for w in x_words]
    e_words = _words(fuzzy_dir / "expected.mem")
    assert expected[:, 3].tolist() == [_sext(w >> 48 & 0xFFFF, 16) for w in e_words]
    rows = (fuzzy_dir / "vectors.csv").read_text().splitlines()
    header = rows[0].split(",")
    assert header[:5] == ["index", "dtheta", "dtheta_raw", "dphi", "dphi_raw"]
    assert header[-1] == "no_rule_fired" and "dW1R_raw" in header
    cells = rows[1 + 1].split(",")  # vector 1 = Table 4
    assert float(cells[1]) == -205 / 64 and cells[2] == "-205"
    k = header.index("dW2L")
    assert float(cells[k]) == expected[1, 3] / 16  # sQ11.4: 16 LSB per rpm


def test_manifest_hashes_counts_seed_and_sources(fuzzy_dir):
    manifest = json.loads((fuzzy_dir / "manifest.json").read_text())
    names = {e["file"] for e in manifest["files"]}
    assert names == {
        "inputs.mem",
        "expected.mem",
        "inputs.coe",
        "expected.coe",
        "vectors.h",
        "vectors.csv",
        "vectors.npz",
    }
    for entry in manifest["files"]:
        data = (fuzzy_dir / entry["file"]).read_bytes()
        assert entry["sha256"] == hashlib.sha256(data).hexdigest()
        assert entry["bytes"] == len(data)
    assert manifest["count"] == 200 and manifest["seed"] == 7
    assert manifest["config"]["sha256"] == hashlib.sha256(CONFIG.read_bytes()).hexdigest()
    spec_file = ROOT / "golden" / "specs" / "fuzzy" / "paper.toml"
    assert manifest["spec"]["sha256"] == hashlib.sha256(spec_file.read_bytes()).hexdigest()
    assert manifest["tools"]["numpy"] == np.__version__
    assert manifest["layout"]["expected_width"] == 8 * 16 + 3


def test_two_runs_write_identical_bytes(tmp_path):
    params = VectorParams("fuzzy", "paper", str(CONFIG), "random", 50, 3)
    for out in ("a", "b"):
        write_vector_set(generate(params), tmp_path / out)
    for f in (tmp_path / "a").iterdir():
        assert f.read_bytes() == (tmp_path / "b" / f.name).read_bytes(), f.name
    # the npz is a plain zip with fixed time stamps
    with zipfile.ZipFile(io.BytesIO((tmp_path / "a" / "vectors.npz").read_bytes())) as z:
        assert {i.date_time for i in z.infolist()} == {(1980, 1, 1, 0, 0, 0)}


def test_another_seed_gives_other_random_vectors(tmp_path):
    a = generate(VectorParams("fuzzy", "paper", str(CONFIG), "random", 60, 1))
    b = generate(VectorParams("fuzzy", "paper", str(CONFIG), "random", 60, 2))
    n_anchor = 18  # zero, Table 4, 16 range/format-end pairs: the same in both
    assert (a.inputs_raw[:n_anchor] == b.inputs_raw[:n_anchor]).all()
    assert (a.inputs_raw[n_anchor:] != b.inputs_raw[n_anchor:]).any()


@pytest.mark.slow
def test_exhaustive_small_config_covers_every_input_pair():
    vs = generate(VectorParams("fuzzy", "paper", "paper-q8-wavg", "exhaustive"))
    assert vs.count == 1 << 16  # 2 x 8-bit inputs
    assert len({tuple(r) for r in vs.inputs_raw.tolist()}) == 1 << 16
    assert vs.inputs_raw.min() == -128 and vs.inputs_raw.max() == 127


def _hopfield_rows(hopfield_dir):
    with np.load(hopfield_dir / "vectors.npz") as f:
        return f["inputs"], f["expected"]


def _code(vector):  # 2 bits a neuron: 0 -> 00, +1 -> 01, -1 -> 11; neuron i at bits 2i+1:2i
    return sum({0: 0, 1: 1, -1: 3}[v] << (2 * i) for i, v in enumerate(vector))


@pytest.mark.parametrize(
    ("vector", "state", "iterations", "repaint", "white"),
    [
        ((1, -1, 1), (1, -1, 1), 1, 0b000, 0b000),  # a memory: recognised at once
        ((-1, 1, -1), (-1, 1, -1), 1, 0b000, 0b000),
        ((0, -1, 1), (1, -1, 1), 2, 0b001, 0b001),  # Figure 10: paint block 0 white
        ((1, 0, 1), (1, -1, 1), 2, 0b010, 0b000),  # block 1 black
        ((1, -1, 0), (1, -1, 1), 2, 0b100, 0b100),  # block 2 white
    ],
)
def test_hopfield_set_holds_the_paper_decisions(
    hopfield_dir, vector, state, iterations, repaint, white
):
    inputs, expected = _hopfield_rows(hopfield_dir)
    assert len(inputs) == 2 * 27  # every ternary triple in both modes
    rows = np.flatnonzero((inputs[:, 0] == _code(vector)) & (inputs[:, 1] == 0))  # sync
    assert len(rows) == 1
    got = expected[rows[0]].tolist()
    assert got == [_code(state), iterations, 1, repaint, white, 0]


def test_c_header_compiles_and_holds_the_mem_values(fuzzy_dir, tmp_path):
    gcc = shutil.which("gcc")
    if gcc is None:
        pytest.skip("gcc not installed")
    prog = tmp_path / "probe.c"
    prog.write_text(
        '#include <stdio.h>\n#include "vectors.h"\n'
        "int main(void) {\n"
        '  printf("%u %u %u\\n", OCTOFUZZ_VEC_COUNT, OCTOFUZZ_VEC_N_INPUTS,\n'
        "         OCTOFUZZ_VEC_N_EXPECTED);\n"
        '  printf("%ld %ld\\n", (long)octofuzz_vec_input[1][OCTOFUZZ_VEC_IN_DTHETA],\n'
        "         (long)octofuzz_vec_expected[199][OCTOFUZZ_VEC_EXP_DW4L]);\n"
        "  return 0;\n}\n"
    )
    exe = tmp_path / "probe"
    subprocess.run(
        [gcc, "-std=c11", "-Wall", "-Wextra", "-Werror", f"-I{fuzzy_dir}", str(prog), "-o", exe],
        check=True,
    )
    out = subprocess.run([exe], check=True, capture_output=True, text=True).stdout.split("\n")
    assert out[0] == "200 2 11"
    last = _words(fuzzy_dir / "expected.mem")[199]
    assert out[1] == f"-205 {_sext(last >> 112 & 0xFFFF, 16)}"
