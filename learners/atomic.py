"""Atomic file writing (learners cannot import sim; :mod:`sim.atomic` uses this): temporary file, then rename.

An interrupted write never leaves a half-written file where a good one was. A watcher
(:func:`watching`; the run lock of :mod:`sim.tasks.run_lock` is one) is told each temporary
file's exact name before it is created and each target once it is in place, so whoever tidies
up after a killed process removes exactly the files that were made, never files that merely
look alike.
"""

from __future__ import annotations

import contextlib
import os
import secrets
import shutil
from collections.abc import Iterator
from pathlib import Path
from typing import Protocol


class Watcher(Protocol):
    """Told about every atomic write while registered with :func:`watching`."""

    def creating(self, temporary: Path) -> None:
        """``temporary`` is about to be created (it does not exist yet)."""

    def not_made(self, temporary: Path) -> None:
        """``temporary`` was not created by us after all (the name was taken); never remove it."""

    def wrote(self, target: Path) -> None:
        """``target`` has just been renamed into place."""


_WATCHERS: list[Watcher] = []


@contextlib.contextmanager
def watching(watcher: Watcher) -> Iterator[Watcher]:
    """Tell ``watcher`` about every atomic write in this process while the block runs."""
    _WATCHERS.append(watcher)
    try:
        yield watcher
    finally:
        _WATCHERS.remove(watcher)


def file_in_the_way(folder: str | os.PathLike[str]) -> Path | None:
    """The nearest existing one of ``folder`` and its parents if it is a file (nothing fits under it)."""
    folder = Path(folder)
    for p in (folder, *folder.parents):
        if p.exists():
            return None if p.is_dir() else p
    return None


def write_bytes(path: str | os.PathLike[str], data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically; return the path."""
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)


def write_text(path: str | os.PathLike[str], text: str) -> Path:
    """Write UTF-8 ``text`` to ``path`` atomically; return the path."""
    return write_bytes(path, text.encode("utf-8"))


def copy_file(source: str | os.PathLike[str], path: str | os.PathLike[str]) -> Path:
    """Copy ``source`` to ``path`` atomically (:func:`atomic_path`); return the path."""
    with atomic_path(path) as tmp:
        shutil.copyfile(source, tmp)
    return Path(path)


def _temporary(target: Path) -> Path:
    """Create ``.stem.xxxxxxxx.suffix`` beside ``target`` exclusively (watchers are told first)."""
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_CLOEXEC", 0)
    for _ in range(100):
        tmp = target.parent / f".{target.stem}.{secrets.token_hex(4)}{target.suffix}"
        for watcher in _WATCHERS:
            watcher.creating(tmp)
        try:
            fd = os.open(tmp, flags, 0o666)  # the umask applies, as for any file
        except FileExistsError:
            for watcher in _WATCHERS:
                watcher.not_made(tmp)
            continue
        except BaseException:
            for watcher in _WATCHERS:
                watcher.not_made(tmp)
            raise
        os.close(fd)
        return tmp
    raise FileExistsError(f"no free temporary name beside {target}")


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path (same folder and suffix as ``path``); rename it over ``path`` on success.

    On an exception the temporary file is removed and ``path`` is left untouched.
    """
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    try:
        tmp_path = _temporary(target)
    except OSError as error:  # a read-only or full folder: name the file meant, not the temporary
        raise OSError(error.errno, error.strerror or str(error), str(target)) from None
    try:
        yield tmp_path
        os.replace(tmp_path, target)
    except OSError as error:
        tmp_path.unlink(missing_ok=True)
        if error.filename is None or error.filename == str(tmp_path):  # name the file meant
            raise OSError(error.errno, error.strerror or str(error), str(target)) from None
        raise
    except BaseException:
        tmp_path.unlink(missing_ok=True)
        raise
    for watcher in _WATCHERS:
        watcher.wrote(target)
