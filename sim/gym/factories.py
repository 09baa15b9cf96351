"""``gym.make`` entry points: scenario names or paths and plain keyword arguments → a Steer env.

Each factory loads the experiment file (a shipped stem or a TOML path), applies the keyword
arguments as overrides of its keys, checks them exactly as a scenario file is checked (bounds,
allowed values; an unknown key or value is an :class:`~learners.errors.InputError` naming the
allowed ones) and builds the env with the experiment's aggregation grid attached as ``env.grid``
(what :class:`sim.gym.wrappers.AggregatedObservation` uses by default).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

from learners.aggregation import Grid
from learners.errors import InputError
from sim.render.env_view import check_mode

# keys of the experiment files that are not env settings (or are named by a keyword of their own)
_RACE_FIXED = {"kind", "track"}
# start_phi, start_psi: CaravanEnv always resets to its own (3°, 2°) unless reset's options say otherwise
_CARAVAN_FIXED = {"kind", "rig", "model", "start_phi", "start_psi"}
_RIG_FIXED = {"kind"}


def _settings(cls: type, fixed: set[str]) -> list[str]:
    from sim.scenario.schema import fields_of

    return [f.name for f, _ in fields_of(cls) if f.name not in fixed]


def _check_unknown(env_id: str, given: Mapping[str, Any], own: Sequence[str], allowed: Sequence[str]) -> None:
    unknown = sorted(set(given) - set(allowed))
    if unknown:
        plural = "s" * (len(unknown) > 1)
        raise InputError(f"{env_id}: unknown keyword argument{plural} {', '.join(unknown)}; "
                         f"allowed: {', '.join([*own, *allowed])}")


def _check_model(env_id: str, model: str | None, allowed: Sequence[str]) -> None:
    if model is not None and model not in allowed:
        raise InputError(f"{env_id}: model must be one of {', '.join(allowed)}, got {model!r}")


def _plain(value: Any) -> Any:
    """A keyword value as TOML would give it (tuples and arrays become lists)."""
    if isinstance(value, tuple | list):
        return [_plain(v) for v in value]
    if hasattr(value, "tolist"):
        return value.tolist()
    return value


def _overridden(cls: type, path: Path, overrides: Mapping[str, Any], env_id: str, quote: bool = True) -> Any:
    """The spec of ``path`` with ``overrides``, checked as a file is (ScenarioError naming the key).

    ``quote=False``: a file another names (the experiment's rig); it is checked alone first, with
    messages that leave its values out, so only the keyword arguments' values can be quoted.
    """
    from sim.scenario.schema import from_mapping, read_toml

    _, data = read_toml(path)
    if not quote:
        from_mapping(cls, data, source=str(path), base=path.parent, quote=False)
    merged = {**data, **{k: _plain(v) for k, v in overrides.items()}}
    source = f"{env_id} ({path.name} with keyword arguments)"
    return from_mapping(cls, merged, source=source, base=path.parent)


def race_models() -> tuple[str, ...]:
    """The race env's vehicle models."""
    from sim.race.env import MODELS as RACE_MODELS

    return RACE_MODELS


def make_race(track: str | Path | None = None, *, experiment: str | Path = "race_thesis",
              model: str | None = None, render_mode: str | None = None, **settings: Any) -> Any:
    """``steer/Race-v0``: the kerb-avoiding car (thesis 5.1–5.2) on a track.

    Args:
        track: shipped track stem (``thesis``, ``hairpin``, …) or a track TOML path; default the
            experiment's track.
        experiment: race experiment stem or path (car, nudges, starts, aggregation).
        model: vehicle model, one of ``sim.race.env.MODELS``; default the experiment's.
        render_mode: None, ``"rgb_array"`` or ``"human"``.
        **settings: any key of the race experiment file (``speed`` [m/s], ``dt`` [s], ``actions``
            [°], ``max_steps``, ``start_d`` [m], ``nd``, ``nv``, …), checked as in the file.
    """
    from sim.race.experiment import make_env, setup
    from sim.race.spec import RaceExperimentSpec
    from sim.race.starts import experiment_grid
    from sim.scenario.files import resolve

    env_id = "steer/Race-v0"
    _check_unknown(env_id, settings, ("track", "experiment", "model", "render_mode"),
                   _settings(RaceExperimentSpec, _RACE_FIXED))
    _check_model(env_id, model, race_models())
    check_mode(render_mode)
    path = resolve(experiment, "experiments")
    if track is not None:
        resolve(track, "tracks")  # an unknown track: InputError naming the shipped ones
    checked = _overridden(RaceExperimentSpec, path, settings, env_id)
    spec, built = setup(str(path), str(track) if track is not None else None,
                        **{k: getattr(checked, k) for k in settings})
    grid = experiment_grid(spec, built)
    chosen: Any = model or spec.model  # checked against the race's MODELS above
    spec = replace(spec, model=chosen)  # the attached experiment is the one the env runs (its feasibility)
    env = make_env(spec, built, grid, render_mode=render_mode)
    _attach(env, grid, spec)
    return env


def make_caravan(rig: str | Path | None = None, *, experiment: str | Path = "caravan_thesis",
                 model: str | None = None, render_mode: str | None = None, **settings: Any) -> Any:
    """``steer/Caravan-v0``: reverse a car and caravan without jack-knifing (thesis 4.3).

    Args:
        rig: shipped rig stem (``thesis_caravan``) or a rig TOML path; default the experiment's rig.
        experiment: caravan experiment stem or path (nudges, step limit, aggregation).
        model: one of ``sim.caravan.env.MODELS``; default the experiment's.
        render_mode: None, ``"rgb_array"`` or ``"human"``.
        **settings: any key of the rig file (``speed`` [m/s], ``dt`` [s], ``lock`` [°],
            ``jackknife`` [°], …) or of the experiment file (``actions`` [°], ``max_steps``,
            ``phi_edges``, ``psi_edges`` [°], …), checked as in the files. The start is not one
            (the env resets to φ = 3°, Ψ = 2°): give it to ``reset(options={"start": (φ, Ψ)})``.
    """
    from sim.caravan.env import MODELS, CaravanEnv
    from sim.caravan.experiment import grid_of
    from sim.caravan.pipeline import mismatches
    from sim.caravan.spec import ExperimentSpec, RigSpec
    from sim.scenario.files import resolve

    env_id = "steer/Caravan-v0"
    rig_keys = _settings(RigSpec, _RIG_FIXED)
    exp_keys = [k for k in _settings(ExperimentSpec, _CARAVAN_FIXED) if k not in rig_keys]
    _check_unknown(env_id, settings, ("rig", "experiment", "model", "render_mode"), rig_keys + exp_keys)
    _check_model(env_id, model, MODELS)
    check_mode(render_mode)
    exp_path = resolve(experiment, "experiments")
    exp = _overridden(ExperimentSpec, exp_path, {k: v for k, v in settings.items() if k in exp_keys}, env_id)
    rig_path = resolve(rig, "rigs") if rig is not None else resolve(exp.rig, "rigs", beside=exp_path.parent)
    rig_spec = _overridden(RigSpec, rig_path, {k: v for k, v in settings.items() if k in rig_keys}, env_id,
                           quote=rig is not None)
    for key, problem in mismatches(rig_spec, exp):
        raise InputError(f"{env_id}: {key}: {problem} of the rig {rig_path}")
    grid = grid_of(exp)
    chosen: Any = model or exp.model  # checked against MODELS above
    env = CaravanEnv(rig_spec, model=chosen, nudges=exp.actions, max_steps=exp.max_steps,
                     describe=lambda o: grid.describe(grid.index(o)), render_mode=render_mode)
    _attach(env, grid, exp)
    return env


def _attach(env: Any, grid: Grid, experiment: Any) -> None:
    """The experiment's aggregation and spec, for wrappers and baselines (no effect on stepping)."""
    env.grid = grid
    env.experiment = experiment
