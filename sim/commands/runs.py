"""Argparse glue of running tasks: the executor options, a run's settings and the command runner.

``--executor``, ``--workers``, ``--ray-address`` and ``--resume`` choose where and how tasks run
(:mod:`sim.tasks.executors`), never what they compute; :func:`run_only` marks such options so
that :func:`settings_of` (what ``--resume`` compares, :mod:`sim.tasks.store`) leaves them out.
"""

from __future__ import annotations

import argparse
import contextlib
import os
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from learners.errors import InputError
from sim.commands.common import int_in
from sim.tasks import run_meta
from sim.tasks.executors import DEFAULT_WORKERS, NAMES, Executor, InProcess, Processes, Ray, check_reachable
from sim.tasks.store import Runner, TaskStore

MAX_WORKERS = 1024  # most --workers (each a process or a Ray CPU)
RUN_ONLY = "run_only_options"  # the namespace entry naming the options marked by run_only()
NOT_SETTINGS = {"func", "out", RUN_ONLY}


def run_only(parser: argparse.ArgumentParser, *dests: str) -> None:
    """Mark options that never change a command's results (where or how it runs, what it shows).

    They stay out of :func:`settings_of`, so ``--resume`` accepts other values for them.
    """
    parser.set_defaults(**{RUN_ONLY: (*(parser.get_default(RUN_ONLY) or ()), *dests)})


def settings_of(args: argparse.Namespace) -> dict[str, Any]:
    """The options that decide a command's results (all but --out and those marked :func:`run_only`).

    With the options come the contents of the files they name (``files``: file → SHA-256 of its
    bytes, :func:`input_digests`), so a file edited between a run and its ``--resume`` is other
    settings, not the same name.
    """
    skip = NOT_SETTINGS | set(getattr(args, RUN_ONLY, ()))
    settings = {k: (str(v) if isinstance(v, Path) else v) for k, v in sorted(vars(args).items())
                if k not in skip and not callable(v)}
    files = input_digests(args)
    return {**settings, "files": files} if files else settings


# option → scenario kind of a value given without common.input_file (a Namespace made in code)
SCENARIO_KEYS = {"experiment": "experiments", "rig": "rigs", "track": "tracks"}
READ_AS = {"policy": "policy", "record": "record"}  # file kind → learners.reading limit (else "scenario")
MAX_FILES = 1000  # most files one command's inputs name (references included)


def input_digests(args: argparse.Namespace) -> dict[str, str]:
    """File → SHA-256 of the bytes of every file the options name, and of the scenario files those name.

    The files are the values made by :func:`sim.commands.common.input_file` (every option or
    argument that names a file the command reads, lists of them included); a scenario file's
    own references (an experiment's ``rig = "..."``, any top-level key naming a scenario kind)
    follow. A name that does not resolve or read is left out (the command itself reports it).
    """
    import hashlib

    from learners.reading import read_bytes
    from sim.commands.common import InputFile
    from sim.scenario.files import KINDS, resolve
    from sim.scenario.schema import parse_toml

    todo: list[tuple[Any, str, Path | None]] = []
    for key, value in sorted(vars(args).items()):
        for item in value if isinstance(value, list | tuple) else (value,):
            if isinstance(item, InputFile) and str(item):
                todo.append((item, item.kind, None))
            elif key in SCENARIO_KEYS and isinstance(item, str | Path) and str(item):
                todo.append((item, SCENARIO_KEYS[key], None))
    digests: dict[str, str] = {}
    seen: set[str] = set()  # real paths: a cycle of references, however spelt, is read once
    while todo and len(seen) < MAX_FILES:
        name, kind, beside = todo.pop()
        try:
            path = resolve(name, kind, beside=beside) if kind in KINDS else Path(name)
            real = os.path.realpath(path)
            if real in seen:
                continue
            raw = read_bytes(path, READ_AS.get(kind, "scenario"))
        except (InputError, OSError, ValueError):
            continue
        seen.add(real)
        digests[str(path)] = hashlib.sha256(raw).hexdigest()
        if kind not in KINDS:
            continue
        try:
            data = parse_toml(raw.decode("utf-8-sig"), str(path))
        except (InputError, UnicodeDecodeError):  # the command reports a malformed file
            continue
        todo += [(value, f"{key}s", path.parent) for key, value in data.items()
                 if f"{key}s" in KINDS and isinstance(value, str) and value]
    return dict(sorted(digests.items()))


