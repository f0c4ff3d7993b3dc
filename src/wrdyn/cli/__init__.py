"""The ``wrdyn`` command line: a thin shell over the public Python API.

Every analysis command shares the system options (``--model``, ``--m-w``, ``--k-t``, ``--zeta`` or
``--c-t``, ``--m-t`` and the parameters of the models beyond the paper's: ``--k-H``, ``--m-b``,
``--k-p``, ``--c-p``), ``--speed-kmh`` and the track choice, runs every combination of the listed values and
prints a table, or with ``--json`` one object ``{"cases": [...]}``. Bad input prints one line
naming the flag and exits with status 2.

Commands load lazily: :data:`wrdyn.cli.commands.COMMAND_MODULES` names each command's module and
one-line help, so ``wrdyn --help`` lists every command without importing any of them (nor scipy or
matplotlib); only the module of the command being run is imported, and it appends its
:class:`Command` to ``COMMANDS``.

Modules: :mod:`.commands` (the registry), :mod:`.parsing` (flag values, one-line errors),
:mod:`.options` (the shared flags and the cases they ask for), :mod:`.output` (tables and JSON)
and one module per group of commands (:mod:`.frequency`, :mod:`.time`, :mod:`.assess`,
:mod:`.info`, :mod:`.latex`, :mod:`.models`, :mod:`.paper`). This module holds the entry point.
"""

from __future__ import annotations

import argparse
import os
import sys
import traceback
import warnings
from collections.abc import Sequence

from .. import __version__
from .commands import COMMAND_MODULES, Command, load_command
from .commands import COMMANDS as COMMANDS  # re-exported: the commands loaded so far
from .parsing import CliError, _Parser, parse_values

__all__ = ["EXIT_STATUSES", "CliError", "Command", "main", "parse_values"]

EXIT_OK, EXIT_REJECTED, EXIT_USAGE, EXIT_INTERNAL = 0, 1, 2, 3
#: Every exit status of ``wrdyn``: 0 done; 1 ``assess`` rejected some input files (or the reader
#: of the output went away); 2 bad input (one line naming the flag); 3 internal error (a bug).
EXIT_STATUSES = {
    EXIT_OK: "done",
    EXIT_REJECTED: "assess rejected some input files, or the output's reader went away",
    EXIT_USAGE: "bad input: one line naming the flag, its value and the allowed range",
    EXIT_INTERNAL: "internal error (a bug): one line; --debug shows the traceback",
}


def _requested_command(argv: Sequence[str]) -> str | None:
    """The command named on the command line: the first word that is not an option."""
    return next((a for a in argv if not a.startswith("-")), None)


def build_parser(command: str | None = None, *, every_command: bool = True) -> argparse.ArgumentParser:
    """The parser; only ``command``'s module is imported and its options added (None: no module).

    Every registered command appears in ``wrdyn --help`` with its one-line help; with
    ``every_command=False`` only ``command`` gets a subparser (a run of it: the other 14 cost
    ~2 ms each to build).
    """
    parser = _Parser(prog="wrdyn", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"wrdyn {__version__}")
    parser.add_argument(
        "--debug", action="store_true", help="show the traceback of an internal error (anywhere on the line)"
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name, (_module, help_line) in COMMAND_MODULES.items():
        if not every_command and name != command:
            continue
        p = sub.add_parser(name, help=help_line, description=help_line)
        if name == command:
            cmd = load_command(name)
            cmd.add_arguments(p)
            p.set_defaults(_run=cmd.run)
    return parser


def _debug(argv: list[str]) -> tuple[bool, list[str]]:
    """``--debug`` anywhere on the line (or ``WRDYN_DEBUG=1``), and the line without it."""
    rest = [a for a in argv if a != "--debug"]
    return len(rest) != len(argv) or os.environ.get("WRDYN_DEBUG", "") not in ("", "0"), rest


def _run(argv: list[str]) -> int:
    requested = _requested_command(argv)
    from .system import apply_model_path

    apply_model_path(argv)  # before the parser: the system flags include the path's models
    known = requested in COMMAND_MODULES
    before = argv[: argv.index(requested)] if known else argv
    # A run of one command builds its parser alone; `wrdyn --help ...` lists every command.
    parser = build_parser(
        requested if known else None, every_command=not known or "-h" in before or "--help" in before
    )
    args = parser.parse_args(argv)
    if not getattr(args, "_run", None):
        parser.print_help()
        return EXIT_USAGE
    return int(args._run(args) or 0)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``wrdyn`` console script; returns the exit status (:data:`EXIT_STATUSES`).

    A user error is one line naming the flag (exit 2). Anything else that goes wrong is a bug:
    one line ``wrdyn: internal error: ...`` (exit 3), its traceback with ``--debug``. A numpy
    RuntimeWarning (overflow, invalid value) is such an error too, never a number reported as a
    success.
    """
    debug, argv = _debug(sys.argv[1:] if argv is None else list(argv))
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", RuntimeWarning)
            return _run(argv)
    except BrokenPipeError:
        # The reader went away (e.g. `| head`): stop quietly, like other command-line tools.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_REJECTED
    except (CliError, ValueError, OSError, argparse.ArgumentError) as exc:
        if debug:
            traceback.print_exc()
        print(f"wrdyn: error: {_one_line(exc)}", file=sys.stderr)
        return EXIT_USAGE
    except Exception as exc:  # the guard: a bug, shown whole with --debug
        if debug:
            traceback.print_exc()
        print(
            f"wrdyn: internal error: {type(exc).__name__}: {_one_line(exc)}; "
            "rerun with --debug for the traceback",
            file=sys.stderr,
        )
        return EXIT_INTERNAL


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split()) or type(exc).__name__
