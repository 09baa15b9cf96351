"""The run-time learner of an experiment (composition): its empty table, its env and the playground's data.

Joins a race or caravan experiment file to :mod:`learners.live`: the experiment's cells and
actions as an empty policy whose ``meta.learner`` holds the experiment's rule, ε, η and γ, and a
function making the env it learns in (``steer learner export``/``trace`` and the run page's
playground use them; nothing here writes files).
"""

from __future__ import annotations

import tomllib
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from learners.aggregation import ActionSet, Grid
from learners.errors import InputError
from learners.live import LearnerSettings, empty_policy
from learners.policy import Policy
from learners.reading import read_bytes


@dataclass
class Experiment:
    """An experiment as the run-time learner sees it.

    Attributes:
        task: "race" or "caravan".
        policy: the empty table with ``meta.learner``.
        make_env: () → (a fresh env, the reset options of a learning episode).
        spec: the experiment spec; track_or_rig: the built track (race) or the rig spec (caravan).
    """

    task: str
    policy: Policy
    make_env: Callable[[], tuple[Any, dict]]
    spec: Any
    track_or_rig: Any


def kind_of(path: Path) -> str:
    """"race" or "caravan" from an experiment file's ``kind`` (InputError for anything else)."""
    try:
        doc = tomllib.loads(read_bytes(path, "scenario").decode("utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: not valid TOML ({exc})") from None
    kind = doc.get("kind")
    if kind not in ("experiment", "caravan-experiment"):
        raise InputError(f"{path}: kind is {kind!r}, expected 'experiment' (race) or 'caravan-experiment'")
    return "race" if kind == "experiment" else "caravan"


def experiment(name: str, changes: Mapping[str, Any] | None = None, track: str | None = None) -> Experiment:
    """The experiment ``name`` (a file or shipped stem), its settings changed by ``changes`` (None: kept).

    ``changes``: LearnerSettings fields (rule, epsilon, eta, gamma, seed, stream); ``track`` another
    track for a race experiment.
    """
    from sim.scenario.files import resolve

    path = resolve(name, "experiments")
    task = kind_of(path)
    grid, actions, meta, first, spec, other, env = (_race(path, track) if task == "race" else _caravan(path))
    base = LearnerSettings(rule=spec.rule, epsilon=float(spec.epsilon), eta=int(spec.eta),
                           gamma=float(spec.gamma), first_action=first)
    settings = with_changes(base, changes or {})
    shape = (grid.n_states, len(actions))
    empty = Policy(grid, actions, np.zeros(shape), np.zeros(shape, dtype=np.int64), meta)
    return Experiment(task, empty_policy(empty, settings), env, spec, other)


def _race(path: Path, track: str | None) -> tuple[Grid, ActionSet, dict[str, Any], str, Any, Any, Any]:
    from sim.race.experiment import make_env, setup
    from sim.race.starts import action_set, experiment_grid

    spec, built = setup(str(path), track)
    grid = experiment_grid(spec, built)
    meta = {"task": "race", "experiment": spec.name, "track": built.name, "speed": spec.speed, "dt": spec.dt}

    def env() -> tuple[Any, dict]:
        return make_env(spec, built, grid), {"record": False}
    return grid, action_set(spec), meta, spec.first_action, spec, built, env


def _caravan(path: Path) -> tuple[Grid, ActionSet, dict[str, Any], str, Any, Any, Any]:
    from sim.caravan.experiment import actions_of, grid_of, make_env
    from sim.caravan.pipeline import setup

    rig, exp = setup(str(path))
    meta = {"task": "caravan", "experiment": exp.name, "rig": exp.rig, "model": exp.model}

    def env() -> tuple[Any, dict]:
        start = {"phi": exp.start_phi, "psi": exp.start_psi}
        return make_env(rig, exp), {"record": False, "start": start}
    return grid_of(exp), actions_of(exp), meta, "rule", exp, rig, env


def with_changes(base: LearnerSettings, changes: Mapping[str, Any]) -> LearnerSettings:
    """``base`` with the given (not None) settings, checked as a policy file's are."""
    d = {**base.to_dict(), **{k: v for k, v in changes.items() if v is not None}}
    return LearnerSettings.from_dict(d, "options")

