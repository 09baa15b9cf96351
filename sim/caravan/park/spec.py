"""Pitch scenario files (``scenarios/pitches/*.toml``, ``kind = "pitch"``) and the park experiment.

A pitch is a yard with static obstacles, a target pose for the caravan's axle and a start
region (issue 28)::

    kind = "pitch"
    name = "dock"
    yard = [-2.0, -16.0, 40.0, 16.0]   # [m] x0, y0, x1, y1: walls all round
    time_limit = 60.0                   # [s]
    [target]                            # the caravan's axle C and heading (the way its drawbar points)
    x = 3.5
    y = 0.0
    heading = 0.0                       # [°]
    [start]                             # the caravan's axle C, heading and Ψ, a grid of starts
    x = [16.0, 22.0]
    y = [-5.0, 5.0]
    heading = [-30.0, 30.0]
    psi = [-4.0, 4.0]
    counts = [2, 3, 3, 3]               # points along x, y, heading, Ψ
    [[obstacles]]
    shape = "wall"                      # "wall" (a thick segment), "box" or "post"
    start = [0.0, -8.0]
    end = [0.0, 8.0]
    thickness = 0.3

Geometry problems are errors naming the key: a target or a start outside the yard, a target
inside an obstacle, an unreachable target (the straight lane in front of it, which every rig
reverses along for its last metres, crosses an obstacle), a start inside an obstacle.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from learners.selection import RuleName
from sim.caravan.spec import Model
from sim.scenario.schema import load, param

Point = tuple[float, float]
LIMIT = 1e4  # [m] largest |coordinate|


@dataclass(frozen=True)
class BoxSpec:
    """A rectangular obstacle (a hedge, a parked car, a building)."""

    shape: Literal["box"] = param("obstacle shape")
    x: float = param("centre x", "m", ge=-LIMIT, le=LIMIT)
    y: float = param("centre y", "m", ge=-LIMIT, le=LIMIT)
    length: float = param("length along its angle", "m", gt=0, le=1e4)
    width: float = param("width across it", "m", gt=0, le=1e4)
    angle: float = param("direction of its length, anticlockwise from +x", "°", default=0.0, ge=-360, le=360)
    name: str = param("label in tables and figures", default="box")

    def distance(self, p: Point) -> float:
        """Distance [m] from ``p`` to the box (negative inside)."""
        c, s = math.cos(math.radians(self.angle)), math.sin(math.radians(self.angle))
        dx, dy = p[0] - self.x, p[1] - self.y
        u, v = abs(dx * c + dy * s) - self.length / 2, abs(-dx * s + dy * c) - self.width / 2
        outside = math.hypot(max(u, 0.0), max(v, 0.0))
        return outside if outside > 0 else max(u, v)

    def corners(self) -> list[Point]:
        """The four corners, anticlockwise [m]."""
        c, s = math.cos(math.radians(self.angle)), math.sin(math.radians(self.angle))
        hl, hw = self.length / 2, self.width / 2
        return [(self.x + u * c - v * s, self.y + u * s + v * c)
                for u, v in ((hl, hw), (-hl, hw), (-hl, -hw), (hl, -hw))]


@dataclass(frozen=True)
class PostSpec:
    """A round post (an electric hook-up point, a tree, a bollard)."""

    shape: Literal["post"] = param("obstacle shape")
    x: float = param("centre x", "m", ge=-LIMIT, le=LIMIT)
    y: float = param("centre y", "m", ge=-LIMIT, le=LIMIT)
    radius: float = param("radius", "m", gt=0, le=100)
    name: str = param("label in tables and figures", default="post")

    def distance(self, p: Point) -> float:
        """Distance [m] from ``p`` to the post (negative inside)."""
        return math.hypot(p[0] - self.x, p[1] - self.y) - self.radius


@dataclass(frozen=True)
class WallSpec:
    """A straight wall of some thickness (a dock face, a fence)."""

    shape: Literal["wall"] = param("obstacle shape")
    start: tuple[float, float] = param("one end [x, y]", "m", ge=-LIMIT, le=LIMIT)
    end: tuple[float, float] = param("the other end [x, y]", "m", ge=-LIMIT, le=LIMIT)
    thickness: float = param("thickness (a capsule of this diameter)", "m", default=0.3, gt=0, le=100)
    name: str = param("label in tables and figures", default="wall")

    def distance(self, p: Point) -> float:
        """Distance [m] from ``p`` to the wall (negative inside)."""
        return segment_distance(p, self.start, self.end) - self.thickness / 2

    def problems(self) -> list[tuple[str, str]]:
        """A wall needs two distinct ends."""
        return [("end", "must differ from start")] if tuple(self.start) == tuple(self.end) else []


Obstacle = BoxSpec | PostSpec | WallSpec


def segment_distance(p: Point, a: Point, b: Point) -> float:
    """Distance [m] from point ``p`` to the segment ``a``–``b``."""
    ax, ay = a
    dx, dy = b[0] - ax, b[1] - ay
    t = ((p[0] - ax) * dx + (p[1] - ay) * dy) / (dx * dx + dy * dy) if dx or dy else 0.0
    t = min(1.0, max(0.0, t))
    return math.hypot(p[0] - ax - t * dx, p[1] - ay - t * dy)


@dataclass(frozen=True)
class TargetSpec:
    """Where the caravan's axle C must end, and how close counts as parked."""

    x: float = param("axle x", "m", ge=-LIMIT, le=LIMIT)
    y: float = param("axle y", "m", ge=-LIMIT, le=LIMIT)
    heading: float = param("caravan heading (from its axle towards its tow ball), anticlockwise from +x", "°",
                           ge=-360, le=360)
    position_tolerance: float = param("largest distance of the axle from (x, y) when parked", "m",
                                      default=0.25, gt=0, le=10)
    heading_tolerance: float = param("largest heading error when parked", "°", default=5.0, gt=0, le=90)
    hitch_tolerance: float = param("largest |Ψ| when parked (the car in line)", "°", default=10.0, gt=0,
                                   le=90)


