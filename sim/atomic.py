"""Atomic file writing: write to a temporary file beside the target, then rename.

An interrupted run never leaves a half-written file where a good one was. The temporary-file
mechanism, :func:`atomic_path`, lives in :mod:`learners.atomic` (learners cannot import sim).
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

# the one mechanism lives in learners (which cannot import sim)
from learners.atomic import atomic_path, file_in_the_way, write_bytes, write_text

__all__ = ["atomic_path", "file_in_the_way", "write_bytes", "write_text", "write_json"]


def write_json(path: str | os.PathLike[str], document: Any) -> Path:
    """Write ``document`` as stable, indented JSON (sorted keys, trailing newline) atomically."""
    text = json.dumps(document, indent=2, sort_keys=True, allow_nan=False) + "\n"
    return write_text(path, text)
