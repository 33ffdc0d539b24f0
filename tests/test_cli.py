# SPDX-License-Identifier: MIT
"""The CLI dispatcher: nested commands, one-line user errors, exit codes."""

import argparse

import pytest

from octofuzz import cli
from octofuzz.golden.errors import SpecError


def test_nested_commands_are_created_on_demand():
    root = argparse.ArgumentParser(prog="x")
    tree = cli.CommandTree(root)
    parser = tree.add(("report", "demo"), help="a demo report")
    parser.add_argument("--n", type=int)
    parser.set_defaults(func=lambda args: args.n)
    args = root.parse_args(["report", "demo", "--n", "7"])
    assert args.func(args) == 7


def test_user_error_is_one_line_and_exit_2(monkeypatch, capsys):
    def fake_parser():
        root = argparse.ArgumentParser(prog="octofuzz")
        tree = cli.CommandTree(root)
        p = tree.add(("boom",), help="fails")

        def run(args):
            raise SpecError("spec.toml: rules.rows[3][1]: unknown set 'XL'")

        p.set_defaults(func=run)
        return root

    monkeypatch.setattr(cli, "build_parser", fake_parser)
    assert cli.main(["boom"]) == 2
    err = capsys.readouterr().err
    assert err == "octofuzz: error: spec.toml: rules.rows[3][1]: unknown set 'XL'\n"


def test_real_parser_builds_and_prints_help(capsys):
    parser = cli.build_parser()
    with pytest.raises(SystemExit) as exc:
        parser.parse_args(["--help"])
    assert exc.value.code == 0
    assert "octofuzz" in capsys.readouterr().out
