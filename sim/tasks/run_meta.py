"""``run.json``: when, where and how a run ran (the one output file that may differ between runs).

It is written first, with ``"status": "running"`` and the run's id, and rewritten at the end
with ``"complete"`` (or ``"stopped"``): a folder whose run.json does not say "complete" holds
an interrupted run's files. The last word is written with SIGINT and SIGTERM held back
(:func:`signals_held`), so a signal at any phase of a run leaves "stopped" or "complete".

The command and its settings, start and end time, host, Python and library versions, and the
executor. Every other output
file depends only on the settings and the seed.
"""

from __future__ import annotations

import contextlib
import datetime
import json
import platform
import signal
import socket
import threading
from collections.abc import Iterator
from importlib import metadata
from pathlib import Path
from typing import Any

from sim import atomic

PACKAGES = ("steer-rl", "numpy", "scipy", "pymunk", "gymnasium", "matplotlib", "ray")


def now() -> str:
    """The current UTC time, ISO 8601 to the second."""
    return datetime.datetime.now(datetime.UTC).replace(microsecond=0).isoformat()


def versions() -> dict[str, str]:
    """Installed versions of Python and the packages that shape results (missing ones left out)."""
    out = {"python": platform.python_version()}
    for name in PACKAGES:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            continue
    return out


def start(out: Path, *, command: str, run_id: str, started: str, executor: dict[str, Any],
          settings: dict[str, Any] | None = None) -> Path:
    """Write ``out/run.json`` with status "running" before any other output (atomically)."""
    return _write(out, command=command, run_id=run_id, started=started, finished=None, status="running",
                  executor=executor, settings=settings)


def write(out: Path, *, command: str, started: str, executor: dict[str, Any],
          settings: dict[str, Any] | None = None, run_id: str | None = None,
          status: str = "complete") -> Path:
    """Write ``out/run.json`` (atomically) at the end of a run (status "complete" or "stopped")."""
    return _write(out, command=command, run_id=run_id, started=started, finished=now(), status=status,
                  executor=executor, settings=settings)


def _write(out: Path, *, command: str, run_id: str | None, started: str, finished: str | None, status: str,
           executor: dict[str, Any], settings: dict[str, Any] | None) -> Path:
    plain = json.loads(json.dumps(settings or {}, default=str))
    document = {"command": command, "run": run_id, "status": status, "settings": plain, "started": started,
                "finished": finished, "host": socket.gethostname(), "platform": platform.platform(),
                "versions": versions(), "executor": executor}
    return atomic.write_json(Path(out) / "run.json", document)


@contextlib.contextmanager
def signals_held() -> Iterator[None]:
    """Hold SIGINT and SIGTERM back for the block (main thread only); they take effect right after it.

    For the few writes that must finish once begun: the final run.json, the manifest, the lock's
    removal. The handlers are swapped for one that only notes the signal (a signal mask would not
    do: the kernel hands a process's signal to any thread that does not block it), and a noted
    signal is passed to the handler it was meant for once the block is done.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    noted: list[signal.Signals] = []
    held = (signal.SIGINT, signal.SIGTERM)
    def note(signum: int, _frame: object) -> None:
        noted.append(signal.Signals(signum))

    previous = {s: signal.signal(s, note) for s in held}
    try:
        yield
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
        if noted:
            handler = previous[noted[0]]
            if callable(handler):
                handler(noted[0], None)
            elif handler == signal.SIG_DFL:
                signal.raise_signal(noted[0])
