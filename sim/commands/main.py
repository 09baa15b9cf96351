"""Entry point of the ``steer`` command."""

from __future__ import annotations

import argparse
import os
import signal
import sys
import threading
from typing import Any

from learners.errors import InputError
from sim.commands import command_modules
from sim.commands.common import Formatter, Parser, printable
from sim.tasks.executors import Terminated, on_sigterm
from sim.tasks.progress import path_text


def build_parser() -> argparse.ArgumentParser:
    """The full ``steer`` parser, assembled from every command module."""
    parser = Parser(prog="steer", formatter_class=Formatter,
                    description="Steer: tabular reinforcement learners steering vehicles on "
                                "rigid-body physics (thesis reproduction and testbed).")
    sub = parser.add_subparsers(title="commands", metavar="COMMAND", parser_class=Parser)
    for module in command_modules():
        register = getattr(module, "register", None)
        if register is not None:
            register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run ``steer``; return the exit status (0 ok, 2 bad input, 130 interrupted, 143 terminated)."""
    for stream in (sys.stdout, sys.stderr):  # e.g. PYTHONIOENCODING=ascii: "Δα" prints as "\u0394\u03b1"
        reconfigure = getattr(stream, "reconfigure", None)
        if reconfigure is not None:
            reconfigure(errors="backslashreplace")
    parser = build_parser()
    args = parser.parse_args(argv)
    func = getattr(args, "func", None)
    if func is None:
        parser.print_help()
        return 2
    main_thread = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGTERM, on_sigterm) if main_thread else None  # SIGTERM is Ctrl-C
    try:
        return _run(parser, func, args)
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


def _run(parser: argparse.ArgumentParser, func: Any, args: argparse.Namespace) -> int:
    """``func(args)`` with every expected failure turned into one line and an exit status."""
    try:
        status = func(args)
    except InputError as error:
        print(printable(f"{parser.prog}: error: {error}"), file=sys.stderr)
        return 2
    except Terminated:
        print(f"{parser.prog}: terminated", file=sys.stderr)
        return 143
    except KeyboardInterrupt:
        print(f"{parser.prog}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # output piped into e.g. `head`: stop quietly
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141
    except OSError as error:  # the file system refused (not a folder, no permission, disk full)
        where = f"{path_text(error.filename)}: " if error.filename else ""  # a line break stays escaped
        print(f"{parser.prog}: error: {where}{error.strerror or error}", file=sys.stderr)
        return 2
    return int(status or 0)


if __name__ == "__main__":
    sys.exit(main())
