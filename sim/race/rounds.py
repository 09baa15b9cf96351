"""Validation-aware learning for the racing car (issue 16): learn in rounds, keep the best policy.

The thesis learns for a fixed number of episodes (200 ε-greedy, 300 UCB, 5.7) and reads
convergence from P̄21 (5.8.3). P̄21 weights each state by how often *learning* visited it, so it
can read converged while the greedy policy finishes nothing (measured: UCB, seed 1007, on a
chicane-and-hairpin track: P̄21 = 0.950, 0 of 23 feasible starts). Here learning runs in rounds
of :data:`ROUND` episodes on the same exploration stream (after k rounds the table is the one
``k·ROUND`` fixed episodes give); after each round the greedy policy is validated from every
(D_i, V_j) start on the same model, the best policy so far is kept (ties: the later), and
learning stops when every start the turning-radius test (5.7.1–5.7.2) calls feasible finishes,
or when ``budget`` episodes have run.

``--seeds N`` learns N such runs as executor tasks (child seeds of the root seed) and keeps the
best by validation; the spread of the N is reported.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from learners import protocols
from learners.episodes import LearningRecord, merge_records, train
from learners.errors import InputError
from learners.policy import Policy
from learners.sarsa import SarsaAgent
from learners.seeding import SeedLike, generators
from learners.selection import rule_for
from learners.state_convergence import THRESHOLD, ConvergenceSummary, p21_per_state, visit_distribution
from sim.race.env import RaceEnv
from sim.race.experiment import TIES, LearningRun, Validation, make_env, run_validation
from sim.race.feasibility import SEARCH, TESTS
from sim.race.spec import RaceExperimentSpec
from sim.race.starts import action_set, experiment_grid
from sim.track.track import Track

ROUND = 50  # [episodes] per learning round
BUDGET = 1000  # [episodes] default budget of validation-aware learning


@dataclass(frozen=True)
class Round:
    """One round's greedy policy, validated.

    Attributes:
        episodes: episodes learnt so far.
        finished: feasible starts its greedy policy finished.
        feasible: starts the turning-radius test calls feasible.
        p21_bar: P̄21 (5.8.3) after the round, visits of every round so far.
    """

    episodes: int
    finished: int
    feasible: int
    p21_bar: float


@dataclass
class Validated:
    """A validation-aware learning run.

    Attributes:
        learnt: the record of every round; its policy, P21 and summary are the kept round's.
        rounds: each round's validation.
        best: index into ``rounds`` of the kept policy.
        budget: the episode budget.
        stop: why learning stopped.
        validation: the kept policy's validation from every start (no trajectories).
    """

    learnt: LearningRun
    rounds: list[Round]
    best: int
    budget: int
    stop: str
    validation: Validation

    @property
    def kept(self) -> Round:
        """The kept round."""
        return self.rounds[self.best]


def resolve_protocol(protocol: str | None, spec: RaceExperimentSpec, budget: int | None) -> str:
    """The learning protocol (:func:`learners.protocols.resolve_protocol`).

    ``validated``, unless the episode count is fixed (the thesis's protocol) by ``--episodes``, the
    experiment file's ``episodes`` or ``--stop-p21``.
    """
    fixed = spec.episodes is not None or spec.stop_p21 is not None
    return protocols.resolve_protocol(protocol, fixed, budget,
                                      goal="every feasible start finishes",
                                      fixed_by="--episodes/--stop-p21 (or the experiment's episodes key)",
                                      thesis_count=f"{spec.episode_count} episodes")


def learn_validated(spec: RaceExperimentSpec, track: Track, seed: SeedLike, *, budget: int = BUDGET,
                    round_episodes: int = ROUND, keep: Callable[[int], bool] | None = None,
                    on_episode: Callable | None = None, env: RaceEnv | None = None,
                    impossible: bool = False, label: str | None = None) -> Validated:
    """SARSA(0) in rounds with the greedy policy validated after each (see the module docstring).

    ``impossible``: a piece no policy gets round (:func:`sim.race.feasibility.tight_pieces`):
    one round is learnt and validated, then learning stops with that reason. ``label``: the
    seed as the policy's provenance records it (default: ``seed`` itself).
    """
    if budget < 1 or round_episodes < 1:
        raise InputError(f"--budget: must be ≥ 1 episode, got {budget}")
    grid = experiment_grid(spec, track)
    env = env or make_env(spec, track, grid)
    if isinstance(seed, np.random.SeedSequence):  # spawning mutates it: a copy gives one stream every call
        seed = np.random.SeedSequence(seed.entropy, spawn_key=seed.spawn_key, pool_size=seed.pool_size)
    (rng,) = generators(seed, 1)
    agent = SarsaAgent(grid.n_states, len(spec.actions), rule=rule_for(spec.rule, epsilon=spec.epsilon,
                                                                      eta=spec.eta), gamma=spec.gamma)
    actions = action_set(spec)
    visits = np.zeros(grid.n_states, dtype=np.int64)
    parts: list[LearningRecord] = []
    rounds: list[Round] = []
    best: tuple[int, np.ndarray, np.ndarray, np.ndarray, ConvergenceSummary, Validation] | None = None
    done, stop = 0, f"budget of {budget} episodes spent"
    val: Validation | None = None
    last_greedy: tuple[int, ...] = ()
    while done < budget:
        n = min(round_episodes, budget - done)
        offset = done

        def kept(ep: int, o: int = offset) -> bool:
            return bool(keep and keep(ep + o))

        def opts(ep: int) -> dict[str, Any]:
            return {"record": kept(ep)}

        def finished(ep: int, r: Any, o: int = offset) -> None:
            if on_episode is not None:
                on_episode(ep + o, r)
        parts.append(train(env, agent, grid, episodes=n, max_steps=env.max_steps, rng=rng, reset_options=opts,
                           keep=kept if keep else None, on_episode=finished if on_episode else None,
                           env_seed=0, first_action=spec.first_action, visits=visits))
        done += n
        policy = Policy(grid, actions, agent.q, agent.n, {})
        greedy = tuple(policy.greedy(s, TIES) for s in range(grid.n_states))
        if val is None or greedy != last_greedy:  # validation depends on the greedy table alone
            last_greedy, val = greedy, run_validation(spec, env, grid, policy.controller(TIES), keep=False)
        p21 = p21_per_state(agent)
        summary = ConvergenceSummary.of(p21, visit_distribution(visits))
        feasible = val.n_feasible
        rounds.append(Round(done, val.feasible_finished, feasible, summary.p21_bar))
        if best is None or val.feasible_finished >= rounds[best[0]].finished:
            best = (len(rounds) - 1, agent.q.copy(), agent.n.copy(), p21, summary, val)
        if impossible:
            stop = "no policy can finish: a piece is tighter than the car can turn"
            break
        if val.feasible_finished == feasible:
            stop = ("every feasible start finished" if feasible else "no start is feasible") + \
                f" after {done} episodes"
            break
    assert best is not None
    index, q, counts, p21, summary, kept_validation = best
    record = merge_records(parts, visits)
    meta = {"task": "race", "experiment": spec.name, "track": track.name, "rule": spec.rule,
            "first_action": spec.first_action, "seed": seed if label is None else label,
            "episodes": rounds[index].episodes, "protocol": "validated", "learnt_episodes": done,
            "speed": spec.speed, "dt": spec.dt}
    learnt = LearningRun(replace(spec, episodes=None), track, env, grid, agent, record,
                    Policy(grid, actions, q, counts, meta), summary, p21)
    return Validated(learnt, rounds, index, budget, stop, kept_validation)


def headline(finished: int, feasible: int, total_finished: int, total: int, on: str = "") -> str:
    """``finished 21 of 21 feasible starts (21/25 of all starts)``: what a policy could save first.

    ``on``: where the starts are feasible, e.g. ``" on tyre"`` (``feasible starts on tyre``).
    """
    return f"finished {finished} of {feasible} feasible starts{on} ({total_finished}/{total} of all starts)"


def validation_headline(validation: Validation) -> str:
    """:func:`headline` of a validation."""
    feasible = validation.n_feasible
    on = " on tyre" if validation.test_short == TESTS[SEARCH][1] else ""
    return headline(validation.feasible_finished, feasible, validation.finished, len(validation.runs), on)


def unfinished_reasons(validation: Validation, track: Track) -> list[str]:
    """``s = 7: off track at step 65 on pieces[3] (s = 6.55 m of 15)`` per feasible start not finished."""
    out = []
    for i, (run, feas) in enumerate(zip(validation.runs, validation.feasible, strict=True)):
        if run.outcome == "finish" or not feas.feasible:
            continue
        where = ""
        if run.trajectory:
            extra = getattr(run.trajectory[-1], "extra", {}) or {}
            if "piece" in extra:
                where = f" on pieces[{int(extra['piece'])}] (s = {extra['s']:.3g} m of {track.length:.3g})"
        out.append(f"s = {i + 1}: {run.outcome} at step {run.length}{where}")
    return out


def rounds_report(run: Validated, validation: Validation, spread: list[int] | None = None,
                  tight: list[str] | None = None) -> list[str]:
    """The report lines of a validation-aware run: headline, kept round, P̄21 beside the share, reasons."""
    from sim.race.outputs import mean_text

    learnt, kept = run.learnt, run.kept
    feasible = kept.feasible
    dt, steps = learnt.spec.dt, int(learnt.record.lengths.sum())
    lines = [f"{learnt.spec.rule} on {learnt.track.name}: validation-aware learning, {len(run.rounds)} round"
             f"{'s' * (len(run.rounds) != 1)} of up to {ROUND} episodes, {learnt.record.episodes} episodes, "
             f"{steps} learning steps ({steps * dt:.1f} s of driving at Δt {dt:g} s); {run.stop}",
             f"validation: {validation_headline(validation)}, mean length {mean_text(validation, dt)}; "
             f"kept the "
             f"policy of round {run.best + 1} ({kept.episodes} episodes)",
             f"P̄21 = {learnt.summary.p21_bar:.3f} beside the validated share {validation.feasible_finished}/"
             f"{feasible}; P21 > 0.95 in {learnt.summary.converged}/{learnt.summary.n_states} states",
             "rounds (episodes: feasible finished, P̄21): "
             + ", ".join(f"{r.episodes}: {r.finished}/{r.feasible} {r.p21_bar:.2f}" for r in run.rounds)]
    misleading = [r for r in run.rounds if r.p21_bar >= THRESHOLD and r.finished < r.feasible]
    if misleading:
        r = misleading[0]
        lines.append(f"note: P̄21 read converged (≥ {THRESHOLD}) after {r.episodes} episodes while the greedy "
                     f"policy finished {r.finished} of {r.feasible} feasible starts: P̄21 weights states by "
                     "how often learning visited them, not by whether the policy finishes")
    if spread:
        ordered = sorted(spread)
        median = float(np.median(ordered))
        lines.append(f"seeds: {len(spread)} policies, feasible starts finished min {ordered[0]} / median "
                     f"{median:g} / max {ordered[-1]} of {feasible}; kept the best")
    infeasible = validation.infeasible
    lines.append(f"infeasible starts ({validation.test_short}, not counted against the learner): "
                 f"s = {infeasible}")
    reasons = unfinished_reasons(validation, learnt.track)
    if reasons:
        cause = ("; every start must pass a piece tighter than the car can turn" if tight else "")
        lines.append("feasible starts not finished" + cause + ": " + "; ".join(reasons))
    return lines


def keep_episode(ep: int) -> bool:
    """Learning episodes whose snapshots a validation-aware run keeps: the first 200, then every 10th."""
    return ep < 200 or ep % 10 == 0


def seed_task(arg: tuple[RaceExperimentSpec, Track, int, bool], seed: Any) -> dict[str, Any]:
    """Task: one validation-aware run from ``seed`` (a child of the root); its rounds as arrays."""
    spec, track, budget, impossible = arg
    run = learn_validated(spec, track, seed, budget=budget, impossible=impossible)
    return {"finished": np.array([r.finished for r in run.rounds], dtype=np.int64),
            "feasible": np.int64(run.kept.feasible), "best": np.int64(run.best),
            "p21_bar": np.array([r.p21_bar for r in run.rounds])}


def best_of_seeds(results: list[dict[str, Any]]) -> int:
    """Index of the seed whose kept policy finished the most feasible starts (ties: the first)."""
    return int(np.argmax(kept_scores(results)))


def kept_scores(results: list[dict[str, Any]]) -> list[int]:
    """Feasible starts finished by each seed's kept policy."""
    return [int(r["finished"][int(r["best"])]) for r in results]
