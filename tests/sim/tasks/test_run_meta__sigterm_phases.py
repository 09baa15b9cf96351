"""SIGTERM at every phase of a run leaves run.json "stopped" or "complete" (issue 24, item 8).

A real SIGTERM to this process (the ``steer`` command's handler, as installed by ``main``) at
each phase: just after run.json says "running", in a task, while the kept tasks are removed,
while the page is written, while the last run.json and the manifest are written.
"""

import json
import os
import signal

import pytest
from command_helpers import TINY_CARAVAN, run

import sim.pages
import sim.tasks.executors
from sim.tasks import run_files, run_meta
from sim.tasks.run_lock import LOCK
from sim.tasks.store import TaskStore


def _term() -> None:
    os.kill(os.getpid(), signal.SIGTERM)


def _after(real, hook=_term):  # noqa: ANN001, ANN202 - a wrapper calling real, then the hook
    def wrapped(*args, **kwargs):  # noqa: ANN202
        out = real(*args, **kwargs)
        hook()
        return out
    return wrapped


def _before(real):  # noqa: ANN001, ANN202
    def wrapped(*args, **kwargs):  # noqa: ANN202
        _term()
        return real(*args, **kwargs)
    return wrapped


def _clear_midway(real):  # noqa: ANN001, ANN202 - remove one kept task, then SIGTERM, then the rest
    def clear(self):  # noqa: ANN001, ANN202
        first = next(self.folder.rglob("*.npz"))
        first.unlink()
        _term()
        return real(self)
    return clear


def _final_write(real):  # noqa: ANN001, ANN202 - SIGTERM as the last run.json is being written
    def write(*args, **kwargs):  # noqa: ANN202
        if kwargs.get("status") == "complete":
            _term()
        return real(*args, **kwargs)
    return write


PHASES = {
    "run.json just written": (run_meta, "start", _after),
    "in a task": (sim.tasks.executors, "call", _before),
    "removing the kept tasks": (TaskStore, "clear", _clear_midway),
    "writing the page": (sim.pages, "write_index", _before),
    "writing the last run.json": (run_meta, "write", _final_write),
    "writing the manifest": (run_files.Journal, "finish", _before),
}


@pytest.mark.parametrize("phase", list(PHASES))
def test_run_meta__sigterm_at_any_phase_leaves_stopped_or_complete(phase, tmp_path, monkeypatch, capsys):
    tiny = tmp_path / "tiny.toml"
    tiny.write_text(TINY_CARAVAN)
    out = tmp_path / "out"
    owner, name, wrap = PHASES[phase]
    monkeypatch.setattr(owner, name, wrap(getattr(owner, name)))
    argv = ["caravan", "learn", "--experiment", str(tiny), "--epochs", "2", "--no-films", "--out", str(out)]
    status = run(argv)
    assert status == 143, phase
    err = capsys.readouterr().err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1 and "terminated" in err, err
    meta = json.loads((out / "run.json").read_text())
    assert meta["status"] in ("stopped", "complete"), phase
    if phase in ("writing the last run.json", "writing the manifest"):
        assert meta["status"] == "complete"  # the signal waited until the last word was written
    else:
        assert meta["status"] == "stopped"
    assert not (out / LOCK).exists()
