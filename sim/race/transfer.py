"""``steer race transfer``: learn on each model, validate on each (the race's 3 × 3 matrix).

Rows: the model learnt on (``kinematic``: the point car on the exact geometry; ``physics``: the
thesis's car on pymunk sensors; ``tyre``: a small car on tyres of finite grip); columns: the
model its greedy policy is validated on, from the 25 (D_i, V_j) midpoints (5.7). Each cell
gives the finishes over ``seeds`` independent learning runs (child seeds of the root seed, the
same seeds on every row, so rows differ only by the model). Each (model, seed) learning run is
one executor task.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from learners.seeding import child_seeds
from sim import atomic
from sim.race.experiment import TIES, learn, make_env, run_validation
from sim.race.spec import RaceExperimentSpec, RaceModel
from sim.race.starts import experiment_grid
from sim.report import markdown_grid, transfer_moves
from sim.tasks.store import Runner
from sim.track.track import Track

MODELS: tuple[RaceModel, ...] = ("kinematic", "physics", "tyre")


def learn_and_check(arg: tuple[RaceExperimentSpec, Track, RaceModel], seed: Any) -> dict[str, Any]:
    """Task: learn on one model, then the greedy policy's finishes on every model (25 starts each)."""
    spec, track, model = arg  # model: one of MODELS
    learnt = learn(replace(spec, model=model), track, seed)
    act = learnt.policy.controller(TIES)
    finished = []
    for check_on in MODELS:
        on = replace(spec, model=check_on)
        env = make_env(on, track, learnt.grid)
        finished.append(run_validation(on, env, learnt.grid, act, keep=False).finished)
    return {"finished": np.array(finished, dtype=np.int64),
            "steps": np.array(int(learnt.record.lengths.sum()), dtype=np.int64)}


def matrix(spec: RaceExperimentSpec, track: Track, *, seed: int, seeds: int,
           runner: Runner) -> np.ndarray:
    """Finishes [learnt on, validated on, seed] (shape 3 × 3 × seeds)."""
    children = child_seeds(seed, seeds)
    args = [(spec, track, model) for model in MODELS for _ in range(seeds)]
    parts = runner.map(learn_and_check, args, seeds=[c for _ in MODELS for c in children],
                       key="race-transfer", desc="learning runs (model × seed)")
    finished = np.array([p["finished"] for p in parts]).reshape(len(MODELS), seeds, len(MODELS))
    return finished.transpose(0, 2, 1)


def markdown(spec: RaceExperimentSpec, track: Track, finished: np.ndarray, seed: int) -> str:
    """The matrix as Markdown: each cell "mean (min–max) of 25" over the seeds; the moves between models."""
    n = experiment_grid(spec, track).n_states  # one validation start per cell
    seeds = finished.shape[2]

    def cell(values: np.ndarray) -> str:
        return f"{values.mean():.1f} ({values.min()}–{values.max()}) of {n}"
    cells = [[cell(finished[a, b]) for b in range(len(MODELS))] for a in range(len(MODELS))]
    title = (f"Race transfer on {track.name}: validated finishes ({spec.rule}, {seeds} seeds from root "
             f"{seed}; V = {spec.speed:g} m/s, tyre μ = {spec.tyre.mu:g}; thesis 21/25 on physics)")
    text = markdown_grid(title, [f"learnt on {m}" for m in MODELS], [f"validated on {m}" for m in MODELS],
                         cells, "")
    mean = finished.mean(axis=2)
    means: dict[tuple[str, str], float] = {(a, b): float(mean[i, j]) for i, a in enumerate(MODELS)
                                           for j, b in enumerate(MODELS)}
    return text + "\n" + transfer_moves(MODELS, means, "finishes")


def run(spec: RaceExperimentSpec, track: Track, *, seed: int, seeds: int, out_dir: Path,
        runner: Runner) -> str:
    """Learn on each model, validate on each, write ``transfer.md``; return its text."""
    text = markdown(spec, track, matrix(spec, track, seed=seed, seeds=seeds, runner=runner), seed)
    atomic.write_text(out_dir / "transfer.md", text)
    return text
