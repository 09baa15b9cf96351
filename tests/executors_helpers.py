"""Shared helpers of the executor tests: run a command, compare output folders, cached baselines."""

import atexit
import functools
import shutil
import tempfile
from collections.abc import Callable
from pathlib import Path

from sim.commands.main import main
from sim.tasks.run_files import MANIFEST

COMMANDS = {
    "stop": ["bandit", "stop", "--table", "2.17.3", "--epochs", "150", "--horizon", "400"],
    "kpath": ["bandit", "kpath", "--epochs", "120", "--stat-horizon", "600", "--horizon", "40",
              "--etas", "4"],
    "compare": ["bandit", "compare", "--epochs", "12", "--plays", "60", "--window", "10",
                "--rules", "ucb,egreedy,softmax"],
    "sweep": ["bandit", "sweep", "--epochs", "8", "--plays", "60", "--window", "10", "--rules", "ucb,rc"],
    "caravan": ["caravan", "learn", "--epochs", "3", "--episodes", "8", "--no-films"],
    "race": ["race", "learn", "thesis", "--episodes", "15", "--films", "none"],
    "transfer": ["caravan", "transfer", "--epochs", "2"],
}


def run(argv):
    try:
        return main(argv)
    except SystemExit as exit_:
        return exit_.code


def outputs(folder: Path) -> dict[str, bytes]:
    """Every output file but run.json and the manifest (times of day: the files that may differ)."""
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*"))
            if p.is_file() and p.name not in ("run.json", MANIFEST)}


def _masked(folder: Path) -> dict[str, bytes]:
    """:func:`outputs` with the folder's own path as ``OUT`` (the "what next" commands name it)."""
    own = str(folder).encode()
    return {k: v.replace(own, b"OUT") for k, v in outputs(folder).items()}


def same_outputs(a: Path, b: Path) -> None:
    fa, fb = _masked(a), _masked(b)
    assert fa and fa.keys() == fb.keys()
    assert [k for k in fa if fa[k] != fb[k]] == []


@functools.cache
def baseline(name: str) -> Path:
    """The in-process output folder of ``COMMANDS[name]`` (computed once per test process)."""
    out = Path(tempfile.mkdtemp(prefix=f"steer-baseline-{name}-"))
    atexit.register(shutil.rmtree, out, True)
    assert run([*COMMANDS[name], "--out", str(out)]) == 0
    return out


def interrupt_second_task(monkeypatch) -> Callable[[], None]:  # noqa: ANN001
    """Make the second task a run starts raise KeyboardInterrupt (Ctrl-C); returns the undo."""
    import sim.tasks.executors

    real, calls = sim.tasks.executors.call, []

    def interrupt_second(task):  # noqa: ANN001, ANN202
        calls.append(task.index)
        if len(calls) == 2:
            raise KeyboardInterrupt
        return real(task)
    monkeypatch.setattr(sim.tasks.executors, "call", interrupt_second)
    return lambda: monkeypatch.setattr(sim.tasks.executors, "call", real)
