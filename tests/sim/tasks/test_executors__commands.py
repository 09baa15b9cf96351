"""Acceptance of issue 9 for each integrated command: same bytes on every executor, resumable kills."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from executors_helpers import COMMANDS, baseline, interrupt_second_task, run, same_outputs


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_executors__interrupted_then_resumed_on_processes_is_byte_identical(name, tmp_path, monkeypatch,
                                                                          capsys):
    """Ctrl-C after the first task (in-process), then --resume on 2 processes: the in-process bytes."""
    undo = interrupt_second_task(monkeypatch)
    out = tmp_path / "b"
    assert run([*COMMANDS[name], "--out", str(out)]) == 130
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "1 of" in err and "--resume" in err
    assert len(list(out.glob(".tasks/*/*.npz"))) == 1
    undo()
    options = ["--executor", "process", "--workers", "2", "--resume"]
    assert run([*COMMANDS[name], "--out", str(out), *options]) == 0
    same_outputs(baseline(name), out)
    meta = json.loads((out / "run.json").read_text())
    assert meta["executor"]["name"] == "process" and meta["executor"]["workers"] == 2
    assert {"started", "finished", "host", "versions", "settings"} <= meta.keys()
    assert meta["versions"]["numpy"] and meta["settings"]["seed"] == 2026
    assert not (out / ".tasks").exists()


@pytest.mark.parametrize("name", sorted(COMMANDS))
@pytest.mark.parametrize("options", [
    ["--executor", "cluster"],
    ["--executor", "process", "--workers", "0"],
    ["--workers", "3"],
    ["--executor", "ray", "--ray-address", "127.0.0.1:1"],
    ["--executor", "ray", "--ray-address", "nonsense"],
])
def test_executors__bad_options_exit_2_one_line(name, options, tmp_path, capsys):
    start = time.monotonic()
    assert run([*COMMANDS[name], "--out", str(tmp_path), *options]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert any(word in err for word in ("--executor", "--workers", "--ray-address"))
    assert time.monotonic() - start < 30
    assert not list(tmp_path.rglob("*.npz"))


def _grandchildren(pid: int) -> list[int]:
    """Processes two levels below ``pid`` (forkserver workers are children of the fork server)."""
    def children(p: int) -> list[int]:
        try:
            return [int(c) for c in Path(f"/proc/{p}/task/{p}/children").read_text().split()]
        except OSError:
            return []
    return [g for c in children(pid) for g in children(c)]


@pytest.mark.skipif(not Path("/proc/self/task").exists(), reason="needs /proc to find worker processes")
def test_executors__killed_worker_then_resume_gives_uninterrupted_files(tmp_path, capsys):
    argv = ["bandit", "stop", "--table", "2.17.3", "--epochs", "300", "--horizon", "300"]
    out = tmp_path / "killed"
    env = {**os.environ, "STEER_NO_PROGRESS": "1"}
    proc = subprocess.Popen([sys.executable, "-m", "sim.commands.main", *argv, "--out", str(out),
                             "--executor", "process", "--workers", "2"], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while not list(out.glob(".tasks/*/*.npz")) and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.05)
    workers = _grandchildren(proc.pid)
    assert workers and proc.poll() is None, "the run ended before a worker could be killed"
    os.kill(workers[0], signal.SIGKILL)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 2
    assert len(err.strip().splitlines()) == 1 and "--resume" in err and "died" in err, err
    kept = list(out.glob(".tasks/*/*.npz"))
    assert kept
    assert run([*argv, "--out", str(out), "--seed", "1", "--resume"]) == 2
    assert "other settings (seed)" in capsys.readouterr().err
    assert run([*argv, "--out", str(out), "--resume", "--executor", "process"]) == 0
    assert run([*argv, "--out", str(tmp_path / "whole")]) == 0
    same_outputs(out, tmp_path / "whole")
