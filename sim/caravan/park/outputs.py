"""What ``steer caravan park`` writes: the headline, the per-start table (learnt beside the baseline)."""

from __future__ import annotations

import math
import statistics
from collections.abc import Sequence

from sim.caravan.env import outlines
from sim.caravan.park.env import CRASH, PARKED
from sim.caravan.park.experiment import Run
from sim.caravan.park.spec import PitchSpec, PostSpec, WallSpec
from sim.caravan.spec import RigSpec
from sim.snapshot import Point, Scene, Snapshot


def share(runs: Sequence[Run], ok: Sequence[bool]) -> tuple[int, int, int]:
    """(feasible starts parked, feasible starts, crashes from feasible starts)."""
    pairs = [r for r, f in zip(runs, ok, strict=True) if f]
    return sum(r.outcome == PARKED for r in pairs), len(pairs), sum(r.outcome == CRASH for r in pairs)


def errors(runs: Sequence[Run], ok: Sequence[bool]) -> tuple[float, float]:
    """Median |position error| [m] and |heading error| [°] of the feasible starts parked (nan if none)."""
    parked = [r for r, f in zip(runs, ok, strict=True) if f and r.parked]
    if not parked:
        return math.nan, math.nan
    position = statistics.median(abs(r.lateral) for r in parked)
    return position, statistics.median(abs(r.heading) for r in parked)


def headline(name: str, runs: Sequence[Run], ok: Sequence[bool]) -> str:
    """One line: parked share of the feasible starts, crashes, median errors."""
    parked, feasible, crashed = share(runs, ok)
    pos, head = errors(runs, ok)
    pct = 100.0 * parked / feasible if feasible else 0.0
    return (f"{name}: parked {parked}/{feasible} feasible starts ({pct:.0f} %), {crashed} crashes; median "
            f"position error {pos:.3f} m, heading error {head:.2f}°")


def infeasible_line(starts: Sequence[tuple[float, ...]], ok: Sequence[bool]) -> str:
    """The infeasible starts, numbered as in the table."""
    bad = [f"start {i + 1}" for i, f in enumerate(ok) if not f]
    if not bad:
        return "every start is feasible (some pure-pursuit setting parks it)"
    return (f"{len(bad)} of {len(starts)} starts infeasible (no pure-pursuit setting of the bounded search "
            f"parks them), left out: {', '.join(bad)}")


def _cell(run: Run) -> str:
    end = f"{run.outcome}"
    if run.outcome == CRASH and run.contacts:
        end += f" ({'; '.join(run.contacts)}, step {run.steps})"
    elif not math.isnan(run.lateral):
        end += f" {run.lateral:+.2f} m {run.heading:+.1f}°"
    return end


def markdown(title: str, lines: Sequence[str], starts: Sequence[tuple[float, ...]], ok: Sequence[bool],
             learnt: Sequence[Run], baseline: Sequence[Run]) -> str:
    """PARK.md: the headline lines, then one row per start (learnt and baseline)."""
    out = [f"# {title}", "", *[f"- {line}" for line in lines], "",
           "| start | x [m] | y [m] | heading [°] | Ψ [°] | feasible | learnt | baseline |",
           "|---|---|---|---|---|---|---|---|"]
    for i, (s, f, a, b) in enumerate(zip(starts, ok, learnt, baseline, strict=True)):
        out.append(f"| {i + 1} | {s[0]:g} | {s[1]:g} | {s[2]:g} | {s[3]:g} | {'yes' if f else 'no'} "
                   f"| {_cell(a)} | {_cell(b)} |")
    return "\n".join(out) + "\n"


def scene_of(pitch: PitchSpec, rig: RigSpec) -> Scene:
    """The pitch for films: the yard's walls and each obstacle's outline as kerbs, the rig's outlines.

    Each wall of the yard is its own polyline, so the renderer never takes two of them for a
    track's left and right kerbs.
    """
    kerbs: list[tuple[Point, ...]] = [(a, b) for a, b in pitch.walls()]
    for ob in pitch.obstacles:
        if isinstance(ob, WallSpec):
            kerbs.append((ob.start, ob.end))
        elif isinstance(ob, PostSpec):
            turn = math.pi / 6
            kerbs.append(tuple((ob.x + ob.radius * math.cos(k * turn), ob.y + ob.radius * math.sin(k * turn))
                               for k in range(13)))
        else:
            corners = ob.corners()
            kerbs.append((*corners, corners[0]))
    return Scene(name=pitch.name, kerbs=tuple(kerbs), lines=(), bodies=outlines(rig), bounds=pitch.yard,
                 hitch_limit=math.radians(rig.jackknife))


def snapshots(run: Run, dt: float) -> list[Snapshot]:
    """A recorded run as film snapshots (its outcome on the last)."""
    last = len(run.trace) - 1
    return [Snapshot(step=k, time=k * dt, poses=(car, van), steer=math.radians(phi),
                     state=(("φ", phi, "°"), ("Ψ", math.degrees(van.angle - car.angle), "°")),
                     outcome=run.outcome if k == last else "") for k, (car, van, phi) in enumerate(run.trace)]
