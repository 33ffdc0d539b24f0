# SPDX-License-Identifier: MIT
"""``octofuzz`` command line: wires subcommands to golden/, hw/ and sim/.

Each module in :mod:`octofuzz.commands` defines ``register(commands)``, where
``commands.add(("report", "vision"), help=...)`` returns an
:class:`argparse.ArgumentParser` for that (possibly nested) subcommand; the
parser's ``func`` default is called with the parsed namespace and returns the
exit code.

:func:`main` is the one error boundary around every command:

- errors the user can fix (:class:`octofuzz.golden.errors.UserError`, :class:`OSError` with its
  path, :class:`MemoryError`, text that is not UTF-8) print one line
  ``octofuzz: error: <file or field>: <reason>`` and exit 2, as do argparse's own errors
  (:class:`octofuzz.options.Parser`);
- Ctrl-C exits 130 (outputs are written whole or not at all, so earlier ones stay);
- anything else is a bug: one line naming the exception, asking for a report, exit 70;
  the traceback only with ``--debug`` or ``OCTOFUZZ_DEBUG=1``.
"""

from __future__ import annotations

import argparse
import errno
import importlib
import os
import pkgutil
import sys
import traceback

import octofuzz.commands
from octofuzz.golden.errors import UserError
from octofuzz.options import Parser

__all__ = ["main", "build_parser", "EXIT_USER", "EXIT_INTERNAL", "EXIT_INTERRUPTED"]

EXIT_USER = 2  # bad input (the README's promise)
EXIT_INTERNAL = 70  # EX_SOFTWARE: a bug in octofuzz
EXIT_INTERRUPTED = 130  # 128 + SIGINT

#: Help lines of command groups that exist only as parents of subcommands.
GROUP_HELP = {
    ("report",): "reports: quant (error vs float), vision (accuracy), closed-loop (settling)",
    ("sim",): "simulations: closed-loop (octocopter plant with a controller in the loop)",
}


class CommandTree:
    """Creates nested argparse subcommands on demand, in the order they are added."""

    def __init__(self, root: argparse.ArgumentParser):
        self._parsers: dict[tuple[str, ...], argparse.ArgumentParser] = {(): root}
        self._subparsers: dict[tuple[str, ...], argparse._SubParsersAction] = {}

    def _subparsers_of(self, path: tuple[str, ...]) -> argparse._SubParsersAction:
        if path not in self._subparsers:
            parser = self.get(path)
            self._subparsers[path] = parser.add_subparsers(
                dest="_cmd_" + "_".join(path or ("root",)), metavar="COMMAND"
            )
        return self._subparsers[path]

    def get(self, path: tuple[str, ...], help: str | None = None) -> argparse.ArgumentParser:
        """The parser at ``path``, created (with its parents) if missing."""
        if path not in self._parsers:
            parent = self.get(path[:-1])
            sub = self._subparsers_of(path[:-1])
            help = help or GROUP_HELP.get(path)
            parser = sub.add_parser(path[-1], help=help, description=help)
            parser.set_defaults(func=lambda args, p=parser: (p.print_help(), 2)[1])
            self._parsers[path] = parser
            del parent
        return self._parsers[path]

    def add(self, path: tuple[str, ...], help: str) -> argparse.ArgumentParser:
        """A new parser for command ``path`` (a tuple of words)."""
        return self.get(tuple(path), help=help)


def build_parser() -> argparse.ArgumentParser:
    root = Parser(
        prog="octofuzz",
        description="Fixed-point co-design toolkit for the fuzzy octocopter stabilizer "
        "and the Hopfield decision network (Zynq-7000).",
    )
    root.add_argument(
        "--debug",
        action="store_true",
        help="print the traceback of an internal error (also OCTOFUZZ_DEBUG=1)",
    )
    root.set_defaults(func=lambda args: (root.print_help(), 2)[1])
    tree = CommandTree(root)
    for info in sorted(pkgutil.iter_modules(octofuzz.commands.__path__), key=lambda m: m.name):
        module = importlib.import_module(f"octofuzz.commands.{info.name}")
        register = getattr(module, "register", None)
        if register is not None:
            register(tree)
    return root


