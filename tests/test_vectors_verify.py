# SPDX-License-Identifier: MIT
"""``octofuzz vectors verify``: every kind of damage is reported with the file and line the
test itself damaged, one line per bad file, exit 2, no traceback."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from octofuzz.cli import main
from octofuzz.golden.vectors import VectorParams, generate, verify_vector_set, write_vector_set

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "golden" / "configs" / "paper-q.toml"
WAVG = ROOT / "golden" / "configs" / "paper-q-wavg.toml"


@pytest.fixture(scope="module")
def pristine(tmp_path_factory):
    out = tmp_path_factory.mktemp("set")
    write_vector_set(generate(VectorParams("fuzzy", "paper", str(CONFIG), "random", 40, 5)), out)
    return out


@pytest.fixture
def vec(pristine, tmp_path):
    out = tmp_path / "vec"
    shutil.copytree(pristine, out)
    return out


def _flip(path: Path, line_number: int, bit: int) -> None:
    lines = path.read_text().split("\n")
    text = lines[line_number - 1]
    word, tail = (text[:-1], text[-1]) if text[-1] in ",;" else (text, "")
    lines[line_number - 1] = format(int(word, 16) ^ (1 << bit), f"0{len(word)}x") + tail
    path.write_text("\n".join(lines))


def _problems(directory) -> list[str]:
    return verify_vector_set(directory).problems


def test_good_set_verifies(vec, capsys):
    assert _problems(vec) == []
    assert main(["vectors", "verify", str(vec)]) == 0
    out = capsys.readouterr().out
    assert "OK" in out and "40 vectors" in out and "0 mismatches" in out


def test_flipped_bit_in_expected_mem_names_line_vector_field_and_bit(vec):
    _flip(vec / "expected.mem", 12, bit=16 * 2 + 3)  # vector 10, field dW2R (outputs 16 bits)
    (problem,) = _problems(vec)
    assert problem.startswith(f"{vec}/expected.mem:12: vector 10:")
    assert "one flipped bit: dW2R bit 3" in problem
    assert "sha256 differs from manifest.json" in problem


def test_flipped_bit_in_inputs_mem(vec):
    _flip(vec / "inputs.mem", 30, bit=13)  # vector 28, dphi bit 1 (dtheta is 12 bits)
    (problem,) = _problems(vec)
    assert problem.startswith(f"{vec}/inputs.mem:30: vector 28:")
    assert "dphi bit 1" in problem


def test_flipped_bit_in_coe(vec):
    _flip(vec / "expected.coe", 4 + 7, bit=130)  # vector 7, the no_rule_fired flag
    (problem,) = _problems(vec)
    assert problem.startswith(f"{vec}/expected.coe:11: vector 7:")
    assert "no_rule_fired bit 0" in problem


def test_changed_csv_cell_names_its_column(vec):
    path = vec / "vectors.csv"
    lines = path.read_text().split("\n")
    cells = lines[5].split(",")
    header = lines[0].split(",")
    k = header.index("dW4L_raw")
    cells[k] = str(int(cells[k]) + 1)
    lines[5] = ",".join(cells)
    path.write_text("\n".join(lines))
    (problem,) = _problems(vec)
    assert problem.startswith(f"{vec}/vectors.csv:6: vector 4, column dW4L_raw:")


def test_truncated_mem(vec):
    path = vec / "expected.mem"
    data = path.read_bytes()
    lines = data.split(b"\n")
    cut = sum(len(line) + 1 for line in lines[:25]) + 5  # 25 complete lines, 5 bytes of line 26
    path.write_bytes(data[:cut])
    (problem,) = _problems(vec)
    assert problem.startswith(f"{vec}/expected.mem:26: truncated:")
    assert "25 of 41 complete lines" in problem


def test_truncated_npz(vec):
    path = vec / "vectors.npz"
    path.write_bytes(path.read_bytes()[:-100])
    (problem,) = _problems(vec)
    assert problem.startswith(f"{vec}/vectors.npz: truncated:")


def test_corrupted_npz_value(vec):
    import numpy as np

    with np.load(vec / "vectors.npz") as f:
        arrays = {k: f[k] for k in f.files}
    arrays["expected"][3, 2] += 1
    np.savez(vec / "vectors.npz", **arrays)
    (problem,) = _problems(vec)
    assert problem.startswith(f"{vec}/vectors.npz: array expected, row 3, field dW2R:")


def test_missing_file(vec):
    (vec / "vectors.h").unlink()
    (problem,) = _problems(vec)
    assert problem == f"{vec}/vectors.h: missing (listed in manifest.json)"


def test_manifest_from_another_config(vec, tmp_path):
    other = tmp_path / "wavg"
    write_vector_set(generate(VectorParams("fuzzy", "paper", str(WAVG), "random", 40, 5)), other)
    shutil.copy(other / "manifest.json", vec / "manifest.json")
    (problem,) = _problems(vec)
    assert problem.startswith(f"{vec}/manifest.json: config: manifest from another config:")
    assert "names paper-q-wavg" in problem and "made from paper-q " in problem


def test_config_changed_since_the_vectors_were_made(tmp_path):
    config = tmp_path / "mine.toml"
    config.write_text(CONFIG.read_text())
    out = tmp_path / "vec"
    write_vector_set(generate(VectorParams("fuzzy", "paper", str(config), "random", 20, 1)), out)
    config.write_text(CONFIG.read_text().replace('divide = "half-up"', 'divide = "truncate"'))
    (problem,) = _problems(out)
    assert problem.startswith(f"{out}/manifest.json: config: {config} has sha256")
    assert "the vectors come from another config" in problem


def test_manifest_with_an_edited_hash(vec):
    path = vec / "manifest.json"
    doc = json.loads(path.read_text())
    doc["files"][1]["sha256"] = "0" * 64
    path.write_text(json.dumps(doc))
    (problem,) = _problems(vec)
    assert problem.startswith(f"{vec}/manifest.json: files: {doc['files'][1]['file']}:")
    assert "manifest edited?" in problem


def test_manifest_that_is_not_json(vec):
    path = vec / "manifest.json"
    path.write_text(path.read_text()[:200])
    (problem,) = _problems(vec)
    assert problem.startswith(f"{vec}/manifest.json:") and "not valid JSON" in problem


def test_two_damaged_files_give_two_lines(vec):
    _flip(vec / "expected.mem", 3, bit=0)
    (vec / "vectors.csv").unlink()
    problems = _problems(vec)
    assert len(problems) == 2
    assert any(p.startswith(f"{vec}/expected.mem:3:") for p in problems)
    assert any(p.startswith(f"{vec}/vectors.csv: missing") for p in problems)


def test_cli_prints_one_line_per_problem_and_exits_2(vec, capsys):
    _flip(vec / "expected.mem", 9, bit=5)
    assert main(["vectors", "verify", str(vec)]) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().split("\n")
    assert len(lines) == 1 and lines[0].startswith(f"octofuzz: error: {vec}/expected.mem:9:")
    assert "Traceback" not in captured.err


def test_cli_on_a_folder_without_manifest(tmp_path, capsys):
    assert main(["vectors", "verify", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err == f"octofuzz: error: {tmp_path}/manifest.json: missing (not a vector set folder?)\n"


def test_hopfield_set_verifies_and_detects_a_flip(tmp_path):
    out = tmp_path / "h"
    write_vector_set(generate(VectorParams("hopfield", "hopfield-paper", "", "exhaustive")), out)
    assert _problems(out) == []
    _flip(out / "expected.mem", 2 + 40, bit=6)  # vector 40: iterations (after 6 state bits)
    (problem,) = _problems(out)
    assert problem.startswith(f"{out}/expected.mem:42: vector 40:")
    assert "iterations bit 0" in problem


def test_expected_words_are_recomputed_from_the_files_inputs(tmp_path):
    # a set whose input words are not the ones its seed gives (e.g. another numpy's stream):
    # still verified, against golden/ outputs for the inputs actually in the file
    import dataclasses

    import numpy as np

    from octofuzz.golden.fixed import model_for
    from octofuzz.golden.spec_loader import load_spec
    from octofuzz.golden.vectors.sets import fuzzy_expected_raw

    vs = generate(VectorParams("fuzzy", "paper", str(CONFIG), "random", 30, 5))
    x = np.flipud(vs.inputs_raw).copy()
    spec = load_spec("paper")
    model = model_for(spec, str(CONFIG))
    out = tmp_path / "other"
    write_vector_set(
        dataclasses.replace(vs, inputs_raw=x, expected_raw=fuzzy_expected_raw(model, x)), out
    )
    report = verify_vector_set(out)
    assert report.problems == [] and report.recomputed == 30
    _flip(out / "expected.mem", 2 + 4, bit=0)
    (problem,) = _problems(out)
    assert problem.startswith(f"{out}/expected.mem:6: vector 4:")


def test_forged_manifest_hash_does_not_hide_a_wrong_expected_word(vec):
    import hashlib

    _flip(vec / "expected.mem", 2 + 17, bit=20)  # vector 17, dW1L (bits 31:16) bit 4
    path = vec / "manifest.json"
    doc = json.loads(path.read_text())
    for entry in doc["files"]:
        if entry["file"] == "expected.mem":
            entry["sha256"] = hashlib.sha256((vec / "expected.mem").read_bytes()).hexdigest()
    path.write_text(json.dumps(doc))
    (problem,) = _problems(vec)
    assert problem.startswith(f"{vec}/expected.mem:19: vector 17:")
    assert "dW1L bit 4" in problem and "sha256 differs" not in problem


def test_changed_value_in_c_header_names_vector_and_field(vec):
    path = vec / "vectors.h"
    lines = path.read_text().split("\n")
    start = next(i for i, t in enumerate(lines) if "octofuzz_vec_expected[" in t)
    row = lines[start + 1 + 12]  # vector 12
    cells = row.strip().strip("{},").split(", ")
    cells[9] = str(1 - int(cells[9]))  # dphi_saturated
    lines[start + 1 + 12] = "    {" + ", ".join(cells) + "},"
    path.write_text("\n".join(lines))
    (problem,) = _problems(vec)
    assert problem.startswith(f"{vec}/vectors.h:{start + 14}: octofuzz_vec_expected[12], field")
    assert "dphi_saturated" in problem
