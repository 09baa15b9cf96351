import os
import signal

import numpy as np
import pytest

ray = pytest.importorskip("ray")

from executors_helpers import COMMANDS, baseline, run, same_outputs  # noqa: E402
from test_executors__library import _args, draw  # noqa: E402

from sim.tasks.executors import InProcess, Ray  # noqa: E402
from sim.tasks.store import Runner, RunStopped  # noqa: E402


@pytest.fixture(scope="module")
def local_ray():
    executor = Ray(2)
    executor._init()
    yield executor
    executor.close()


def test_executors__ray_gives_inprocess_results(local_ray):
    a = Runner(InProcess(), progress=False).map(draw, _args(6), seed=11)
    b = Runner(local_ray, progress=False).map(draw, _args(6), seed=11)
    for ra, rb in zip(a, b, strict=True):
        assert all(np.array_equal(ra[k], rb[k]) for k in ra)
    assert local_ray.describe()["address"] == "local"


def suicide(arg, seed):
    if arg == 1:
        os.kill(os.getpid(), signal.SIGKILL)
    return {"x": arg}


def test_executors__ray_dead_worker_stops_with_resume_hint(local_ray):
    with pytest.raises(RunStopped, match="--resume|run again"):
        Runner(local_ray, progress=False).map(suicide, [0, 1, 2])


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_executors__ray_command_output_is_byte_identical(name, local_ray, tmp_path):
    assert run([*COMMANDS[name], "--out", str(tmp_path), "--executor", "ray"]) == 0
    same_outputs(baseline(name), tmp_path)
    assert '"name": "ray"' in (tmp_path / "run.json").read_text()
    assert ray.is_initialized()  # a command joins the Ray that runs, and leaves it running


def bad_input(arg, seed):
    from learners.errors import InputError

    raise InputError("--thing: bad in a task")


def test_executors__ray_task_input_error_keeps_its_one_line(local_ray):
    from learners.errors import InputError

    with pytest.raises(InputError) as error:
        Runner(local_ray, progress=False).map(bad_input, [0])
    assert str(error.value) == "--thing: bad in a task"
