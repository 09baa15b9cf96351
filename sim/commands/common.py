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


class InputFile:
    """A command-line value naming a file the command reads: what ``--resume`` hashes by content.

    Made only by :func:`input_file`; ``kind`` says how the name resolves (see there).
    """

    kind: str = ""


class ScenarioName(str, InputFile):
    """A scenario named on the command line: a TOML path or a shipped stem (the text as given)."""


class InputPath(type(Path()), InputFile):  # type: ignore[misc] # Path's concrete class (PosixPath) on 3.11
    """A path of a file the command reads (a policy, a record)."""


def input_file(kind: str) -> Callable[[str], Any]:
    """The option type of every option or argument that names a file the command reads.

    ``kind``: a scenario kind of :data:`sim.scenario.files.KINDS` (``"tracks"``, ``"surfaces"``
    ...: a path or a shipped stem; the value is the text given, a ``str``) or another file
    kind (``"policy"``, ``"record"``: a path, a ``Path``). The value keeps its kind, so the
    resume identity (:func:`sim.commands.runs.settings_of`) hashes the bytes of every file a
    command takes, whatever the option: a new file option is covered by being declared so.
    """
    from sim.scenario.files import KINDS

    def parse(text: str) -> ScenarioName | InputPath:
        value = ScenarioName(text) if kind in KINDS else InputPath(text)
        value.kind = kind
        return value
    parse.__name__ = f"{kind} file"
    parse.input_kind = kind  # type: ignore[attr-defined] # what tests read to find the file options
    return parse


def add_run_options(parser: argparse.ArgumentParser, command: str, seed: bool = True,
                    locked: bool = True) -> None:
    """Add ``--seed`` (unless ``seed`` is False) and ``--out`` (default ``media/<command>``).

    ``locked``: the command runs holding the folder's lock (:mod:`sim.tasks.run_lock`), which
    ``--out``'s help then describes.
    """
    if seed:
        parser.add_argument("--seed", type=nonnegative_int, default=DEFAULT_SEED,
                            help="root seed (an integer ≥ 0); the same seed gives the same bytes")
    tidy = ("; a rerun of the same command there first removes the files its previous run recorded "
            "(OUT/.steer-outputs.json; never other files), so nothing stale is shown") if locked else ""
    parser.add_argument("--out", type=out_folder, default=MEDIA / command,
                        help=f"folder the command writes into{tidy}")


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


def _checked(convert: Callable[[str], Any], ok: Callable[[Any], bool], what: str,
             bounds: dict[str, float] | None = None) -> Callable[[str], Any]:
    """An option type: ``convert(text)``, refused (one line) when NaN or not ``ok``.

    ``bounds`` (``gt``/``ge``/``lt``/``le``, as a scenario field's) is kept on the type as
    ``.bounds``: what the test of every numeric option reads to try it at and past its ends.
    """
    def parse(text: str) -> Any:
        try:
            value = convert(text)
        except (ValueError, OverflowError):
            raise argparse.ArgumentTypeError(f"expected a number, got {_short(text)}") from None
        if isinstance(value, float) and math.isnan(value) or not ok(value):
            raise argparse.ArgumentTypeError(f"must be {what}, got {_short(text, quoted=False)}")
        return value
    parse.__name__ = what
    parse.bounds = dict(bounds or {})  # type: ignore[attr-defined]
    return parse


def _short(text: str, quoted: bool = True) -> str:
    """A user's option text for a message: at most 40 characters, control characters escaped."""
    shown = repr(text) if quoted else text
    shown = shown if shown.isprintable() else shown.encode("unicode_escape").decode("ascii")
    return shown if len(shown) <= 40 else shown[:39] + "…"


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
    return _checked(_integer, lambda v: lo <= v <= hi, f"an integer in [{lo}, {hi:_}]", {"ge": lo, "le": hi})


def number_in(*, gt: float | None = None, ge: float | None = None, lt: float | None = None,
              le: float | None = None) -> Callable[[str], float]:
    """An option type: a finite number within the bounds (as a scenario field's ``param`` takes them).

    NaN, ±inf and anything outside is refused in one line: ``must be a number in (0, 1000000],
    got 2e6``.
    """
    from sim.scenario.schema import broken_bound, range_text

    bounds = {k: v for k, v in (("gt", gt), ("ge", ge), ("lt", lt), ("le", le)) if v is not None}
    return _checked(float, lambda v: math.isfinite(v) and broken_bound(v, bounds) is None,
                    f"a number {range_text(bounds)}", bounds)


def spec_number(cls: type, name: str) -> Callable[[str], Any]:
    """An option type with the bounds (and integer or not) of the scenario key ``name`` of spec ``cls``.

    One place for a bound: ``--grip`` takes what a file's ``[tyre] mu`` takes, ``--speed`` what
    the experiment's ``speed`` takes, ``--episodes`` what its ``episodes`` takes.
    """
    import typing

    from sim.scenario.schema import fields_of

    field, tp = next((f, tp) for f, tp in fields_of(cls) if f.name == name)
    bounds = {k: field.metadata[k] for k in ("gt", "ge", "lt", "le") if field.metadata.get(k) is not None}
    if tp is int or int in typing.get_args(tp):
        return int_in(bounds["ge"], bounds["le"])
    return number_in(**bounds)


positive_int = int_in(1, MAX_COUNT)
nonnegative_int = int_in(0, 2**64 - 1)  # seeds take any 64-bit value
scale = number_in(ge=1e-6, le=1e6)  # a positive parameter of a learner or a figure (steps, temperatures)
unit_interval = number_in(ge=0, le=1)
open_unit_interval = number_in(gt=0, lt=1)
half_open_unit = number_in(gt=0, le=1)


def number_list(item: Callable[[str], float], most: int = 50) -> Callable[[str], tuple[float, ...]]:
    """An option type: comma-separated numbers of type ``item`` (``0.5,1,2``), distinct, in order given."""
    def parse(text: str) -> tuple[float, ...]:
        parts = [p.strip() for p in text.split(",")]
        if not text.strip() or any(not p for p in parts):
            raise argparse.ArgumentTypeError(f"expected comma-separated numbers > 0 (like 0.5,1,2), "
                                             f"got {_short(text)}")
        if len(parts) > most:
            raise argparse.ArgumentTypeError(f"at most {most} values, got {len(parts)}")
        values = tuple(item(p) for p in parts)
        if len(set(values)) != len(values):
            raise argparse.ArgumentTypeError(f"the values must be distinct, got {_short(text)}")
        return values
    parse.__name__ = f"comma-separated {item.__name__}"
    parse.bounds = getattr(item, "bounds", {})  # type: ignore[attr-defined]
    return parse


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
    """Print the files a command wrote (one line each, whatever characters the paths hold)."""
    from sim.tasks.progress import path_text

    for path in paths:
        say(f"wrote {path_text(path)}")


def page(out: Path, title: str, report: Sequence[str] = ()) -> Path:
    """Write the run's ``index.html`` (:func:`sim.pages.write_index`) and print where it is.

    Call it inside the run (its lock held): the page reads only the files steer runs wrote in
    ``out`` (:func:`sim.tasks.run_files.outputs`), this run's own for its kind.
    """
    from sim.pages import write_index
    from sim.tasks.progress import path_text
    from sim.tasks.run_files import outputs

    path = write_index(Path(out), title, report=report, files=outputs(Path(out)))
    say(f"page: {path_text(path)} (open it in a browser)")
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
