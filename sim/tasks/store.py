"""Tasks with seeds fixed before dispatch, results in task order, finished tasks kept for ``--resume``.

:class:`Runner` is what commands use: ``runner.map(func, args, seed=seed, key="...")`` gives task
i the child seed i of ``seed`` (``learners.seeding.child_seeds``), runs the tasks on the chosen
executor, counts finished tasks on a progress bar and returns the results in task order, so
output never depends on which worker finished first.

Every finished task is written at once (atomically, one ``.npz`` per task) under
``OUT/.tasks/<key>/``; ``OUT/.tasks/settings.json`` holds the hash of the command's settings (the
options and the SHA-256 of every input file's bytes; a file edited since is named in the refusal).
A run stopped by Ctrl-C (exit status 130) or a dead worker (status 2) says so in one line;
``--resume`` with the same
settings runs only the missing tasks, other settings are refused. A finished command removes
``OUT/.tasks``.
"""

from __future__ import annotations

import contextlib
import hashlib
import io
import json
import re
import zipfile
import zlib
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from learners.errors import InputError
from learners.seeding import SeedLike, child_seeds
from sim import atomic
from sim.tasks.executors import Executor, InProcess, Packing, Result, Task, Terminated, WorkerDied, normalise


class RunStopped(InputError):
    """A run stopped before all its tasks finished (the message says how to resume)."""


