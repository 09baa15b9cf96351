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
from sim.gym.checks import shown
from sim.gym.distributions import PhysicsRanges, StartGrid, StartRanges, interval
from sim.gym.observations import KINDS as OBSERVATIONS
from sim.gym.pickling import packed, unpacked
from sim.render.env_view import check_mode

# keys of the experiment files that are not env settings (or are named by a keyword of their own)
_RACE_FIXED = {"kind", "track", "randomise"}  # randomise: the keyword of its own
# start_phi, start_psi: CaravanEnv always resets to its own (3°, 2°) unless reset's options say otherwise
_CARAVAN_FIXED = {"kind", "rig", "model", "start_phi", "start_psi", "randomise"}
_RIG_FIXED = {"kind"}
RACE_OWN = ("track", "experiment", "model", "render_mode", "record", "observation", "continuous", "starts",
            "randomise", "grip", "surface")
CARAVAN_OWN = ("rig", "experiment", "model", "render_mode", "record", "observation", "starts", "randomise",
               "grip", "surface")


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
    """A keyword value as TOML would give it (tuples and arrays become lists, in tables too)."""
    if isinstance(value, Mapping):
        return {k: _plain(v) for k, v in value.items()}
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
              model: str | None = None, render_mode: str | None = None, record: bool = False,
              observation: str = "raw", continuous: bool = False,
              starts: str | Mapping[str, Any] = "grid", randomise: Mapping[str, Any] | None = None,
              grip: float | None = None, surface: str | None = None, **settings: Any) -> Any:
    """``steer/Race-v0`` and its variants: the kerb-avoiding car (thesis 5.1–5.2) on a track.

    Args:
        track: shipped track stem (``thesis``, ``hairpin``, …) or a track TOML path; default the
            experiment's track.
        experiment: race experiment stem or path (car, nudges, starts, aggregation).
        model: vehicle model, one of ``sim.race.env.MODELS``; default the experiment's (``tyre``
            when ``grip`` or ``surface`` is given).
        render_mode: None, ``"rgb_array"`` or ``"human"``.
        record: keep a snapshot in every step's ``info`` (default off: ≈ 1.5–1.8× faster; ``steer bench``).
        observation: ``"raw"`` (d [m], v [m/s]), ``"thesis"``, ``"state"`` or ``"lookahead"``
            (scaled to [−1, 1]; :mod:`sim.gym.observations`).
        continuous: the game car's continuous actions (steering target, longitudinal command).
        starts: ``"grid"`` (a draw from the Nd·Nv validation starts of 5.7; ``reset(options=
            {"start": k})`` picks start k), ``"learning"`` (the experiment's learning start), or
            ranges ``{"s": (lo, hi), "d": (lo, hi), "v": (lo, hi)}`` [m, m, m/s] drawn uniformly.
        randomise: per-episode ranges ``{"mu": (lo, hi), "speed": …, "mass": …, "stiffness": …}``
            (:class:`~sim.gym.distributions.PhysicsRanges`); default the experiment's ``[randomise]``
            table; given, it replaces the table (``{}``: none).
        grip: the tyres' μ (implies the ``tyre`` model).
        surface: a road surface (``dry``, ``wet``, ``snow``, ``ice`` or a file) setting μ (implies
            the ``tyre`` model).
        **settings: any key of the race experiment file (``speed`` [m/s], ``dt`` [s], ``actions``
            [°], ``max_steps``, ``start_d`` [m], ``nd``, ``nv``, …), checked as in the file.
    """
    from sim.race.experiment import setup
    from sim.race.spec import RaceExperimentSpec
    from sim.race.starts import experiment_grid
    from sim.scenario.files import resolve

    env_id = "steer/Race-v0"
    _check_unknown(env_id, settings, RACE_OWN, _settings(RaceExperimentSpec, _RACE_FIXED))
    model, mu = _grip(env_id, model, grip, surface)
    _check_model(env_id, model, race_models())
    _check_choice(env_id, "observation", observation, OBSERVATIONS)
    check_mode(render_mode)
    path = resolve(experiment, "experiments")
    if track is not None:
        resolve(track, "tracks")  # an unknown track: InputError naming the shipped ones
    checked = _overridden(RaceExperimentSpec, path, settings, env_id)
    chosen: Any = model or checked.model  # checked against the race's MODELS above
    # the attached experiment is the one the env runs (its feasibility)
    spec, built = setup(str(path), str(track) if track is not None else None, model=chosen, mu=mu,
                        **{k: getattr(checked, k) for k in settings})
    grid = experiment_grid(spec, built)
    try:
        env = _race_env(env_id, spec, built, grid, render_mode=render_mode, observation=observation,
                        continuous=continuous, starts=starts,
                        randomise=spec.randomise.ranges() if randomise is None else randomise)
    except ValueError as error:
        raise InputError(f"{env_id}: {error}") from None
    env.record_default = bool(record)
    _attach(env, grid, spec)
    return env


