"""``steer race learn``'s validation starts as executor tasks (:mod:`sim.tasks.executors`).

A learning run is one sequential SARSA(0) epoch, so the part of ``race learn`` that splits into
independent tasks is the validation: the greedy policy from each (D_i, V_j) midpoint (5.7).
Greedy validation has no randomness and a freshly built world replays a start bit for bit, so a
chunk of starts run in any process gives the runs the learning env gives. Each task gets the
spec, the track and the Q table and runs :func:`sim.race.experiment.run_validation` on its chunk;
in process its :class:`~sim.race.experiment.Validation` is handed over as it is, and only to
cross a process or be kept for ``--resume`` is it packed into arrays (:data:`PACKING`, snapshots
as JSON text, :mod:`sim.tasks.packing`).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from learners.aggregation import Grid
from learners.policy import Policy
from sim.race.experiment import TIES, Validation, make_env, run_validation
from sim.race.feasibility import Feasibility
from sim.race.spec import RaceExperimentSpec
from sim.race.starts import action_set, validation_starts
from sim.tasks.executors import Packing, Result
from sim.tasks.packing import pack_runs, unpack_runs
from sim.tasks.store import Runner, spans
from sim.track.track import Track

CHUNK = 5  # [starts] per task; fixed, never derived from the number of workers


ChunkArg = tuple[RaceExperimentSpec, Track, dict, np.ndarray, np.ndarray, list[dict]]


def validate_chunk(arg: ChunkArg, _seed: Any) -> Validation:
    """Task: greedy runs from ``starts`` on a freshly built world (no seed: validation is deterministic)."""
    spec, track, grid_doc, q, n, starts = arg
    grid = Grid.from_dict(grid_doc)  # a Grid holds closures, so it travels as its JSON form
    env = make_env(spec, track, grid)
    policy = Policy(grid, action_set(spec), np.asarray(q), np.asarray(n), {})
    return run_validation(spec, env, grid, policy.controller(TIES), starts=starts)


def pack_validation(validation: Validation) -> dict[str, Any]:
    """A chunk's validation as named arrays: its runs with their trajectories, and each start's test."""
    tests = validation.feasible
    return {**pack_runs(validation.runs, frames=True), "feasible": [f.feasible for f in tests],
            "kerb": [f.kerb for f in tests], "clearance": [f.clearance for f in tests]}


def unpack_validation(arrays: Result, arg: ChunkArg) -> Validation:
    """:func:`pack_validation` undone; the starts are the task's own (``arg``)."""
    tests = [Feasibility(bool(ok), str(kerb), float(c))
             for ok, kerb, c in zip(arrays["feasible"], arrays["kerb"], arrays["clearance"], strict=True)]
    return Validation(unpack_runs(arrays, arg[-1], frames=True), tests)


PACKING = Packing(pack_validation, unpack_validation)


def run_validation_tasks(spec: RaceExperimentSpec, track: Track, policy: Policy,
                         runner: Runner, starts: list[dict] | None = None) -> Validation:
    """:func:`~sim.race.experiment.run_validation` of the greedy policy in chunk tasks on ``runner``.

    What ``race learn`` and ``race validate`` run; the chunks' validations joined in start order.
    ``starts``: other starts than the midpoints (``race validate --jitter``).
    """
    starts = validation_starts(policy.grid, spec.validate_s) if starts is None else starts
    chunks = [starts[a:b] for a, b in spans(len(starts), CHUNK)]
    args = [(spec, track, policy.grid.to_dict(), policy.q, policy.counts, chunk) for chunk in chunks]
    return Validation.joined(runner.map(validate_chunk, args, desc="validation starts (chunks)",
                                        packing=PACKING))
