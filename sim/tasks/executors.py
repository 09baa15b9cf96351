"""Run independent tasks in-process, on local processes or on Ray, with identical results.

One small interface, three executors; none schedules anything itself:

- :class:`InProcess` (default): the tasks one after the other, in task order.
- :class:`Processes`: ``concurrent.futures.ProcessPoolExecutor`` with the forkserver start
  method (spawn where forkserver is missing).
- :class:`Ray`: ``ray.remote`` tasks on a local Ray instance (``num_cpus = --workers``) or,
  with ``--ray-address``, on a running cluster. Ray is the optional dependency group ``ray``.

A task is a picklable top-level function called as ``func(arg, seed)``; every executor yields
``(index, result)`` as tasks finish, and :mod:`sim.tasks.store` puts results back in task order.
A dead worker raises :class:`WorkerDied`.

A task returns a dict of arrays, or any result object together with a :class:`Packing` that turns
it into named arrays and back. Such a result is packed only where it must be arrays: to cross a
process (:class:`Processes`, :class:`Ray`) or to be kept for ``--resume``; :class:`InProcess`
hands the object over as the task returned it.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import socket
import sys
import threading
import time
from collections.abc import Callable, Generator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from learners.errors import InputError

NAMES = ("inprocess", "process", "ray")
DEFAULT_WORKERS = 2
CONNECT_TIMEOUT = 10.0  # [s] to reach a Ray head before giving up (the acceptance asks for < 30 s)

Result = dict[str, np.ndarray]


class WorkerDied(RuntimeError):
    """A worker process was killed or crashed before its task finished."""


@dataclass(frozen=True)
class Packing:
    """How a task's result object becomes named arrays (:func:`normalise`) and back.

    ``pack(result)`` gives the arrays; ``unpack(arrays, arg)`` the result again, given the task's
    ``arg`` (what the caller already knows need not travel). Both are picklable top-level functions.
    """

    pack: Callable[[Any], dict[str, Any]]
    unpack: Callable[[Result, Any], Any]


@dataclass(frozen=True)
class Task:
    """One unit of work: ``func(arg, seed)`` is task number ``index``.

    With ``packing``, ``func`` may return any result object; ``here``: the result stays in this
    process (the object itself is handed over, not its arrays).
    """

    index: int
    func: Callable[[Any, Any], Any]
    arg: Any
    seed: Any
    packing: Packing | None = None
    here: bool = False


def normalise(result: dict[str, Any]) -> Result:
    """A task result as plain numpy arrays (what a task file stores and gives back)."""
    if not isinstance(result, dict):
        raise TypeError(f"a task must return a dict of arrays, got {type(result).__name__}")
    out = {str(k): np.asarray(v) for k, v in result.items()}
    for k, v in out.items():
        if v.dtype == object:
            raise TypeError(f"task result {k!r}: object arrays cannot be stored without pickle")
    return out


def call(task: Task) -> tuple[int, Any]:
    """Run one task (in whichever process) and return ``(index, result)``.

    The result is normalised arrays (packed first where the task has a packing), except a packed
    task's result that stays in this process (``task.here``): that is the object itself.
    """
    result = task.func(task.arg, task.seed)
    if task.packing is None:
        return task.index, normalise(result)
    return task.index, result if task.here else normalise(task.packing.pack(result))


class Executor:
    """Runs tasks and yields ``(index, result)`` as each finishes (any order).

    ``in_process``: the tasks run in this process, so a packed task's result object is handed
    over as it is (:class:`Task` ``here``).
    """

    name = "executor"
    workers = 1
    in_process = False

    def run(self, tasks: Sequence[Task]) -> Generator[tuple[int, Any], None, None]:  # pragma: no cover
        """Run ``tasks``; yield each result as it is ready."""
        raise NotImplementedError

    def close(self) -> None:
        """Release workers (a no-op where there are none)."""

    def describe(self) -> dict[str, Any]:
        """What ``run.json`` records about this executor."""
        return {"name": self.name, "workers": self.workers}


class InProcess(Executor):
    """The tasks in this process, in task order."""

    name = "inprocess"
    in_process = True

    def run(self, tasks: Sequence[Task]) -> Generator[tuple[int, Any], None, None]:  # noqa: D102
        for task in tasks:
            yield call(task)


class Terminated(KeyboardInterrupt):
    """SIGTERM, handled like Ctrl-C (kept tasks, the resume line) but with exit status 143."""


def on_sigterm(_signum: int, _frame: Any) -> None:
    """The ``steer`` command's SIGTERM handler: stop like Ctrl-C; a second SIGTERM kills at once."""
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    raise Terminated


def _quiet_worker(parent: int) -> None:
    # Ctrl-C goes to the whole process group: the parent alone decides what to do with it.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    threading.Thread(target=_exit_with, args=(parent,), daemon=True, name="parent-watch").start()


def _exit_with(parent: int, every: float = 0.5) -> None:
    """End this worker once process ``parent`` is gone (killed with -9, say), so no worker outlives it.

    Workers are children of the fork server, not of the command, so the kernel's parent-death
    signal does not reach them; the fork server itself exits once no worker holds its pipe.
    """
    while _running(parent):
        time.sleep(every)
    os._exit(1)


