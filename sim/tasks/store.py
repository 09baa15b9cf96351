"""Tasks with seeds fixed before dispatch, results in task order, finished tasks kept for ``--resume``.

:class:`Runner` is what commands use: ``runner.map(func, args, seed=seed, key="...")`` gives task
i the child seed i of ``seed`` (``learners.seeding.child_seeds``), runs the tasks on the chosen
executor, counts finished tasks on a progress bar and returns the results in task order, so
output never depends on which worker finished first.

Every finished task is written at once (atomically, one ``.npz`` per task) under
``OUT/.tasks/<key>/``; ``OUT/.tasks/settings.json`` holds the hash of the command's settings.
A run stopped by Ctrl-C (exit status 130) or a dead worker (status 2) says so in one line;
``--resume`` with the same
settings runs only the missing tasks, other settings are refused. A finished command removes
``OUT/.tasks``.
"""

from __future__ import annotations

import hashlib
import json
import re
import shutil
import zipfile
import zlib
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from learners.errors import InputError
from learners.seeding import SeedLike, child_seeds
from sim import atomic
from sim.tasks.executors import Executor, InProcess, Result, Task, WorkerDied


class RunStopped(InputError):
    """A run stopped before all its tasks finished (the message says how to resume)."""


def settings_hash(command: str, settings: dict[str, Any]) -> str:
    """SHA-256 of the command name and its settings (stable JSON)."""
    text = json.dumps({"command": command, "settings": settings}, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()


class TaskStore:
    """Finished task results of one command run, under ``folder`` (``OUT/.tasks``)."""

    def __init__(self, folder: Path, command: str, settings: dict[str, Any], resume: bool) -> None:
        self.folder, self.command = Path(folder), command
        self.hash = settings_hash(command, settings)
        self._settings: dict[str, Any] | None = None  # written with the first kept task
        marker = self.folder / "settings.json"
        if resume and marker.exists():
            kept = json.loads(marker.read_text())
            if kept.get("hash") != self.hash:
                changed = sorted(k for k in set(kept.get("settings", {})) | set(settings)
                                 if kept.get("settings", {}).get(k) != settings.get(k))
                what = ", ".join(changed) if changed else f"command {kept.get('command')!r}"
                raise InputError(f"--resume: the tasks kept in {self.folder} were run with other settings "
                                 f"({what}); rerun with the same settings, or without --resume")
            return
        if resume:
            from sim.tasks.progress import warn

            warn(f"--resume: no kept tasks in {self.folder}; running every task")
        if self.folder.exists():
            shutil.rmtree(self.folder)
        self._settings = {"command": command, "hash": self.hash,
                          "settings": json.loads(json.dumps(settings, default=str))}

    def _path(self, key: str, index: int) -> Path:
        return self.folder / re.sub(r"[^A-Za-z0-9._=-]+", "_", key) / f"{index:06d}.npz"

    def load(self, key: str, n: int) -> dict[int, Result]:
        """The kept results of tasks ``0..n-1`` under ``key``; an unreadable file is run again."""
        from sim.tasks.progress import warn

        out = {}
        for i in range(n):
            path = self._path(key, i)
            if path.exists():
                try:
                    with np.load(path, allow_pickle=False) as data:
                        out[i] = {name: data[name] for name in data.files}
                except (OSError, ValueError, EOFError, zipfile.BadZipFile, zlib.error) as error:  # damaged
                    warn(f"--resume: {path} cannot be read ({type(error).__name__}); running that task again")
        return out

    def save(self, key: str, index: int, result: Result) -> None:
        """Keep one finished task's result (atomic)."""
        if self._settings is not None:
            atomic.write_json(self.folder / "settings.json", self._settings)
            self._settings = None
        with atomic.atomic_path(self._path(key, index)) as tmp, open(tmp, "wb") as handle:
            np.savez(handle, allow_pickle=False, **result)

    def clear(self) -> None:
        """Remove the kept tasks (the command finished)."""
        shutil.rmtree(self.folder, ignore_errors=True)


class Runner:
    """An executor plus (optionally) a task store: the one thing a command passes around."""

    def __init__(self, executor: Executor | None = None, store: TaskStore | None = None,
                 progress: bool = True) -> None:
        self.executor = executor or InProcess()
        self.store = store
        self.progress = progress
        self._calls = 0

    def map(self, func: Callable[[Any, Any], dict[str, Any]], args: Sequence[Any], *,
            seed: SeedLike | None = None, seeds: Sequence[Any] | None = None, key: str | None = None,
            desc: str = "") -> list[Result]:
        """Run ``func(args[i], seeds[i])`` for every i; results in task order.

        ``seeds`` default to ``child_seeds(seed, len(args))`` (seed i for task i, fixed before
        dispatch); give ``seeds`` explicitly when a task carries several (e.g. per-epoch) seeds.
        ``key`` names the folder of the kept results; by default the call's number in this run
        (a command makes its calls in the same order for the same settings).
        """
        from sim.tasks.progress import bar

        self._calls += 1
        key = key or f"{self._calls:03d}-{desc or 'tasks'}"
        n = len(args)
        if seeds is None:
            seeds = child_seeds(seed, n) if seed is not None else [None] * n
        if len(seeds) != n:
            raise ValueError(f"{len(seeds)} seeds for {n} tasks")
        results: dict[int, Result] = self.store.load(key, n) if self.store else {}
        todo = [Task(i, func, args[i], seeds[i]) for i in range(n) if i not in results]
        progress = bar(n, desc or key) if self.progress else None
        if progress is not None:
            progress.update(n - len(todo))
        stream = self.executor.run(todo)
        try:
            for index, result in stream:
                if self.store is not None:
                    self.store.save(key, index, result)
                results[index] = result
                if progress is not None:
                    progress.update(1)
        except WorkerDied as error:
            raise RunStopped(self._stopped(str(error), len(results), n)) from None
        except KeyboardInterrupt:
            from sim.tasks.progress import warn

            warn(self._stopped("interrupted", len(results), n))
            if self.store is None:
                raise
            raise SystemExit(130) from None  # a command run: that line, and the usual Ctrl-C status
        finally:
            stream.close()  # stops the executor's workers now, whatever interrupted the loop
            if progress is not None:
                progress.close()
        return [results[i] for i in range(n)]

    def _stopped(self, why: str, finished: int, n: int) -> str:
        if self.store is None:
            return f"{why}: {finished} of {n} tasks finished; run again"
        return (f"{why}: {finished} of {n} tasks finished and kept in {self.store.folder}; "
                "rerun the same command with --resume to finish the rest")

    def close(self) -> None:
        """Release the executor's workers."""
        self.executor.close()


def spans(n: int, size: int) -> list[tuple[int, int]]:
    """``[start, stop)`` chunks of ``size`` items covering ``range(n)`` (independent of workers)."""
    if size < 1:
        raise ValueError(f"chunk size must be ≥ 1, got {size}")
    return [(a, min(a + size, n)) for a in range(0, n, size)]