def settings_hash(command: str, settings: dict[str, Any]) -> str:
    """SHA-256 of the command name and its settings (stable JSON)."""
    text = json.dumps({"command": command, "settings": settings}, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()


def seed_tag(seed: Any) -> str:
    """A stable text naming a task's seed (a SeedSequence: entropy and spawn key; lists: item by item)."""
    if isinstance(seed, np.random.SeedSequence):
        return f"{seed.entropy}/{'.'.join(map(str, seed.spawn_key))}"
    if isinstance(seed, list | tuple):
        return "[" + ",".join(seed_tag(s) for s in seed) + "]"
    return repr(seed)


def _digest(result: Result) -> str:
    """SHA-256 of a result's names, dtypes, shapes and bytes (a file edited after it was kept differs)."""
    h = hashlib.sha256()
    for name in sorted(result):
        array = np.ascontiguousarray(result[name])
        h.update(f"{name}|{array.dtype.str}|{array.shape}|".encode())
        h.update(array.tobytes())
    return h.hexdigest()


TAG = "__steer_task__"  # the entry of a task file naming its index, seed, settings and content


class TaskStore:
    """Finished task results of one command run, under ``folder`` (``OUT/.tasks``).

    Each task file records its index, its seed, the settings hash and a digest of its arrays;
    a file that does not match the task it is loaded for (swapped, from another seed or other
    settings, damaged, edited, not a regular file) is run again with a one-line notice.
    """

    def __init__(self, folder: Path, command: str, settings: dict[str, Any], resume: bool) -> None:
        from sim.tasks.progress import warn

        self.folder, self.command = Path(folder), command
        self._mine: set[Path] = set()  # the files this run kept or took up (what clear() removes via a link)
        self.hash = settings_hash(command, settings)
        self._settings: dict[str, Any] | None = {"command": command, "hash": self.hash,
                                                 "settings": json.loads(json.dumps(settings, default=str))}
        marker = self.folder / "settings.json"
        if resume and (marker.exists() or marker.is_symlink()):
            kept = self._kept_settings(marker)
            if kept is None:  # damaged: each task file still says which settings it was run with
                return
            if kept.get("hash") != self.hash:
                old: dict[str, Any] = kept["settings"] if isinstance(kept.get("settings"), dict) else {}
                plain = json.loads(json.dumps(settings, default=str))  # as kept: tuples are lists
                raise InputError(self._refusal(old, plain, kept.get("command")))
            self._settings = None
            return
        if resume:
            warn(f"--resume: no kept tasks in {self.folder}; running every task")
        elif self.folder.is_dir() and not self.folder.parent.is_symlink():  # a linked --out: nothing goes
            kept_tasks = sum(1 for _ in self.folder.rglob("*.npz"))
            if kept_tasks:
                warn(f"removing {kept_tasks} kept tasks of an earlier run in {self.folder} "
                     "(rerun with --resume to keep them)")
        if self.folder.is_symlink() or self.folder.exists() and not self.folder.is_dir():
            raise InputError(f"{_shown(str(self.folder))}: not a folder of kept tasks (a file or a link of "
                             "another's); move it away, or give another --out")
        remove_kept(self.folder)

    def _refusal(self, old: dict[str, Any], settings: dict[str, Any], command: Any) -> str:
        """Why ``--resume`` is refused: the input files edited since, else the settings that differ."""
        changed = sorted(k for k in set(old) | set(settings) if old.get(k) != settings.get(k))
        before: dict[str, Any] = old["files"] if isinstance(old.get("files"), dict) else {}
        now: dict[str, Any] = settings.get("files") or {}
        edited = sorted(f for f in set(before) & set(now) if before[f] != now[f])
        if edited and changed == ["files"]:
            names = ", ".join(_shown(f) for f in edited[:3])
            names += f" and {len(edited) - 3} more" if len(edited) > 3 else ""
            return (f"--resume: {names} changed since the tasks kept in {self.folder} were run (its "
                    "content differs); restore it, or rerun without --resume")
        what = ", ".join(_shown(k) for k in changed) if changed else f"command {_shown(str(command))}"
        return (f"--resume: the tasks kept in {self.folder} were run with other settings ({what}); "
                "rerun with the same settings, or without --resume")

    @staticmethod
    def _kept_settings(marker: Path) -> dict[str, Any] | None:
        """The kept settings.json, or None (with a notice) if it is damaged."""
        from learners.reading import parse_json, read_bytes
        from sim.tasks.progress import warn

        try:
            kept = parse_json(read_bytes(marker, "settings"), str(marker))
        except InputError as error:
            kept = error
        if isinstance(kept, dict) and isinstance(kept.get("hash"), str):
            return kept
        why = kept if isinstance(kept, InputError) else f"{marker}: not a settings record"
        warn(f"--resume: {str(why).splitlines()[0]}; checking each kept task against these settings")
        return None

    def _path(self, key: str, index: int) -> Path:
        return self.folder / re.sub(r"[^A-Za-z0-9._=-]+", "_", key) / f"{index:06d}.npz"

    def _tag(self, index: int, seed: Any) -> dict[str, Any]:
        return {"index": index, "seed": seed_tag(seed), "settings": self.hash}

    def _expected(self, index: int, seeds: Sequence[Any] | None) -> dict[str, Any]:
        if seeds is None:  # the caller does not know the seeds: check the rest
            return {"index": index, "settings": self.hash}
        return self._tag(index, seeds[index])

    def load(self, key: str, n: int, seeds: Sequence[Any] | None = None) -> dict[int, Result]:
        """The kept results of tasks ``0..n-1`` (with seeds ``seeds``) under ``key``; others run again."""
        from sim.tasks.progress import warn

        out = {}
        for i in range(n):
            path = self._path(key, i)
            if path.exists() or path.is_symlink():
                try:
                    out[i] = self._read(path, self._expected(i, seeds))
                    self._mine.add(path)
                except _Damaged as why:
                    warn(f"--resume: {path} {why}; running that task again")
        return out

    def _read(self, path: Path, expected: dict[str, Any]) -> Result:
        """One kept task's arrays; :class:`_Damaged` unless the file is this task's, intact."""
        from learners.reading import read_bytes

        try:
            data = read_bytes(path, "task", what="task")
            with np.load(io.BytesIO(data), allow_pickle=False) as arrays:
                result = {name: arrays[name] for name in arrays.files}
        except InputError as error:
            raise _Damaged(f"cannot be read ({str(error).removeprefix(f'{path}: ')})") from None
        except (OSError, ValueError, EOFError, KeyError, zipfile.BadZipFile, zlib.error) as error:
            raise _Damaged(f"cannot be read ({type(error).__name__})") from None
        tag = result.pop(TAG, None)
        try:
            recorded = json.loads(str(tag[()])) if tag is not None and tag.shape == () else None
        except (ValueError, TypeError):
            recorded = None
        if not isinstance(recorded, dict):
            raise _Damaged("does not say which task it holds")
        for name, value in expected.items():
            if recorded.get(name) != value:
                raise _Damaged(f"holds another task (its {name} differs)")
        if recorded.get("digest") != _digest(result):
            raise _Damaged("was changed after it was kept")
        return result

    def save(self, key: str, index: int, result: Result, seed: Any = None) -> None:
        """Keep one finished task's result with its index, seed, settings hash and digest (atomic)."""
        if self._settings is not None:
            atomic.write_json(self.folder / "settings.json", self._settings)
            self._settings = None
        self._mine.update((self.folder / "settings.json", self._path(key, index)))
        tag = {**self._tag(index, seed), "digest": _digest(result)}
        with atomic.atomic_path(self._path(key, index)) as tmp, open(tmp, "wb") as handle:
            np.savez(handle, allow_pickle=False, **result, **{TAG: np.array(json.dumps(tag, sort_keys=True))})

    def clear(self) -> None:
        """Remove the kept tasks (the command finished); through a linked ``--out``, only this run's own."""
        if self.folder.parent.is_symlink():
            remove_kept(self.folder, only=self._mine)
        else:
            remove_kept(self.folder)


# a kept task's file name (TaskStore._path), and its temporary (learners.atomic) left by a killed run
_KEPT = re.compile(r"\.?\d{6}(\.[0-9a-f]{8})?\.npz")
_SETTINGS = re.compile(r"settings\.json|\.settings\.[0-9a-f]{8}\.json")


def remove_kept(folder: Path, only: set[Path] | None = None) -> None:
    """Remove what a store keeps under ``folder``, and the folders that leaves empty; nothing else.

    That is ``settings.json`` and ``<key>/NNNNNN.npz`` (and their temporaries, which a killed
    run may leave), regular files only: a user's own files in a
    folder of that name stay (and so does the folder), no link is followed, and nothing is removed
    through an ``--out`` that is a symbolic link (``folder``'s parent), as for every other output,
    unless ``only`` names the files (those a run kept itself).
    """
    if folder.is_symlink() or not folder.is_dir() or only is None and folder.parent.is_symlink():
        return
    subs = sorted(p for p in folder.iterdir() if p.is_dir() and not p.is_symlink())
    for sub in (*subs, folder):  # the folder last, once its own folders are gone
        for f in sub.iterdir():
            ours = (_SETTINGS if sub == folder else _KEPT).fullmatch(f.name) is not None
            if ours and (only is None or f in only) and f.is_file() and not f.is_symlink():
                f.unlink()
        with contextlib.suppress(OSError):  # not empty: something not ours is in it
            sub.rmdir()


def _shown(text: str) -> str:
    """A name for a one-line message: control characters escaped, at most 120 characters."""
    text = text if text.isprintable() else text.encode("unicode_escape").decode("ascii")
    return text if len(text) <= 120 else text[:119] + "…"


class _Damaged(Exception):
    """A kept task file that cannot be used (the message says why)."""


class Runner:
    """An executor plus (optionally) a task store: the one thing a command passes around."""

    def __init__(self, executor: Executor | None = None, store: TaskStore | None = None,
                 progress: bool = True) -> None:
        self.executor = executor or InProcess()
        self.store = store
        self.progress = progress
        self._calls = 0

    def map(self, func: Callable[[Any, Any], Any], args: Sequence[Any], *,
            seed: SeedLike | None = None, seeds: Sequence[Any] | None = None, key: str | None = None,
            desc: str = "", packing: Packing | None = None) -> list[Any]:
        """Run ``func(args[i], seeds[i])`` for every i; results in task order.

        ``seeds`` default to ``child_seeds(seed, len(args))`` (seed i for task i, fixed before
        dispatch); give ``seeds`` explicitly when a task carries several (e.g. per-epoch) seeds.
        ``key`` names the folder of the kept results; by default the call's number in this run
        (a command makes its calls in the same order for the same settings).
        Without ``packing`` a task returns a dict of arrays and the results are those arrays; with
        it, the result objects (in process as the task returned them; packed only to cross a
        process or to be kept, and unpacked from there).
        """
        from sim.tasks.progress import bar

        self._calls += 1
        key = key or f"{self._calls:03d}-{desc or 'tasks'}"
        n = len(args)
        if seeds is None:
            seeds = child_seeds(seed, n) if seed is not None else [None] * n
        if len(seeds) != n:
            raise ValueError(f"{len(seeds)} seeds for {n} tasks")
        kept: dict[int, Result] = self.store.load(key, n, seeds) if self.store else {}
        results: dict[int, Any] = {i: _unpacked(packing, r, args[i]) for i, r in kept.items()}
        in_memory = packing is not None and self.executor.in_process  # results come as objects
        todo = [Task(i, func, args[i], seeds[i], packing, in_memory) for i in range(n) if i not in results]
        progress = bar(n, desc or key) if self.progress else None
        if progress is not None:
            progress.update(n - len(todo))
        stream = self.executor.run(todo)
        try:
            for index, result in stream:
                if self.store is not None:  # a result object is packed only to be kept
                    arrays = normalise(packing.pack(result)) if packing is not None and in_memory else result
                    self.store.save(key, index, arrays, seeds[index])
                results[index] = result if in_memory else _unpacked(packing, result, args[index])
                if progress is not None:
                    progress.update(1)
        except WorkerDied as error:
            raise RunStopped(self._stopped(str(error), len(results), n)) from None
        except KeyboardInterrupt as stop:
            from sim.tasks.progress import warn

            terminated = isinstance(stop, Terminated)
            warn(self._stopped("terminated" if terminated else "interrupted", len(results), n))
            if self.store is None:
                raise
            # a command run: that line, and the usual status of Ctrl-C (130) or SIGTERM (143)
            raise SystemExit(143 if terminated else 130) from None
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


def _unpacked(packing: Packing | None, arrays: Result, arg: Any) -> Any:
    """A task's result from its arrays (the arrays themselves without a packing)."""
    return arrays if packing is None else packing.unpack(arrays, arg)


def spans(n: int, size: int) -> list[tuple[int, int]]:
    """``[start, stop)`` chunks of ``size`` items covering ``range(n)`` (independent of workers)."""
    if size < 1:
        raise ValueError(f"chunk size must be ≥ 1, got {size}")
    return [(a, min(a + size, n)) for a in range(0, n, size)]
