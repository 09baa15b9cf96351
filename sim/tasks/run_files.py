"""The files a run made in its ``--out`` folder, by exact name: its journal and the folder's manifest.

While a run holds the folder's lock (:mod:`sim.tasks.run_lock`), a :class:`Journal` watches every
atomic write (:func:`learners.atomic.watching`) under the folder and appends one line per event
to the lock file: the exact name of each temporary file *before* it is created, and each output
with its size and modification time once it is in place. Nothing under a folder whose name
starts with a dot (``.tasks``, ``.git``) is a run's output.

- A run killed however hard leaves its lock file, journal included: the next run removes exactly
  the temporaries named there and takes the outputs into the manifest.
- ``OUT/.steer-outputs.json`` (the manifest) records, per run kind (``"race learn"``), the
  outputs of the latest run of that kind. Just before a run writes its first file it removes the
  outputs the previous run of its kind recorded that are still as that run left them (same
  size and modification time), so a ``--no-films`` rerun shows no old films; files of other
  kinds and every file no run recorded (a user's) are never touched.
- Removal goes through the folder's directory descriptor, one name at a time, following no
  symbolic link; through an ``--out`` that is itself a symbolic link nothing is removed (a notice
  says so; the names stay recorded for a run given the real folder).

:func:`outputs` is what a page may read: the files steer runs wrote into the folder, this run's
for its own kind.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import stat
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

from learners.errors import InputError

MANIFEST = ".steer-outputs.json"
Identity = tuple[int, int]  # (size [bytes], modification time [ns]) as the run left the file


def relative(folder: Path, path: Path) -> str | None:
    """``path`` relative to ``folder`` (posix), or None outside it (by spelling; links not resolved)."""
    root, full = os.path.abspath(folder), os.path.abspath(path)
    if not full.startswith(root.rstrip(os.sep) + os.sep):
        return None
    return Path(os.path.relpath(full, root)).as_posix()


def plain_name(rel: str) -> bool:
    """A name a run's output may have: relative, no ``..``, no part starting with a dot, no NUL."""
    parts = rel.split("/")
    return bool(rel) and "\x00" not in rel and not rel.startswith("/") and all(
        p and not p.startswith(".") for p in parts)


_TEMPORARY = re.compile(r"\.[^/]*\.[0-9a-f]{8}(\.[^/.]*)?")  # learners.atomic's ".stem.xxxxxxxx.suffix"


def temporary_name(rel: str) -> bool:
    """``rel`` is a name :func:`learners.atomic.atomic_path` gives its temporaries, in a plain folder.

    A check of a name the journal recorded (a damaged or forged record names no user file), never
    a pattern matched over the folder's files.
    """
    folder, _, name = rel.rpartition("/")
    return bool(_TEMPORARY.fullmatch(name)) and (not folder or plain_name(folder))


def identity(folder: Path, rel: str) -> Identity | None:
    """The (size, mtime) of the regular file ``rel`` under ``folder``, reached without following links.

    ``folder`` itself may be a link (the file is only looked at).
    """
    try:
        with _parent(folder, rel, follow_root=True) as (dfd, name):
            info = os.stat(name, dir_fd=dfd, follow_symlinks=False)
    except (OSError, ValueError):
        return None
    return (info.st_size, info.st_mtime_ns) if stat.S_ISREG(info.st_mode) else None


def remove(folder: Path, rel: str, expected: Identity | None = None) -> bool:
    """Remove the regular file ``rel`` under ``folder`` (as ``expected`` if given); False if left alone.

    Each folder on the way is opened with ``O_NOFOLLOW`` from the one before, so a symbolic link
    anywhere (``folder`` itself included) stops the removal; the file itself must be a regular file.
    """
    if os.path.islink(folder):
        return False
    try:
        with _parent(folder, rel) as (dfd, name):
            info = os.stat(name, dir_fd=dfd, follow_symlinks=False)
            if not stat.S_ISREG(info.st_mode):
                return False
            if expected is not None and (info.st_size, info.st_mtime_ns) != expected:
                return False
            os.unlink(name, dir_fd=dfd)
    except (OSError, ValueError):
        return False
    return True


@contextlib.contextmanager
def _parent(folder: Path, rel: str, follow_root: bool = False) -> Iterator[tuple[int, str]]:
    """A descriptor of ``rel``'s folder (reached without following links) and ``rel``'s last name."""
    parts = rel.split("/")
    if not rel or rel.startswith("/") or any(p in ("", ".", "..") for p in parts):
        raise ValueError(rel)
    flags = os.O_RDONLY | os.O_DIRECTORY | os.O_NOFOLLOW | getattr(os, "O_CLOEXEC", 0)
    fd = os.open(folder, flags & ~os.O_NOFOLLOW if follow_root else flags)
    try:
        for part in parts[:-1]:
            below = os.open(part, flags, dir_fd=fd)
            os.close(fd)
            fd = below
        yield fd, parts[-1]
    finally:
        os.close(fd)


