"""Plain-float records of the world that rendering, records and reports consume.

The physics produces a :class:`Scene` once (what does not move: kerbs, lines, body outlines)
and a :class:`Snapshot` per step (what moves, plus the overlay text). Rendering never sees
pymunk or a live env, only these. Coordinates are world metres, y up; angles radians,
counter-clockwise from +x.
"""

from __future__ import annotations

import sys
from dataclasses import asdict, dataclass, field
from typing import Any

Point = tuple[float, float]


@dataclass(frozen=True)
class Pose:
    """A body's pose: reference point and heading."""

    x: float  # [m]
    y: float  # [m]
    angle: float  # [rad] heading, counter-clockwise from +x


@dataclass(frozen=True)
class BodyOutline:
    """How to draw one body, in the body's own frame (x forward along its heading, y left).

    Attributes:
        name: ``"car"``, ``"caravan"`` (colour and legend role).
        length: outline length along the heading [m].
        width: outline width [m].
        centre: the outline's centre in the body frame [m] (x forward, y left).
        wheels: wheel centres in the body frame [m].
        steered: indices into ``wheels`` of wheels turned by :attr:`Snapshot.steer`.
        wheel_length: wheel outline length [m].
        wheel_width: wheel outline width [m].
        hitch: the tow-ball / coupling point in the body frame [m], if any.
        radius: for a point-like car (race): draw a disc of this radius [m] if > 0 and
            ``length`` is 0.
    """

    name: str
    length: float
    width: float
    centre: Point = (0.0, 0.0)
    wheels: tuple[Point, ...] = ()
    steered: tuple[int, ...] = ()
    wheel_length: float = 0.0
    wheel_width: float = 0.0
    hitch: Point | None = None
    radius: float = 0.0


@dataclass(frozen=True)
class Line:
    """A line segment drawn on the ground (start, finish, centre line)."""

    a: Point  # [m]
    b: Point  # [m]
    kind: str  # "start" | "finish" | "centre" | "grid"


@dataclass(frozen=True)
class Scene:
    """What does not move during a run.

    Attributes:
        name: scenario name (title of the animation).
        kerbs: kerb polylines [m] (left kerb first for a track; empty for the caravan).
        lines: start/finish/centre lines.
        bodies: outlines, in the order of :attr:`Snapshot.poses`.
        bounds: (xmin, ymin, xmax, ymax) [m] that a fit-to-scene camera shows.
        hitch_limit: the largest hitch angle |Ψ| before a jack-knife [rad] (0: no hitch limit),
            drawn at the hitch.
    """

    name: str
    kerbs: tuple[tuple[Point, ...], ...]
    lines: tuple[Line, ...]
    bodies: tuple[BodyOutline, ...]
    bounds: tuple[float, float, float, float]
    hitch_limit: float = 0.0


@dataclass(frozen=True)
class Snapshot:
    """What moves, at one decision step.

    Attributes:
        step: decision step in the episode (0 = start state).
        time: simulated time [s].
        poses: one per :attr:`Scene.bodies`.
        steer: front-wheel steering angle [rad] (0 for vehicles without one).
        state: overlay lines, (name, value, unit), e.g. ``("φ", 3.0, "°")``.
        action: the action value taken to reach this step, e.g. ``"+4°"`` ("" at the start).
        reward: reward received on reaching this step.
        outcome: "" while running; "jack-knife", "off track", "finish", "truncated" at the end.
        cell: description of the aggregation cell the state is in ("" if none).
    """

    step: int
    time: float
    poses: tuple[Pose, ...]
    steer: float = 0.0
    state: tuple[tuple[str, float, str], ...] = ()
    action: str = ""
    reward: float = 0.0
    outcome: str = ""
    cell: str = ""
    extra: dict[str, float] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict."""
        return asdict(self)

    @staticmethod
    def from_dict(d: dict[str, Any]) -> Snapshot:
        """Inverse of :meth:`to_dict` (KeyError/TypeError/ValueError if malformed or not finite)."""
        return Snapshot(
            step=int(number(d["step"], "step")), time=number(d["time"], "time"),
            poses=tuple(Pose(number(p["x"], "pose x"), number(p["y"], "pose y"),
                             number(p["angle"], "pose angle")) for p in d["poses"]),
            steer=number(d["steer"], "steer"),
            state=tuple((str(n), number(v, f"state {n}"), str(u)) for n, v, u in d["state"]),
            action=str(d["action"]), reward=number(d["reward"], "reward"), outcome=str(d["outcome"]),
            cell=str(d["cell"]), extra={str(k): number(v, f"extra {k}") for k, v in d["extra"].items()})


def number(x: Any, what: str) -> float:
    """``x`` as a float if it is a finite JSON number, else ValueError naming ``what``."""
    if isinstance(x, bool) or not isinstance(x, int | float) or not abs(x) <= sys.float_info.max:  # NaN too
        raise ValueError(f"{what} must be a finite number, got {x!r:.60}")
    return float(x)


def scene_to_dict(scene: Scene) -> dict[str, Any]:
    """A JSON-ready dict of a scene."""
    return asdict(scene)


def scene_from_dict(d: dict[str, Any]) -> Scene:
    """Inverse of :func:`scene_to_dict`."""
    def pt(p: Any) -> Point:
        x, y = p
        return (number(x, "point x"), number(y, "point y"))
    bodies = tuple(BodyOutline(
        name=str(b["name"]), length=number(b["length"], "body length"),
        width=number(b["width"], "body width"),
        centre=pt(b["centre"]), wheels=tuple(pt(w) for w in b["wheels"]),
        steered=tuple(int(i) for i in b["steered"]), wheel_length=number(b["wheel_length"], "wheel length"),
        wheel_width=number(b["wheel_width"], "wheel width"),
        hitch=None if b["hitch"] is None else pt(b["hitch"]), radius=number(b["radius"], "body radius"))
        for b in d["bodies"])
    xmin, ymin, xmax, ymax = (number(v, "bounds") for v in d["bounds"])
    if xmax < xmin or ymax < ymin:
        raise ValueError(f"bounds (xmin, ymin, xmax, ymax) must not be inverted, got {d['bounds']}")
    return Scene(name=str(d["name"]),
                 kerbs=tuple(tuple(pt(p) for p in k) for k in d["kerbs"]),
                 lines=tuple(Line(pt(x["a"]), pt(x["b"]), str(x["kind"])) for x in d["lines"]),
                 bodies=bodies, bounds=(xmin, ymin, xmax, ymax),
                 hitch_limit=number(d.get("hitch_limit", 0.0), "hitch_limit"))  # absent in older records