@dataclass(frozen=True)
class StartRegion:
    """The region the rig starts in (the caravan's axle, heading and Ψ) and its grid of validation starts."""

    x: tuple[float, float] = param("axle x range [low, high]", "m", ge=-LIMIT, le=LIMIT)
    y: tuple[float, float] = param("axle y range [low, high]", "m", ge=-LIMIT, le=LIMIT)
    heading: tuple[float, float] = param("caravan heading range", "°", ge=-360, le=360)
    psi: tuple[float, float] = param("Ψ range (caravan − car heading)", "°", default=(0.0, 0.0), ge=-90,
                                     le=90)
    counts: tuple[int, int, int, int] = param("grid points along x, y, heading and Ψ (validation starts)",
                                              default=(2, 3, 3, 3), ge=1, le=50)

    def problems(self) -> list[tuple[str, str]]:
        """Each range low ≤ high."""
        return [(k, f"low must not exceed high, got {list(getattr(self, k))}")
                for k in ("x", "y", "heading", "psi") if getattr(self, k)[0] > getattr(self, k)[1]]

    def grid(self) -> list[tuple[float, float, float, float]]:
        """Validation starts (x [m], y [m], heading [°], Ψ [°]), x outermost, evenly spaced, ends included."""
        ranges = (self.x, self.y, self.heading, self.psi)
        axes = [_spaced(r, n) for r, n in zip(ranges, self.counts, strict=True)]
        return [tuple(p) for p in itertools.product(*axes)]  # type: ignore[misc]

    def corners(self) -> list[Point]:
        """The region's four (x, y) corners [m]."""
        (x0, x1), (y0, y1) = self.x, self.y
        return [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]


def _spaced(bounds: tuple[float, float], n: int) -> list[float]:
    lo, hi = bounds
    return [0.5 * (lo + hi)] if n == 1 else [lo + (hi - lo) * i / (n - 1) for i in range(n)]


