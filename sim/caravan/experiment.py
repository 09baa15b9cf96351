"""The reversing-caravan experiment of thesis 4.3: learn, validate, transfer, symmetry.

- :func:`learn`: TD SARSA(0) for ``epochs`` independent epochs (each its own child seed) of
  ``episodes`` episodes of at most ``max_steps`` steps from (φ, Ψ) = (3°, 2°).
- :func:`validate`: the greedy policy from every (φ_i, Ψ_j) sub-range midpoint (Table 4.3.3's
  protocol: 6 × 6 starts, the jack-knife columns left out), ``validate_steps`` steps each.
- :func:`symmetry`: the antidiagonal symmetry of Table 4.3.2, π(i, j) = −π(5 − i, 7 − j).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from learners.aggregation import ActionSet, Axis, Grid
from learners.episodes import LearningRecord, ValidationRun, train
from learners.episodes import validate as run_validation
from learners.policy import Policy
from learners.sarsa import SarsaAgent
from learners.seeding import SeedLike, child_seeds
from learners.selection import rule_for
from learners.state_convergence import p21_per_state
from sim.caravan.env import DIVERGED, CaravanEnv
from sim.caravan.spec import ExperimentSpec, Model, RigSpec
from sim.report import share_text as share_text  # re-exported: tests call X.share_text

LAST = 20  # episodes at the end of an epoch whose mean length is the acceptance figure


def grid_of(exp: ExperimentSpec) -> Grid:
    """The 6 × 8 aggregation of Table 4.3.1: φ rows, Ψ columns with open (±∞) end cells."""
    psi = (-math.inf, *exp.psi_edges, math.inf)
    return Grid([Axis("φ", "°", tuple(exp.phi_edges)), Axis("Ψ", "°", psi)])


def actions_of(exp: ExperimentSpec) -> ActionSet:
    """The steering nudges Δφ [°]."""
    return ActionSet("Δφ", "°", tuple(exp.actions))


def make_env(rig: RigSpec, exp: ExperimentSpec, model: Model | None = None,
             max_steps: int | None = None) -> CaravanEnv:
    """The env of this experiment (``model`` overrides the experiment's backend)."""
    grid = grid_of(exp)
    return CaravanEnv(rig, model=model or exp.model, nudges=exp.actions,
                      max_steps=max_steps or exp.max_steps, describe=lambda o: grid.describe(grid.index(o)))


@dataclass
class Epoch:
    """One learning epoch: its record, its table and the jack-knife arrivals per state."""

    index: int
    record: LearningRecord
    policy: Policy
    p21: np.ndarray  # (S,) P21 per state after the last episode
    arrivals: np.ndarray  # (S,) episodes that ended (jack-knifed) in each state

    @property
    def last_mean(self) -> float:
        """Mean length of the last 20 episodes."""
        return float(self.record.lengths[-LAST:].mean())

    def table(self) -> np.ndarray:
        """Table 4.3.1 (φ rows × Ψ columns): decisions taken in each state plus jack-knife arrivals."""
        return (self.record.visits + self.arrivals).reshape(self.policy.grid.shape)


@dataclass
class LearningRun:
    """All epochs of one learning run."""

    rig: RigSpec
    exp: ExperimentSpec
    model: Model  # "physics" | "kinematic"
    rule: str
    seed: SeedLike  # the root of the epochs' child seeds
    epochs: list[Epoch] = field(default_factory=list)

    def lengths(self) -> np.ndarray:
        """(epochs, episodes) episode lengths (Figure 4.3.2); NaN past an epoch's last episode."""
        return _rows([e.record.lengths for e in self.epochs])

    def q_zero(self) -> np.ndarray:
        """(epochs, episodes) % of Q still zero (Figure 4.3.3); NaN past an epoch's last episode."""
        return 100.0 * _rows([e.record.q_zero_share for e in self.epochs])


def _rows(series: list[np.ndarray]) -> np.ndarray:
    """One row per epoch; epochs of validation-aware learning stop at different episodes (NaN after)."""
    if len({s.size for s in series}) <= 1:
        return np.array(series)
    out = np.full((len(series), max(s.size for s in series)), np.nan)
    for row, s in zip(out, series, strict=True):
        row[:s.size] = s
    return out


def learn(rig: RigSpec, exp: ExperimentSpec, *, seed: int, model: Model | None = None,
          rule: str | None = None, epochs: int | None = None, episodes: int | None = None,
          keep: Callable[[int, int], bool] | None = None,
          on_episode: Callable[[int, int], None] | None = None) -> LearningRun:
    """Learn ``epochs`` independent epochs; epoch e uses child seed e of ``seed``.

    ``keep(epoch, episode)`` says which episodes record snapshots (for the animation).
    """
    model = model or exp.model
    n_epochs, n_episodes = epochs or exp.epochs, episodes or exp.episodes
    env = make_env(rig, exp, model)
    out = LearningRun(rig, exp, model, rule or exp.rule, seed)
    for e, child in enumerate(child_seeds(seed, n_epochs)):
        kept = (lambda ep, e=e: keep(e, ep)) if keep else None
        done = (lambda ep, e=e: on_episode(e, ep)) if on_episode else None
        epoch = learn_epoch(env, exp, out.rule, np.random.default_rng(child), n_episodes, kept, done)
        epoch.index = e
        epoch.policy.meta.update({"task": "caravan", "rig": rig.name, "model": model, "rule": out.rule,
                                  "seed": seed, "epoch": e, "episodes": n_episodes,
                                  "max_steps": exp.max_steps})
        out.epochs.append(epoch)
    return out


def replay(learned: LearningRun, e: int, keep: set[int]) -> Epoch:
    """Epoch ``e`` of ``learned`` run again (same child seed), recording the episodes in ``keep``.

    Learning is deterministic, so the replay takes the same decisions; ``ValueError`` if not (lengths
    or final table differ). An epoch of validation-aware learning (:mod:`sim.caravan.rounds`) holds
    the record up to its kept round, so the replay ends at the kept round's table.
    """
    exp, n_epochs = learned.exp, len(learned.epochs)
    n_episodes = int(learned.epochs[e].record.lengths.size)
    child = child_seeds(fresh(learned.seed), n_epochs)[e]
    env = make_env(learned.rig, exp, learned.model)
    epoch = learn_epoch(env, exp, learned.rule, np.random.default_rng(child), n_episodes, keep.__contains__,
                        None)
    if not (np.array_equal(epoch.record.lengths, learned.epochs[e].record.lengths)
            and np.array_equal(epoch.policy.q, learned.epochs[e].policy.q)):
        raise ValueError(f"replay of epoch {e} differs from the learning run")
    epoch.index, epoch.policy.meta = e, dict(learned.epochs[e].policy.meta)
    return epoch


def random_lengths(rig: RigSpec, exp: ExperimentSpec, *, seed: int, episodes: int = 200,
                   model: Model | None = None) -> np.ndarray:
    """Episode lengths under uniformly random nudges from the learning start (thesis: about 25)."""
    env = make_env(rig, exp, model)
    rng = np.random.default_rng(child_seeds(seed, 1)[0])
    out = np.zeros(episodes, dtype=np.int64)
    start = {"phi": exp.start_phi, "psi": exp.start_psi}
    for ep in range(episodes):
        env.reset(options={"start": start, "record": False})
        t = 0
        while t < exp.max_steps:
            t += 1
            if any(env.step(int(rng.integers(len(exp.actions))))[2:4]):
                break
        out[ep] = t
    return out


def learn_epoch(env: CaravanEnv, exp: ExperimentSpec, rule: str, rng: np.random.Generator, episodes: int,
                kept: Callable[[int], bool] | None, done: Callable[[int], object] | None) -> Epoch:
    """One epoch: a fresh agent learning for ``episodes`` episodes from the learning start.

    ``kept(episode)`` says which episodes record snapshots, ``done(episode)`` is called after each;
    :func:`learn` and :mod:`sim.caravan.tasks` (one epoch per task) both call it.
    """
    grid, acts = grid_of(exp), actions_of(exp)
    selection = rule_for(rule or exp.rule, epsilon=exp.epsilon, eta=exp.eta)
    agent = SarsaAgent(grid.n_states, len(acts), rule=selection, gamma=exp.gamma)
    arrivals = np.zeros(grid.n_states, dtype=np.int64)

    def episode_done(ep: int, result) -> None:
        if result.outcome == "jack-knife":
            arrivals[grid.index(env.observation().tolist())] += 1
        if done is not None:
            done(ep)

    tour = starts_of(exp) if exp.exploring_starts else []

    def options(ep: int) -> dict:
        return {"start": episode_start(exp, tour, ep), "record": bool(kept and kept(ep))}

    record = train(env, agent, grid, episodes=episodes, max_steps=exp.max_steps, rng=rng,
                   reset_options=options, keep=kept, on_episode=episode_done)
    policy = Policy(grid, acts, agent.q, agent.n, {})
    return Epoch(0, record, policy, p21_per_state(agent), arrivals)


def episode_start(exp: ExperimentSpec, tour: Sequence[Start], ep: int) -> dict[str, float]:
    """Episode ``ep``'s start: (3°, 2°), or with exploring starts every other one the next of ``tour``."""
    if tour and ep % 2 == 1:
        s = tour[(ep // 2) % len(tour)]
        return {"phi": s.phi, "psi": s.psi}
    return {"phi": exp.start_phi, "psi": exp.start_psi}


def fresh(seed: SeedLike) -> SeedLike:
    """``seed`` as a fresh copy if a ``SeedSequence`` (spawning mutates it): the same children every call."""
    if isinstance(seed, np.random.SeedSequence):
        return np.random.SeedSequence(seed.entropy, spawn_key=seed.spawn_key, pool_size=seed.pool_size)
    return seed


@dataclass(frozen=True)
class Start:
    """A validation start: cell indices (i over φ, j over Ψ), values [°], and state numbers."""

    i: int
    j: int
    phi: float
    psi: float
    index: int  # our state index (row-major φ, Ψ)
    thesis: int  # the thesis's s0 (column-major, 1-based)


def starts_of(exp: ExperimentSpec) -> list[Start]:
    """Table 4.3.3's starts: every φ midpoint × every Ψ midpoint of the cells inside the limit."""
    grid = grid_of(exp)
    phis, psis = grid.axis_midpoints(0), grid.axis_midpoints(1)
    n_phi = grid.shape[0]
    return [Start(i, j, phis[i], psis[j], i * grid.shape[1] + j, j * n_phi + i + 1)
            for j in range(1, grid.shape[1] - 1) for i in range(n_phi)]


def validate(rig: RigSpec, exp: ExperimentSpec, act: Callable[[np.ndarray], int], *,
             model: Model | None = None, starts: Sequence[Start] | None = None,
             keep: bool = False) -> list[ValidationRun]:
    """Run ``act`` (observation → action index) from every start for ``validate_steps`` steps."""
    env = make_env(rig, exp, model, max_steps=exp.validate_steps)
    starts = starts_of(exp) if starts is None else starts
    options = [{"phi": s.phi, "psi": s.psi} for s in starts]
    if not keep:
        env.record_default = False
    return run_validation(env, act, starts=options, max_steps=exp.validate_steps, keep=keep)


FAILURES = ("jack-knife", DIVERGED)  # a validation run with either outcome did not keep the caravan


def survivors(runs: Sequence[ValidationRun]) -> int:
    """Runs that neither jack-knifed nor ended with the physics diverged."""
    return sum(r.outcome not in FAILURES for r in runs)


def epoch_survivors(learned: LearningRun, model: Model | None = None) -> list[int]:
    """Survivors of every epoch's greedy policy validated on ``model`` (default: the experiment's)."""
    rig, exp = learned.rig, learned.exp
    return [survivors(validate(rig, exp, e.policy.controller(), model=model)) for e in learned.epochs]


def symmetry(policy: Policy) -> tuple[int, int, list[tuple[int, int]]]:
    """Antidiagonal symmetry of the greedy table: (pairs broken, pairs, broken cells (i, j)).

    Cell (i, j) pairs with (n_φ−1−i, n_Ψ−1−j); the pair keeps the symmetry when the actions
    are opposite, Δφ(i, j) = −Δφ(pair). Meaningful for boundaries symmetric about 0.
    """
    n_phi, n_psi = policy.grid.shape
    values = policy.actions.values
    table = [[values[policy.greedy(i * n_psi + j)] for j in range(n_psi)] for i in range(n_phi)]
    broken, pairs = [], 0
    for i in range(n_phi):
        for j in range(n_psi):
            mi, mj = n_phi - 1 - i, n_psi - 1 - j
            if (i, j) >= (mi, mj):
                continue
            pairs += 1
            if table[i][j] != -table[mi][mj]:
                broken.append((i, j))
    return len(broken), pairs, broken


def hopeless(rig: RigSpec, exp: ExperimentSpec, start: Start, model: Model | None = None) -> bool:
    """Whether even the strongest correcting steering jack-knifes from ``start``.

    The probe nudges the steering by the largest nudge towards the lock that swings Ψ back
    (for reversing, opposite to Ψ) every step; the start is hopeless if |Ψ| passes the limit
    before it starts to fall.
    """
    env = make_env(rig, exp, model, max_steps=exp.validate_steps)
    obs, _ = env.reset(options={"start": {"phi": start.phi, "psi": start.psi}, "record": False})
    sign = -math.copysign(1.0, obs[1]) * math.copysign(1.0, -rig.speed)
    a = int(np.argmax(np.asarray(exp.actions) * sign))
    last = abs(obs[1])
    for _ in range(exp.validate_steps):
        obs, _, terminated, _, _ = env.step(a)
        if terminated:
            return True
        if abs(obs[1]) < last:
            return False
        last = abs(obs[1])
    return False
