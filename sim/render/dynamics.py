"""What the ``tyre`` model adds to a film: skid marks, the velocity vector, the slip angles.

All of it is read from :attr:`Snapshot.extra` (written by the tyre envs, see
:meth:`sim.caravan.tyre_physics.TyreCaravanRig.readings` and
:meth:`sim.race.tyre_physics.TyreRaceWorld.readings`); snapshots of the other models carry no
such keys and draw nothing here.

- Skid marks: wherever an axle's tyre reached its friction limit μ·N during a step
  (``skid_front``, ``skid_rear``, ``skid_caravan`` = 1), a dark mark at that axle, kept for
  the rest of the run.
- Velocity vector: an arrow from the reference point (the car's rear axle; the caravan's axle)
  along its velocity (``vx``/``vy``, or ``vx_car``/``vy_car`` and ``vx_caravan``/``vy_caravan``),
  of fixed length: where it leaves the body's heading, the vehicle slides.
- Overlay text (:func:`sim.render.overlay.dynamics_lines`): the slip angles α [°] of each axle,
  and which tyres skid.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from sim.render import style
from sim.render.camera import Camera, rotate
from sim.snapshot import BodyOutline, Scene, Snapshot

SKID: style.Colour = (40, 36, 34)
VELOCITY: style.Colour = (235, 120, 20)
AXLES = ("front", "rear", "caravan")


def has_dynamics(snapshot: Snapshot) -> bool:
    """Whether the snapshot carries tyre readings."""
    return any(f"skid_{a}" in snapshot.extra for a in AXLES)


def axle_points(scene: Scene, snapshot: Snapshot) -> dict[str, tuple[float, float]]:
    """World position [m] of each axle: from the bodies' wheels (front: steered, rear: the others)."""
    out: dict[str, tuple[float, float]] = {}
    for k, (outline, pose) in enumerate(zip(scene.bodies, snapshot.poses, strict=False)):
        if not outline.wheels:  # a point-like car: both axles at its reference point
            out.setdefault("front", (pose.x, pose.y))
            out.setdefault("rear", (pose.x, pose.y))
            continue
        groups = _wheel_groups(outline, k)
        for axle, wheels in groups.items():
            pts = rotate(tuple(wheels), pose.angle, pose.x, pose.y)
            out[axle] = (sum(p[0] for p in pts) / len(pts), sum(p[1] for p in pts) / len(pts))
    return out


def _wheel_groups(outline: BodyOutline, body: int) -> dict[str, list[tuple[float, float]]]:
    if body > 0:
        return {"caravan": list(outline.wheels)}
    steered = [w for i, w in enumerate(outline.wheels) if i in outline.steered]
    rest = [w for i, w in enumerate(outline.wheels) if i not in outline.steered]
    return {k: v for k, v in (("front", steered), ("rear", rest)) if v}


def skid_marks(scene: Scene, snapshots: Sequence[Snapshot]) -> list[tuple[int, tuple[float, float]]]:
    """(step, world point [m]) of every axle that skidded, in step order: a run's marks, found once."""
    marks: list[tuple[int, tuple[float, float]]] = []
    for t, snap in enumerate(snapshots):
        skids = [a for a in AXLES if snap.extra.get(f"skid_{a}", 0.0) >= 1.0]
        if skids:
            points = axle_points(scene, snap)
            marks += [(t, points[axle]) for axle in skids if axle in points]
    return marks


def draw_skids(pg: Any, target: Any, cam: Camera, marks: Sequence[tuple[int, tuple[float, float]]], upto: int,
               factor: float) -> None:
    """Marks at every axle that skidded in the steps before ``upto`` (``marks``: :func:`skid_marks`)."""
    r = max(1.5, 2.5 * factor)
    for t, point in marks:
        if t >= upto:
            break
        pg.draw.circle(target, SKID, cam.px(*point), r)


def draw_velocity(pg: Any, target: Any, cam: Camera, scene: Scene, snapshot: Snapshot, factor: float) -> None:
    """Arrows along the velocity of each reference point that has one (fixed length, 40 px at 640 wide)."""
    e = snapshot.extra
    if not snapshot.poses:
        return
    origin = (snapshot.poses[0].x, snapshot.poses[0].y)  # the car's rear axle A
    starts = {"": origin, "_car": origin}
    if "vx_caravan" in e:
        starts["_caravan"] = axle_points(scene, snapshot).get("caravan", starts[""])
    for suffix, point in starts.items():
        vx, vy = e.get(f"vx{suffix}"), e.get(f"vy{suffix}")
        if vx is None or vy is None:
            continue
        speed = math.hypot(vx, vy)
        if not speed > 0 or not math.isfinite(speed):
            continue
        start = cam.px(*point)
        length = 40 * factor
        ux, uy = vx / speed, -vy / speed  # screen y grows downwards
        tip = (start[0] + length * ux, start[1] + length * uy)
        width = max(1, round(2 * factor))
        pg.draw.line(target, VELOCITY, start, tip, width)
        head = 8 * factor
        for side in (0.5, -0.5):
            c, s = math.cos(math.pi - side), math.sin(math.pi - side)
            back = (tip[0] + head * (c * ux - s * uy), tip[1] + head * (s * ux + c * uy))
            pg.draw.line(target, VELOCITY, tip, back, width)


def draw_dynamics(pg: Any, target: Any, cam: Camera, scene: Scene, snapshots: Sequence[Snapshot], i: int,
                  factor: float, marks: Sequence[tuple[int, tuple[float, float]]] | None = None) -> None:
    """Skid marks of the run up to step ``i``, the velocity arrow at step ``i`` (none without readings).

    ``marks``: the run's :func:`skid_marks`, when the caller keeps them across frames.
    """
    if snapshots and has_dynamics(snapshots[i]):
        draw_skids(pg, target, cam, skid_marks(scene, snapshots) if marks is None else marks, i + 1, factor)
        draw_velocity(pg, target, cam, scene, snapshots[i], factor)
