"""One run per output folder: a lock file in ``--out`` that is also the run's journal.

``OUT/.steer-run.lock`` is held with ``flock`` for the whole run (the kernel lets go when the
process dies, however it dies) and names the holder's pid and command on its first line, so a
second run into the same folder is refused in one line, and the file a killed run left behind is
taken over with a notice. The lines after the first are the run's journal
(:mod:`sim.tasks.run_files`): the exact names of the temporary files of its atomic writes and
the outputs it wrote. Taking over a killed run's lock removes exactly the temporaries it named
(never a file that merely looks like one) and records its outputs; at a run's end its outputs go
into ``OUT/.steer-outputs.json`` and the lock file is removed.
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import os
import socket
import uuid
from collections.abc import Iterator
from pathlib import Path

from learners.errors import InputError

LOCK = ".steer-run.lock"
JOURNAL_LIMIT = 64 * 2**20  # [bytes] of a killed run's journal read back (a line per write, ~100 B each)


@contextlib.contextmanager
def one_run(out: str | os.PathLike[str], command: str) -> Iterator[str]:
    """Hold ``out``'s run lock for the block; yield a new run id (InputError if another run holds it).

    While the block runs every atomic write under ``out`` is journaled, and just before the
    first one the outputs of the previous run of ``command`` are removed (:mod:`sim.tasks.run_files`).
    """
    from sim.tasks import run_files
    from sim.tasks.run_meta import signals_held

    folder = Path(out)
    created = not folder.exists()
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / LOCK
    run_id = uuid.uuid4().hex
    handle, previous = _acquire(path, folder)
    try:
        with run_files.journal(folder, command, handle, previous) as journal:
            handle.seek(0)
            handle.truncate()
            handle.write(json.dumps({"pid": os.getpid(), "host": socket.gethostname(), "command": command,
                                     "run": run_id}).encode() + b"\n")
            handle.flush()
            try:
                yield run_id
            finally:
                with signals_held():  # the manifest and the lock's removal are not cut short by SIGTERM
                    try:
                        journal.finish()
                    except OSError:  # a full or read-only disk: the lock keeps the journal for the next run
                        pass
                    else:
                        with contextlib.suppress(OSError):
                            path.unlink()
    finally:
        handle.close()  # releases the lock
        if created:  # a run refused before it wrote anything leaves no folder behind
            with contextlib.suppress(OSError):
                folder.rmdir()  # only if empty


def _acquire(path: Path, folder: Path):  # noqa: ANN202 - (open binary file holding the lock, its old text)
    from sim.tasks.progress import path_text, warn

    while True:
        fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW | os.O_CLOEXEC | os.O_NONBLOCK, 0o666)
        handle = os.fdopen(fd, "r+b", buffering=0)  # each journal line reaches the file at once
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = _holder(handle)
            handle.close()
            raise InputError(f"{path_text(folder)}: another steer run{holder} is writing into this folder; "
                             "wait for it to finish or give another --out") from None
        try:
            same = os.stat(path, follow_symlinks=False).st_ino == os.fstat(fd).st_ino
        except FileNotFoundError:
            same = False
        if not same:  # the holder removed the file between our open and lock: try again
            handle.close()
            continue
        previous = handle.read(JOURNAL_LIMIT)
        if previous.strip():
            warn(f"{path_text(folder)}: taking over the stale lock of an earlier run{_holder_text(previous)} "
                 "that is no longer running")
        return handle, previous


def _holder(handle) -> str:  # noqa: ANN001
    handle.seek(0)
    return _holder_text(handle.read(4096))


def _holder_text(data: bytes) -> str:
    try:
        info = json.loads(data.split(b"\n", 1)[0])
    except (ValueError, RecursionError):
        return ""
    if not isinstance(info, dict):
        return ""
    pid, command = info.get("pid"), info.get("command")
    parts = [f"pid {pid}" if isinstance(pid, int) else "", f"{command!r}" if isinstance(command, str) else ""]
    text = ", ".join(p for p in parts if p)
    return f" ({text})" if text else ""
