"""Validation runs (:class:`learners.episodes.ValidationRun`) to and from a task's named arrays.

A task result that crosses a process or is kept for ``--resume`` is plain arrays
(:func:`sim.tasks.executors.normalise`; in process, a task with a
:class:`~sim.tasks.executors.Packing` hands its result object over as it is), so the runs a task
validates travel as one array per field, ``<prefix>length``, ``<prefix>reward``,
``<prefix>outcome`` and ``<prefix>final_obs`` (one row per run), plus, with ``frames``,
``<prefix>frames``: each run's trajectory as JSON text (snapshots as their dicts). The starts do
not travel: the caller knows them and gives them back to :func:`unpack_runs`.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from learners.episodes import ValidationRun
from sim.snapshot import Snapshot


def pack_runs(runs: Sequence[ValidationRun], prefix: str = "", *, frames: bool = False) -> dict[str, Any]:
    """``runs`` as named arrays (``frames``: also each run's trajectory, as JSON text)."""
    out: dict[str, Any] = {f"{prefix}length": [r.length for r in runs],
                           f"{prefix}reward": [r.reward for r in runs],
                           f"{prefix}outcome": [r.outcome for r in runs],
                           f"{prefix}final_obs": np.array([r.final_obs for r in runs])}
    if frames:
        out[f"{prefix}frames"] = [json.dumps([_plain(f) for f in r.trajectory]) for r in runs]
    return out


def _plain(frame: Any) -> Any:
    """A trajectory frame as JSON-ready values: a snapshot's dict, else the observation as a list."""
    return frame.to_dict() if isinstance(frame, Snapshot) else np.asarray(frame).tolist()


def _frame(value: Any) -> Snapshot | np.ndarray:
    """:func:`_plain` undone."""
    return Snapshot.from_dict(value) if isinstance(value, dict) else np.array(value, dtype=np.float64)


def unpack_runs(d: Mapping[str, np.ndarray], starts: Sequence[dict], prefix: str = "", *,
                frames: bool = False) -> list[ValidationRun]:
    """The runs :func:`pack_runs` packed, run k from ``starts[k]`` (no trajectories unless ``frames``)."""
    out = []
    for k, start in enumerate(starts):
        trajectory = [_frame(f) for f in json.loads(str(d[f"{prefix}frames"][k]))] if frames else []
        out.append(ValidationRun(dict(start), int(d[f"{prefix}length"][k]), float(d[f"{prefix}reward"][k]),
                                 str(d[f"{prefix}outcome"][k]),
                                 np.array(d[f"{prefix}final_obs"][k], dtype=np.float64), trajectory))
    return out
