"""One run per output folder: a lock file in ``--out`` and the removal of earlier runs' temporaries.

``OUT/.steer-run.lock`` is held with ``flock`` for the whole run (the kernel lets go when the
process dies, however it dies) and names the holder's pid and command, so a second run into
the same folder is refused in one line, and the file a killed run left behind is taken over
with a notice. With the lock held no other run writes into the folder, so the temporaries of
interrupted atomic writes (``.name.xxxxxxxx.suffix``, :func:`sim.atomic.atomic_path`) are
removed at the start.
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import os
import re
import socket
import uuid
from collections.abc import Iterator
from pathlib import Path

from learners.errors import InputError

LOCK = ".steer-run.lock"
TEMPORARY = re.compile(r"^\..+\.[a-z0-9_]{8}(\.[^.]+)*$")  # what tempfile.mkstemp(prefix=".stem.") makes


@contextlib.contextmanager
def one_run(out: str | os.PathLike[str], command: str) -> Iterator[str]:
    """Hold ``out``'s run lock for the block; yield a new run id (InputError if another run holds it)."""
    folder = Path(out)
    created = not folder.exists()
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / LOCK
    run_id = uuid.uuid4().hex
    handle = _acquire(path, folder)
    try:
        handle.seek(0)
        handle.truncate()
        handle.write(json.dumps({"pid": os.getpid(), "host": socket.gethostname(), "command": command,
                                 "run": run_id}).encode())
        handle.flush()
        remove_temporaries(folder)
        yield run_id
    finally:
        with contextlib.suppress(OSError):
            path.unlink()
        handle.close()  # releases the lock
        if created:  # a run refused before it wrote anything leaves no folder behind
            with contextlib.suppress(OSError):
                folder.rmdir()  # only if empty


def _acquire(path: Path, folder: Path):  # noqa: ANN202 - an open binary file holding the lock
    from sim.tasks.progress import warn

    while True:
        fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW | os.O_CLOEXEC | os.O_NONBLOCK, 0o666)
        handle = os.fdopen(fd, "r+b")
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = _holder(handle)
            handle.close()
            raise InputError(f"{folder}: another steer run{holder} is writing into this folder; wait for it "
                             "to finish or give another --out") from None
        try:
            same = os.stat(path, follow_symlinks=False).st_ino == os.fstat(fd).st_ino
        except FileNotFoundError:
            same = False
        if not same:  # the holder removed the file between our open and lock: try again
            handle.close()
            continue
        previous = handle.read(4096)
        if previous.strip():
            warn(f"{folder}: taking over the stale lock of an earlier run{_holder_text(previous)} "
                 "that is no longer running")
        return handle


def _holder(handle) -> str:  # noqa: ANN001
    handle.seek(0)
    return _holder_text(handle.read(4096))


def _holder_text(data: bytes) -> str:
    try:
        info = json.loads(data)
    except (ValueError, RecursionError):
        return ""
    if not isinstance(info, dict):
        return ""
    pid, command = info.get("pid"), info.get("command")
    parts = [f"pid {pid}" if isinstance(pid, int) else "", f"{command!r}" if isinstance(command, str) else ""]
    text = ", ".join(p for p in parts if p)
    return f" ({text})" if text else ""


def remove_temporaries(folder: Path) -> list[Path]:
    """Remove the ``.name.xxxxxxxx.suffix`` files interrupted atomic writes left under ``folder``."""
    gone = []
    for root, _dirs, files in os.walk(folder):
        for name in files:
            path = Path(root) / name
            if TEMPORARY.match(name) and not path.is_symlink():
                with contextlib.suppress(OSError):
                    path.unlink()
                    gone.append(path)
    return gone