def _race_env(env_id: str, spec: Any, track: Any, grid: Grid, *, render_mode: str | None, observation: str,
              continuous: bool, starts: Any, randomise: Any) -> Any:
    """The experiment's race env (as :func:`sim.race.experiment.make_env` builds it) with the gym options."""
    from sim.race.env import MAX_START_SPEED, RaceEnv
    from sim.race.starts import validation_starts

    drawn: StartGrid | StartRanges | None
    if isinstance(starts, str) and starts in ("grid", "learning"):
        drawn = StartGrid(tuple(validation_starts(grid, spec.validate_s))) if starts == "grid" else None
    elif isinstance(starts, Mapping):
        bounds = {"s": (0.0, track.length), "d": (0.0, track.width), "v": (-MAX_START_SPEED, MAX_START_SPEED)}
        unknown = sorted(set(map(str, starts)) - set(bounds))
        if unknown or "d" not in starts or "v" not in starts:
            raise InputError(f"{env_id}: starts ranges take d and v (and optionally s), got "
                             f"{sorted(map(str, starts))}")
        drawn = StartRanges({k: interval(v, f"starts.{k}", *bounds[k]) for k, v in starts.items()})
    else:
        raise InputError(f"{env_id}: starts must be 'grid', 'learning' or a mapping of ranges, got "
                         f"{shown(starts)}")
    if continuous and not spec.game:
        raise InputError(f"{env_id}: continuous actions drive the game car: model 'tyre' with "
                         "car_actions.interface = 'game'")
    start = {"s": spec.start_s, "d": spec.start_d, "angle": spec.start_angle}
    return RaceEnv(track, spec.car_settings(), model=spec.model, tyres=spec.tyre, actions=spec.actions,
                   max_steps=spec.step_limit(track.length), start=start, describe=CellNames(grid),
                   render_mode=render_mode, controls=spec.controls() if spec.game else None,
                   observation=observation, continuous=bool(continuous), starts=drawn,
                   randomise=PhysicsRanges.of(randomise))


def _grip(env_id: str, model: str | None, grip: Any, surface: Any) -> tuple[str | None, float | None]:
    """(model, μ) from the ``grip`` and ``surface`` keywords (either implies ``tyre``)."""
    if grip is None and surface is None:
        return model, None
    if grip is not None and surface is not None:
        raise InputError(f"{env_id}: give grip or surface, not both")
    if model is not None and model != "tyre":
        raise InputError(f"{env_id}: grip and surface set the tyres' μ: model must be 'tyre', got {model!r}")
    if surface is not None:
        from sim.dynamics.tyre import load_surface

        return "tyre", load_surface(surface).mu
    if isinstance(grip, bool) or not isinstance(grip, int | float) or not 0 < grip <= 1e6:
        raise InputError(f"{env_id}: grip must be a number μ in (0, 1e6], got {grip!r}")
    return "tyre", float(grip)


def _check_choice(env_id: str, key: str, value: Any, allowed: Sequence[str]) -> None:
    if value not in allowed:
        raise InputError(f"{env_id}: {key} must be one of {', '.join(allowed)}, got {value!r}")


class CellNames:
    """Observation → its aggregation cell's description (a picklable ``describe``)."""

    def __init__(self, grid: Grid) -> None:
        self.grid = grid
        self.names = [grid.describe(i) for i in range(grid.n_states)]  # once, as make_env does

    def __getstate__(self) -> dict[str, Any]:
        """The grid as its axes."""
        return packed(self.__dict__, ())

    def __setstate__(self, state: dict[str, Any]) -> None:
        """The grid again."""
        self.__dict__.update(unpacked(state))

    def __call__(self, obs: Any) -> str:
        """The cell text of a raw observation; empty for a scaled one (the grid is over raw values)."""
        if len(obs) != len(self.grid.shape):
            return ""
        return self.names[self.grid.index(obs)]


