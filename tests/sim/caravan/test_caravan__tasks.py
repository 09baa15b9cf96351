"""``sim.caravan.tasks``: epochs as tasks; in-process results are handed over as objects (#13 item 4)."""

from __future__ import annotations

import numpy as np

from sim.caravan import experiment as X
from sim.caravan import tasks
from sim.caravan.pipeline import setup
from sim.tasks.executors import InProcess, Packing, Processes
from sim.tasks.store import Runner

CALLS: list[str] = []  # the unpacks in this process


def counted_unpack(arrays, arg):  # noqa: ANN001, ANN201 - top level: a packing travels to the workers
    CALLS.append("unpack")
    return tasks.unpack_result(arrays, arg)


def counting(monkeypatch) -> list[str]:  # noqa: ANN001
    """Replace the tasks' packing by one that records each unpack in this process."""
    CALLS.clear()
    monkeypatch.setattr(tasks, "PACKING", Packing(tasks.pack_result, counted_unpack))
    return CALLS


def learn(executor) -> tuple[X.LearningRun, dict]:  # noqa: ANN001
    rig, exp = setup("caravan_demo")
    return tasks.learn_epochs(rig, exp, seed=5, model="kinematic", rule="egreedy", epochs=2, episodes=6,
                              models=["kinematic"], runner=Runner(executor, progress=False))


def test_caravan_tasks__in_process_results_are_the_objects_and_equal_the_packed_ones(monkeypatch):
    calls = counting(monkeypatch)
    here, here_runs = learn(InProcess())
    assert calls == []  # nothing unpacked: the epochs came back as objects
    there, there_runs = learn(Processes(2))
    assert calls == ["unpack", "unpack"]  # across a process: packed there, unpacked here
    for a, b in zip(here.epochs, there.epochs, strict=True):
        assert np.array_equal(a.record.lengths, b.record.lengths) and np.array_equal(a.policy.q, b.policy.q)
        assert a.policy.meta == b.policy.meta and a.index == b.index
    assert [[r.outcome for r in runs] for runs in here_runs["kinematic"]] == \
        [[r.outcome for r in runs] for runs in there_runs["kinematic"]]
