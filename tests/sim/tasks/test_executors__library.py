import argparse
import os
import signal
import time
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from learners.errors import InputError
from learners.seeding import child_seeds
from sim.commands.runs import add_executor_options, executor_from_args
from sim.tasks.executors import InProcess, Processes
from sim.tasks.store import Runner, RunStopped, TaskStore, spans


def draw(arg, seed):
    """A tiny task: a few draws from the task's own seed; slower for low indices."""
    index, flag = arg
    if flag and Path(flag).exists() and index == 3:
        os.kill(os.getpid(), signal.SIGKILL)
    time.sleep(0.02 * (4 - index % 4))
    rng = np.random.default_rng(seed)
    return {"index": index, "x": rng.standard_normal(3), "label": f"task {index}"}


def _args(n, flag=""):
    return [(i, flag) for i in range(n)]


def test_executors__process_gives_inprocess_results_in_task_order():
    a = Runner(InProcess(), progress=False).map(draw, _args(6), seed=7)
    b = Runner(Processes(2), progress=False).map(draw, _args(6), seed=7)
    assert [int(r["index"]) for r in b] == list(range(6))
    for ra, rb in zip(a, b, strict=True):
        assert ra.keys() == rb.keys()
        assert all(np.array_equal(ra[k], rb[k]) for k in ra)
    expected = np.random.default_rng(child_seeds(7, 6)[4]).standard_normal(3)
    assert np.array_equal(a[4]["x"], expected)


def test_executors__killed_worker_then_resume_matches_uninterrupted(tmp_path, capsys):
    flag = tmp_path / "die"
    flag.touch()
    store = TaskStore(tmp_path / ".tasks", "demo", {"n": 8}, resume=False)
    with pytest.raises(RunStopped) as stopped:
        Runner(Processes(2), store, progress=False).map(draw, _args(8, str(flag)), seed=3, key="k")
    message = str(stopped.value)
    assert "--resume" in message and "died" in message and len(message.splitlines()) == 1
    kept = sorted(p.name for p in (tmp_path / ".tasks" / "k").glob("*.npz"))
    assert "000003.npz" not in kept
    flag.unlink()
    store = TaskStore(tmp_path / ".tasks", "demo", {"n": 8}, resume=True)
    assert len(store.load("k", 8)) == len(kept)
    resumed = Runner(Processes(2), store, progress=False).map(draw, _args(8, str(flag)), seed=3, key="k")
    fresh = Runner(InProcess(), progress=False).map(draw, _args(8, str(flag)), seed=3, key="k")
    for ra, rb in zip(resumed, fresh, strict=True):
        assert all(np.array_equal(ra[k], rb[k]) for k in ra)


def test_executors__resume_with_other_settings_is_refused(tmp_path):
    TaskStore(tmp_path, "demo", {"n": 8, "seed": 1}, resume=False).save("k", 0, {"x": np.zeros(1)})
    with pytest.raises(InputError, match="seed") as refused:
        TaskStore(tmp_path, "demo", {"n": 8, "seed": 2}, resume=True)
    assert len(str(refused.value).splitlines()) == 1


def test_executors__nothing_is_written_before_a_task_finishes(tmp_path):
    TaskStore(tmp_path / ".tasks", "demo", {}, resume=False)
    assert not (tmp_path / ".tasks").exists()


def test_executors__store_round_trips_results(tmp_path):
    store = TaskStore(tmp_path, "demo", {}, resume=False)
    result = draw((1, ""), child_seeds(0, 1)[0])
    from sim.tasks.executors import normalise

    store.save("key with spaces", 1, normalise(result))
    back = store.load("key with spaces", 3)
    assert list(back) == [1] and back[1]["label"] == "task 1"
    assert np.array_equal(back[1]["x"], result["x"])


def test_executors__ctrl_c_without_a_store_stays_a_keyboard_interrupt():
    with pytest.raises(KeyboardInterrupt):
        Runner(InProcess(), progress=False).map(interrupt_at_two, [0, 1, 2, 3])


def test_executors__object_results_are_refused():
    with pytest.raises(TypeError, match="object"):
        Runner(progress=False).map(lambda a, s: {"x": [object()]}, [0])


def test_executors__spans_do_not_depend_on_workers():
    assert spans(7, 3) == [(0, 3), (3, 6), (6, 7)]
    assert spans(0, 3) == []


def _parse(argv):
    p = argparse.ArgumentParser()
    add_executor_options(p)
    return p.parse_args(argv)


@pytest.mark.parametrize(("argv", "word"), [
    (["--executor", "cluster"], "--executor"),
    (["--executor", "process", "--workers", "0"], "--workers"),
    (["--workers", "-1"], "--workers"),
    (["--ray-address", "127.0.0.1:1"], "--ray-address"),
])
def test_executors__bad_options_one_line(argv, word, capsys):
    """Refused in one line naming the option: at parse time (a number out of range) or when built."""
    try:
        args = _parse(argv)
    except SystemExit as stop:
        assert stop.code == 2
        error = capsys.readouterr().err.strip().splitlines()[-1]
        assert word in error and ": error: argument" in error
        return
    with pytest.raises(InputError, match=word) as bad:
        executor_from_args(args)
    assert len(str(bad.value).splitlines()) == 1


