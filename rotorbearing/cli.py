"""Command-line interface: ``rotorbearing <command> ...``.

Each command lives in ``rotorbearing/commands/<name>.py`` and provides
``add_parser(subparsers)`` (which registers the sub-command and sets
``func``) so that this module stays a thin dispatcher.

Every failure class becomes its exit code here, once (:data:`rotorbearing.faults.EXIT_CODES`):
bad input 2, an environment failure (disk full, quota, read-only file system) 74, Ctrl-C 130,
each with a one-paragraph message and no traceback; a failed model run is the command's own 1.
"""

from __future__ import annotations

import importlib
import sys

from rotorbearing._validation import ParameterError
from rotorbearing.argparsing import ArgumentParser
from rotorbearing.faults import EXIT_BAD_INPUT, EXIT_ENVIRONMENT, EXIT_INTERRUPTED, ResourceError, is_resource_error
from rotorbearing.interrupt import enable_ctrl_c

#: Command modules, in the order they appear in ``--help``.
COMMANDS = ("run", "friction", "reduced", "modes", "static", "sweep", "simulate", "view", "stability")


def build_parser() -> ArgumentParser:
    parser = ArgumentParser(
        prog="rotorbearing",
        description="Friction-induced vibration of a water-lubricated stern bearing.",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in COMMANDS:
        try:
            mod = importlib.import_module(f"rotorbearing.commands.{name}")
        except ModuleNotFoundError as exc:
            if exc.name == f"rotorbearing.commands.{name}":
                continue  # command not built yet
            raise
        mod.add_parser(sub)
    return parser


def main(argv=None) -> int:
    """Entry point of the ``rotorbearing`` console script. Returns the exit code."""
    enable_ctrl_c()  # also when started with SIGINT ignored (a shell's background job)
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
    except KeyboardInterrupt:
        print("rotorbearing: interrupted (Ctrl-C) before anything ran", file=sys.stderr)
        return EXIT_INTERRUPTED
    prog = f"rotorbearing {args.command}"
    try:
        return int(args.func(args) or 0)
    except ParameterError as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except ResourceError as exc:
        print(f"{prog}: environment error (exit {EXIT_ENVIRONMENT}): {exc}", file=sys.stderr)
        return EXIT_ENVIRONMENT
    except OSError as exc:
        if not is_resource_error(exc):
            raise
        where = f" writing {exc.filename}" if exc.filename else ""
        print(f"{prog}: environment error (exit {EXIT_ENVIRONMENT}){where}: {exc.strerror or exc}; free space "
              "(or choose another --out) and rerun the same command", file=sys.stderr)
        return EXIT_ENVIRONMENT
    except KeyboardInterrupt as exc:
        text = str(exc) or ("interrupted (Ctrl-C); files are written atomically, so none is left half-written; "
                            "give the same command again (a campaign or sweep resumes from its finished cases)")
        print(f"{prog}: {text}", file=sys.stderr)
        return EXIT_INTERRUPTED


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
