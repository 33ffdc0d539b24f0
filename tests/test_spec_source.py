# SPDX-License-Identifier: MIT
"""octofuzz.golden.spec_source: built-in names or paths, the kind told by the folder."""

from __future__ import annotations

import hashlib
from pathlib import Path

import pytest

from octofuzz.golden.errors import ConfigError, SpecError
from octofuzz.golden.spec_source import builtin_kind, builtin_names, load_source, resolve_source

GOLDEN = Path(__file__).resolve().parents[1] / "golden"


def test_each_kind_lists_its_own_folder():
    assert builtin_names("fuzzy") == ["paper", "paper-rate"]
    assert builtin_names("hopfield") == ["hopfield-n16", "hopfield-n8", "hopfield-paper"]
    assert builtin_names("harvester") == ["harvester-paper"]
    assert {"paper-q", "paper-q-wavg", "paper-q8", "paper-q8-wavg"} <= set(builtin_names("config"))
    assert not list((GOLDEN / "specs").glob("*.toml"))  # no spec outside a kind's folder


def test_builtin_name_resolves_in_its_kind_folder():
    src = load_source("hopfield-paper", "hopfield")
    assert src.path == GOLDEN / "specs" / "hopfield" / "hopfield-paper.toml"
    assert src.source == "builtin:hopfield-paper" and src.label == "hopfield-paper"
    assert src.sha256 == hashlib.sha256(src.path.read_bytes()).hexdigest()
    assert builtin_kind("paper") == "fuzzy" and builtin_kind("paper-q") == "config"
    assert builtin_kind("nope") is None and builtin_kind("../paper") is None


def test_a_file_wins_over_a_builtin_of_the_same_name(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    Path("paper").write_text("[fis]\n")
    src = load_source("paper", "fuzzy")
    assert src.path == Path("paper") and src.source == "paper" and src.data == b"[fis]\n"


def test_wrong_kind_is_named(tmp_path):
    with pytest.raises(
        SpecError, match=r"^hopfield-paper: spec: is a built-in Hopfield spec, not a spec$"
    ):
        resolve_source("hopfield-paper", "fuzzy")
    with pytest.raises(ConfigError, match=r"^paper: config: is a built-in spec, not a config$"):
        resolve_source("paper", "config")


def test_unknown_names_list_the_builtins_and_folders_are_refused(tmp_path):
    with pytest.raises(
        SpecError,
        match=r"^nope: spec: no such file and no built-in harvester "
        r"spec of that name \(built-ins: harvester-paper\)$",
    ):
        resolve_source("nope", "harvester")
    with pytest.raises(SpecError, match=r": spec: not a regular file$"):
        resolve_source(tmp_path, "hopfield")


def test_bad_bytes_and_bad_toml_are_one_line(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_bytes(b"a = \xff\n")
    with pytest.raises(ConfigError, match=r"bad\.toml: file: not UTF-8 text \(byte 4\)$"):
        load_source(bad, "config").toml()
    bad.write_text("[x\n")
    with pytest.raises(SpecError) as info:
        load_source(bad, "fuzzy").toml()
    assert str(info.value).startswith(f"{bad}: toml: ") and "\n" not in str(info.value)
