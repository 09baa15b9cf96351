"""``steer race learn``'s validation starts as executor tasks (:mod:`sim.tasks.executors`).

A learning run is one sequential SARSA(0) epoch, so the part of ``race learn`` that splits into
independent tasks is the validation: the greedy policy from each (D_i, V_j) midpoint (5.7).
Greedy validation has no randomness and a freshly built world replays a start bit for bit, so a
chunk of starts run in any process gives the runs the learning env gives. Each task gets the
spec, the track and the Q table, and returns plain arrays (:mod:`sim.tasks.packing`;
snapshots travel as JSON text).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from learners.aggregation import Grid
from learners.episodes import validate
from learners.policy import Policy
from sim.race.experiment import TIES, Validation, make_env
from sim.race.spec import RaceExperimentSpec
from sim.race.starts import action_set, start_feasibility, validation_starts
from sim.tasks.packing import pack_runs, unpack_runs
from sim.tasks.store import Runner, spans
from sim.track.track import Track

CHUNK = 5  # [starts] per task; fixed, never derived from the number of workers


def validate_chunk(arg: tuple[RaceExperimentSpec, Track, dict, np.ndarray, np.ndarray, list[dict]],
                   _seed: Any) -> dict[str, Any]:
    """Task: greedy runs from ``starts`` on a freshly built world (no seed: validation is deterministic)."""
    spec, track, grid_doc, q, n, starts = arg
    grid = Grid.from_dict(grid_doc)  # a Grid holds closures, so it travels as its JSON form
    env = make_env(spec, track, grid)
    policy = Policy(grid, action_set(spec), np.asarray(q), np.asarray(n), {})
    act = policy.controller(TIES)
    runs = validate(env, act, starts=starts, max_steps=env.max_steps, keep=True)
    return pack_runs(runs, frames=True)


def run_validation_tasks(spec: RaceExperimentSpec, track: Track, policy: Policy,
                         runner: Runner) -> Validation:
    """The greedy policy from every midpoint start, in chunk tasks on ``runner`` (learn and validate)."""
    starts = validation_starts(policy.grid, spec.validate_s)
    chunks = [starts[a:b] for a, b in spans(len(starts), CHUNK)]
    args = [(spec, track, policy.grid.to_dict(), policy.q, policy.counts, chunk) for chunk in chunks]
    parts = runner.map(validate_chunk, args, desc="validation starts (chunks)")
    runs = [run for chunk, part in zip(chunks, parts, strict=True)
            for run in unpack_runs(part, chunk, frames=True)]
    return Validation(runs, start_feasibility(spec, starts, track.width, spec.actions))
