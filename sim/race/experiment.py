"""Learning and validating the racing car (thesis 5.6–5.8): SARSA(0) on the race env.

The composition of track, world, env, aggregation and learner for ``steer race``; the command
module only parses options and writes files.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from learners.aggregation import Grid
from learners.episodes import LearningRecord, ValidationRun, train, validate
from learners.errors import InputError
from learners.policy import Policy, Ties
from learners.sarsa import SarsaAgent
from learners.seeding import generators
from learners.selection import rule_for
from learners.state_convergence import ConvergenceSummary, p21_per_state, visit_distribution
from sim.race.env import RaceEnv
from sim.race.feasibility import RADIUS, TESTS, Feasibility
from sim.race.spec import RaceExperimentSpec, load_experiment
from sim.race.starts import action_set, experiment_grid, start_feasibility, validation_starts
from sim.report import share_text
from sim.track.track import Track

TIES: Ties = "smallest-nudge"  # the race's greedy tie rule: an unlearnt state keeps its heading


MAX_EPISODE_STEPS = 1_000_000  # decision steps of one episode


def setup(experiment: str = "race_thesis", track: str | None = None,
          **overrides: Any) -> tuple[RaceExperimentSpec, Track]:
    """The experiment spec (with the ``overrides`` that are not None) and its built track.

    ``track`` (a path or shipped stem) overrides the experiment's; an override ``mu`` sets the
    ``[tyre]`` table's grip. Raises ``InputError`` when the overrides break the experiment's
    checks (say, a speed that tunnels), the learning start or the validation line is not on
    the track, or the car does not fit it.
    """
    from sim.scenario.files import resolve
    from sim.track.spec import load_track

    if track is not None and not track.strip():
        raise InputError("track: an empty name; give a track file or a shipped track name")
    path = resolve(experiment, "experiments")
    spec = load_experiment(path)
    track_name = track or spec.track
    track_spec = load_track(resolve(track, "tracks") if track  # the experiment's track: values stay out
                            else resolve(spec.track, "tracks", beside=path.parent), quote=bool(track))
    mu = overrides.pop("mu", None)
    spec = replace(spec, **{k: v for k, v in overrides.items() if v is not None})
    if mu is not None:
        spec = replace(spec, tyre=replace(spec.tyre, mu=mu))
    for key, problem in spec.problems():
        name = key[0] if isinstance(key, tuple) else key  # a tuple: the keys that may set it
        raise InputError(f"{path}: {name}: {problem} (with the options given)")
    built = track_spec.build()
    r = spec.car_radius
    if 2 * r >= built.width:
        raise InputError(f"{experiment}: car_radius = {r:g} m: the car ({2 * r:g} m across) does not fit "
                         f"{track_name} (W = {built.width:g} m)")
    if spec.game and spec.tyre.width >= built.width:
        raise InputError(f"{experiment}: tyre.width = {spec.tyre.width:g} m: the game car's box does not fit "
                         f"{track_name} (W = {built.width:g} m)")
    steps = spec.step_limit(built.length)
    if steps > MAX_EPISODE_STEPS:
        raise InputError(f"{experiment}: an episode's step limit {steps} (max_steps, else 2·length/(V·Δt)) "
                         f"is over {MAX_EPISODE_STEPS}: raise speed or dt, or set max_steps")
    if not r < spec.start_d < built.width - r:
        raise InputError(f"{experiment}: start_d = {spec.start_d} m is not inside the track ({r:g}, W − "
                         f"car_radius = {built.width - r:g} m)")
    for key in ("start_s", "validate_s"):
        if getattr(spec, key) >= built.length:
            raise InputError(f"{experiment}: {key} = {getattr(spec, key)} m is beyond the end of "
                             f"{track_name} ({built.length:.3g} m)")
    return spec, built


def make_env(spec: RaceExperimentSpec, track: Track, grid: Grid | None = None,
             render_mode: str | None = None) -> RaceEnv:
    """The race env of an experiment (world built once; the snapshot names the cell)."""
    names = [grid.describe(i) for i in range(grid.n_states)] if grid is not None else []

    def describe(obs: np.ndarray) -> str:
        return names[grid.index(obs)] if grid is not None else ""
    start = {"s": spec.start_s, "d": spec.start_d, "angle": spec.start_angle}
    return RaceEnv(track, spec.car_settings(), model=spec.model, tyres=spec.tyre, actions=spec.actions,
                   max_steps=spec.step_limit(track.length), start=start,
                   describe=describe if grid is not None else None, render_mode=render_mode,
                   controls=spec.controls() if spec.game else None)


@dataclass
class LearningRun:
    """What one learning run produced."""

    spec: RaceExperimentSpec
    track: Track
    env: RaceEnv
    grid: Grid
    agent: SarsaAgent
    record: LearningRecord
    policy: Policy
    summary: ConvergenceSummary
    p21: np.ndarray = field(default_factory=lambda: np.zeros(0))


def learn(spec: RaceExperimentSpec, track: Track, seed: int, *, keep: Callable[[int], bool] | None = None,
          on_episode: Callable | None = None, env: RaceEnv | None = None) -> LearningRun:
    """SARSA(0) for the spec's episodes (or until P̄21 ≥ stop_p21), thesis 5.6 listing."""
    grid = experiment_grid(spec, track)
    env = env or make_env(spec, track, grid)
    (rng,) = generators(seed, 1)
    selection = rule_for(spec.rule, epsilon=spec.epsilon, eta=spec.eta)
    agent = SarsaAgent(grid.n_states, len(spec.actions), rule=selection, gamma=spec.gamma)
    record = train(env, agent, grid, episodes=spec.episode_count, max_steps=env.max_steps, rng=rng,
                   reset_options=lambda ep: {"record": bool(keep and keep(ep))}, keep=keep,
                   on_episode=on_episode, stop_p21=spec.stop_p21, env_seed=0,
                   first_action=spec.first_action)
    meta = {"task": "race", "experiment": spec.name, "track": track.name, "rule": spec.rule,
            "first_action": spec.first_action,
            "seed": seed, "episodes": record.episodes, "speed": spec.speed, "dt": spec.dt}
    policy = Policy(grid, action_set(spec), agent.q, agent.n, meta)
    p21 = p21_per_state(agent)
    summary = ConvergenceSummary.of(p21, visit_distribution(record.visits))
    return LearningRun(spec, track, env, grid, agent, record, policy, summary, p21)


