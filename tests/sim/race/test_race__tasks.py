"""Race validation tasks: one validation function, chunks joined, a chunk packed and unpacked unchanged."""

from __future__ import annotations

import numpy as np

from learners.policy import Policy
from sim.race.experiment import TIES, make_env, run_validation, setup
from sim.race.starts import action_set, experiment_grid
from sim.race.tasks import pack_validation, run_validation_tasks, unpack_validation, validate_chunk
from sim.tasks.executors import normalise
from sim.tasks.store import Runner


def _inputs():
    spec, track = setup("race_thesis")
    grid = experiment_grid(spec, track)
    rng = np.random.default_rng(4)
    q = rng.standard_normal((grid.n_states, len(spec.actions)))
    policy = Policy(grid, action_set(spec), q, np.ones_like(q, dtype=np.int64), {})
    return spec, track, grid, policy


def test_race_tasks__chunks_give_the_one_validation():
    spec, track, grid, policy = _inputs()
    whole = run_validation(spec, make_env(spec, track, grid), grid, policy.controller(TIES))
    tasked = run_validation_tasks(spec, track, policy, Runner(progress=False))
    assert [(r.start, r.length, r.outcome) for r in tasked.runs] == [(r.start, r.length, r.outcome)
                                                                      for r in whole.runs]
    assert tasked.feasible == whole.feasible and tasked.share == whole.share


def test_race_tasks__a_packed_chunk_unpacks_to_the_same_validation():
    spec, track, grid, policy = _inputs()
    starts = run_validation(spec, make_env(spec, track, grid), grid, policy.controller(TIES), keep=False).runs
    arg = (spec, track, grid.to_dict(), policy.q, policy.counts, [r.start for r in starts[:3]])
    chunk = validate_chunk(arg, None)
    back = unpack_validation(normalise(pack_validation(chunk)), arg)
    assert back.feasible == chunk.feasible
    for a, b in zip(chunk.runs, back.runs, strict=True):
        assert (a.start, a.length, a.reward, a.outcome) == (b.start, b.length, b.reward, b.outcome)
        assert np.array_equal(a.final_obs, b.final_obs) and a.final_obs.dtype == b.final_obs.dtype
        assert [f.to_dict() for f in a.trajectory] == [f.to_dict() for f in b.trajectory]
        pairs = zip(a.trajectory, b.trajectory, strict=True)
        assert a.trajectory and all(type(f) is type(g) for f, g in pairs)


def test_race_tasks__in_process_validation_is_never_packed(monkeypatch):
    import sim.race.tasks as tasks
    from sim.tasks.executors import Packing

    calls = []

    def counting(validation):
        calls.append(len(validation.runs))
        return pack_validation(validation)
    monkeypatch.setattr(tasks, "PACKING", Packing(counting, unpack_validation))
    spec, track, _, policy = _inputs()
    run_validation_tasks(spec, track, policy, Runner(progress=False))  # race validate's runner: no store
    assert calls == []
