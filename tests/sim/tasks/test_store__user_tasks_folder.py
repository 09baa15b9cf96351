"""A kept-tasks folder is removed by what the store wrote there, never a user's ``.tasks`` (issue 24.2)."""

from pathlib import Path

import numpy as np
import pytest

from learners.errors import InputError
from sim.tasks.store import TaskStore, remove_kept


def _store(out: Path, resume: bool = False) -> TaskStore:
    return TaskStore(out / ".tasks", "test", {"a": 1}, resume)


def test_store__a_users_tasks_folder_survives(tmp_path):
    own = tmp_path / ".tasks"
    (own / "notes").mkdir(parents=True)
    (own / "todo.md").write_text("buy milk\n")
    (own / "notes" / "000001.txt").write_text("mine\n")
    store = _store(tmp_path)
    store.save("k", 1, {"x": np.arange(3)})
    assert (own / "settings.json").is_file() and (own / "k" / "000001.npz").is_file()
    store.clear()
    assert (own / "todo.md").read_text() == "buy milk\n" and (own / "notes" / "000001.txt").is_file()
    assert not (own / "settings.json").exists() and not (own / "k").exists()


def test_store__own_folder_removed_whole(tmp_path):
    store = _store(tmp_path)
    store.save("k", 1, {"x": np.arange(3)})
    _store(tmp_path)  # a new run without --resume: the earlier run's tasks go
    assert not (tmp_path / ".tasks").exists()


def test_store__nothing_removed_through_a_linked_out(tmp_path):
    real = tmp_path / "real"
    _store(real).save("k", 1, {"x": np.arange(3)})
    link = tmp_path / "link"
    link.symlink_to(real)
    remove_kept(link / ".tasks")
    assert (real / ".tasks" / "k" / "000001.npz").is_file()


@pytest.mark.parametrize("kind", ["file", "link"])
def test_store__a_tasks_file_or_link_is_refused_not_removed(tmp_path, kind):
    target = tmp_path / "elsewhere"
    target.mkdir()
    (target / "precious").write_text("x")
    if kind == "file":
        (tmp_path / ".tasks").write_text("mine")
    else:
        (tmp_path / ".tasks").symlink_to(target)
    with pytest.raises(InputError, match="not a folder of kept tasks") as bad:
        _store(tmp_path)
    assert len(str(bad.value).splitlines()) == 1
    assert (tmp_path / ".tasks").exists() and (target / "precious").is_file()


def test_store__a_killed_runs_temporaries_go_too(tmp_path):
    store = _store(tmp_path)
    store.save("k", 1, {"x": np.arange(3)})
    (tmp_path / ".tasks" / "k" / ".000002.0a1b2c3d.npz").write_bytes(b"half")  # killed mid-write
    (tmp_path / ".tasks" / ".settings.0a1b2c3d.json").write_text("{")
    store.clear()
    assert not (tmp_path / ".tasks").exists()