def make_caravan(rig: str | Path | None = None, *, experiment: str | Path = "caravan_thesis",
                 model: str | None = None, render_mode: str | None = None, record: bool = False,
                 observation: str = "raw", starts: str = "grid", randomise: Mapping[str, Any] | None = None,
                 grip: float | None = None, surface: str | None = None, **settings: Any) -> Any:
    """``steer/Caravan-v0``: reverse a car and caravan without jack-knifing (thesis 4.3).

    Args:
        rig: shipped rig stem (``thesis_caravan``) or a rig TOML path; default the experiment's rig.
        experiment: caravan experiment stem or path (nudges, step limit, aggregation).
        model: one of ``sim.caravan.env.MODELS``; default the experiment's.
        render_mode: None, ``"rgb_array"`` or ``"human"``.
        record: keep a snapshot in every step's ``info`` (default off).
        observation: ``"raw"`` (φ, Ψ in degrees) or ``"thesis"`` (scaled to [−1, 1]).
        starts: ``"grid"`` (a draw from the 36 starts of Table 4.3.3; ``reset(options={"start": k})``
            picks start k) or ``"learning"`` (φ = 3°, Ψ = 2°, the thesis's learning start).
        randomise: per-episode ranges ``{"mu": (lo, hi), "speed": …, "mass": …, "stiffness": …}``
            (a number: a point), checked as the experiment's ``[randomise]`` table; default the
            experiment's table; given, it replaces the table (``{}``: none).
        grip: the rig's tyre μ (implies the ``tyre`` model).
        surface: a road surface (``dry``, ``wet``, ``snow``, ``ice`` or a file) setting μ (implies
            the ``tyre`` model).
        **settings: any key of the rig file (``speed`` [m/s], ``dt`` [s], ``lock`` [°],
            ``jackknife`` [°], …) or of the experiment file (``actions`` [°], ``max_steps``,
            ``phi_edges``, ``psi_edges`` [°], …), checked as in the files. The start is not one:
            give it to ``reset(options={"start": (φ, Ψ)})`` or take ``starts``.
    """
    from sim.caravan.env import MODELS
    from sim.caravan.experiment import grid_of
    from sim.caravan.pipeline import mismatches
    from sim.caravan.spec import ExperimentSpec, RigSpec
    from sim.scenario.files import resolve

    env_id = "steer/Caravan-v0"
    rig_keys = _settings(RigSpec, _RIG_FIXED)
    exp_keys = [k for k in _settings(ExperimentSpec, _CARAVAN_FIXED) if k not in rig_keys]
    _check_unknown(env_id, settings, CARAVAN_OWN, rig_keys + exp_keys)
    model, mu = _grip(env_id, model, grip, surface)
    _check_model(env_id, model, MODELS)
    _check_choice(env_id, "observation", observation, ("raw", "thesis"))
    _check_choice(env_id, "starts", starts, ("grid", "learning"))
    check_mode(render_mode)
    exp_path = resolve(experiment, "experiments")
    exp_given = {k: v for k, v in settings.items() if k in exp_keys}
    if randomise is not None:
        exp_given["randomise"] = _ranges_table(env_id, randomise)
    exp = _overridden(ExperimentSpec, exp_path, exp_given, env_id)
    rig_path = resolve(rig, "rigs") if rig is not None else resolve(exp.rig, "rigs", beside=exp_path.parent)
    rig_spec = _overridden(RigSpec, rig_path, {k: v for k, v in settings.items() if k in rig_keys}, env_id,
                           quote=rig is not None)
    if mu is not None:
        rig_spec = replace(rig_spec, tyre=replace(rig_spec.tyre, mu=mu))
    for key, problem in mismatches(rig_spec, exp):
        raise InputError(f"{env_id}: {key}: {problem} of the rig {rig_path}")
    grid = grid_of(exp)
    chosen: Any = model or exp.model  # checked against MODELS above
    try:
        env = _caravan_env(rig_spec, chosen, exp, grid, render_mode, observation, starts)
    except ValueError as error:
        raise InputError(f"{env_id}: {error}") from None
    env.record_default = bool(record)
    _attach(env, grid, exp)
    return env


def _ranges_table(env_id: str, given: Any) -> Any:
    """The ``randomise`` keyword as the experiment's table would hold it (a number: a point range)."""
    if not isinstance(given, Mapping):
        raise InputError(f"{env_id}: randomise must be a mapping of ranges, got {shown(given)}")
    def point(v: Any) -> bool:
        return isinstance(v, int | float) and not isinstance(v, bool)

    return {k: [v, v] if point(v) else v for k, v in given.items()}


def _caravan_env(rig_spec: Any, chosen: Any, exp: Any, grid: Grid, render_mode: str | None, observation: str,
                 starts: str) -> Any:
    """The caravan env of the checked rig and experiment."""
    from sim.caravan.env import CaravanEnv
    from sim.caravan.experiment import starts_of

    grid_starts = tuple({"phi": s.phi, "psi": s.psi} for s in starts_of(exp))
    drawn = StartGrid(grid_starts) if starts == "grid" else None
    ranges = exp.randomise.ranges()
    return CaravanEnv(rig_spec, model=chosen, nudges=exp.actions, max_steps=exp.max_steps,
                      describe=CellNames(grid), render_mode=render_mode, observation=observation,
                      starts=drawn, randomise=PhysicsRanges(ranges) if ranges else None)


def _attach(env: Any, grid: Grid, experiment: Any) -> None:
    """The experiment's aggregation and spec, for wrappers and baselines (no effect on stepping)."""
    env.grid = grid
    env.experiment = experiment