def _running(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    try:  # a killed parent not yet reaped is a zombie: gone for our purposes
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except (OSError, IndexError):
        return True


class Processes(Executor):
    """Local worker processes (``concurrent.futures``; forkserver, else spawn)."""

    name = "process"

    def __init__(self, workers: int = DEFAULT_WORKERS, start_method: str | None = None) -> None:
        methods = multiprocessing.get_all_start_methods()
        self.start_method = start_method or ("forkserver" if "forkserver" in methods else "spawn")
        self.workers = workers

    def run(self, tasks: Sequence[Task]) -> Generator[tuple[int, Any], None, None]:  # noqa: D102
        from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
        from concurrent.futures.process import BrokenProcessPool

        if not tasks:
            return
        context = multiprocessing.get_context(self.start_method)
        if self.start_method == "forkserver":
            # the fork server imports the task's module once; every worker forks with it loaded
            context.set_forkserver_preload(["sim.tasks.executors", tasks[0].func.__module__])
        pool = ProcessPoolExecutor(max_workers=min(self.workers, len(tasks)), mp_context=context,
                                   initializer=_quiet_worker, initargs=(os.getpid(),))
        try:
            try:
                pending = {pool.submit(call, task) for task in tasks}
            except BrokenProcessPool as error:
                # a worker died while the pool was still starting the others (CPython then waits
                # for a worker it never told to stop: _stop ends it, or exit would hang)
                raise WorkerDied(f"a worker process died ({type(error).__name__})") from None
            while pending:
                done, pending = wait(pending, return_when=FIRST_COMPLETED)
                broken = None
                for future in sorted(done, key=lambda f: f.exception() is not None):
                    if isinstance(future.exception(), BrokenProcessPool):
                        broken = future.exception()
                        continue
                    yield future.result()
                if broken is not None:
                    raise WorkerDied(f"a worker process died ({type(broken).__name__})")
        finally:
            _stop(pool)

    def describe(self) -> dict[str, Any]:  # noqa: D102
        return {**super().describe(), "start_method": self.start_method}


def _stop(pool: Any) -> None:
    """Shut ``pool`` down now: cancel queued tasks and end running workers."""
    processes = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        if process.is_alive():
            process.terminate()
    for process in processes:
        process.join(timeout=5)


class Ray(Executor):
    """Ray tasks: a local instance with ``workers`` CPUs, or the cluster at ``address``."""

    name = "ray"

    def __init__(self, workers: int = DEFAULT_WORKERS, address: str | None = None) -> None:
        self.workers, self.address = workers, address
        self._started = False

    def _init(self) -> Any:
        import ray

        if not ray.is_initialized():
            options: dict[str, Any] = {"include_dashboard": False, "log_to_driver": False,
                                       "configure_logging": False}
            if self.address:
                try:
                    ray.init(address=self.address, **options)
                except (ConnectionError, RuntimeError, ValueError) as error:
                    first = (str(error).strip().splitlines() or [type(error).__name__])[0]
                    raise InputError(f"--ray-address: cannot join Ray at {self.address}: {first}") from None
            else:  # a local instance: its workers inherit this interpreter's import path
                path = os.pathsep.join(p for p in sys.path if p and os.path.isdir(p))
                before = os.environ.get("PYTHONPATH")
                os.environ["PYTHONPATH"] = path
                try:
                    ray.init(address="local", num_cpus=self.workers, **options)
                finally:
                    if before is None:
                        os.environ.pop("PYTHONPATH")
                    else:
                        os.environ["PYTHONPATH"] = before
            self._started = True
        return ray

    def run(self, tasks: Sequence[Task]) -> Generator[tuple[int, Any], None, None]:  # noqa: D102
        if not tasks:
            return
        ray = self._init()
        remote = ray.remote(max_retries=0, num_cpus=1)(call)
        pending = [remote.remote(task) for task in tasks]
        try:
            while pending:
                done, pending = ray.wait(pending, num_returns=1)
                try:
                    yield ray.get(done[0])
                except (ray.exceptions.WorkerCrashedError, ray.exceptions.NodeDiedError,
                        ray.exceptions.LocalRayletDiedError) as error:
                    raise WorkerDied(f"a Ray worker died ({type(error).__name__})") from None
                except ray.exceptions.RayTaskError as error:
                    cause = getattr(error, "cause", None)
                    if isinstance(cause, InputError):  # bad input found in a task: its one line
                        raise cause from None
                    raise error.as_instanceof_cause() from None
        finally:
            for ref in pending:
                ray.cancel(ref, force=True)

    def close(self) -> None:  # noqa: D102
        if self._started:
            import ray

            ray.shutdown()
            self._started = False

    def describe(self) -> dict[str, Any]:  # noqa: D102
        import ray

        return {**super().describe(), "address": self.address or "local", "ray": ray.__version__}


def check_reachable(address: str, timeout: float = CONNECT_TIMEOUT) -> None:
    """Fail fast (within ``timeout`` seconds) when nothing listens at a Ray head ``address``."""
    if address == "auto":
        return
    hostport = address.removeprefix("ray://")
    host, _, port = hostport.rpartition(":")
    if not host or not port.isdigit():
        raise InputError(f"--ray-address: expected HOST:PORT (or ray://HOST:PORT), got {address!r}")
    try:
        with socket.create_connection((host.strip("[]"), int(port)), timeout=timeout):
            pass
    except OSError as error:
        reason = "timed out" if isinstance(error, TimeoutError) else (error.strerror or type(error).__name__)
        raise InputError(f"--ray-address: cannot reach a Ray head at {address} ({reason})") from None
