"""``run.json``: when, where and how a run ran (the one output file that may differ between runs).

The command and its settings, start and end time, host, Python and library versions, and the
executor. Every other output
file depends only on the settings and the seed.
"""

from __future__ import annotations

import datetime
import json
import platform
import socket
from importlib import metadata
from pathlib import Path
from typing import Any

from sim import atomic

PACKAGES = ("steer", "numpy", "scipy", "pymunk", "gymnasium", "matplotlib", "ray")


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


def write(out: Path, *, command: str, started: str, executor: dict[str, Any],
          settings: dict[str, Any] | None = None) -> Path:
    """Write ``out/run.json`` (atomically) and return its path."""
    plain = json.loads(json.dumps(settings or {}, default=str))
    document = {"command": command, "settings": plain, "started": started,
                "finished": now(), "host": socket.gethostname(), "platform": platform.platform(),
                "versions": versions(), "executor": executor}
    return atomic.write_json(Path(out) / "run.json", document)
