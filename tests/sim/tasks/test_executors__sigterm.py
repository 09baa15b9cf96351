"""SIGTERM like Ctrl-C, and no worker outlives its parent (issue 19, case 5): sim.tasks.executors."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
LEARN = ["caravan", "learn", "--executor", "process", "--workers", "2", "--epochs", "4",
         "--episodes", "400", "--no-films"]


def _children(pid: int) -> list[int]:
    out = []
    for task in Path(f"/proc/{pid}/task").glob("*"):
        try:
            out += [int(c) for c in (task / "children").read_text().split()]
        except OSError:
            continue
    return out


def _descendants(pid: int) -> set[int]:
    found, todo = set(), [pid]
    while todo:
        for child in _children(todo.pop()):
            if child not in found:
                found.add(child)
                todo.append(child)
    return found


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


def _start(tmp_path):
    err = (tmp_path / "stderr").open("w")  # a file, not a pipe: a surviving worker would hold a pipe open
    argv = [sys.executable, "-m", "sim.commands.main", *LEARN, "--out", str(tmp_path / "o")]
    child = subprocess.Popen(argv, cwd=ROOT, env={**os.environ, "PYTHONPATH": str(ROOT)},
                             stdout=subprocess.DEVNULL, stderr=err)
    deadline = time.monotonic() + 60
    seen: set[int] = set()
    while time.monotonic() < deadline and len(seen) < 4:  # fork server, resource tracker, 2 workers
        seen |= _descendants(child.pid)
        time.sleep(0.2)
    assert len(seen) >= 4, seen
    time.sleep(0.3)
    return child, seen | _descendants(child.pid)


def _all_gone(pids, within=5.0) -> set[int]:
    deadline = time.monotonic() + within
    while time.monotonic() < deadline:
        alive = {p for p in pids if _alive(p)}
        if not alive:
            return set()
        time.sleep(0.1)
    return alive


@pytest.mark.skipif(not Path("/proc/self/task").exists(), reason="reads /proc")
def test_executors__sigterm_is_like_ctrl_c_and_leaves_no_process(tmp_path):
    child, family = _start(tmp_path)
    child.send_signal(signal.SIGTERM)
    child.wait(timeout=20)
    err = (tmp_path / "stderr").read_text()
    left = _all_gone(family)
    for pid in left:
        os.kill(pid, signal.SIGKILL)
    assert child.returncode == 143, err
    assert "--resume" in err and "Traceback" not in err, err
    assert not left


@pytest.mark.skipif(not Path("/proc/self/task").exists(), reason="reads /proc")
def test_executors__workers_exit_when_the_parent_is_killed(tmp_path):
    child, family = _start(tmp_path)
    child.kill()
    child.wait(timeout=20)
    left = _all_gone(family)
    for pid in left:
        os.kill(pid, signal.SIGKILL)
    assert not left
