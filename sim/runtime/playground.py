"""The data of a run page's playground: the vehicle's kinematic model, the policies, the starts.

The page (``sim/pages/playground``) drives the learnt policy and the run-time learner in the
browser on the JavaScript kinematic models (``models.js``): a race on a track of straights and
circular bends (the point car on the exact geometry), or the reversing caravan of the thesis's
kinematics. Everything the page needs is here, as plain JSON: no file is fetched (a page opened
from disk may not fetch).
"""

from __future__ import annotations

import math
from typing import Any

from learners.errors import InputError
from learners.policy import Policy
from sim.runtime.experiment import Experiment, experiment

# the page's learning budget [episodes]: the thesis's 200 (ε-greedy) and 300 (UCB), ε-greedy doubled (on
# the kinematic model with PCG32 seed 2026 its greedy policy finishes 21/25 after 300 episodes, 19/25 at 200)
LEARNING_EPISODES = {"egreedy": 400, "ucb": 300, "eta-ucb": 300}


def race_model(exp: Experiment) -> dict[str, Any] | None:
    """The race's model description for ``RaceModel`` (None: a track with free-form pieces)."""
    from sim.track.pieces import Bend, Straight

    track, spec = exp.track_or_rig, exp.spec
    pieces = []
    for p in track.pieces:
        pose = {"x": p.start.x, "y": p.start.y, "heading": p.start.heading}
        if isinstance(p, Straight):
            pieces.append({"kind": "straight", **pose, "length": p.length})
        elif isinstance(p, Bend):
            pieces.append({"kind": "bend", **pose, "radius": p.radius, "angle": p.angle, "turn": p.turn})
        else:
            return None
    car = spec.car_settings()
    return {"track": {"width": track.width, "closed": track.closed, "pieces": pieces},
            "car": {"speed": car.speed, "dt": car.dt, "substeps": car.substeps, "radius": car.radius,
                    "kerb_thickness": car.kerb_thickness},
            "actions": list(spec.actions), "max_steps": spec.step_limit(track.length)}


def caravan_model(exp: Experiment) -> dict[str, Any]:
    """The caravan's model description for ``CaravanModel``."""
    rig, spec = exp.track_or_rig, exp.spec
    return {"rig": {"wheelbase": rig.wheelbase, "hitch_offset": rig.hitch_offset,
                    "caravan_length": rig.caravan_length, "speed": rig.speed, "dt": rig.dt, "lock": rig.lock,
                    "jackknife": rig.jackknife},
            "actions": list(spec.actions), "max_steps": spec.max_steps}


def _starts(exp: Experiment) -> tuple[dict[str, float], list[dict[str, float]], int]:
    """(learning start, validation starts, validation steps)."""
    spec = exp.spec
    if exp.task == "race":
        from sim.race.starts import validation_starts

        learn = {"s": spec.start_s, "d": spec.start_d, "angle": spec.start_angle}
        steps = spec.step_limit(exp.track_or_rig.length)
        return learn, validation_starts(exp.policy.grid, spec.validate_s), steps
    from sim.caravan.experiment import starts_of

    return ({"phi": spec.start_phi, "psi": spec.start_psi},
            [{"phi": s.phi, "psi": s.psi} for s in starts_of(spec)], spec.validate_steps)


def data(policy: Policy) -> dict[str, Any] | None:
    """The playground's data for a run's learnt ``policy`` (None when the page cannot show one).

    The vehicle comes from the policy's ``meta`` (a race's experiment and track; the shipped
    caravan experiment for a caravan), the learner's settings from its rule; a policy whose grid
    or actions are not the experiment's gets no playground.
    """
    meta = policy.meta
    task = meta.get("task")
    learner = meta.get("learner")
    rule = meta.get("rule") or (learner.get("rule") if isinstance(learner, dict) else None)
    if task not in ("race", "caravan"):
        return None
    try:
        if task == "race":
            track = str(meta["track"]) if "track" in meta else None
            name = str(meta.get("experiment", "race_thesis"))
            exp = experiment(name, {"rule": rule}, track=track)
        else:
            exp = experiment("caravan_thesis", {"rule": rule})
    except (InputError, KeyError, ValueError, OSError):
        return None
    if exp.policy.grid != policy.grid or exp.policy.actions != policy.actions:
        return None
    model = race_model(exp) if task == "race" else caravan_model(exp)
    if model is None:
        return None
    learn, starts, steps = _starts(exp)
    axes = [{"name": a.name, "unit": a.unit, "midpoints": a.midpoints()} for a in policy.grid.axes]
    shown = replace_learner(policy, exp.policy)
    settings = exp.policy.meta["learner"]
    return {"task": task, "model": model, "policy": shown.dumps(), "empty": exp.policy.dumps(),
            "learn_start": learn, "starts": starts, "validate_steps": steps, "axes": axes,
            "labels": [policy.actions.label(i) for i in range(len(policy.actions))],
            "budget": LEARNING_EPISODES[settings["rule"]], "rule": settings["rule"]}


def replace_learner(policy: Policy, empty: Policy) -> Policy:
    """``policy``'s table with the experiment's ``meta.learner`` (so "keep learning" goes on from it)."""
    meta = {k: v for k, v in policy.meta.items() if _plain(v)}
    meta["learner"] = empty.meta["learner"]
    return Policy(policy.grid, policy.actions, policy.q, policy.counts, meta)


def _plain(value: Any) -> bool:
    """JSON a page can hold without growing: numbers, text, flags (a record's long lists stay out)."""
    number = isinstance(value, int | float) and math.isfinite(value)
    return value is None or isinstance(value, bool | str) or number