def add_executor_options(parser: argparse.ArgumentParser) -> None:
    """Add ``--executor``, ``--workers``, ``--ray-address`` and ``--resume`` (none of them a setting)."""
    run_only(parser, "executor", "workers", "ray_address", "resume")
    parser.add_argument("--executor", default="inprocess", metavar="NAME",
                        help="where tasks (epochs, seeds, sweep points) run: inprocess, process "
                        "(local processes) or ray; results are identical")
    parser.add_argument("--workers", type=int_in(1, MAX_WORKERS), default=None,
                        help=f"worker processes for process/ray, 1 to {MAX_WORKERS} "
                        f"(default {DEFAULT_WORKERS}) [processes]")
    parser.add_argument("--ray-address", default=None, metavar="HOST:PORT",
                        help="with --executor ray: join this Ray cluster (default: start a local Ray with "
                        "--workers CPUs); every node needs Steer installed")
    parser.add_argument("--resume", action="store_true",
                        help="keep the tasks an interrupted run finished (in OUT/.tasks) and run only "
                        "the missing ones; refused if the settings differ")


def executor_from_args(args: argparse.Namespace) -> Executor:
    """The executor the options name; :class:`InputError` (one line) for bad options."""
    name = getattr(args, "executor", "inprocess") or "inprocess"
    workers = getattr(args, "workers", None)
    address = getattr(args, "ray_address", None)
    if name not in NAMES:
        raise InputError(f"--executor: unknown executor {name!r}; choose one of {', '.join(NAMES)}")
    if workers is not None and workers < 1:
        raise InputError(f"--workers: must be ≥ 1, got {workers}")
    if address and name != "ray":
        raise InputError("--ray-address: only with --executor ray")
    if workers is not None and name == "inprocess":
        raise InputError("--workers: only with --executor process or ray (inprocess runs one task at a time)")
    workers = workers or DEFAULT_WORKERS
    if name == "inprocess":
        return InProcess()
    if name == "process":
        return Processes(workers)
    try:
        import ray  # noqa: F401
    except ImportError:
        raise InputError("--executor ray: Ray is not installed (pip install 'steer-rl[ray]'; in a checkout "
                         "pip install -e '.[ray]')") from None
    if address:
        check_reachable(address)
    return Ray(workers, address)


@contextlib.contextmanager
def command_runner(args: argparse.Namespace, command: str) -> Iterator[Runner]:
    """The runner of one ``steer`` command run (run lock, executor options, task store, ``run.json``).

    The run holds ``OUT``'s lock (:mod:`sim.tasks.run_lock`: a second run into the folder is
    refused; the previous outputs of this command in ``OUT`` are removed just before the first
    write, :mod:`sim.tasks.run_files`) and writes ``OUT/run.json`` as "running" before anything
    else. On success the kept tasks are removed and run.json says "complete"; on failure or a
    signal at any point (the removal of the kept tasks included) the kept tasks that are left stay
    for ``--resume`` and run.json says "stopped".
    """
    from sim.tasks.run_lock import one_run

    started = run_meta.now()
    executor = executor_from_args(args)
    out = Path(args.out)
    settings = settings_of(args)
    with one_run(out, command) as run_id:
        store = TaskStore(out / ".tasks", command, settings, bool(getattr(args, "resume", False)))
        runner = Runner(executor, store)
        status, meta = "stopped", executor.describe()
        try:
            run_meta.start(out, command=command, run_id=run_id, started=started, executor=meta,
                           settings=settings)
            yield runner
            meta = executor.describe()
            runner.close()
            store.clear()
            status = "complete"
        finally:
            with run_meta.signals_held():  # the last word is written whatever signal comes now
                try:
                    meta = meta if status == "complete" else executor.describe()
                    run_meta.write(out, command=command, started=started, executor=meta, settings=settings,
                                   run_id=run_id, status=status)
                except OSError:
                    if status == "complete":  # a stopped run's own error says more than this one
                        raise
            runner.close()
