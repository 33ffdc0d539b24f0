# SPDX-License-Identifier: MIT
"""Hopfield spec loader: built-ins, and one-line errors naming the file and the field."""

import pytest

from octofuzz.golden.errors import SpecError
from octofuzz.golden.hopfield_spec import load_hopfield_spec
from octofuzz.golden.spec_source import builtin_names


def test_builtins_listed_and_loadable():
    names = builtin_names("hopfield")
    assert {"hopfield-paper", "hopfield-n8", "hopfield-n16"} <= set(names)
    sizes = {name: load_hopfield_spec(name).neurons for name in names}
    assert sizes["hopfield-n8"] == 8 and sizes["hopfield-n16"] == 16


def test_load_by_path_records_source_and_hash(tmp_path):
    path = tmp_path / "net.toml"
    path.write_text(
        '[hopfield]\nname = "x"\nneurons = 2\nmemories = [[1, -1]]\nmax_iterations = 3\n'
    )
    spec = load_hopfield_spec(path)
    assert (spec.name, spec.neurons, spec.memories, spec.max_iterations) == ("x", 2, ((1, -1),), 3)
    assert spec.source == str(path) and len(spec.source_sha256) == 64


BASE = 'name = "x"\nneurons = 3\nmax_iterations = 4\n'


@pytest.mark.parametrize(
    ("body", "message"),
    [
        ('name = "x"\nneurons = 3\nmemories = [[1, -1, 1]]\n', "hopfield.max_iterations: missing"),
        (BASE + "memories = [[1, -1]]", "hopfield.memories[0]: must be a list of 3 values"),
        (BASE + "memories = [[1, 0, 1]]", "hopfield.memories[0][1]: must be 1 or -1 (bipolar)"),
        (BASE + "memories = [[1, 1, 1], [1, 1, 1]]", "hopfield.memories[1]: duplicates"),
        (BASE + "memories = []", "hopfield.memories: must be a non-empty list"),
        (BASE + "memories = [[1, 1, 1]]\nthreshold = 0", "hopfield.threshold: unknown key"),
        (
            'name = "x"\nneurons = 3\nmax_iterations = 0\nmemories = [[1, 1, 1]]',
            "hopfield.max_iterations: must be in [1, 65535], got 0",
        ),
        (
            'name = "x"\nneurons = 1.5\nmax_iterations = 2\nmemories = [[1]]',
            "hopfield.neurons: must be an integer, got 1.5",
        ),
    ],
)
def test_bad_spec_gives_one_line_naming_file_and_field(tmp_path, body, message):
    path = tmp_path / "bad.toml"
    path.write_text("[hopfield]\n" + body + "\n")
    with pytest.raises(SpecError) as info:
        load_hopfield_spec(path)
    text = str(info.value)
    assert text.startswith(f"{path}: ")
    assert message in text
    assert "\n" not in text


def test_missing_table_and_bad_toml(tmp_path):
    path = tmp_path / "a.toml"
    path.write_text("[fis]\nname = 1\n")
    with pytest.raises(SpecError, match=r"hopfield: missing \[hopfield\] table"):
        load_hopfield_spec(path)
    path.write_text("[hopfield\n")
    with pytest.raises(SpecError, match=r"a\.toml: toml: "):
        load_hopfield_spec(path)


def test_unknown_builtin_lists_the_builtins():
    with pytest.raises(SpecError) as info:
        load_hopfield_spec("hopfield-nope")
    assert str(info.value).startswith(
        "hopfield-nope: spec: no such file and no built-in Hopfield spec of that name (built-ins: "
    )
    assert "hopfield-paper" in str(info.value)