def thesis_index(grid: Grid, state: int) -> int:
    """The thesis's state number s = D_i + (V_j − 1)·Nd (1-based, d fastest: sub2ind([Nd, Nv]))."""
    di, vj = grid.cell(state)
    return di + vj * grid.shape[0] + 1


@dataclass(frozen=True)
class Validation:
    """Validation from every (D_i, V_j) midpoint (5.7, Figures 5.7.3–5.7.4)."""

    runs: list[ValidationRun]
    feasible: list[Feasibility]

    @property
    def finished(self) -> int:
        """Runs that crossed the finish line."""
        return sum(r.outcome == "finish" for r in self.runs)

    @property
    def share(self) -> str:
        """``21/25 (84 %)``."""
        return share_text(self.finished, len(self.runs))

    @property
    def mean_length(self) -> float:
        """Mean length [steps] of the finishing runs (nan if none)."""
        lengths = [r.length for r in self.runs if r.outcome == "finish"]
        return float(np.mean(lengths)) if lengths else math.nan

    @property
    def mean_text(self) -> str:
        """``"123.4 steps"``, or ``"— (no start finished)"``."""
        mean = self.mean_length
        return "— (no start finished)" if math.isnan(mean) else f"{mean:.1f} steps"

    @property
    def test(self) -> str:
        """The feasibility test's name (``turning-radius test (5.7.1–5.7.2)`` or the tyre model's search)."""
        return TESTS[self.feasible[0].test if self.feasible else RADIUS][0]

    @property
    def test_short(self) -> str:
        """The test's short name: ``turning radius`` or ``tyre action search``."""
        return TESTS[self.feasible[0].test if self.feasible else RADIUS][1]

    def infeasible_reasons(self) -> list[str]:
        """``s = 6: no sequence …`` for each infeasible start whose test gave a reason."""
        return [f"s = {i + 1}: {f.reason}" for i, f in enumerate(self.feasible)
                if not f.feasible and f.reason]

    @property
    def infeasible(self) -> list[int]:
        """Thesis numbers s of the starts the turning-radius test calls infeasible."""
        return [i + 1 for i, f in enumerate(self.feasible) if not f.feasible]

    @property
    def failed(self) -> list[int]:
        """Thesis numbers s of the starts that did not finish."""
        return [i + 1 for i, r in enumerate(self.runs) if r.outcome != "finish"]

    @property
    def n_feasible(self) -> int:
        """Starts the turning-radius test (5.7.1–5.7.2) calls feasible."""
        return sum(f.feasible for f in self.feasible)

    @classmethod
    def joined(cls, parts: list[Validation]) -> Validation:
        """The validations of consecutive parts of the starts as one (runs and tests in start order)."""
        return cls([r for p in parts for r in p.runs], [f for p in parts for f in p.feasible])

    @property
    def feasible_finished(self) -> int:
        """Finishing runs among the feasible starts."""
        pairs = zip(self.runs, self.feasible, strict=True)
        return sum(r.outcome == "finish" and f.feasible for r, f in pairs)


def run_validation(spec: RaceExperimentSpec, env: RaceEnv, grid: Grid, policy_fn: Callable[[np.ndarray], int],
                   *, keep: bool = True, starts: list[dict] | None = None) -> Validation:
    """Run ``policy_fn`` from every midpoint start; classify each start by (5.7.1–5.7.2).

    The one validation of the race: ``starts`` (a part of the midpoint starts) is how
    :mod:`sim.race.tasks` runs it in chunks on an executor.
    """
    starts = validation_starts(grid, spec.validate_s) if starts is None else starts
    recording, env.record_default = env.record_default, keep  # unkept runs need no snapshots
    try:
        runs = validate(env, policy_fn, starts=starts, max_steps=env.max_steps, keep=keep)
    finally:
        env.record_default = recording
    return Validation(runs, start_feasibility(spec, starts, env.track.width, env.actions, env.track))
