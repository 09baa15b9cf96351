"""``steer caravan learn``'s epochs as executor tasks (:mod:`sim.tasks.executors`).

Epoch e of the thesis 4.3 experiment learns from child seed e of the root seed on its own,
freshly built world (pymunk replays bit for bit, so the world an epoch runs in does not matter:
:func:`sim.caravan.experiment.replay` relies on the same), then validates its greedy policy on
each model. A task returns an :class:`EpochResult`; in-process it is handed over as it is, and
only a result that crosses a process or is kept for ``--resume`` is packed into arrays
(:data:`PACKING`). :func:`learn_epochs` assembles the :class:`~sim.caravan.experiment.LearningRun`
and the validation runs in epoch order.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from learners.episodes import LearningRecord, ValidationRun
from learners.policy import Policy
from sim.caravan import experiment as X
from sim.caravan.spec import ExperimentSpec, Model, RigSpec
from sim.tasks.executors import Packing, Result
from sim.tasks.packing import pack_runs, unpack_runs
from sim.tasks.store import Runner

if TYPE_CHECKING:
    from sim.render.live import LiveLearning


@dataclass(frozen=True)
class EpochWatch:
    """A live window to show one epoch's learning in, headed ``title`` (in-process only)."""

    live: LiveLearning
    title: str


# rig, exp, model, rule, episodes, models to validate on, live window (None but with --watch)
EpochArg = tuple[RigSpec, ExperimentSpec, Model, str, int, tuple[Model, ...], EpochWatch | None]


@dataclass
class EpochResult:
    """What an epoch task gives back.

    Attributes:
        epoch: the epoch (its policy's meta left to the caller, :func:`with_meta`).
        runs: model → its greedy policy's validation runs from the Table 4.3.3 starts.
        rounds: validation-aware learning only: its rounds as small arrays (:mod:`sim.caravan.rounds`).
    """

    epoch: X.Epoch
    runs: dict[str, list[ValidationRun]]
    rounds: dict[str, Any] = field(default_factory=dict)


def epoch_task(arg: EpochArg, seed: np.random.SeedSequence) -> EpochResult:
    """Task: learn one epoch from ``seed``, validate its greedy policy on every model."""
    rig, exp, model, rule, episodes, models, watch = arg
    env = X.make_env(rig, exp, model)
    done = None
    if watch is not None:
        watch.live.begin(watch.title)
        env.watch, done = watch.live.snapshot, watch.live.finished
    epoch = X.learn_epoch(env, exp, rule, np.random.default_rng(seed), episodes, None, done)
    env.watch = None
    return EpochResult(epoch, validations(rig, exp, epoch, models))


def validations(rig: RigSpec, exp: ExperimentSpec, epoch: X.Epoch,
                models: Sequence[Model]) -> dict[str, list[ValidationRun]]:
    """The epoch's greedy policy validated from every start on each of ``models``."""
    return {m: X.validate(rig, exp, epoch.policy.controller(), model=m) for m in models}


def pack_result(result: EpochResult) -> dict[str, Any]:
    """An :class:`EpochResult` as named arrays (what crosses a process and what a task file keeps)."""
    epoch, r = result.epoch, result.epoch.record
    out: dict[str, Any] = {
        "lengths": r.lengths, "returns": r.returns, "outcomes": list(r.outcomes), "visits": r.visits,
        "q_zero_share": r.q_zero_share, "p21_bar": r.p21_bar,
        "stopped_at": -1 if r.stopped_at is None else r.stopped_at, "p21_states": r.p21_states,
        "converged_at": r.converged_at, "q": epoch.policy.q, "counts": epoch.policy.counts,
        "p21": epoch.p21, "arrivals": epoch.arrivals, **result.rounds}
    for m, runs in result.runs.items():
        out.update(pack_runs(runs, f"{m}."))
    return out


ROUNDS_KEYS = ("rounds", "rounds_p21", "best", "learnt", "stop")  # the rounds' arrays (validation-aware)


def unpack_result(d: Result, arg: tuple) -> EpochResult:
    """:func:`pack_result` undone; the experiment and the models are the task's own (``arg``)."""
    exp, models = arg[1], arg[-2]
    stopped = int(d["stopped_at"])
    record = LearningRecord(d["lengths"], d["returns"], [str(o) for o in d["outcomes"]], d["visits"],
                            d["q_zero_share"], d["p21_bar"], {}, None if stopped < 0 else stopped,
                            d["p21_states"], d["converged_at"])
    policy = Policy(X.grid_of(exp), X.actions_of(exp), d["q"], d["counts"], {})
    starts = [{"phi": s.phi, "psi": s.psi} for s in X.starts_of(exp)]
    return EpochResult(X.Epoch(0, record, policy, d["p21"], d["arrivals"]),
                       {m: unpack_runs(d, starts, f"{m}.") for m in models},
                       {k: d[k] for k in ROUNDS_KEYS if k in d})


PACKING = Packing(pack_result, unpack_result)


def with_meta(epoch: X.Epoch, e: int, meta: dict[str, Any]) -> X.Epoch:
    """Epoch ``e`` with its index and its policy's meta in :func:`sim.caravan.experiment.learn`'s order."""
    keys = ("task", "rig", "model", "rule", "seed", "epoch", "episodes", "max_steps")  # learn()'s order
    epoch.index = e
    epoch.policy.meta = {k: e if k == "epoch" else meta[k] for k in keys}
    return epoch


def learn_epochs(rig: RigSpec, exp: ExperimentSpec, *, seed: int, model: Model, rule: str, epochs: int,
                 episodes: int, models: Sequence[Model], runner: Runner | None = None,
                 live: LiveLearning | None = None,
                 ) -> tuple[X.LearningRun, dict[str, list[list[ValidationRun]]]]:
    """:func:`sim.caravan.experiment.learn` plus every epoch's validation, epochs as tasks.

    Task e gets child seed e of ``seed``, as :func:`~sim.caravan.experiment.learn` gives epoch e.
    ``live``: a window showing each episode as it is learnt (the in-process executor only).
    """
    def watch(e: int) -> EpochWatch | None:
        title = f"{rig.name}: learning, epoch {e + 1} of {epochs} ({rule}, {model})"
        return None if live is None else EpochWatch(live, title)
    args = [(rig, exp, model, rule, episodes, tuple(models), watch(e)) for e in range(epochs)]
    parts = (runner or Runner()).map(epoch_task, args, seed=seed, desc=f"caravan epochs ({rule}, {model})",
                                     packing=PACKING)
    learned = X.LearningRun(rig, exp, model, rule, seed)
    meta = {"task": "caravan", "rig": rig.name, "model": model, "rule": rule, "seed": seed,
            "episodes": episodes, "max_steps": exp.max_steps}
    learned.epochs = [with_meta(res.epoch, e, meta) for e, res in enumerate(parts)]
    return learned, {m: [res.runs[m] for res in parts] for m in models}
