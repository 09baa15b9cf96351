"""Where the shipped scenario files live, and how a user names one.

A scenario argument is either a path to a TOML file or the stem of a shipped file of that
kind (``steer race learn thesis`` means ``scenarios/tracks/thesis.toml``).
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

from learners.errors import InputError

KINDS = ("tracks", "rigs", "experiments", "surfaces", "pitches", "cars")


def shipped_dir(kind: str = "") -> Path:
    """The folder of shipped scenarios (optionally one kind's subfolder)."""
    spec = importlib.util.find_spec("scenarios")
    places = [Path(p) for p in (spec.submodule_search_locations or [])] if spec else []
    places.append(Path(__file__).resolve().parents[1] / "scenarios")
    root = next(p for p in places if p.is_dir())
    return root / kind if kind else root


def shipped(kind: str) -> list[Path]:
    """Shipped TOML files of ``kind``, sorted by name."""
    return sorted(shipped_dir(kind).glob("*.toml"))


def resolve(name: str | Path, kind: str, beside: Path | None = None) -> Path:
    """Map a path or a shipped stem to an existing file; InputError naming the choices if neither.

    ``beside``: the folder of the file that names this one; a relative name is looked for there
    first (an experiment's rig or track sits beside it).
    """
    path = Path(name)
    if beside is not None and not path.is_absolute() and (beside / path).is_file():
        return beside / path
    if path.is_file():
        return path
    candidate = shipped_dir(kind) / f"{path.name}.toml"
    if path.suffix == "" and candidate.is_file():
        return candidate
    choices = ", ".join(p.stem for p in shipped(kind)) or "none"
    raise InputError(f"{name}: no such file, nor a shipped {kind[:-1]} (shipped: {choices})")
