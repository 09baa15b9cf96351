"""One-screen summaries of checked scenario files (``steer scenario check``): each spec summarises itself."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any, Protocol


class Summarised(Protocol):
    """A spec class of a scenario kind: it describes itself in a few lines."""

    def summary(self, refs: Mapping[str, Any], experiment: Any = None) -> list[str]:
        """Summary lines; ``refs``: key → checked spec of each file it names; ``experiment``: the race car."""
        ...


def summary(spec: Summarised, refs: Mapping[str, Any] | None = None, *, experiment: Any = None) -> list[str]:
    """Indented summary lines of a valid spec (its own ``summary``).

    ``refs``: key → the checked spec of each scenario file it names
    (``sim.scenario.kinds.Checked.references``), so a track named relative to its experiment file
    is the one summarised. ``experiment``: the race experiment whose car a track's start
    feasibility is tested for (default: the thesis's car).
    """
    return spec.summary(refs or {}, experiment)


def tight_problems(track_path: Path, track_spec: Any, experiment: Any) -> tuple[list[Any], list[Any]]:
    """Pieces of a track tighter than an experiment's car can turn (5.7.1), as problems of the track file.

    Returns (errors, warnings): an error where even the widest line through the piece is tighter
    than the car's turning radius (no policy gets round), a warning where only a line using the
    track's width does. Each names the piece's line in the track file and what would pass.
    """
    from sim.race.feasibility import tight_pieces
    from sim.scenario.lines import key_lines, line_of
    from sim.scenario.schema import Problem

    try:
        text = track_path.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError):
        text = ""
    lines = key_lines(text) if text else {}
    found = tight_pieces(track_spec.build(), speed=experiment.speed, dt=experiment.dt,
                         turn_deg=experiment.max_nudge, car_radius=experiment.car_radius)
    errors: list[Problem] = []
    warnings: list[Problem] = []
    for tight in found:
        problem = Problem(str(track_path), line_of(lines, tight.key, 1), tight.key, tight.message)
        (errors if tight.impossible else warnings).append(problem)
    return errors, warnings
