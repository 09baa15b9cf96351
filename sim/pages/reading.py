"""How a page reads a run folder's files and names them in links: capped, no links followed, never code.

A page reads only the files its caller names (the run's outputs, :func:`sim.tasks.run_files.outputs`),
and each through :func:`read_text`: a regular file reached without following a symbolic link,
at most :data:`TEXT_LIMIT` bytes, UTF-8 with undecodable bytes replaced. A file name becomes a
link only through :func:`href`, percent-encoded so that no name (``javascript:alert(1)``) can
become a scheme, a query or markup.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path
from urllib.parse import quote

TEXT_LIMIT = 4 * 2**20  # [bytes] of one Markdown file shown on a page (Steer's largest tables: ~100 kB)


def read_text(path: Path, limit: int = TEXT_LIMIT) -> str | None:
    """The text of the regular file ``path`` (not a link); None if it is not one, or over ``limit`` bytes."""
    flags = os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_CLOEXEC
    try:
        fd = os.open(path, flags)
    except (OSError, ValueError):
        return None
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode) or info.st_size > limit:
            return None
        with os.fdopen(fd, "rb", closefd=False) as handle:
            data = handle.read(limit + 1)  # the file may grow after fstat
    except OSError:
        return None
    finally:
        os.close(fd)
    if len(data) > limit:
        return None
    return data.decode("utf-8", errors="replace")


def is_file(path: Path) -> bool:
    """``path`` is a regular file itself (a symbolic link, even to a file, is not)."""
    try:
        return stat.S_ISREG(os.lstat(path).st_mode)
    except (OSError, ValueError):
        return False


def href(name: str) -> str:
    """A relative link to the file ``name`` (posix, relative to the page), percent-encoded.

    Letters, digits, ``_.-~`` and ``/`` stay as they are (every name Steer writes), so
    ``learning.mp4`` is ``learning.mp4``; ``javascript:alert(1)`` is
    ``javascript%3Aalert%281%29``, a file beside the page, never a script.
    """
    link = quote(name, safe="/")
    return "./" + link if link.startswith("/") else link  # never "//host/…" nor an absolute path
