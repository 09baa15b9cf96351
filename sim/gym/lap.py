"""``steer/RaceLap-v0``: the lap task (issue 26's ``LapEnv``, the game car round ``circuit``) for Gymnasium.

:class:`RaceLapEnv` adds to the task's env what the benchmark's other envs do: seeded starts drawn
from the experiment's validation grid of starts (offsets × headings × speeds, ``validate_back``
before the line; ``reset(options={"start": k})`` picks start k, a dict places the car as
:class:`~sim.race.lap.env.LapEnv` reads it), the action checks, ``ResetNeeded`` after the end, a
finite observation Box and pickling (the pymunk world is rebuilt). Divergence is already a crash
in ``LapEnv`` (−``crash_penalty``, as a kerb).

An episode is one lap from its start (``options={"flying": True}`` for the flying lap), so its
return is the progress Σ Δs [m] (minus ``crash_penalty`` on a kerb, a stall or diverged physics):
a finished lap returns ≥ the circuit's centre-line length L (36.03 m on ``circuit``, the distance
a lap at the centre-line QSS limit covers), anything else less (truncation stops short of L, a
crash adds −20 m). ``reward_threshold`` is L: "solved" means the lap is driven, at any speed
within the step limit (``max_laps`` = 3 × the centre-line limit's lap time, 1259 steps of 0.02 s).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from learners.errors import InputError
from sim.gym.checks import EpisodeOrder, action_index
from sim.gym.distributions import StartGrid
from sim.gym.pickling import packed, unpacked
from sim.race.lap.env import LapEnv, LapWorld


class RaceLapEnv(LapEnv):
    """:class:`LapEnv` with seeded starts, checked actions and order, a finite Box, pickling.

    Starting State: without ``options["start"]``, a start of the experiment's validation grid
    (:func:`sim.race.lap.experiment.validation_starts`: 3 offsets × 3 headings × 2 speeds on
    ``lap_circuit``) drawn with ``self.np_random``; ``options={"start": k}`` picks start k; a dict
    {s, offset, heading, speed} places the car there.
    Rewards: Δs [m] per step; −``crash_penalty`` more on a kerb, a stall or diverged physics.
    Observation Space: LapEnv's five variables in a finite Box (:func:`observation_box`), clipped to it.
    Action Space: LapEnv's (the experiment's interface: assisted paces × trims on ``lap_circuit``).
    """

    def __init__(self, base: LapEnv, starts: list[dict[str, float]]) -> None:
        super().__init__(base.track, base.car, base.tyres, base.controls, max_steps=base.max_steps,
                         crash_penalty=base.penalty, preview_time=base.preview_time,
                         preview_min=base.preview_min, feedforward=base.feedforward,
                         stall_speed=base.stall_speed, stall_time=base.stall_time, assist=base.assist,
                         assisted=base.assisted)
        self.starts = StartGrid(tuple(dict(s) for s in starts))
        self.order = EpisodeOrder()
        self.experiment: Any = None  # the lap experiment (make_lap attaches it)
        self.box = observation_box(self)
        self.observation_space = self.box

    def reset(self, *, seed: int | None = None, options: Any = None):
        """A start drawn from the grid (or the one ``options["start"]`` gives)."""
        options = dict(options or {})
        gym.Env.reset(self, seed=seed)  # seeds np_random (LapEnv.reset then gets no seed)
        given = options.get("start")
        index: int | None = None
        if given is None:
            index = int(self.np_random.integers(len(self.starts.starts)))
        elif type(given) is int or isinstance(given, np.integer):
            self.starts.pick(given)  # ValueError (one line) when out of range
            index = int(given)
        if index is not None:
            options["start"] = dict(self.starts.starts[index])
        obs, info = super().reset(options=options)
        self.order.started()
        info = {**info, "start": dict(options["start"])}
        if index is not None:
            info["start_index"] = index
        return obs, info

    def step(self, action: Any):
        """Checked action, then one decision step of :class:`LapEnv`."""
        self.order.check()
        result = super().step(action_index(action, self.n_actions))
        self.order.stepped(result[2], result[3])
        return result

    def _obs(self) -> np.ndarray:
        return np.clip(super()._obs(), self.box.low, self.box.high)

    def __getstate__(self) -> dict[str, Any]:
        """Settings and counters; the world (pymunk) stays out."""
        return packed(self.__dict__, ("world",))

    def __setstate__(self, state: dict[str, Any]) -> None:
        """Rebuild the world; the episode is closed (``reset()`` first)."""
        self.__dict__.update(unpacked(state))
        self.world = LapWorld(self.track, self.car, self.tyres, self.controls)
        self.order = EpisodeOrder()


def observation_box(env: LapEnv) -> gym.spaces.Box:
    """Bounds of (d/W, ψ [°], v [m/s], demand, s [m]) for ``env``; values past them clip.

    d/W ∈ [0, 1] while the box is on the track; the episode ends on the substep it touches a
    kerb, one substep's travel (under the box's width plus the kerb's thickness) past it, so
    [−0.5, 1.5] holds the last step too on a track over twice the car's width (the lap task's
    check). ψ ∈ [−180°, 180°]. v ≤ the guard speed (``car.speed``: faster is "physics diverged",
    clipped on that last step). |demand| = v²·|κ_p|/(μ·g) ≤ guard²·max|κ|/(μ·g). s ∈ [0, L].
    """
    guard = float(env.car.speed)
    demand = guard * guard * float(np.max(np.abs(env._kappa))) / env.grip
    low = np.array([-0.5, -180.0, 0.0, -demand, 0.0])
    high = np.array([1.5, 180.0, guard, demand, float(env.track.length)])
    return gym.spaces.Box(low, high, dtype=np.float64)


def make_lap(experiment: str | Path = "lap_circuit", *, track: str | None = None, car: str | None = None,
             grip: float | None = None, surface: str | None = None) -> RaceLapEnv:
    """``steer/RaceLap-v0``: the game car lapping a circuit (``lap_circuit``: ``model_car`` on ``circuit``).

    Args:
        experiment: shipped lap experiment stem or a lap experiment TOML path.
        track: a closed circuit (stem or file) in place of the experiment's.
        car: a car file (stem or path) in place of the experiment's.
        grip: the tyre–road μ in place of the experiment's ``mu``.
        surface: a road surface setting μ (not with ``grip``).
    """
    from sim.race.lap.experiment import limits, make_env, setup, validation_starts

    env_id = "steer/RaceLap-v0"
    if grip is not None and surface is not None:
        raise InputError(f"{env_id}: give grip or surface, not both")
    mu: float | None = None
    if surface is not None:
        from sim.dynamics.tyre import load_surface

        mu = load_surface(surface).mu
    elif grip is not None:
        if isinstance(grip, bool) or not isinstance(grip, int | float) or not 0 < grip <= 10:
            raise InputError(f"{env_id}: grip must be a number μ in (0, 10], got {grip!r}")
        mu = float(grip)
    spec, built, car_spec = setup(str(experiment), track, car, mu)
    base = make_env(spec, built, car_spec, limits(car_spec, built, spec.mu))
    env = RaceLapEnv(base, validation_starts(spec, built))
    env.experiment = spec
    return env
