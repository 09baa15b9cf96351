"""An experiment's grid, nudges and validation starts, and each start's feasibility (no physics).

What ``steer scenario check`` reports before any learning: the (Nd, Nv) cells over [0, W] × [−V, V]
(5.3), one start per cell midpoint in the thesis's order (5.7), and the turning-radius test
(5.7.1–5.7.2) of each start.
"""

from __future__ import annotations

from collections.abc import Sequence

from learners.aggregation import ActionSet, Grid
from sim.race.feasibility import SEARCH, TESTS, Feasibility, feasibility, turning_radius
from sim.race.handcrafted import race_grid
from sim.race.spec import RaceExperimentSpec
from sim.track.track import Track


def experiment_grid(spec: RaceExperimentSpec, track: Track) -> Grid:
    """(Nd, Nv) equispaced cells over [0, W] × [−V, V] (5.3)."""
    return race_grid(track.width, spec.speed, spec.nd, spec.nv)


def action_set(spec: RaceExperimentSpec) -> ActionSet:
    """The nudges Δα [°]."""
    return ActionSet("Δα", "°", tuple(spec.actions))


def validation_starts(grid: Grid, s: float) -> list[dict]:
    """One start per (D_i, V_j) midpoint, in the thesis's order s = 1 … Nd·Nv (5.7)."""
    nd, nv = grid.shape
    dm, vm = grid.axis_midpoints(0), grid.axis_midpoints(1)
    return [{"s": s, "d": dm[i], "v": vm[j]} for j in range(nv) for i in range(nd)]


def start_feasibility(spec: RaceExperimentSpec, starts: list[dict], width: float,
                      actions: Sequence[float], track: Track | None = None) -> list[Feasibility]:
    """The turning-radius test (5.7.1–5.7.2) of every start, at the largest of ``actions`` [°].

    On the game car (``spec.game``) with the ``track`` given, the dynamic test instead: some
    sequence of the experiment's actions avoids the first kerb (:mod:`sim.race.reachable`).
    """
    if spec.game and track is not None:
        from sim.race.reachable import reachable_feasibility

        return reachable_feasibility(spec, track, starts)
    lock = max(abs(a) for a in actions)
    return [feasibility(st["d"], st["v"], width=width, speed=spec.speed, dt=spec.dt,
                        turn_deg=lock, car_radius=spec.car_radius) for st in starts]


def feasibility_lines(track: Track, experiment: RaceExperimentSpec | None = None) -> list[str]:
    """Start feasibility by the turning-radius test (5.7.1–5.7.2) at the validation starts, as summary lines.

    Uses the race's own grid, starts and test; without an experiment, the thesis's car (the race
    experiment spec's defaults: V = 1 m/s, Δt = 0.1 s, nudges ±20°, 5 × 5 starts).
    """
    spec = experiment or RaceExperimentSpec(kind="experiment", track=track.name)
    grid = experiment_grid(spec, track)
    lock = spec.max_nudge
    starts = validation_starts(grid, spec.validate_s)
    tests = start_feasibility(spec, starts, track.width, spec.actions, track)
    bad = [i + 1 for i, t in enumerate(tests) if not t.feasible]
    first = (f"start feasibility: {len(tests) - len(bad)}/{len(tests)} of the {grid.shape[0]} × "
             f"{grid.shape[1]} validation starts")
    first += f" (infeasible s = {', '.join(map(str, bad))})" if bad else ""
    if spec.game:
        return [first, f"  by the {TESTS[SEARCH][0]}: an action sequence avoids the first kerb "
                       f"(V = {spec.speed:g} m/s, Δt = {spec.dt:g} s, μ = {spec.tyre.mu:g})"]
    car = "" if experiment else "thesis car, "
    return [first, f"  by the turning-radius test ({car}V = {spec.speed:g} m/s, Δt = {spec.dt:g} s, "
                   f"Δα = {lock:g}°: R = {turning_radius(spec.dt, spec.speed, lock):.3g} m)"]
