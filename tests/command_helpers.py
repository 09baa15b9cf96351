"""Shared helpers of the end-to-end command tests: run ``steer``, check one-line errors, make inputs.

Used by test files in several folders (``tests/sim/commands/``, ``tests/learners/``,
``tests/sim/scenario/``), so this module sits at the top of ``tests/`` (put on the path by
``pythonpath`` in pyproject.toml).
"""

from pathlib import Path

import numpy as np

from learners.aggregation import ActionSet, Axis, Grid
from learners.policy import Policy
from sim.commands.main import main

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"

TINY_CARAVAN = """kind = "caravan-experiment"
name = "tiny"
rig = "thesis_caravan"
epochs = 2
episodes = 6
max_steps = 20
validate_steps = 8
"""  # a caravan experiment small enough for a test (and the golden outputs) to learn in a second


def run(argv):
    try:
        return main(argv)
    except SystemExit as exit_:
        return exit_.code


def one_line_error(capsys) -> str:
    err = capsys.readouterr().err.strip()
    assert err and len(err.splitlines()) == 1, err
    assert "Traceback" not in err
    return err


def one_line_error_with(capsys, *words: str) -> str:
    """Exactly one stderr line, no traceback, naming each of ``words``."""
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    for word in words:
        assert word in err, err
    return err


def copy_with(tmp_path: Path, shipped: str, key: str, value: str) -> Path:
    """A shipped scenario file with one ``key = value`` line replaced."""
    lines = (SCENARIOS / shipped).read_text().splitlines()
    hits = [i for i, line in enumerate(lines) if line.split("=")[0].strip() == key]
    assert hits, key
    lines[hits[0]] = f"{key} = {value}"
    path = tmp_path / f"{key}.toml"
    path.write_text("\n".join(lines) + "\n")
    return path


def small_policy(tmp_path, actions=(-10.0, 0.0, 10.0)):
    """A saved 2 × 2-cell (d, v) policy, zeros but for one greedy cell; ``tmp_path/policy.json``."""
    grid = Grid([Axis("d", "m", (0.0, 0.25, 0.5)), Axis("v", "m/s", (float("-inf"), 0.0, float("inf")))])
    q = np.zeros((4, len(actions)))
    q[1, -1] = 1.0
    return Policy(grid, ActionSet("Δα", "°", actions), q, np.ones(q.shape, dtype=np.int64)).save(
        tmp_path / "policy.json")


def race_policy(path: Path, width: float, speed: float) -> Path:
    """A race policy (zeros) on the cells of track width ``width`` and speed ``speed``."""
    from sim.race.handcrafted import race_grid
    from sim.race.starts import action_set

    class Spec:
        actions = (-20.0, 0.0, 20.0)
    grid = race_grid(width, speed, 5, 5)
    shape = (grid.n_states, 3)
    counts = np.zeros(shape, dtype=np.int64)
    Policy(grid, action_set(Spec), np.zeros(shape), counts, {"task": "race"}).save(path)
    return path


def run_bounded(argv, *, timeout=10.0, memory=2**30, env=None):
    """Run ``steer argv`` in a child limited to ``memory`` bytes of address space; (status, stderr).

    The acceptance bound of the hostile-input cases (issue 19): a one-line answer within 10 s and
    1 GB. A hang raises ``subprocess.TimeoutExpired`` (the child is killed).
    """
    import os
    import resource
    import subprocess
    import sys

    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (memory, memory))

    root = Path(__file__).resolve().parents[1]
    child_env = {**os.environ, "PYTHONPATH": str(root), **(env or {})}
    done = subprocess.run([sys.executable, "-m", "sim.commands.main", *map(str, argv)], preexec_fn=limit,
                          capture_output=True, text=True, timeout=timeout, env=child_env, cwd=root)
    return done.returncode, done.stderr