def _error(reason: str) -> int:
    print(f"octofuzz: error: {' '.join(str(reason).split())}", file=sys.stderr)
    return EXIT_USER


def _os_error(exc: OSError) -> str:
    """``<path>: <reason>`` for an OSError (both paths of a rename)."""
    reason = exc.strerror or str(exc)
    if exc.filename is None:
        return f"{errno.errorcode.get(exc.errno or 0, 'I/O')}: {reason}"
    where = str(exc.filename)
    if exc.filename2 is not None:
        where += f" -> {exc.filename2}"
    return f"{where}: {reason}"


class _GuardedStdout:
    """sys.stdout, but a failed write (a full disk, an I/O error) is a UserError naming
    standard output; a closed pipe stays BrokenPipeError."""

    def __init__(self, stream):
        self._stream = stream

    def __getattr__(self, name):
        return getattr(self._stream, name)

    def _guard(self, call, *args):
        try:
            return call(*args)
        except BrokenPipeError:
            raise
        except OSError as exc:
            _silence_stdout()
            raise UserError(f"standard output: {exc.strerror or exc}") from None

    def write(self, text):
        return self._guard(self._stream.write, text)

    def writelines(self, lines):
        return self._guard(self._stream.writelines, lines)

    def flush(self):
        return self._guard(self._stream.flush)


def _silence_stdout() -> None:
    """Point stdout at /dev/null so that the interpreter's final flush cannot fail again."""
    try:
        if not sys.__stdout__ or sys.__stdout__.fileno() != sys.stdout.fileno():
            return  # captured (tests): nothing to silence
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, AttributeError, ValueError):
        pass  # not a real file descriptor (captured in tests): nothing to silence


def _debugging(argv: list[str]) -> bool:
    return os.environ.get("OCTOFUZZ_DEBUG", "") not in ("", "0") or "--debug" in argv


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    debug = _debugging(argv)
    if "--debug" in argv:  # accepted anywhere on the line, not only before the command
        argv.remove("--debug")
    real_stdout = sys.stdout
    sys.stdout = _GuardedStdout(real_stdout)
    try:
        return _run(argv, debug)
    finally:
        sys.stdout = real_stdout


def _run(argv: list[str], debug: bool) -> int:
    try:
        parser = build_parser()
        try:
            args = parser.parse_args(argv)
        except SystemExit as exc:  # --help (0) or an argparse error already printed (2)
            return exc.code if isinstance(exc.code, int) else EXIT_USER
        code = args.func(args)
        sys.stdout.flush()  # a full disk is reported here, by name
        return int(code or 0)
    except UserError as exc:
        return _error(str(exc))
    except KeyboardInterrupt:
        print("octofuzz: interrupted; earlier outputs are unchanged", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        _silence_stdout()  # `octofuzz ... | head`: the reader left, nothing to report
        return 0
    except MemoryError:
        return _error("memory: the machine ran out of memory; give a smaller size")
    except UnicodeDecodeError as exc:
        return _error(f"input: not UTF-8 text ({exc.reason} at byte {exc.start})")
    except OSError as exc:
        return _error(_os_error(exc))
    except RecursionError:
        return _error("input: nested too deeply to process")
    except Exception as exc:  # a bug: say so in one line, ask for a report
        if debug:
            traceback.print_exc()
        where = "" if debug else "; run again with --debug for the traceback"
        first = " ".join(str(exc).split())[:200]
        print(
            f"octofuzz: internal error: {type(exc).__name__}: {first} (this is a bug in "
            f"octofuzz: please report it with the command line{where})",
            file=sys.stderr,
        )
        return EXIT_INTERNAL


if __name__ == "__main__":
    sys.exit(main())