@dataclass(frozen=True, kw_only=True)
class PitchSpec:
    """A yard with obstacles, a target pose and a start region (issue 28)."""

    kind: Literal["pitch"] = param("file kind marker", default="pitch")
    name: str = param("pitch name shown in titles", default="pitch")
    about: str = param("one line on what the pitch is", default="")
    yard: tuple[float, float, float, float] = param("the yard's walls: x0, y0, x1, y1", "m", ge=-LIMIT,
                                                    le=LIMIT)
    target: TargetSpec = param("the caravan axle's target pose and tolerances")
    start: StartRegion = param("the start region and its grid of validation starts")
    obstacles: tuple[Obstacle, ...] = param("static obstacles besides the yard's walls", default=(),
                                            max_items=500)
    time_limit: float = param("an episode's time limit", "s", default=60.0, gt=0, le=3600)
    lane: float = param("straight lane in front of the target that must be clear (the last metres of "
                        "any reversing approach)", "m", default=5.0, ge=0, le=100)
    lane_half_width: float = param("half-width of that lane (half a caravan's width)", "m", default=1.1,
                                   ge=0, le=50)

    def problems(self) -> list[tuple[str, str]]:
        """Target and starts inside the yard and clear of obstacles; the target's lane clear."""
        found: list[tuple[str, str]] = []
        x0, y0, x1, y1 = self.yard
        if not (x0 < x1 and y0 < y1):
            return [("yard", f"must be [x0, y0, x1, y1] with x0 < x1 and y0 < y1, got {list(self.yard)}")]
        t = self.target
        inside = lambda p: x0 < p[0] < x1 and y0 < p[1] < y1  # noqa: E731
        if not inside((t.x, t.y)):
            found.append(("target", f"({t.x:g}, {t.y:g}) lies outside the yard {list(self.yard)}"))
        for i, ob in enumerate(self.obstacles):
            gap = ob.distance((t.x, t.y))
            if gap < t.position_tolerance:
                found.append(("target", f"the target lies inside obstacles[{i}] ({ob.name}): its axle point "
                              f"is {gap:.2f} m from it"))
            elif (lane := self._lane_gap(ob)) is not None:
                found.append(("target", f"unreachable: the straight lane {self.lane:g} m in front of the "
                              f"target (half-width {self.lane_half_width:g} m) crosses obstacles[{i}] "
                              f"({ob.name}) {lane:.2f} m out"))
        for corner in self.start.corners():
            if not inside(corner):
                found.append(("start", f"the start region's corner ({corner[0]:g}, {corner[1]:g}) lies "
                              "outside the yard"))
                break
        for x, y, _, _ in self.start.grid():
            hit = next((i for i, ob in enumerate(self.obstacles) if ob.distance((x, y)) < 0), None)
            if hit is not None:
                found.append(("start", f"the start ({x:g}, {y:g}) lies inside obstacles[{hit}] "
                              f"({self.obstacles[hit].name})"))
                break
        return found

    def _lane_gap(self, ob: Obstacle) -> float | None:
        """How far out along the target's lane ``ob`` comes within its half-width [m], or None."""
        t, h = self.target, math.radians(self.target.heading)
        steps = max(1, math.ceil(self.lane / 0.05))
        for k in range(steps + 1):
            s = self.lane * k / steps
            if ob.distance((t.x + s * math.cos(h), t.y + s * math.sin(h))) < self.lane_half_width:
                return s
        return None

    def summary(self, refs: Mapping[str, Any] | None = None, experiment: Any = None) -> list[str]:
        """The yard, target, start grid and obstacles in a few lines (``refs``, ``experiment`` unused)."""
        x0, y0, x1, y1 = self.yard
        t, s = self.target, self.start
        kinds: dict[str, int] = {}
        for ob in self.obstacles:
            kinds[ob.shape] = kinds.get(ob.shape, 0) + 1
        plural = {"box": "boxes", "post": "posts", "wall": "walls"}
        obs = ", ".join(f"{n} {plural[k] if n > 1 else k}" for k, n in kinds.items()) or "none"
        return [f'pitch "{self.name}"' + (f": {self.about}" if self.about else ""),
                f"yard {x1 - x0:g} × {y1 - y0:g} m, obstacles: {obs}; time limit {self.time_limit:g} s",
                f"target: caravan axle at ({t.x:g}, {t.y:g}) m heading {t.heading:g}°, within "
                f"{t.position_tolerance:g} m, {t.heading_tolerance:g}°, |Ψ| ≤ {t.hitch_tolerance:g}°",
                f"starts: x {s.x[0]:g}–{s.x[1]:g} m, y {s.y[0]:g}–{s.y[1]:g} m, heading {s.heading[0]:g}–"
                f"{s.heading[1]:g}°, Ψ {s.psi[0]:g}–{s.psi[1]:g}°: a grid of {len(s.grid())}"]

    def walls(self) -> list[tuple[Point, Point]]:
        """The yard's four walls as segments [m]."""
        x0, y0, x1, y1 = self.yard
        return [((x0, y0), (x1, y0)), ((x1, y0), (x1, y1)), ((x1, y1), (x0, y1)), ((x0, y1), (x0, y0))]


