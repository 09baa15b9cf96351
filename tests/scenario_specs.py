"""Small spec classes the scenario tests load (stand-ins shaped like a track and a rig)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from sim.scenario.schema import param


@dataclass(frozen=True, kw_only=True)
class Straight:
    """A straight piece."""

    kind: Literal["straight"] = param("piece kind")
    length: float = param("length along the centre line", "m", gt=0)


@dataclass(frozen=True, kw_only=True)
class Bend:
    """A circular bend."""

    kind: Literal["bend"] = param("piece kind")
    radius: float = param("centre-line radius", "m", gt=0)
    angle: float = param("angle turned", "°", gt=0, le=360)
    turn: Literal["left", "right"] = param("direction of the turn")


@dataclass(frozen=True, kw_only=True)
class Start:
    """Start pose of the centre line."""

    x: float = param("x of the start point", "m", default=0.0)
    y: float = param("y of the start point", "m", default=0.0)
    heading: float = param("heading", "°", default=0.0, ge=-360, le=360)


@dataclass(frozen=True, kw_only=True)
class Track:
    """A toy track."""

    kind: Literal["track"] = param("file kind marker", default="track")
    name: str = param("display name", default="")
    width: float = param("track width W", "m", gt=0)
    closed: bool = param("whether the end must meet the start", default=False)
    laps: int = param("laps", default=1, ge=1)
    start: Start = param("start pose", default=Start())
    pieces: tuple[Straight | Bend, ...] = param("the pieces in order", min_items=1)
    points: tuple[tuple[float, float], ...] | None = param("free centre line", "m", default=None)
    speeds: tuple[float, ...] = param("speeds", "m/s", default=(1.0,), gt=0)

    def problems(self) -> list[tuple[str, str]]:
        return [(f"pieces[{i}].radius", f"must be at least W/2 = {self.width / 2:g} m, got {p.radius:g}")
                for i, p in enumerate(self.pieces) if isinstance(p, Bend) and p.radius < self.width / 2]


@dataclass(frozen=True, kw_only=True)
class Experiment:
    """A toy experiment naming a track."""

    kind: Literal["experiment"] = param("file kind marker", default="experiment")
    track: str = param("track file or shipped name", ref="tracks")
    episodes: int = param("episodes", default=10, ge=1)
    rule: Literal["egreedy", "ucb"] = param("selection rule", default="egreedy")


@dataclass(frozen=True, kw_only=True)
class Crashing:
    """A spec whose cross-field check has a bug."""

    x: float = param("x", default=0.0)

    def problems(self) -> list[tuple[str, str]]:
        return [("x", str(1 / self.x))]
