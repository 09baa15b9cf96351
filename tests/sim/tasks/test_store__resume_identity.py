"""A resume that cannot mix results (issue 19, cases 2, 3 and 9): sim.tasks.store and settings_of."""

import argparse
import os

import numpy as np
import pytest
from command_helpers import SCENARIOS, run

from learners.seeding import child_seeds
from sim.commands.runs import settings_of
from sim.tasks.executors import normalise
from sim.tasks.store import Runner, TaskStore


def square(arg, seed):
    """A tiny task: its index and one draw from its own seed."""
    return {"q": np.array([arg, np.random.default_rng(seed).standard_normal()])}


def _kept(tmp_path, n=4, seed=7, settings=None):
    store = TaskStore(tmp_path, "demo", settings or {"n": n}, resume=False)
    Runner(store=store, progress=False).map(square, list(range(n)), seed=seed, key="k")
    return store


def _resumed(tmp_path, n=4, seed=7, settings=None):
    store = TaskStore(tmp_path, "demo", settings or {"n": n}, resume=True)
    return store.load("k", n, child_seeds(seed, n))


def test_store__swapped_task_files_are_run_again(tmp_path, capsys):
    store = _kept(tmp_path)
    a, b = store._path("k", 0), store._path("k", 3)
    data_a, data_b = a.read_bytes(), b.read_bytes()
    a.write_bytes(data_b)
    b.write_bytes(data_a)
    assert sorted(_resumed(tmp_path)) == [1, 2]
    err = capsys.readouterr().err
    assert err.count("\n") == 2 and "running that task again" in err and "Traceback" not in err


def test_store__task_of_another_seed_is_run_again(tmp_path, capsys):
    _kept(tmp_path / "one", seed=1)
    _kept(tmp_path / "two", seed=2)
    other = TaskStore(tmp_path / "two", "demo", {"n": 4}, resume=True)._path("k", 2)
    mine = TaskStore(tmp_path / "one", "demo", {"n": 4}, resume=True)._path("k", 2)
    mine.write_bytes(other.read_bytes())
    assert sorted(_resumed(tmp_path / "one", seed=1)) == [0, 1, 3]


def test_store__task_missing_a_key_or_tampered_is_run_again(tmp_path, capsys):
    store = _kept(tmp_path)
    path = store._path("k", 1)
    with np.load(path) as data:
        kept = {k: data[k] for k in data.files}
    np.savez(path.with_suffix(".tmp.npz"), **{k: v for k, v in kept.items() if k != "q"})
    os.replace(path.with_suffix(".tmp.npz"), path)
    path2 = store._path("k", 2)
    with np.load(path2) as data:
        kept2 = {k: data[k] for k in data.files}
    kept2["q"] = kept2["q"] + 1
    np.savez(path2.with_suffix(".tmp.npz"), **kept2)
    os.replace(path2.with_suffix(".tmp.npz"), path2)
    assert sorted(_resumed(tmp_path)) == [0, 3]


def test_store__task_that_is_a_fifo_does_not_hang(tmp_path, capsys):
    store = _kept(tmp_path)
    path = store._path("k", 1)
    path.unlink()
    os.mkfifo(tmp_path / "fifo")
    path.symlink_to(tmp_path / "fifo")
    assert sorted(_resumed(tmp_path)) == [0, 2, 3]
    assert "running that task again" in capsys.readouterr().err


@pytest.mark.parametrize("damage", [b"", b'{"hash": "ab', b"[1, 2]", b"\xff\xfe\x00binary", b'{"x": 1}'])
def test_store__damaged_settings_file_is_a_notice(tmp_path, capsys, damage):
    _kept(tmp_path)
    (tmp_path / "settings.json").write_bytes(damage)
    back = _resumed(tmp_path)
    assert sorted(back) == [0, 1, 2, 3]  # every task file carries the settings hash it was run with
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "settings.json" in err and "Traceback" not in err


def test_store__damaged_settings_and_other_settings_rerun_every_task(tmp_path, capsys):
    _kept(tmp_path)
    (tmp_path / "settings.json").write_bytes(b"[1, 2]")
    assert _resumed(tmp_path, settings={"n": 4, "other": 1}) == {}


def test_store__rerun_without_resume_says_it_removes_kept_tasks(tmp_path, capsys):
    _kept(tmp_path)
    capsys.readouterr()
    TaskStore(tmp_path, "demo", {"n": 4}, resume=False)
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "4 kept tasks" in err and "--resume" in err


def test_store__settings_cover_scenario_file_contents(tmp_path):
    exp = tmp_path / "exp.toml"
    text = (SCENARIOS / "experiments" / "caravan_thesis.toml").read_text()
    rig_text = (SCENARIOS / "rigs" / "thesis_caravan.toml").read_text()
    exp.write_text(text.replace('rig = "thesis_caravan"', 'rig = "rig.toml"'))
    rig = tmp_path / "rig.toml"
    rig.write_text(rig_text)
    args = argparse.Namespace(experiment=str(exp), rig=None, seed=1, out=tmp_path)
    before = settings_of(args)
    local = text.replace('rig = "thesis_caravan"', 'rig = "rig.toml"')
    exp.write_text(local.replace("gamma = 0.9", "gamma = 0.8"))
    assert settings_of(args) != before
    exp.write_text(local)
    assert settings_of(args) == before
    rig.write_text(rig_text + "\n# an edit of the rig\n")
    assert settings_of(args) != before


def test_store__resume_after_editing_the_experiment_is_refused(tmp_path, capsys):
    exp = tmp_path / "exp.toml"
    text = (SCENARIOS / "experiments" / "caravan_thesis.toml").read_text()
    exp.write_text(text)
    out = tmp_path / "out"
    base = ["caravan", "learn", "--experiment", str(exp), "--epochs", "2", "--episodes", "3",
            "--no-films", "--out", str(out)]
    store = TaskStore(out / ".tasks", "caravan learn",
                      settings_of(_parsed(base)), resume=False)
    store.save("k", 0, normalise({"q": np.zeros(2)}), child_seeds(0, 1)[0])
    exp.write_text(text.replace("epsilon = ", "epsilon = 0.05 #", 1))
    capsys.readouterr()
    assert run([*base, "--resume"]) == 2
    err = capsys.readouterr().err
    assert f"{exp} changed since" in err and err.count("\n") == 1


def _parsed(argv):
    from sim.commands.main import build_parser

    return build_parser().parse_args(argv)