@dataclass
class Manifest:
    """``OUT/.steer-outputs.json``: run kind → output name → identity; temporaries not yet removed."""

    runs: dict[str, dict[str, Identity]] = field(default_factory=dict)
    temporaries: set[str] = field(default_factory=set)

    @classmethod
    def read(cls, folder: Path) -> Manifest:
        """The folder's manifest (empty if there is none; a damaged one is ignored with a notice)."""
        from learners.reading import read_json
        from sim.tasks.progress import path_text, warn

        path = folder / MANIFEST
        if not (path.exists() or path.is_symlink()):
            return cls()
        try:
            data = read_json(path, "settings", what="manifest")
            return cls.parse(data)
        except (InputError, ValueError, TypeError):
            warn(f"{path_text(path)}: not a manifest of a steer run; ignoring it (files of earlier runs "
                 "in this folder stay)")
            return cls()

    @classmethod
    def parse(cls, data: Any) -> Manifest:
        """The manifest from its JSON document; ValueError if it is not one."""
        if not isinstance(data, dict) or not isinstance(data.get("runs"), dict):
            raise ValueError("not a manifest")
        manifest = cls()
        for kind, files in data["runs"].items():
            if isinstance(kind, str) and isinstance(files, dict):
                manifest.runs[kind] = {name: (value[0], value[1]) for name, value in files.items()
                                       if plain_name(name) and _is_identity(value)}
        pending = data.get("temporaries", ())
        manifest.temporaries = {t for t in pending if isinstance(t, str) and temporary_name(t)}
        return manifest

    def document(self) -> dict[str, Any]:
        """The JSON document (sorted, stable)."""
        return {"version": 1, "temporaries": sorted(self.temporaries),
                "runs": {kind: {name: list(ident) for name, ident in sorted(files.items())}
                         for kind, files in sorted(self.runs.items()) if files}}

    def write(self, folder: Path) -> None:
        """Write it atomically through a fixed temporary name (``.steer-outputs.json.tmp``)."""
        path, tmp = folder / MANIFEST, folder / (MANIFEST + ".tmp")
        if not self.runs and not self.temporaries and not (path.exists() or path.is_symlink()):
            return
        with contextlib.suppress(OSError):
            tmp.unlink()
        data = (json.dumps(self.document(), indent=1, sort_keys=True) + "\n").encode()
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW | os.O_CLOEXEC, 0o666)
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
        os.replace(tmp, path)


def _in_plain_folder(rel: str) -> bool:
    """``rel``'s folder is the run folder or one under it whose names start with no dot."""
    parent = rel.rpartition("/")[0]
    return not parent or plain_name(parent)


def _is_identity(value: Any) -> bool:
    return (isinstance(value, list) and len(value) == 2
            and all(isinstance(v, int) and not isinstance(v, bool) for v in value))


@dataclass
class Journal:
    """One run's watcher (:class:`learners.atomic.Watcher`) of the writes under ``folder``.

    ``lines`` is the open lock file the journal lines go to; ``previous`` the outputs the latest
    run of this ``command`` recorded, removed just before the first write.
    """

    folder: Path
    command: str
    lines: IO[bytes] | None
    manifest: Manifest
    written: dict[str, Identity] = field(default_factory=dict)
    started: bool = False

    def _note(self, **entry: Any) -> None:
        if self.lines is not None:
            self.lines.seek(0, os.SEEK_END)
            self.lines.write((json.dumps(entry, ensure_ascii=True) + "\n").encode())
            self.lines.flush()

    def _start(self) -> None:
        if not self.started:
            self.started = True
            previous = self.manifest.runs.get(self.command, {})
            kept = tidy(self.folder, self.manifest, {name: previous[name] for name in previous})
            self.manifest.runs[self.command] = kept

    def creating(self, temporary: Path) -> None:  # noqa: D102 - learners.atomic.Watcher
        rel = relative(self.folder, temporary)
        if rel is None or not _in_plain_folder(rel):
            return
        self._start()
        self._note(tmp=rel)

    def not_made(self, temporary: Path) -> None:  # noqa: D102
        rel = relative(self.folder, temporary)
        if rel is not None:
            self._note(gone=rel)

    def wrote(self, target: Path) -> None:  # noqa: D102
        rel = relative(self.folder, target)
        if rel is None or not plain_name(rel):
            return
        ident = identity(self.folder, rel)
        if ident is not None:
            self.written[rel] = ident
            self._note(out=rel, size=ident[0], mtime=ident[1])

    def outputs(self) -> list[str]:
        """What a page of this folder may read now: this run's files, other kinds' still as recorded."""
        names = set(self.written)
        for kind, files in self.manifest.runs.items():
            if kind != self.command:
                names |= {n for n, ident in files.items() if identity(self.folder, n) == ident}
        return sorted(n for n in names if identity(self.folder, n) is not None)

    def finish(self) -> None:
        """Record this run's outputs as its kind's in the manifest (previous ones still there kept too)."""
        if not self.started and not self.written:
            return
        mine = self.manifest.runs.setdefault(self.command, {})
        mine.update(self.written)
        self.manifest.runs[self.command] = {n: i for n, i in mine.items() if identity(self.folder, n) == i}
        self.manifest.write(self.folder)


