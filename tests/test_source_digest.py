# SPDX-License-Identifier: MIT
"""octofuzz.golden.source_digest: the key follows every source byte, file name and (recursive)
subfolder."""

from octofuzz.golden.source_digest import python_sources_digest


def test_digest_follows_the_sources(tmp_path):
    (tmp_path / "pkg" / "sub").mkdir(parents=True)
    (tmp_path / "pkg" / "a.py").write_text("x = 1\n")
    (tmp_path / "pkg" / "sub" / "b.py").write_text("y = 2\n")
    (tmp_path / "pkg" / "notes.txt").write_text("not code\n")
    flat = python_sources_digest(tmp_path, ["pkg"])
    deep = python_sources_digest(tmp_path, ["pkg"], recursive=True)
    assert flat != deep  # sub/b.py only counts when recursive
    (tmp_path / "pkg" / "notes.txt").write_text("changed\n")
    assert python_sources_digest(tmp_path, ["pkg"]) == flat  # only *.py count
    (tmp_path / "pkg" / "sub" / "b.py").write_text("y = 3\n")
    assert python_sources_digest(tmp_path, ["pkg"]) == flat
    assert python_sources_digest(tmp_path, ["pkg"], recursive=True) != deep
    (tmp_path / "pkg" / "a.py").rename(tmp_path / "pkg" / "c.py")
    assert python_sources_digest(tmp_path, ["pkg"]) != flat  # same bytes, other name