def test_executors__options_build_executors():
    assert executor_from_args(_parse([])).name == "inprocess"
    ex = executor_from_args(_parse(["--executor", "process", "--workers", "3"]))
    assert ex.name == "process" and ex.workers == 3 and ex.describe()["start_method"]


def interrupt_at_two(arg, seed):
    if arg == 2:
        raise KeyboardInterrupt
    return {"x": arg}


def test_executors__ctrl_c_keeps_finished_tasks_and_says_resume(tmp_path, capsys):
    store = TaskStore(tmp_path, "demo", {}, resume=False)
    with pytest.raises(SystemExit) as stopped:
        Runner(InProcess(), store, progress=False).map(interrupt_at_two, [0, 1, 2, 3])
    assert stopped.value.code == 130
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "2 of 4 tasks" in err and "--resume" in err
    assert sorted(TaskStore(tmp_path, "demo", {}, resume=True).load("001-tasks", 4)) == [0, 1]


def test_executors__workers_need_a_parallel_executor():
    with pytest.raises(InputError, match="--workers: only with"):
        executor_from_args(_parse(["--workers", "4"]))


def test_executors__chunked_epochs_equal_one_lockstep_run():
    from learners.convergence.chunks import epoch_chunks, join_stop, stop_chunk
    from learners.convergence.lockstep import BanditSetting
    from learners.convergence.stopping import run_stopping

    setting = BanditSetting.of((1.0, 0.5, 0.0), (1.0, 1.0, 1.0))
    whole = run_stopping(setting, epochs=7, seed=5, rr=2, horizon=300)
    parts = [stop_chunk(((1.0, 0.5, 0.0), (1.0, 1.0, 1.0), 2, 0.05, 300, 2), c)
             for c in epoch_chunks(5, 7, size=3)]
    joined = join_stop(parts, setting, 300)
    for name in ("t_x", "action_x", "t_break", "action_break"):
        assert np.array_equal(getattr(whole, name), getattr(joined, name))


@settings(max_examples=15, deadline=None)
@given(epochs=st.integers(1, 12), size=st.integers(1, 5), seed=st.integers(0, 2**31))
def test_executors__any_chunking_of_epochs_gives_the_same_reach(epochs, size, seed):
    from learners.convergence.chunks import epoch_chunks, reach_chunk
    from learners.convergence.kpath import reach_and_share
    from learners.convergence.lockstep import BanditSetting

    whole = reach_and_share(BanditSetting.of((1.0, 0.2), (1.0, 1.0)), eta=2, epochs=epochs, seed=seed,
                            horizon=80)
    parts = [reach_chunk(((1.0, 0.2), (1.0, 1.0), 2, 2, 0.05, 80, "sample"), c)
             for c in epoch_chunks(seed, epochs, size=size)]
    assert np.array_equal(np.concatenate([p["reach"] for p in parts]), whole[0])
    assert np.array_equal(np.concatenate([p["share"] for p in parts]), whole[1], equal_nan=True)
    assert sum(len(c) for c in epoch_chunks(seed, epochs, size=size)) == epochs


def test_executors__a_worker_dying_while_the_pool_starts_is_worker_died(monkeypatch):
    """CPython's pool can break during submit (a worker died while it spawned the next one); the
    run must say WorkerDied and end the pool's workers (left running, they hung the exit)."""
    import concurrent.futures
    from concurrent.futures.process import BrokenProcessPool

    from sim.tasks.executors import Task, WorkerDied

    pools = []

    class BreaksOnSecondSubmit:
        def __init__(self, **kwargs):
            self._processes, self.submitted, self.stopped = {}, 0, False
            pools.append(self)

        def submit(self, fn, task):
            self.submitted += 1
            if self.submitted == 2:
                raise BrokenProcessPool("a child process terminated abruptly")
            return concurrent.futures.Future()

        def shutdown(self, wait=True, cancel_futures=False):
            self.stopped = cancel_futures
    monkeypatch.setattr(concurrent.futures, "ProcessPoolExecutor", BreaksOnSecondSubmit)
    tasks = [Task(i, draw, (i, ""), s) for i, s in enumerate(child_seeds(1, 3))]
    with pytest.raises(WorkerDied, match="a worker process died"):
        list(Processes(2).run(tasks))
    assert pools[0].submitted == 2 and pools[0].stopped


def test_executors__a_damaged_kept_task_is_run_again(tmp_path, capsys):
    from sim.tasks.executors import normalise

    store = TaskStore(tmp_path, "demo", {}, resume=False)
    for i in range(2):
        store.save("k", i, normalise(draw((i, ""), child_seeds(0, 2)[i])))
    damaged = store._path("k", 1)
    damaged.write_bytes(damaged.read_bytes()[:40])  # truncated on disk after it was written
    back = store.load("k", 2)
    assert list(back) == [0]
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and str(damaged) in err and "running that task again" in err
