"""Start feasibility on the game car: can some sequence of the experiment's actions avoid the first kerb?

The turning-radius test (:mod:`sim.race.feasibility`, thesis 5.7.1–5.7.2) asks whether the
point car's full-lock polygon, from the start's heading, turns parallel to the kerb it heads
for before touching it. On ``tyre`` the car is not that polygon (it slews its steering, its
tyres lag and slide), so the question is asked of the dynamics themselves: a start is
feasible if some sequence of the experiment's actions drives the game car, without touching
a kerb, to a step's end where it no longer approaches the kerb it started heading for (v no
longer of the start's sign), or over the finish. A start moving along the kerbs (v = 0) is
feasible.

The search is depth-first, the actions that turn away from the kerb first, each branch
continued from the world's saved state (:meth:`GameRaceWorld.save`; a restore re-adds the
body, so no contact carries over). Its depth is max(K, ⌈β·V/(μ·g·Δt)⌉) + 3 steps: K = 1 +
⌈β/Δα⌉ is the turning-radius test's look-ahead (its polygon's steps to turn parallel, β =
asin(|v|/V) the start heading's angle into the kerb, Δα the largest nudge), and β·V/(μ·g) the
least time any car turns by β with its lateral acceleration within μ·g. A search that drives
``BUDGET`` steps without settling calls the start feasible ("not refuted"). Results are cached
per track, experiment (its tyre table included) and start.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from sim.dynamics.tyre import G
from sim.race.env import RaceEnv
from sim.race.feasibility import SEARCH, Feasibility
from sim.race.game_physics import GameRaceWorld
from sim.race.spec import RaceExperimentSpec
from sim.track.track import Track

BUDGET = 20_000  # the most decision steps one start's search drives
MAX_DEPTH = 400  # the deepest sequence searched (recursion); a start that needs more is "not refuted"
_CACHE: dict[tuple[int, RaceExperimentSpec, float, float, float], Feasibility] = {}
_TRACKS: dict[int, Track] = {}  # keeps each cached track alive, so its id is not reused


def look_ahead(spec: RaceExperimentSpec, v: float) -> int:
    """K = 1 + ⌈β/Δα⌉: the turning-radius test's steps to turn parallel to the kerb (β = asin(|v|/V))."""
    beta = math.degrees(math.asin(min(1.0, abs(v) / spec.speed)))
    return 1 + math.ceil(beta / spec.max_nudge - 1e-12)


def reachable_feasibility(spec: RaceExperimentSpec, track: Track,
                          starts: Sequence[dict]) -> list[Feasibility]:
    """The dynamic test of every start (module docstring), cached."""
    _TRACKS[id(track)] = track
    out: list[Feasibility] = []
    env: RaceEnv | None = None
    for start in starts:
        key = (id(track), spec, float(start.get("s", spec.validate_s)), float(start["d"]), float(start["v"]))
        if key not in _CACHE:
            if env is None:
                env = RaceEnv(track, spec.car_settings(), model="tyre", tyres=spec.tyre, actions=spec.actions,
                              max_steps=spec.step_limit(track.length), controls=spec.controls())
                env.record_default = False
            _CACHE[key] = _search(env, spec, start)
        out.append(_CACHE[key])
    return out


def depth_of(spec: RaceExperimentSpec, v: float) -> int:
    """The search's depth [steps]: max(K, ⌈β·V/(μ·g·Δt)⌉) + 3 (module docstring), at most ``MAX_DEPTH``."""
    beta = math.asin(min(1.0, abs(v) / spec.speed))
    grip_limited = beta * spec.speed / (spec.tyre.mu * G * spec.dt) - 1e-12  # inf for a subnormal μ
    steps = max(look_ahead(spec, v), math.ceil(min(grip_limited, MAX_DEPTH))) + 3
    return min(steps, MAX_DEPTH)


def _search(env: RaceEnv, spec: RaceExperimentSpec, start: dict) -> Feasibility:
    """Depth-first search for an action sequence that stops the approach to the kerb the start heads for."""
    v = float(start["v"])
    if v == 0.0:
        return Feasibility(True, "", math.nan, "moving along the kerbs", SEARCH)
    kerb = "left" if v < 0 else "right"
    depth = depth_of(spec, v)
    targets = [a for a, _ in spec.controls()]
    # away from the left kerb is clockwise (a negative steering target) first; from the right, the reverse
    order = sorted(range(len(targets)), key=lambda i: targets[i] * (1.0 if v < 0 else -1.0))
    world = env.world
    assert isinstance(world, GameRaceWorld)
    world.reset(*env.start_pose(start))
    tried = 0

    def grow(level: int) -> bool:
        nonlocal tried
        here = world.save()
        for action in order:
            if tried >= BUDGET:
                return False
            tried += 1
            world.restore(here)
            event = world.act(action)
            if event == "finish" or (not event and (world.state()[1] * v <= 0.0
                                                     or (level + 1 < depth and grow(level + 1)))):
                return True
        return False

    found = grow(0)
    n = len(targets)
    if found:
        return Feasibility(True, kerb, math.nan, f"some sequence of the {n} actions turns the car off its "
                           f"approach to the {kerb} kerb", SEARCH)
    if tried >= BUDGET or depth >= MAX_DEPTH:  # undecided: not counted against the car
        searched = f"{BUDGET} steps" if tried >= BUDGET else f"sequences of up to {MAX_DEPTH} steps"
        return Feasibility(True, kerb, math.nan, f"not refuted: {searched} of the {n} actions searched "
                           "without settling it", SEARCH)
    return Feasibility(False, kerb, math.nan, f"no sequence of the {n} actions keeps the car off the {kerb} "
                       f"kerb until it stops approaching it ({tried} steps searched, sequences of up to "
                       f"{depth} steps, on the tyre model)", SEARCH)
