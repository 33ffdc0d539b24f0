# SPDX-License-Identifier: MIT
"""The bad-input check itself: it must fail on each way a refusal can go wrong."""

import argparse

import pytest
from bad_input import assert_refused, snapshot

from octofuzz import cli
from octofuzz.golden.errors import UserError


def _parser_running(run):
    def build():
        root = argparse.ArgumentParser(prog="octofuzz")
        tree = cli.CommandTree(root)
        tree.add(("boom",), help="test").set_defaults(func=run)
        return root

    return build


def _refuse(args):
    raise UserError("x.toml: inputs[0].range: must be finite")


def test_accepts_a_proper_refusal(monkeypatch, capsys, tmp_path):
    monkeypatch.setattr(cli, "build_parser", _parser_running(_refuse))
    line = assert_refused(["boom"], field="inputs[0].range", capsys=capsys, keep=[tmp_path])
    assert line == "octofuzz: error: x.toml: inputs[0].range: must be finite"


def test_fails_on_wrong_field(monkeypatch, capsys):
    monkeypatch.setattr(cli, "build_parser", _parser_running(_refuse))
    with pytest.raises(AssertionError, match="not named"):
        assert_refused(["boom"], field="outputs", capsys=capsys)


def test_fails_on_exit_0(monkeypatch, capsys):
    monkeypatch.setattr(cli, "build_parser", _parser_running(lambda args: 0))
    with pytest.raises(AssertionError, match="exit 0"):
        assert_refused(["boom"], field="x", capsys=capsys)


def test_fails_on_a_changed_file(monkeypatch, capsys, tmp_path):
    kept = tmp_path / "out" / "a.sv"
    kept.parent.mkdir()
    kept.write_text("module a; endmodule\n")

    def clobber_then_refuse(args):
        kept.write_text("")
        _refuse(args)

    monkeypatch.setattr(cli, "build_parser", _parser_running(clobber_then_refuse))
    with pytest.raises(AssertionError, match="files changed"):
        assert_refused(["boom"], field="range", capsys=capsys, keep=[tmp_path])


def test_fails_on_two_lines(monkeypatch, capsys):
    def two_lines(args):
        import sys

        print("warning: something", file=sys.stderr)
        _refuse(args)

    monkeypatch.setattr(cli, "build_parser", _parser_running(two_lines))
    with pytest.raises(AssertionError, match="one line"):
        assert_refused(["boom"], field="range", capsys=capsys)


def test_snapshot_sees_links(tmp_path):
    (tmp_path / "t").write_text("x")
    (tmp_path / "l").symlink_to("t")
    assert snapshot(tmp_path)[str(tmp_path / "l")] == "link:t"