def tidy(folder: Path, manifest: Manifest, outputs: dict[str, Identity]) -> dict[str, Identity]:
    """Remove ``outputs`` (as recorded) and the manifest's pending temporaries; return the outputs left.

    Through a symbolically linked ``folder`` nothing is removed and a notice names what stays.
    """
    from sim.tasks.progress import path_text, warn

    if os.path.islink(folder):
        present = [n for n, ident in outputs.items() if identity(folder, n) == ident]
        present += [t for t in manifest.temporaries if identity(folder, t) is not None]
        if present:
            warn(f"{path_text(folder)}: a symbolic link, so nothing earlier runs wrote in it is removed "
                 "(what this run does not rewrite stays; give the folder itself as --out to have it removed)")
        return {n: outputs[n] for n in outputs if identity(folder, n) == outputs[n]}
    for name in list(manifest.temporaries):
        remove(folder, name)
        manifest.temporaries.discard(name)
    for name, ident in outputs.items():
        remove(folder, name, ident)
    return {n: i for n, i in outputs.items() if identity(folder, n) == i}


def recover(folder: Path, previous: bytes, manifest: Manifest) -> None:
    """Take over a killed run's journal (the lock file's lines after the first).

    Its temporaries are removed, its outputs join its kind's entry of the manifest.
    """
    lines = previous.split(b"\n")
    try:
        head = json.loads(lines[0])
        command = head.get("command") if isinstance(head, dict) else None
    except (ValueError, RecursionError):
        command = None
    made: set[str] = set()
    outs: dict[str, Identity] = {}
    for entry in _entries(lines[1:]):
        if isinstance(entry.get("tmp"), str) and temporary_name(entry["tmp"]):
            made.add(entry["tmp"])
        elif isinstance(entry.get("gone"), str):
            made.discard(entry["gone"])
        elif isinstance(entry.get("out"), str) and plain_name(entry["out"]) and _is_identity(
                [entry.get("size"), entry.get("mtime")]):
            outs[entry["out"]] = (entry["size"], entry["mtime"])
    manifest.temporaries |= made
    if isinstance(command, str) and outs:
        manifest.runs.setdefault(command, {}).update(outs)
    tidy(folder, manifest, {})  # the temporaries; outputs stay until a run of their kind writes


def _entries(lines: Iterable[bytes]) -> Iterator[dict[str, Any]]:
    for line in lines:
        try:
            entry = json.loads(line)
        except (ValueError, RecursionError):
            continue
        if isinstance(entry, dict):
            yield entry


@dataclass
class Recorder:
    """A watcher (:class:`learners.atomic.Watcher`) that only lists the files written (``steer demo``)."""

    paths: list[Path] = field(default_factory=list)

    def creating(self, temporary: Path) -> None:  # noqa: D102
        pass

    def not_made(self, temporary: Path) -> None:  # noqa: D102
        pass

    def wrote(self, target: Path) -> None:  # noqa: D102
        self.paths.append(Path(target))

    def under(self, folder: Path) -> list[str]:
        """The recorded files under ``folder``, relative to it (posix; links in the spelling resolved)."""
        root = Path(os.path.realpath(folder))
        found = (relative(root, Path(os.path.realpath(p))) for p in self.paths)
        return sorted({rel for rel in found if rel is not None and plain_name(rel)})


_ACTIVE: dict[str, Journal] = {}


def active(folder: Path) -> Journal | None:
    """The journal of the run holding ``folder`` in this process, if any."""
    return _ACTIVE.get(os.path.abspath(folder))


def outputs(folder: Path) -> list[str] | None:
    """Names (relative, posix) of the files steer runs wrote in ``folder`` that a page may read.

    During a run: :meth:`Journal.outputs`. Otherwise every recorded output still as recorded;
    None if the folder has no manifest (no run wrote it).
    """
    journal = active(folder)
    if journal is not None:
        return journal.outputs()
    if not (Path(folder) / MANIFEST).is_file():
        return None
    manifest = Manifest.read(Path(folder))
    names = {n for files in manifest.runs.values() for n, ident in files.items()
             if identity(Path(folder), n) == ident}
    return sorted(names)


@contextlib.contextmanager
def journal(folder: Path, command: str, lines: IO[bytes], previous: bytes) -> Iterator[Journal]:
    """Watch the run's writes under ``folder`` (after taking over ``previous``, a killed run's lock text)."""
    from learners.atomic import watching

    manifest = Manifest.read(folder)
    if previous.strip():
        recover(folder, previous, manifest)
        manifest.write(folder)
    watcher = Journal(folder, command, lines, manifest)
    key = os.path.abspath(folder)
    _ACTIVE[key] = watcher
    try:
        with watching(watcher):
            yield watcher
    finally:
        _ACTIVE.pop(key, None)
