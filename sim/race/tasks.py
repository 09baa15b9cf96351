"""``steer race learn``'s validation starts as executor tasks (:mod:`sim.executors`).

A learning run is one sequential SARSA(0) epoch, so the part of ``race learn`` that splits into
independent tasks is the validation: the greedy policy from each (D_i, V_j) midpoint (5.7).
Greedy validation has no randomness and a freshly built world replays a start bit for bit, so a
chunk of starts run in any process gives the runs the learning env gives. Each task gets the
spec, the track and the Q table, and returns plain arrays; snapshots travel as JSON text.
"""

from __future__ import annotations

import json
from typing import Any

import numpy as np

from learners.loop import ValidationRun, validate
from learners.policy import Policy
from sim.race.experiment import (
    Validation,
    action_set,
    experiment_grid,
    greedy_fn,
    make_env,
    start_feasibility,
    validation_starts,
)
from sim.race.spec import RaceExperimentSpec
from sim.snapshot import Snapshot
from sim.task_store import Runner, spans
from sim.track.track import Track

CHUNK = 5  # [starts] per task; fixed, never derived from the number of workers


def validate_chunk(arg: tuple[RaceExperimentSpec, Track, np.ndarray, np.ndarray, list[dict]],
                   _seed: Any) -> dict[str, Any]:
    """Task: greedy runs from ``starts`` on a freshly built world (no seed: validation is deterministic)."""
    spec, track, q, n, starts = arg
    grid = experiment_grid(spec, track)
    env = make_env(spec, track, grid)
    policy = Policy(grid, action_set(spec), np.asarray(q), np.asarray(n), {})
    runs = validate(env, greedy_fn(policy), starts=starts, max_steps=env.max_steps, keep=True)
    frames = [[f.to_dict() if isinstance(f, Snapshot) else np.asarray(f).tolist() for f in r.trajectory]
              for r in runs]
    return {"length": [r.length for r in runs], "reward": [r.reward for r in runs],
            "outcome": [r.outcome for r in runs], "final_obs": np.array([r.final_obs for r in runs]),
            "frames": [json.dumps(f) for f in frames]}


def _runs(starts: list[dict], part: dict[str, np.ndarray]) -> list[ValidationRun]:
    out = []
    for k, start in enumerate(starts):
        frames = [Snapshot.from_dict(f) if isinstance(f, dict) else np.array(f, dtype=np.float64)
                  for f in json.loads(str(part["frames"][k]))]
        out.append(ValidationRun(dict(start), int(part["length"][k]), float(part["reward"][k]),
                                 str(part["outcome"][k]), np.array(part["final_obs"][k], dtype=np.float64),
                                 frames))
    return out


def run_validation_tasks(spec: RaceExperimentSpec, track: Track, policy: Policy,
                         runner: Runner) -> Validation:
    """:func:`sim.race.experiment.run_validation` with the starts as chunk tasks on ``runner``."""
    starts = validation_starts(policy.grid, spec.validate_s)
    chunks = [starts[a:b] for a, b in spans(len(starts), CHUNK)]
    args = [(spec, track, policy.q, policy.counts, chunk) for chunk in chunks]
    parts = runner.map(validate_chunk, args, desc="validation starts (chunks)")
    runs = [run for chunk, part in zip(chunks, parts, strict=True) for run in _runs(chunk, part)]
    return Validation(runs, start_feasibility(spec, starts, track.width, spec.actions))
