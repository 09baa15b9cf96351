"""Reading user files with bounded memory and time (learners and sim both read through here).

Only regular files are read (a folder, FIFO, device or socket is refused at once, never waited
on), each kind of file has a size cap, a gzip stream is decompressed only up to that cap, and
the text is parsed once. Every refusal is one :class:`~learners.errors.InputError` line naming
the file. JSON and TOML nested too deep (``RecursionError``) or holding numbers too long for
Python (``ValueError``/``OverflowError``) are bad input like any other syntax error.

Caps (bytes of the file, or of the decompressed text of a ``.gz`` file), generous for anything
Steer writes: a thesis policy is a few kB, a learning record a few MB.
"""

from __future__ import annotations

import gzip
import io
import json
import os
import stat
import zlib
from pathlib import Path
from typing import Any

from learners.errors import InputError

MiB = 2**20
LIMITS: dict[str, int] = {
    "policy": 32 * MiB,  # policy.json: Q and n(s, a) of up to about a million state-action pairs
    "record": 32 * MiB,  # a record's JSON text (after gunzip)
    "scenario": 1 * MiB,  # a TOML track, rig or experiment
    "task": 256 * MiB,  # one kept task result (OUT/.tasks/*.npz)
    "settings": 1 * MiB,  # OUT/.tasks/settings.json, run.json, the run lock
}
DEPTH = 64  # deepest nesting of JSON arrays and objects accepted (Steer writes at most about 6)


def size_text(n: int) -> str:
    """``n`` bytes for a message: "512 B", "3.2 MiB"."""
    return f"{n} B" if n < 1024 else f"{n / MiB:.3g} MiB" if n >= MiB else f"{n / 1024:.3g} KiB"


def read_bytes(path: str | os.PathLike[str], kind: str, *, what: str | None = None) -> bytes:
    """The bytes of the regular file ``path``, at most ``LIMITS[kind]``; :class:`InputError` otherwise.

    The file is opened without blocking (a FIFO does not wait for a writer) and checked with
    ``fstat`` on the opened descriptor, so a file swapped for a FIFO after a check is still refused.
    """
    path = Path(path)
    what = what or kind
    limit = LIMITS[kind]
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0))
    except FileNotFoundError:
        raise InputError(f"{path}: no such {what} file") from None
    except IsADirectoryError:
        raise InputError(f"{path}: is a folder, not a {what} file") from None
    except (OSError, ValueError) as error:  # ValueError: a NUL byte in the name
        reason = getattr(error, "strerror", None) or error
        raise InputError(f"{path}: cannot read {what} file ({reason})") from None
    try:
        info = os.fstat(fd)
        if stat.S_ISDIR(info.st_mode):
            raise InputError(f"{path}: is a folder, not a {what} file")
        if not stat.S_ISREG(info.st_mode):
            raise InputError(f"{path}: not a regular file (a FIFO, device or socket); give a {what} file")
        if info.st_size > limit:
            raise InputError(f"{path}: {size_text(info.st_size)} is over the {size_text(limit)} limit of a "
                             f"{what} file")
        with os.fdopen(fd, "rb", closefd=False) as handle:
            data = handle.read(limit + 1)  # the file may grow after fstat
    except OSError as error:
        raise InputError(f"{path}: cannot read {what} file ({error.strerror or error})") from None
    finally:
        os.close(fd)
    if len(data) > limit:
        raise InputError(f"{path}: over the {size_text(limit)} limit of a {what} file")
    return data


def gunzip(data: bytes, kind: str, where: str, *, what: str | None = None) -> bytes:
    """Decompress a gzip stream, stopping past ``LIMITS[kind]`` bytes (a gzip bomb is refused)."""
    limit = LIMITS[kind]
    try:
        with gzip.GzipFile(fileobj=io.BytesIO(data)) as stream:
            out = stream.read(limit + 1)
    except (EOFError, OSError, ValueError, zlib.error) as error:
        raise InputError(f"{where}: truncated or damaged gzip stream ({_first_line(error)})") from None
    if len(out) > limit:
        raise InputError(f"{where}: decompresses to over the {size_text(limit)} limit of a "
                         f"{what or kind} file")
    return out


def parse_json(text: str | bytes, where: str, *, what: str = "JSON") -> Any:
    """``json.loads`` with NaN/Infinity refused and any failure (depth, huge numbers) one line."""
    try:
        value = json.loads(text, parse_constant=_reject_constant)
    except RecursionError:
        raise InputError(f"{where}: not valid {what} (nested too deeply)") from None
    except UnicodeDecodeError:
        raise InputError(f"{where}: not valid {what} (not UTF-8 text)") from None
    except (ValueError, OverflowError) as error:
        raise InputError(f"{where}: not valid {what} ({_first_line(error)})") from None
    check_depth(value, where)
    return value


def read_json(path: str | os.PathLike[str], kind: str, *, what: str | None = None) -> Any:
    """:func:`read_bytes` (gunzipped if it starts like gzip) then :func:`parse_json`."""
    data = read_bytes(path, kind, what=what)
    if data[:2] == b"\x1f\x8b":
        data = gunzip(data, kind, str(path), what=what)
    return parse_json(data, str(path), what=f"{what or kind} JSON")


def check_depth(value: Any, where: str, limit: int = DEPTH) -> None:
    """Refuse containers nested deeper than ``limit`` (later recursive code would overflow the stack).

    A top-level array or object is level 1; the policy runners (learners/runners/GUIDE.md) count so.
    """
    level = [value]
    for _ in range(limit):
        below: list[Any] = []
        for item in level:
            if isinstance(item, dict):
                below.extend(v for v in item.values() if isinstance(v, list | dict))
            elif isinstance(item, list):
                below.extend(v for v in item if isinstance(v, list | dict))
        if not below:
            return
        level = below
    raise InputError(f"{where}: nested more than {limit} levels deep")


def _reject_constant(name: str) -> float:
    raise ValueError(f"{name} is not allowed")


def _first_line(error: BaseException) -> str:
    text = str(error).splitlines()
    return text[0] if text else type(error).__name__
