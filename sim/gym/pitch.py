"""``steer/CaravanPitch-v0``: the caravan pitch task (issue 28's ``ParkEnv``) for Gymnasium.

:class:`PitchEnv` adds to the task's env what the benchmark's other envs do: seeded starts drawn
from the pitch's grid of validation starts (``reset(options={"start": k})`` picks start k, a
tuple (x, y, heading, Ψ) places it as before), the action checks, ``ResetNeeded`` after the end,
divergence rewarded as a crash (−1), and pickling (the rig and the yard are rebuilt).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from sim.caravan.park.env import ParkEnv, make_rig
from sim.caravan.park.physics import Yard
from sim.dynamics.tyre import DIVERGED
from sim.gym.checks import EpisodeOrder, action_index
from sim.gym.distributions import StartGrid
from sim.gym.pickling import packed, unpacked


class PitchEnv(ParkEnv):
    """:class:`ParkEnv` with seeded starts, checked actions and order, divergence a failure, pickling.

    Starting State: without ``options["start"]``, a start of the pitch's validation grid
    (``pitch.start.grid()``, x outermost) drawn with ``self.np_random``; ``options={"start": k}``
    picks start k; a 4-tuple (x [m], y [m], heading [°], Ψ [°]) places the caravan's axle there.
    Rewards: +1 parked; −1 crash, jack-knife, missed or diverged physics; 0 otherwise.
    Observation Space: ParkEnv's five variables in a finite Box (:func:`observation_box`).
    """

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.starts = StartGrid(tuple(dict(zip(("x", "y", "heading", "psi"), s, strict=True))
                                      for s in self.pitch.start.grid()))
        self.order = EpisodeOrder()
        self.outcome = ""
        self.experiment: Any = None  # the park experiment (make_pitch attaches it)
        self.observation_space = observation_box(self.pitch, self.rig_spec.lock)

    def reset(self, *, seed: int | None = None, options: Any = None):
        """A start drawn from the grid (or the one ``options["start"]`` gives)."""
        options = dict(options or {})
        index: int | None = None
        given = options.get("start")
        gym.Env.reset(self, seed=seed)  # seeds np_random (ParkEnv.reset then gets no seed)
        if given is None:
            index = int(self.np_random.integers(len(self.starts.starts)))
        elif type(given) is int or isinstance(given, np.integer):
            index = int(given)
            self.starts.pick(given)  # ValueError (one line) when out of range
        if index is not None:
            options["start"] = tuple(self.starts.starts[index].values())
        obs, info = super().reset(options=options)
        self.order.started()
        self.outcome = ""
        where = options.get("start") or ()
        info = {**info, "start": dict(zip(("x", "y", "heading", "psi"), where, strict=False))}
        if index is not None:
            info["start_index"] = index
        return obs, info

    def step(self, action: Any):
        """Checked action; a diverged physics is a failure (−1)."""
        self.order.check()
        obs, reward, terminated, truncated, info = super().step(action_index(action, len(self.nudges)))
        if info.get("outcome") == DIVERGED:
            reward = -1.0
            info["reward_terms"] = {DIVERGED: -1.0}
        self.outcome = info.get("outcome", "")
        self.order.stepped(terminated, truncated)
        return obs, reward, terminated, truncated, info

    def __getstate__(self) -> dict[str, Any]:
        """Settings and counters; the rig and the yard (pymunk) stay out."""
        return packed(self.__dict__, ("rig", "yard"))

    def __setstate__(self, state: dict[str, Any]) -> None:
        """Rebuild the rig and the yard; the episode is closed (``reset()`` first)."""
        self.__dict__.update(unpacked(state))
        self.rig, self.yard = make_rig(self.rig_spec, self.model), Yard(self.pitch, self.rig_spec)
        self.order = EpisodeOrder()


def observation_box(pitch: Any, lock: float) -> gym.spaces.Box:
    """Bounds of (φ [°], Ψ [°], lateral [m], heading error [°], along [m]) on ``pitch``.

    |φ| ≤ lock; Ψ and the wrapped heading error lie in [−180°, 180°]; the axle stays inside the yard
    (touching a wall ends the episode), so its offsets from the target are at most the distance R
    from the target to the yard's farthest corner: lateral, along ∈ [−R, R].
    """
    x0, y0, x1, y1 = pitch.yard
    t = pitch.target
    reach = max(float(np.hypot(x - t.x, y - t.y)) for x in (x0, x1) for y in (y0, y1))
    high = np.array([lock, 180.0, reach, 180.0, reach])
    return gym.spaces.Box(-high, high, dtype=np.float64)


def make_pitch(pitch: str | Path = "dock", *, experiment: str | Path | None = None,
               model: str | None = None, grip: float | None = None, surface: str | None = None) -> PitchEnv:
    """``steer/CaravanPitch-v0``: back the caravan onto a pitch (``dock``, ``campsite`` or a pitch file).

    Args:
        pitch: shipped pitch stem or a pitch TOML path.
        experiment: a park experiment (rig, model, nudges); default the park defaults.
        model: ``physics``, ``kinematic`` or ``tyre``; default the experiment's.
        grip: the rig's tyre μ (implies ``tyre``).
        surface: a road surface setting μ (implies ``tyre``).
    """
    from sim.caravan.env import MODELS
    from sim.caravan.park.pipeline import setup
    from sim.gym.factories import _check_model, _grip

    env_id = "steer/CaravanPitch-v0"
    model, mu = _grip(env_id, model, grip, surface)
    _check_model(env_id, model, MODELS)
    pitch_spec, rig, spec = setup(str(pitch), None if experiment is None else str(experiment),
                                  model=model, mu=mu)  # type: ignore[arg-type]  # checked above
    env = PitchEnv(pitch_spec, rig, model=spec.model, nudges=tuple(spec.nudges))
    env.experiment = spec
    return env
