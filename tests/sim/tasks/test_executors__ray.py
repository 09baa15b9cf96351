import os
import signal

import numpy as np
import pytest
import ray  # a test dependency (the `test` extra): missing, the tests fail rather than skip
from executors_helpers import COMMANDS, baseline, run, same_outputs
from test_executors__library import _args, draw

from sim.tasks.executors import InProcess, Ray
from sim.tasks.store import Runner, RunStopped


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


def test_executors__ray_robustness_envelope_is_byte_identical(local_ray, tmp_path):
    """Issue 15: the envelope's cells are executor tasks; on Ray every output keeps its bytes."""
    assert run(["caravan", "learn", "--model", "kinematic", "--epochs", "1", "--episodes", "20",
                "--no-films", "--out", str(tmp_path / "learn")]) == 0
    policy = str(tmp_path / "learn" / "policy.json")
    common = ["caravan", "robustness", policy, "--speeds", "1,3", "--grips", "0.1,0.9"]
    assert run([*common, "--out", str(tmp_path / "inprocess")]) == 0
    assert run([*common, "--out", str(tmp_path / "ray"), "--executor", "ray"]) == 0
    same_outputs(tmp_path / "inprocess", tmp_path / "ray")
    assert any(p.suffix == ".mp4" for p in (tmp_path / "ray").rglob("*"))  # the cells' films, compared too
    assert '"name": "ray"' in (tmp_path / "ray" / "run.json").read_text()
