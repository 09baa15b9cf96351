"""Conventions every command shares: ``--seed``, ``--out``, one-line errors, checked option types."""

from __future__ import annotations

import argparse
import math
import re
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, NoReturn

from learners.seeding import DEFAULT_SEED  # the --seed default (also importable from here)
from sim.tasks.progress import warn  # noqa: F401 - commands import it from here

MEDIA = Path("media")


# argparse reads "-1" and "-.5" as numbers, not options; this also takes "-1e-3" and "-2.5E+4"
NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")


class Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line on stderr and exit status 2.

    Long options must be spelt in full: an abbreviation would be read as whichever option it
    begins (``--seed`` as ``--seeds`` where only that exists), silently.
    """

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault("allow_abbrev", False)
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = NEGATIVE_NUMBER

    def error(self, message: str) -> NoReturn:  # noqa: D102
        self.exit(2, f"{self.prog}: error: {message}\n")


class Formatter(argparse.ArgumentDefaultsHelpFormatter, argparse.RawDescriptionHelpFormatter):
    """Show defaults in --help (unless None, False or already in the help) and keep line breaks."""

    def _get_help_string(self, action: argparse.Action) -> str | None:
        text = action.help or ""
        if action.default is None or action.default is False or "default" in text:
            return text
        return super()._get_help_string(action)


def out_folder(text: str) -> Path:
    """``--out``: a folder to write into (made if missing); an existing file is refused."""
    from sim.atomic import file_in_the_way

    if not text.strip():
        raise argparse.ArgumentTypeError("must name a folder, got an empty name")
    path = Path(text)
    try:
        blocker = file_in_the_way(path)
    except (OSError, ValueError) as error:  # a name too long, a NUL byte
        raise argparse.ArgumentTypeError(f"{text[:40]}{'…' if len(text) > 40 else ''}: "
                                         f"{getattr(error, 'strerror', None) or error}") from None
    if blocker is not None:
        raise argparse.ArgumentTypeError(f"{blocker} is a file, not a folder")
    return path


def add_run_options(parser: argparse.ArgumentParser, command: str, seed: bool = True) -> None:
    """Add ``--seed`` (unless ``seed`` is False) and ``--out`` (default ``media/<command>``)."""
    if seed:
        parser.add_argument("--seed", type=nonnegative_int, default=DEFAULT_SEED,
                            help="root seed (an integer ≥ 0); the same seed gives the same bytes")
    parser.add_argument("--out", type=out_folder, default=MEDIA / command,
                        help="folder the command writes into")


FILM_FORMATS = ("mp4", "gif")  # what ``--films`` takes; an MP4 with a GIF beside it is its small fallback


def film_formats(text: str) -> tuple[str, ...]:
    """``--films``: ``mp4,gif``, ``mp4``, ``gif`` or ``none`` (no films) as a tuple of formats."""
    if text.strip().lower() == "none":
        return ()
    parts = [p.strip().lower() for p in text.split(",")]
    bad = [p for p in parts if p not in FILM_FORMATS]
    if not text.strip() or bad:
        raise argparse.ArgumentTypeError(f"expected mp4, gif, mp4,gif or none, got {text!r}")
    return tuple(f for f in FILM_FORMATS if f in parts)


def add_film_options(parser: argparse.ArgumentParser, default: Sequence[str] = FILM_FORMATS,
                     what: str = "the animations (films)") -> None:
    """Add ``--films mp4,gif|none`` and its shorthand ``--no-films`` (both set ``args.films``, a tuple).

    Every command that writes films takes these two. ``--video`` (the racing car's older name,
    one of mp4, gif, none) is kept as a hidden alias.
    """
    films = parser.add_mutually_exclusive_group()
    films.add_argument("--films", type=film_formats, default=tuple(default), metavar="mp4,gif|none",
                       help=f"formats of {what}: mp4, gif, mp4,gif (an MP4 with a small GIF beside it, "
                            f"which every browser plays) or none (default: {','.join(default) or 'none'})")
    films.add_argument("--no-films", dest="films", action="store_const", const=(),
                       help="write no films (shorthand for --films none)")
    films.add_argument("--video", dest="films", type=film_formats, help=argparse.SUPPRESS)


def subcommand(subparsers: argparse._SubParsersAction, name: str, help_text: str,
               func: Callable[[argparse.Namespace], int | None],
               description: str | None = None) -> argparse.ArgumentParser:
    """Add a subcommand parser that runs ``func(args)``."""
    # help is %-formatted in the group's list ("80 %%" prints "80 %"), a description is not
    p = subparsers.add_parser(name, help=help_text, description=description or help_text.replace("%%", "%"),
                              formatter_class=Formatter)
    p.set_defaults(func=func)
    return p


def group(subparsers: argparse._SubParsersAction, name: str,
          help_text: str) -> argparse._SubParsersAction:
    """Return the sub-subparsers of group ``name`` (e.g. ``bandit``), creating it once.

    Several command modules may add commands to one group.
    """
    cache: dict[str, argparse._SubParsersAction] = subparsers.__dict__.setdefault("_groups", {})
    if name not in cache:
        p = subparsers.add_parser(name, help=help_text, description=help_text,
                                  formatter_class=Formatter)
        p.set_defaults(func=lambda _args, p=p: (p.print_help(), 2)[1])
        cache[name] = p.add_subparsers(title="commands", metavar="COMMAND",
                                       parser_class=Parser)
    return cache[name]


def _checked(convert: Callable[[str], float], ok: Callable[[float], bool], what: str):
    def parse(text: str):
        try:
            value = convert(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
        if isinstance(value, float) and math.isnan(value) or not ok(value):
            raise argparse.ArgumentTypeError(f"must be {what}, got {text}")
        return value
    parse.__name__ = what
    return parse


MAX_COUNT = 10**9  # the largest count any option takes (episodes, epochs, plays, steps, frames ...)


def _integer(text: str) -> int:
    """An integer option: ``"120"``, or a whole number written as ``"1e6"``."""
    try:
        return int(text)
    except ValueError:
        value = float(text)  # ValueError again: not a number at all
        if not value.is_integer():
            raise ValueError(text) from None
        return int(value)


def int_in(lo: int, hi: int) -> Callable[[str], int]:
    """An option type: an integer in [lo, hi] (a larger count would run for days or exhaust memory)."""
    return _checked(_integer, lambda v: lo <= v <= hi, f"an integer in [{lo}, {hi:_}]")


positive_int = int_in(1, MAX_COUNT)
nonnegative_int = int_in(0, 2**64 - 1)  # seeds take any 64-bit value
positive_float = _checked(float, lambda v: 0 < v < math.inf, "a number > 0")
unit_interval = _checked(float, lambda v: 0 <= v <= 1, "in [0, 1]")
open_unit_interval = _checked(float, lambda v: 0 < v < 1, "in (0, 1)")
half_open_unit = _checked(float, lambda v: 0 < v <= 1, "in (0, 1]")
finite_float = _checked(float, lambda v: math.isfinite(v), "a finite number")


def say(text: str = "") -> None:
    """Print to stdout (the command's report); control characters from files are shown escaped."""
    print(printable(text), flush=True)


def printable(text: str) -> str:
    r"""``text`` with every control character but the newline escaped, as ``\x1b``.

    A name in a file then cannot move the cursor, clear the screen or retitle the terminal.
    """
    if text.isprintable():
        return text
    return "\n".join("".join(c if c.isprintable() else c.encode("unicode_escape").decode("ascii")
                             for c in line) for line in text.split("\n"))


def wrote(paths: list[Path]) -> None:
    """Print the files a command wrote."""
    for path in paths:
        say(f"wrote {path}")


def page(out: Path, title: str, report: Sequence[str] = ()) -> Path:
    """Write the run's ``index.html`` (:func:`sim.pages.write_index`) and print where it is."""
    from sim.pages import write_index

    path = write_index(Path(out), title, report=report)
    say(f"page: {path} (open it in a browser)")
    return path


def rule_names(text: str) -> list[str]:
    """``--rules egreedy,ucb``: rule names, each one of :data:`learners.selection.RULE_NAMES`."""
    from learners.errors import InputError
    from learners.selection import RULE_NAMES

    rules = [r for r in text.split(",") if r]
    bad = [r for r in rules if r not in RULE_NAMES]
    if bad or not rules:
        raise InputError(f"--rules: each must be one of {', '.join(RULE_NAMES)}, got {','.join(rules)!r}")
    return rules
