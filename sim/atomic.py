"""Atomic file writing: write to a temporary file beside the target, then rename.

An interrupted run never leaves a half-written file where a good one was. The temporary-file
mechanism, :func:`atomic_path`, lives in :mod:`learners.atomic` (learners cannot import sim).
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from learners.atomic import atomic_path  # the one mechanism; learners cannot import sim

__all__ = ["atomic_path", "file_in_the_way", "write_bytes", "write_text", "write_json"]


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


def write_json(path: str | os.PathLike[str], document: Any) -> Path:
    """Write ``document`` as stable, indented JSON (sorted keys, trailing newline) atomically."""
    text = json.dumps(document, indent=2, sort_keys=True, allow_nan=False) + "\n"
    return write_text(path, text)