@dataclass(frozen=True)
class ParkExperimentSpec:
    """Learning to back the caravan into a pitch: the decomposition (outer table, hitch-angle holder)."""

    kind: Literal["park-experiment"] = param("file kind marker", default="park-experiment")
    name: str = param("experiment name", default="park")
    rig: str = param("rig file (path or shipped stem under scenarios/rigs)", default="touring_caravan",
                     ref="rigs")
    model: Model = param("backend (physics, kinematic or tyre)", default="physics")
    nudges: tuple[float, ...] = param("steering nudges Δφ the hitch-angle holder chooses among", "°",
                                      default=(-8.0, -4.0, -1.0, 0.0, 1.0, 4.0, 8.0), min_items=2,
                                      max_items=50, ge=-90, le=90)
    setpoints: tuple[float, ...] = param("hitch angles Ψ* the outer table chooses among", "°",
                                         default=(-30.0, -15.0, -6.0, 0.0, 6.0, 15.0, 30.0), min_items=2,
                                         max_items=50, ge=-80, le=80)
    hold: int = param("decision steps each chosen Ψ* is held (the outer table's step)", default=5, ge=1,
                      le=1000)
    error_edges: tuple[float, ...] = param(
        "the outer table's boundaries of the heading error ε = e − e*, e* = atan(y/ℓ) the heading that "
        "points the reversing caravan at the target line ℓ ahead (ends open)", "°",
        default=(-20.0, -10.0, -5.0, -2.5, -1.0, 1.0, 2.5, 5.0, 10.0, 20.0), min_items=1, max_items=100,
        ge=-180, le=180)
    psi_edges: tuple[float, ...] = param(
        "the outer table's boundaries of the hitch angle Ψ (ends open)", "°",
        default=(-20.0, -10.0, -4.0, 4.0, 10.0, 20.0), min_items=1, max_items=100, ge=-180, le=180)
    rule: RuleName = param("action selection rule while learning", default="egreedy")
    epsilon: float = param("ε of ε-greedy", default=0.2, ge=0, le=1)
    eta: int = param("η of η-UCB", default=4, ge=1, le=1_000_000)
    gamma: float = param("discount γ per outer step (0: the shaped reward alone carries the horizon)",
                         default=0.0, ge=0, le=1)
    alpha: float = param("constant step size α of the outer table (0: α = 1/n(s, a))", default=0.0, ge=0,
                         le=1)
    rounds: int = param("validation-aware rounds (each a block of episodes, then the greedy table validated "
                        "from the start grid; the best kept)", default=12, ge=1, le=1000)
    episodes: int = param("learning episodes per round", default=100, ge=1, le=1_000_000)
    lookahead: float = param("look-ahead ℓ along the target line: of the desired heading e* = atan(y/ℓ) "
                             "and of the geometric baseline's pure pursuit", "m", default=4.0, gt=0, le=100)

    def problems(self) -> list[tuple[str, str]]:
        """Increasing boundaries, distinct actions."""
        found = []
        for key in ("error_edges", "psi_edges"):
            edges = getattr(self, key)
            if any(b <= a for a, b in zip(edges, edges[1:], strict=False)):
                found.append((key, f"must be strictly increasing, got {list(edges)}"))
        for key in ("nudges", "setpoints"):
            if len(set(getattr(self, key))) != len(getattr(self, key)):
                found.append((key, "must be distinct"))
        return found

    def summary(self, refs: Mapping[str, Any] | None = None, experiment: Any = None) -> list[str]:
        """What it learns with (``refs``, ``experiment`` unused)."""
        cells = (len(self.error_edges) + 1) * (len(self.psi_edges) + 1)
        return [f'park experiment "{self.name}", rig {self.rig}, model {self.model}, rule {self.rule}',
                f"outer table {cells} states (heading error ε × Ψ) × Ψ* "
                f"{', '.join(f'{a:+g}°' for a in self.setpoints)}, held {self.hold} steps",
                f"budget: {self.rounds} rounds × {self.episodes} episodes"]


def load_pitch(path: str | Path) -> PitchSpec:
    """Load a pitch TOML file."""
    return load(PitchSpec, path)


def load_park(path: str | Path) -> ParkExperimentSpec:
    """Load a park experiment TOML file."""
    return load(ParkExperimentSpec, path)


def starts(pitch: PitchSpec) -> Iterator[tuple[float, float, float, float]]:
    """The pitch's validation starts (x [m], y [m], heading [°], Ψ [°])."""
    yield from pitch.start.grid()
