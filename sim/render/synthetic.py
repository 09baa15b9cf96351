"""Synthetic scenes and trajectories (no physics) for tests, benchmarks and the look book.

Shapes follow the thesis: a car reversing a caravan (section 4.3) and a point car on a track
of a straight and a right-hand bend (section 5.7). The motion is simple kinematics, not the
rig's physics: only the pictures matter here.
"""

from __future__ import annotations

import math

import numpy as np

from sim.snapshot import BodyOutline, Line, Pose, Scene, Snapshot

CAR = BodyOutline(name="car", length=4.2, width=1.8, centre=(1.3, 0.0),
                  wheels=((0.0, 0.78), (0.0, -0.78), (2.6, 0.78), (2.6, -0.78)), steered=(2, 3),
                  wheel_length=0.65, wheel_width=0.22, hitch=(-1.2, 0.0))
CARAVAN = BodyOutline(name="caravan", length=4.6, width=2.2, centre=(0.5, 0.0),
                      wheels=((0.0, 1.02), (0.0, -1.02)), wheel_length=0.6, wheel_width=0.2,
                      hitch=(3.4, 0.0))
POINT = BodyOutline(name="car", length=0.0, width=0.0, radius=0.005)


def caravan_scene(with_kerbs: bool = False) -> Scene:
    """An open yard (optionally a lane of kerbs) for a car reversing a caravan towards −x."""
    kerbs = (((-40.0, 7.0), (12.0, 7.0)), ((-40.0, -7.0), (12.0, -7.0))) if with_kerbs else ()
    lines = (Line((6.0, -7.0), (6.0, 7.0), "start"),)
    return Scene(name="synthetic caravan", kerbs=kerbs, lines=lines, bodies=(CAR, CARAVAN),
                 bounds=(-40.0, -9.0, 12.0, 9.0))


def caravan_run(steps: int, phi0: float = 0.0, psi0: float = 0.03, gain: float = 0.0,
                dt: float = 0.1, speed: float = 2.0) -> list[Snapshot]:
    """A reversing car + caravan (kinematic bicycle car, caravan axle trailing the tow ball)."""
    wheelbase, hitch, drawbar = 2.6, 1.2, 3.4
    x, y, th = 5.0, 0.0, 0.0
    phi, nudge = phi0, 0.0
    ax, ay = x - hitch - drawbar * math.cos(psi0), -drawbar * math.sin(psi0)
    out = []
    for k in range(steps + 1):
        hx, hy = x - hitch * math.cos(th), y - hitch * math.sin(th)
        thc = math.atan2(hy - ay, hx - ax)
        psi = math.remainder(th - thc, math.tau)
        outcome = "jack-knife" if abs(psi) > math.radians(90) else ("truncated" if k == steps else "")
        out.append(Snapshot(step=k, time=k * dt, poses=(Pose(x, y, th), Pose(ax, ay, thc)), steer=phi,
                            state=(("φ", math.degrees(phi), "°"), ("Ψ", math.degrees(psi), "°")),
                            action="" if k == 0 else f"{math.degrees(nudge):+.0f}°", reward=0.0,
                            outcome=outcome, cell=f"φ ∈ [{math.degrees(phi):.0f}°, …)"))
        if outcome:
            break
        new_phi = max(-0.26, min(0.26, phi + gain * psi))
        nudge, phi = new_phi - phi, new_phi
        x, y = x - speed * dt * math.cos(th), y - speed * dt * math.sin(th)
        th -= speed * dt / wheelbase * math.tan(phi)
        hx, hy = x - hitch * math.cos(th), y - hitch * math.sin(th)
        d = math.hypot(hx - ax, hy - ay)
        ax, ay = hx - drawbar * (hx - ax) / d, hy - drawbar * (hy - ay) / d
    return out


def track_scene() -> Scene:
    """A 0.5 m wide track: a 2 m straight then a right-hand quarter bend of centre radius 1 m."""
    width, length, radius = 0.5, 2.0, 1.0
    arc = np.linspace(0, math.pi / 2, 40)
    cx, cy = length, -radius

    def side(offset: float) -> tuple[tuple[float, float], ...]:
        r = radius + offset
        straight = [(0.0, offset), (length, offset)]
        bend = [(cx + r * math.sin(a), cy + r * math.cos(a)) for a in arc[1:]]
        return tuple((float(px), float(py)) for px, py in straight + bend)

    left, right = side(width / 2), side(-width / 2)
    lines = (Line((0.0, -width / 2), (0.0, width / 2), "start"),
             Line(left[-1], right[-1], "finish"),
             Line((0.0, 0.0), (length, 0.0), "centre"))
    return Scene(name="synthetic track", kerbs=(left, right), lines=lines, bodies=(POINT,),
                 bounds=(-0.1, -radius - 0.1 - width / 2, length + radius + width / 2 + 0.1, width / 2 + 0.1))


def track_run(steps: int, d0: float = 0.25, wobble: float = 0.1, v: float = 1.0,
              dt: float = 0.1) -> list[Snapshot]:
    """A point car weaving along the track centre line (lateral offset from the left kerb ``d0``)."""
    out = []
    s = 0.0
    for k in range(steps + 1):
        off = 0.25 - d0 + wobble * math.sin(1.3 * k * dt * 3) * (1 - k / (steps + 1))
        if s <= 2.0:
            x, y, a = s, off, 0.0
        else:
            t = min((s - 2.0) / 1.0, math.pi / 2)
            r = 1.0 + off
            x, y, a = 2.0 + r * math.sin(t), -1.0 + r * math.cos(t), -t
        done = k == steps
        out.append(Snapshot(step=k, time=k * dt, poses=(Pose(x, y, a),),
                            state=(("d", 0.25 - off, "m"), ("v", wobble * math.cos(k), "m/s")),
                            action="" if k == 0 else "0°", reward=1.0 if done else 0.0,
                            outcome="finish" if done else ""))
        s += v * dt * 0.9
    return out
