"""Validation-aware learning for the reversing caravan (issue 16): learn in rounds, keep the best policy.

The thesis learns 15 epochs of 100 episodes (4.3) and validates each epoch's greedy policy
from the 36 starts of Table 4.3.3 once, afterwards; its P̄21 (5.8.3) weights each state by how
often *learning* visited it, so it can read converged while the greedy policy jack-knifes
from starts a policy could save. Here each epoch (independent, its own child seed as in the
thesis protocol) learns in rounds of :data:`ROUND` episodes on one exploration stream (after k
rounds its table is the one ``k·ROUND`` fixed episodes give); after each round the greedy
policy is validated from the 36 starts on the judging model
(:func:`sim.caravan.pipeline.reference_model`: physics, or tyre when learning on tyre); the
best round is kept (ties: the later); the epoch stops when every start that is not hopeless
(:func:`sim.caravan.experiment.hopeless`) survives, or when ``budget`` episodes have run.

Since validation judges all 36 starts, ``steer caravan learn`` learns by default with exploring
starts (every other episode from the next Table 4.3.3 start: the thesis's suggested improvement,
:data:`EXPLORING_STARTS`). From (3°, 2°) alone learning seldom visits the |Ψ| ≈ 5° starts, and
more rounds do not mend it (measured, seed 2026, rounds of 25, budget 200: epochs' kept policies
saved mean 32.3, range 29–36 of 36; with exploring starts mean 35.6, range 34–36).

``--seeds N`` learns N such runs (every epoch of every run an executor task; run r's epochs
are child seeds of child seed r of the root seed) and keeps the best by validation; the
spread of the N is reported.

The chosen epoch's learning film needs the snapshots of sampled episodes, which are chosen
from the kept record's lengths only once learning is over. They are got by replaying the
chosen epoch to its kept round (:func:`sim.caravan.experiment.replay`), not recorded during
learning: validation touches neither the table nor the exploration stream, so the replay
takes the same decisions (``replay`` checks lengths and table), costs one epoch's learning,
and holds no snapshot of the epochs (and tasks) whose film is never drawn. (Issue 13 lists this
replay as a data form to remove; recording instead would mean every epoch task keeping and
shipping back snapshots of episodes it cannot yet choose, for the one epoch that is drawn.)
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from learners import protocols
from learners.episodes import LearningRecord, ValidationRun, merge_records, train
from learners.errors import InputError
from learners.policy import Policy
from learners.sarsa import SarsaAgent
from learners.seeding import SeedLike, child_seeds
from learners.selection import rule_for
from learners.state_convergence import THRESHOLD, p21_per_state
from sim.caravan import experiment as X
from sim.caravan import pipeline
from sim.caravan.spec import ExperimentSpec, Model, RigSpec
from sim.caravan.tasks import PACKING, EpochResult, EpochWatch, validations, with_meta
from sim.tasks.store import Runner

if TYPE_CHECKING:
    from sim.render.live import LiveLearning

ROUND = 25  # [episodes] per learning round
BUDGET = 200  # [episodes] default budget per epoch of validation-aware learning
EXPLORING_STARTS = True  # the validated protocol's default: every other episode from a Table 4.3.3 start


@dataclass(frozen=True)
class Round:
    """One round's greedy policy, validated on the judging model.

    Attributes:
        episodes: episodes learnt so far in the epoch.
        saved: savable (not hopeless) starts its greedy policy kept from jack-knifing.
        savable: starts that are not hopeless.
        survivors: starts of all 36 it kept from jack-knifing.
        p21_bar: P̄21 (5.8.3) after the round, visits of every round so far.
    """

    episodes: int
    saved: int
    savable: int
    survivors: int
    p21_bar: float


@dataclass
class EpochRounds:
    """One epoch of validation-aware learning.

    Attributes:
        epoch: the epoch as it stood after the kept round (record, table, P21, visits, arrivals).
        rounds: each round's validation.
        best: index into ``rounds`` of the kept round.
        learnt: episodes learnt in all (the kept round's and any after it).
        stop: why learning stopped.
    """

    epoch: X.Epoch
    rounds: list[Round]
    best: int
    learnt: int
    stop: str

    @property
    def kept(self) -> Round:
        """The kept round."""
        return self.rounds[self.best]


def resolve_protocol(protocol: str | None, episodes: int | None, budget: int | None) -> str:
    """The learning protocol (:func:`learners.protocols.resolve_protocol`).

    ``validated``, unless ``--episodes`` fixes the count (the thesis's protocol).
    """
    return protocols.resolve_protocol(protocol, episodes is not None, budget,
                                      goal="every savable start survives", fixed_by="--episodes",
                                      thesis_count="a fixed number of episodes per epoch")


def savable_starts(rig: RigSpec, exp: ExperimentSpec, model: Model) -> np.ndarray:
    """(36,) bool: the starts of Table 4.3.3 that are not hopeless on ``model``."""
    return np.array([not X.hopeless(rig, exp, s, model) for s in X.starts_of(exp)])


def _survived(runs: Sequence[ValidationRun]) -> np.ndarray:
    return np.array([r.outcome not in X.FAILURES for r in runs])


def learn_epoch_rounds(rig: RigSpec, exp: ExperimentSpec, env: Any, rule: str, rng: np.random.Generator, *,
                       judge: Model, savable: np.ndarray, budget: int = BUDGET, round_episodes: int = ROUND,
                       done: Callable[[int], object] | None = None) -> EpochRounds:
    """One epoch of SARSA(0) in rounds, its greedy policy validated after each (the module docstring).

    The exploration stream is the one :func:`sim.caravan.experiment.learn_epoch` uses: after k
    rounds the table equals that of ``learn_epoch`` for ``k·round_episodes`` episodes.
    """
    if budget < 1:
        raise InputError(f"--budget: must be ≥ 1 episode, got {budget}")
    if round_episodes < 1:
        raise InputError(f"round: must be ≥ 1 episode, got {round_episodes}")
    grid, acts = X.grid_of(exp), X.actions_of(exp)
    agent = SarsaAgent(grid.n_states, len(acts), rule=rule_for(rule, epsilon=exp.epsilon, eta=exp.eta),
                       gamma=exp.gamma)
    visits = np.zeros(grid.n_states, dtype=np.int64)
    arrivals = np.zeros(grid.n_states, dtype=np.int64)
    tour = X.starts_of(exp) if exp.exploring_starts else []
    n_savable = int(savable.sum())
    parts: list[LearningRecord] = []
    rounds: list[Round] = []
    kept: tuple[np.ndarray, ...] | None = None
    last_greedy: tuple[int, ...] = ()
    last_ok = np.zeros(0, dtype=bool)
    best, learnt, stop = 0, 0, f"budget of {budget} episodes spent"
    while learnt < budget:
        offset, n = learnt, min(round_episodes, budget - learnt)

        def options(ep: int, o: int = offset) -> dict:
            return {"start": X.episode_start(exp, tour, ep + o), "record": False}

        def episode_done(ep: int, result: Any, o: int = offset) -> None:
            if result.outcome == "jack-knife":
                arrivals[grid.index(env.observation().tolist())] += 1
            if done is not None:
                done(ep + o)
        # learn_epoch's one train() call draws the env seed from the stream once: so does round 0 only
        parts.append(train(env, agent, grid, episodes=n, max_steps=exp.max_steps, rng=rng,
                           reset_options=options, on_episode=episode_done,
                           env_seed=None if offset == 0 else 0, visits=visits))
        learnt += n
        policy = Policy(grid, acts, agent.q, agent.n, {})
        greedy = tuple(policy.greedy(s) for s in range(grid.n_states))
        if greedy != last_greedy:  # validation depends on the greedy table alone: unchanged, so is it
            last_greedy, last_ok = greedy, _survived(X.validate(rig, exp, policy.controller(), model=judge))
        ok = last_ok
        saved = int(np.sum(ok & savable))
        rounds.append(Round(learnt, saved, n_savable, int(ok.sum()), float(parts[-1].p21_bar[-1])))
        if kept is None or saved >= rounds[best].saved:
            best = len(rounds) - 1
            kept = (agent.q.copy(), agent.n.copy(), p21_per_state(agent), visits.copy(), arrivals.copy())
        if saved == n_savable:
            stop = f"every savable start survives after {learnt} episodes"
            break
    assert kept is not None
    q, counts, p21, kept_visits, kept_arrivals = kept
    record = merge_records(parts[:best + 1], kept_visits)
    epoch = X.Epoch(0, record, Policy(grid, acts, q, counts, {}), p21, kept_arrivals)
    return EpochRounds(epoch, rounds, best, learnt, stop)


# rig, exp, model, rule, budget, round, models to validate on, live window (None but with --watch)
RoundsArg = tuple[RigSpec, ExperimentSpec, Model, str, int, int, tuple[Model, ...], EpochWatch | None]


def rounds_task(arg: RoundsArg, seed: np.random.SeedSequence) -> EpochResult:
    """Task: one epoch of validation-aware learning from ``seed``; the kept policy validated on each model."""
    rig, exp, model, rule, budget, round_episodes, models, watch = arg
    env = X.make_env(rig, exp, model)
    done = None
    if watch is not None:
        watch.live.begin(watch.title)
        env.watch, done = watch.live.snapshot, watch.live.finished
    judge = pipeline.reference_model(models)
    run = learn_epoch_rounds(rig, exp, env, rule, np.random.default_rng(seed), judge=judge,
                             savable=savable_starts(rig, exp, judge), budget=budget,
                             round_episodes=round_episodes, done=done)
    env.watch = None
    rounds = {"rounds": np.array([(x.episodes, x.saved, x.savable, x.survivors) for x in run.rounds],
                                 dtype=np.int64),
              "rounds_p21": np.array([x.p21_bar for x in run.rounds]), "best": np.int64(run.best),
              "learnt": np.int64(run.learnt), "stop": np.array(run.stop)}
    return EpochResult(run.epoch, validations(rig, exp, run.epoch, models), rounds)


def _rounds_of(d: dict[str, Any]) -> tuple[list[Round], int, int, str]:
    rounds = [Round(int(e), int(s), int(f), int(a), float(p))
              for (e, s, f, a), p in zip(d["rounds"], d["rounds_p21"], strict=True)]
    return rounds, int(d["best"]), int(d["learnt"]), str(d["stop"])


@dataclass
class Run:
    """One validation-aware learning run: its epochs, their rounds and validations.

    Attributes:
        learned: the epochs, each as it stood after its kept round.
        rounds: per epoch, the :class:`EpochRounds` (its ``epoch`` is ``learned.epochs[e]``).
        runs: model → per epoch, the kept policy's validation runs.
        budget: episodes per epoch at most.
    """

    learned: X.LearningRun
    rounds: list[EpochRounds]
    runs: dict[Model, list[list[ValidationRun]]]
    budget: int

    def saved(self) -> list[int]:
        """Savable starts each epoch's kept policy saves."""
        return [r.kept.saved for r in self.rounds]

    def score(self) -> tuple[int, float]:
        """(the best epoch's saved starts, the epochs' mean): what ``--seeds`` keeps the best run by."""
        saved = self.saved()
        return max(saved), float(np.mean(saved))


def learn_runs(rig: RigSpec, exp: ExperimentSpec, *, seed: int, model: Model, rule: str, epochs: int,
               budget: int, models: Sequence[Model], runner: Runner | None = None, seeds: int = 1,
               round_episodes: int = ROUND, live: LiveLearning | None = None) -> list[Run]:
    """``seeds`` validation-aware runs of ``epochs`` epochs, every epoch an executor task.

    One run: epoch e from child seed e of ``seed`` (as the thesis protocol). Several: run r's
    epochs from the children of child seed r of ``seed``.
    """
    roots: list[SeedLike] = [seed] if seeds == 1 else list(child_seeds(seed, seeds))
    task_seeds = [s for root in roots for s in child_seeds(X.fresh(root), epochs)]

    def watch(r: int, e: int) -> EpochWatch | None:
        of = f", run {r + 1} of {seeds}" if seeds > 1 else ""
        title = f"{rig.name}: learning, epoch {e + 1} of {epochs}{of} ({rule}, {model})"
        return None if live is None else EpochWatch(live, title)
    args = [(rig, exp, model, rule, budget, round_episodes, tuple(models), watch(r, e))
            for r in range(seeds) for e in range(epochs)]
    parts = (runner or Runner()).map(rounds_task, args, seeds=task_seeds, key="rounds",
                                     desc=f"caravan epochs in rounds ({rule}, {model})", packing=PACKING)
    out = []
    for r, root in enumerate(roots):
        label = seed if seeds == 1 else f"{seed} child {r}"
        learned = X.LearningRun(rig, exp, model, rule, root)
        chunk = parts[r * epochs:(r + 1) * epochs]
        runs_meta = []
        for e, res in enumerate(chunk):
            rounds, best, learnt, stop = _rounds_of(res.rounds)
            meta = {"task": "caravan", "rig": rig.name, "model": model, "rule": rule, "seed": label,
                    "episodes": rounds[best].episodes, "max_steps": exp.max_steps}
            epoch = with_meta(res.epoch, e, meta)
            epoch.policy.meta.update(protocol="validated", learnt_episodes=learnt, budget=budget)
            learned.epochs.append(epoch)
            runs_meta.append(EpochRounds(epoch, rounds, best, learnt, stop))
        out.append(Run(learned, runs_meta, {m: [res.runs[m] for res in chunk] for m in models}, budget))
    return out


def best_run(runs: Sequence[Run]) -> int:
    """Index of the run whose best epoch saves most savable starts, then by the epochs' mean (ties: first)."""
    scores = [r.score() for r in runs]
    return max(range(len(runs)), key=lambda i: (scores[i], -i))


def headline(saved: int, savable: int, survivors: int, total: int) -> str:
    """``kept the caravan from 36 of 36 savable starts (36/36 of all)``: what a policy could save first."""
    return f"kept the caravan from {saved} of {savable} savable starts ({survivors}/{total} of all)"


def rounds_report(run: Run, chosen: int, out: pipeline.CommandReport, judge: Model,
                  spread: Sequence[tuple[int, float]] | None = None) -> None:
    """P̄21 beside the validated share per epoch and over epochs; P̄21 that misleads; the seeds' spread."""
    exp = run.learned.exp
    rounds = run.rounds
    savable = rounds[0].kept.savable
    total = len(X.starts_of(exp))
    saved = run.saved()
    p21 = [r.epoch.record.p21_bar[-1] for r in rounds]
    learnt = [r.learnt for r in rounds]
    out.say(f"validation-aware learning: rounds of up to {ROUND} episodes, budget {run.budget} episodes per "
            f"epoch; each round's greedy policy validated from the {total} starts on {judge}; "
            f"episodes learnt per epoch {pipeline.spread(learnt, 0)}")
    out.say(f"each epoch's kept policy on {judge}: saved {pipeline.spread(saved)} of {savable} savable "
            f"starts; P̄21 mean {np.mean(p21):.3f} (range {min(p21):.3f}–{max(p21):.3f}); every savable "
            f"start in {sum(s == savable for s in saved)} of {len(saved)} epochs")
    for e, r in enumerate(rounds):
        k = r.kept
        out.say(f"  epoch {e}: kept round {r.best + 1} of {len(r.rounds)} ({k.episodes} of {r.learnt} "
                f"episodes): {k.saved}/{k.savable} savable, P̄21 {k.p21_bar:.3f}; {r.stop}")
    misleading = [(e, x) for e, r in enumerate(rounds) for x in r.rounds
                  if x.p21_bar >= THRESHOLD and x.saved < x.savable]
    if misleading:
        e, x = misleading[0]
        epochs = len({e for e, _ in misleading})
        out.say(f"note: P̄21 read converged (≥ {THRESHOLD}) while validation failed in {len(misleading)} "
                f"rounds of {epochs} epochs (first: epoch {e} after {x.episodes} episodes, P̄21 "
                f"{x.p21_bar:.3f}, saved {x.saved} of {x.savable} savable starts): P̄21 weights states by "
                "how often learning visited them, not by whether the policy saves the caravan")
    kept = rounds[chosen].kept
    out.say(f"chosen epoch {chosen}'s policy: {headline(kept.saved, kept.savable, kept.survivors, total)}")
    if spread is not None and len(spread) > 1:
        best = sorted(s for s, _ in spread)
        means = sorted(m for _, m in spread)
        out.say(f"seeds: {len(spread)} runs; best epoch's policy saved min {best[0]} / median "
                f"{float(np.median(best)):g} / max {best[-1]} of {savable}; epochs' mean min "
                f"{means[0]:.1f} / median {float(np.median(means)):.1f} / max {means[-1]:.1f}; kept the best")
    unsaved = _never_saved(run, judge, chosen)
    if unsaved:
        out.say("savable starts no epoch's policy saves: " + "; ".join(unsaved))


def _never_saved(run: Run, judge: Model, chosen: int) -> list[str]:
    """Per savable start no epoch's policy saves: how the chosen policy fails, how often visited."""
    from sim.caravan.tables import failure_reason

    learned = run.learned
    rig, exp = learned.rig, learned.exp
    epochs = run.runs[judge]
    out = []
    for k, s in enumerate(X.starts_of(exp)):
        if X.hopeless(rig, exp, s, judge) or any(e[k].outcome not in X.FAILURES for e in epochs):
            continue
        seen = np.mean([ep.record.visits[s.index] for ep in learned.epochs])
        out.append(f"s0 {s.thesis} (φ {s.phi:g}°, Ψ {s.psi:g}°): {failure_reason(epochs[chosen][k], False)}; "
                   f"its cell was visited {seen:.0f} times per epoch (learning starts at "
                   f"({exp.start_phi:g}°, {exp.start_psi:g}°))")
    return out


def learn(rig: RigSpec, exp: ExperimentSpec, *, seed: int, out_dir: Path, model: Model | None = None,
          rule: str | None = None, epochs: int | None = None, budget: int = BUDGET, seeds: int = 1,
          epoch: int | None = None, films: Sequence[str] = ("mp4", "gif"),
          validation_films: Sequence[str] = ("mp4",), runner: Runner | None = None,
          live: LiveLearning | None = None) -> pipeline.CommandReport:
    """``steer caravan learn`` (validated protocol): every epoch in rounds, the kept policies' outputs.

    As :func:`sim.caravan.pipeline.learn`, with each epoch its kept round; the chosen epoch's
    tables, policy and learning film are its kept round's (the film by replay to that round).
    """
    out = pipeline.CommandReport()
    model_name, rule_name = model or exp.model, rule or exp.rule
    models: list[Model] = ["physics"] if model_name == "physics" else ["physics", model_name]
    judge = pipeline.reference_model(models)
    runs = learn_runs(rig, exp, seed=seed, model=model_name, rule=rule_name, epochs=epochs or exp.epochs,
                      budget=budget, models=models, runner=runner, seeds=seeds, live=live)
    index = best_run(runs)
    run = runs[index]
    learned = run.learned
    if seeds > 1:
        out.say(f"kept seed: {seed} child {index} of root seed {seed}")
    shares: dict[str, list[int]] = {m: [X.survivors(r) for r in run.runs[m]] for m in models}
    pipeline.learn_report(learned, shares, X.random_lengths(rig, exp, seed=seed, model=learned.model), out,
                          rounds=True)
    pipeline.failures_report(learned, run.runs[judge], out, judge)
    chosen = pipeline.choose(learned, run.saved(), epoch)
    rounds_report(run, chosen, out, judge, [r.score() for r in runs])
    kept = learned.epochs[chosen]
    if films:
        kept = X.replay(learned, chosen, set(pipeline.sample_of(kept)))
    out.learned, out.shares, out.chosen = learned, shares, kept
    out.paths += pipeline.write_epoch(learned, kept, out_dir, out, films)
    pipeline.validation_outputs(rig, exp, kept.policy, judge, out_dir, out,
                                [f for f in films if f in validation_films])
    return out
