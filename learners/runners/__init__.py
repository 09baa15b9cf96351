"""Runners of a learnt policy in the languages games are written in: C#, GDScript, JavaScript and C.

Each runner is one source file beside this module, standard library only, with the semantics of
:mod:`learners.policy_runner` bit for bit (the same cells, the same tie rule, the same expected
action, and numbers read and printed as Python's ``float()`` and ``repr()`` do). Each has a small
example driver (one state per line in, one action per line out). :func:`learners.runners.export.export`
writes a runner, its example, a copy of the policy and an executable ``run`` script into a folder a
game project can take; ``GUIDE.md`` says how a game computes the state and applies the action.
"""

from __future__ import annotations

from pathlib import Path

HERE = Path(__file__).resolve().parent

# language -> (name, the runner's files, the example driver)
LANGUAGES: dict[str, tuple[str, tuple[str, ...], str]] = {
    "c": ("C (C99)", ("policy_runner.c", "policy_runner.h"), "example.c"),
    "cs": ("C#", ("policy_runner.cs",), "example.cs"),
    "gd": ("GDScript (Godot 3)", ("policy_runner.gd",), "example.gd"),
    "js": ("JavaScript (ES module)", ("policy_runner.js",), "example.js"),
}


def source(name: str) -> Path:
    """The path of a shipped runner file (``policy_runner.c``, ``example.js``, ``GUIDE.md`` ...)."""
    path = HERE / name
    if not path.is_file():
        raise FileNotFoundError(path)
    return path
