"""Progress bars (tqdm on stderr; silent when stderr is not a terminal) and one-line notices."""

from __future__ import annotations

import os
import sys
from collections.abc import Iterable, Iterator
from typing import TypeVar

from tqdm import tqdm

T = TypeVar("T")


def _disabled() -> bool | None:
    # None lets tqdm decide: off when stderr is not a TTY (CI logs, pipes).
    return True if os.environ.get("STEER_NO_PROGRESS") else None


def progress(iterable: Iterable[T], *, total: int | None = None, desc: str = "") -> Iterator[T]:
    """Iterate ``iterable`` with a progress bar labelled ``desc``."""
    yield from tqdm(iterable, total=total, desc=desc, leave=False, disable=_disabled())


def bar(total: int, desc: str = "") -> tqdm:
    """A manual progress bar: call ``.update(n)`` and ``.close()``."""
    return tqdm(total=total, desc=desc, leave=False, disable=_disabled())


def warn(text: str) -> None:
    """Print a one-line notice to stderr."""
    print(text, file=sys.stderr, flush=True)


def path_text(path: object) -> str:
    r"""A path for one line of output: every control character escaped (``\n``, ``\x1b``), newlines too.

    A folder named with a line break then cannot forge a second output line.
    """
    text = str(path)
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() else c.encode("unicode_escape").decode("ascii") for c in text)
