"""Start feasibility on the game car: can some sequence of the experiment's actions avoid the first kerb?

The turning-radius test (:mod:`sim.race.feasibility`, thesis 5.7.1–5.7.2) asks whether the
point car's full-lock polygon, from the start's heading, turns parallel to the kerb it heads
for before touching it. On ``tyre`` the car is not that polygon (it slews its steering, its
tyres lag and slide), so the question is asked of the dynamics themselves: a start is
feasible if some sequence of the experiment's actions drives the game car, without touching
a kerb, to a step's end where it no longer approaches the kerb it started heading for (v no
longer of the start's sign), within K + 2 decision steps; K = 1 + ⌈β/Δα⌉ is the turning-radius
test's look-ahead, the steps its polygon takes to turn parallel to the kerb (β = asin(|v|/V)
the start heading's angle into the kerb, Δα the largest nudge). A start moving along the
kerbs (v = 0) is feasible. The search is depth-first over at most Σ_k Na^k sequences (1092
for 3 actions and 6 steps), each replayed from the start (a reset, so no pymunk contact
survives a pruned branch), trying the actions that turn away from the kerb first; results are
cached per track, experiment (its tyre table included) and start.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from sim.race.env import RaceEnv
from sim.race.feasibility import SEARCH, Feasibility
from sim.race.spec import RaceExperimentSpec
from sim.track.track import Track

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


def _search(env: RaceEnv, spec: RaceExperimentSpec, start: dict) -> Feasibility:
    """Depth-first search for an action sequence that avoids the kerb the start heads for."""
    v = float(start["v"])
    if v == 0.0:
        return Feasibility(True, "", math.nan, "moving along the kerbs", SEARCH)
    kerb = "left" if v < 0 else "right"
    depth = look_ahead(spec, v) + 2
    targets = [a for a, _ in spec.controls()]
    # away from the left kerb is clockwise (a negative steering target) first; from the right, the reverse
    order = sorted(range(len(targets)), key=lambda i: targets[i] * (1.0 if v < 0 else -1.0))
    tried = 0

    def safe(prefix: list[int]) -> int:
        """-1: the sequence touches a kerb; 1: it leaves the approach; 0: still approaching."""
        nonlocal tried
        tried += 1
        env.reset(options={"start": start, "record": False})
        for action in prefix:
            _, _, terminated, truncated, info = env.step(action)
            if terminated:
                return 1 if info["outcome"] == "finish" else -1
            if truncated:
                return 1
        _, speed = env.world.state()
        return 1 if speed * v <= 0.0 else 0

    def grow(prefix: list[int]) -> bool:
        for action in order:
            seq = [*prefix, action]
            verdict = safe(seq)
            if verdict == 1 or (verdict == 0 and len(seq) < depth and grow(seq)):
                return True
        return False

    found = grow([])
    how = (f"some sequence of the {len(targets)} actions turns the car off its approach to the {kerb} kerb"
           if found else
           f"no sequence of the {len(targets)} actions keeps the car off the {kerb} kerb until it stops "
           f"approaching it ({tried} sequences of up to {depth} steps tried on the tyre model)")
    return Feasibility(found, kerb, math.nan, how, SEARCH)
