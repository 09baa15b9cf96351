"""Gymnasium env of the reversing caravan (thesis 4.3) on either backend.

``model="physics"`` steps the no-slip pymunk rig (:mod:`sim.caravan.physics`), ``model="kinematic"``
the thesis's move-then-turn model (:mod:`sim.caravan.kinematic`), ``model="tyre"`` the rig on tyres
of finite grip (:mod:`sim.caravan.tyre_physics`, set by the rig's ``[tyre]`` table); everything
else is shared.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import replace
from typing import Any

import gymnasium as gym
import numpy as np

from sim.caravan.kinematic import KinematicRig
from sim.caravan.physics import CaravanRig
from sim.caravan.spec import Model, RigSpec
from sim.caravan.tyre_physics import TyreCaravanRig
from sim.dynamics.tyre import DIVERGED  # the outcome of an episode whose physics blew up (re-exported)
from sim.gym.checks import EpisodeOrder, action_index, shown, start_value
from sim.gym.distributions import PhysicsRanges, StartGrid
from sim.gym.pickling import packed, unpacked
from sim.snapshot import BodyOutline, Line, Scene, Snapshot

MODELS: tuple[str, ...] = ("physics", "kinematic", "tyre")
DEFAULT_START = (3.0, 2.0)  # [°] φ, Ψ: the thesis's learning start


class CaravanEnv(gym.Env):
    """Reverse a car and caravan without jack-knifing.

    Description:
        A car reverses at constant speed q towing a caravan; the agent nudges the steering
        each Δt (thesis 4.3). Backends: rigid-body physics without slip, move-then-turn
        kinematics, or rigid bodies on tyres of finite grip.

    Action Space:
        ``Discrete(len(nudges))``: action i adds ``nudges[i]`` degrees to the steering φ
        (default [-4, -1, 1, 4]°), which is then clamped to the lock. Anything but an integer
        in range (a bool, a float, a string, −1) is a one-line ``ValueError``.

    Observation Space:
        ``Box`` float64, shape (2,):

        | index | variable | unit | range |
        |---|---|---|---|
        | 0 | φ, front-wheel steering angle (left positive) | ° | [−lock, lock] |
        | 1 | Ψ, caravan heading − car heading | ° | [−180, 180] |

        ``observation="thesis"``: the same scaled to [−1, 1], (φ/lock, Ψ/180°) (``"raw"``, the
        default, is in degrees).

    Rewards:
        0 per step; −1 at jack-knife (``info["reward_terms"]["jack-knife"]``) and when the physics
        diverges (``info["reward_terms"]["diverged"]``).

    Starting State:
        ``options={"start": {"phi": φ, "psi": Ψ}}`` in degrees (or a pair); ``options={"start": k}``
        the k-th of ``starts`` (a :class:`~sim.gym.distributions.StartGrid`). Without a start
        option: a draw from ``starts`` with ``self.np_random`` (seeded by ``reset(seed=…)``), or
        (3°, 2°), the thesis's learning start, when ``starts`` is None.
        The rig starts at the origin heading +x. ``options={"record": False}`` leaves the
        snapshot and poses out of ``info`` for that episode (learning runs skip them for the
        episodes they do not animate; about 15 µs a step). φ and Ψ must be finite numbers in
        [−180°, 180°] (φ then clamps to the lock); otherwise a one-line ``ValueError`` naming the key.

    Episode End:
        Terminated when |Ψ| > the rig's jack-knife limit ("jack-knife", reward −1) or when the
        ``tyre`` model's physics diverges ("physics diverged": a non-finite state, an exploding
        velocity or the hitch drifting apart; reward −1, as a jack-knife: a failure is never
        better than a crash); truncated after ``max_steps``.
        A step after the end (or before the first reset) raises Gymnasium's ``ResetNeeded``.
        On ``tyre``, ``info["tyre"]`` and the snapshot's ``extra`` hold the slip angles, skids
        and axle velocities (:meth:`TyreCaravanRig.readings`).

    Arguments:
        rig: the rig spec (its ``tyre`` table for ``model="tyre"``). model: ``"physics"``,
        ``"kinematic"`` or ``"tyre"``. nudges: Δφ values [°].
        max_steps: step limit (truncation). describe: optional obs → cell text for snapshots.
        render_mode: None, ``"rgb_array"`` (``render()`` returns the film frame of the latest step,
        follow camera) or ``"human"`` (a pygame window; InputError without a display).
        observation: ``"raw"`` (degrees) or ``"thesis"`` (scaled to [−1, 1]). starts: the start
        distribution of reset without a start option (None: the learning start (3°, 2°)).
        randomise: per-episode physics (:class:`~sim.gym.distributions.PhysicsRanges` over ``mu``,
        ``speed`` q [m/s], ``mass`` (the caravan's) [kg], ``stiffness`` (a factor on the three
        axles' cornering stiffness); ``mu`` and ``stiffness`` on ``tyre`` only), drawn after the
        start with ``self.np_random``; the rig is rebuilt with them and ``info["physics"]`` of
        reset holds the episode's values (absent without ``randomise``).

    Attribute ``watch``: a function given every reset's and step's snapshot, recorded or not
    (``--watch`` feeds a live window with it); it changes nothing else. The env pickles as its
    settings: an unpickled env rebuilds its rig and needs a ``reset()`` before its next step.
    """

    metadata = {"render_modes": ["rgb_array", "human"], "render_fps": 10}

    def __init__(self, rig: RigSpec, *, model: Model = "physics", nudges: Sequence[float] = (-4, -1, 1, 4),
                 max_steps: int = 150, describe: Any = None, render_mode: str | None = None,
                 observation: str = "raw", starts: StartGrid | None = None,
                 randomise: PhysicsRanges | None = None) -> None:
        if model not in MODELS:
            raise ValueError(f"model must be one of {MODELS}, got {model!r}")
        self.nominal_rig, self.randomise = rig, randomise
        if randomise is not None:
            _check_randomise(rig, model, randomise)
        if observation not in ("raw", "thesis"):
            raise ValueError(f"observation must be one of raw, thesis, got {observation!r}")
        self.observation_kind, self.starts = observation, starts
        self.rig_spec, self.model, self.max_steps = rig, model, int(max_steps)
        self.nudges = tuple(float(n) for n in nudges)
        self.labels = tuple(f"{n:+g}°" for n in self.nudges)
        self.rig: CaravanRig | KinematicRig | TyreCaravanRig = self._build()
        self.describe = describe
        self.action_space = gym.spaces.Discrete(len(self.nudges))
        scale = np.array([rig.lock, 180.0])
        self._scale = scale if observation == "thesis" else None
        self.observation_space = (
            gym.spaces.Box(low=-scale, high=scale, dtype=np.float64) if self._scale is None
            else gym.spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float64))
        self._limit = math.radians(rig.jackknife)
        self.steps = 0
        self.phi = 0.0  # [°] steering, the env's own record (the rig holds it in radians)
        self.record_default = True  # record snapshots when reset's options do not say
        self.record = True
        self.watch: Callable[[Snapshot], None] | None = None  # gets every step's snapshot (a live window)
        self.order = EpisodeOrder()
        self.render_mode, self.view = render_mode, None
        self.metadata = {**self.metadata, "render_fps": 1.0 / rig.dt}  # one frame a decision step
        if render_mode is not None:
            from sim.render.env_view import EnvView

            self.view = EnvView(self.scene(), render_mode, fps=1.0 / rig.dt, camera="follow")

    def _build(self) -> CaravanRig | KinematicRig | TyreCaravanRig:
        rig, model = self.rig_spec, self.model
        return (CaravanRig(rig) if model == "physics" else KinematicRig(rig) if model == "kinematic"
                else TyreCaravanRig(rig, rig.tyre))

    def __getstate__(self) -> dict[str, Any]:
        """Settings and counters; the rig (pymunk), the window and ``watch`` stay out."""
        state = packed(self.__dict__, ("rig", "view", "watch"))
        state["render_mode"] = None
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        """Rebuild the rig; the episode is closed (``reset()`` first)."""
        self.__dict__.update(unpacked(state))
        self.view, self.watch, self.rig, self.order = None, None, self._build(), EpisodeOrder()

    def reset(self, *, seed: int | None = None, options: Mapping[str, Any] | None = None):
        """Put the rig at the start (φ, Ψ) [°] of ``options["start"]``, else a draw from ``starts``."""
        super().reset(seed=seed)
        given = (options or {}).get("start")
        index: int | None = None
        if self.starts is not None and given is None:
            index = int(self.np_random.integers(len(self.starts.starts)))
            options = {**(options or {}), "start": self.starts.starts[index]}
        elif self.starts is not None and (type(given) is int or isinstance(given, np.integer)):
            index = int(given)
            options = {**(options or {}), "start": self.starts.pick(given)}
        phi, psi = start_of(options)
        self.phi = min(self.rig_spec.lock, max(-self.rig_spec.lock, phi))
        if self.randomise is not None:
            self.rig_spec = randomised(self.nominal_rig, self.randomise.draw(self.np_random))
            self.rig = self._build()
        self.rig.reset(math.radians(self.phi), math.radians(psi))
        self.steps = 0
        self.record = bool((options or {}).get("record", self.record_default))
        self.order.started()
        raw = np.array((self.phi, math.degrees(self.rig.psi)))
        info = self._info(raw, "", 0.0, "")
        obs = raw if self._scale is None else np.clip(raw / self._scale, -1.0, 1.0)
        info["start"] = {"phi": phi, "psi": psi}
        if index is not None:
            info["start_index"] = index
        if self.randomise is not None:
            t = self.rig_spec.tyre
            info["physics"] = {"speed": self.rig_spec.speed, "mass": self.rig_spec.caravan_mass}
            if self.model == "tyre":
                info["physics"].update(mu=t.mu, front_stiffness=t.front_stiffness,
                                       rear_stiffness=t.rear_stiffness, caravan_stiffness=t.caravan_stiffness)
        return obs, info

    def step(self, action: int):
        """Nudge the steering, drive Δt, read (φ, Ψ)."""
        if not self.order.open:
            self.order.check()  # ResetNeeded
        a = action if type(action) is int and 0 <= action < len(self.nudges) else action_index(
            action, len(self.nudges))
        rig, lock = self.rig, self.rig_spec.lock
        self.phi = phi = min(lock, max(-lock, self.phi + self.nudges[a]))  # kept in degrees: cell edges exact
        rig.step(math.radians(phi))
        self.steps += 1
        psi = rig.psi  # read once: the termination test and the observation share it
        diverged = rig.diverged
        jackknife = not diverged and abs(psi) > self._limit
        terminated = diverged or jackknife
        reward = -1.0 if jackknife or diverged else 0.0
        truncated = not terminated and self.steps >= self.max_steps
        outcome = DIVERGED if diverged else "jack-knife" if jackknife else "truncated" if truncated else ""
        if terminated or truncated:
            self.order.stepped(terminated, truncated)
        obs = np.array((phi, math.degrees(psi)))
        info = self._info(obs, self.labels[a], reward, outcome)
        if self._scale is not None:
            obs = np.clip(obs / self._scale, -1.0, 1.0)
        return obs, reward, terminated, truncated, info

    def observation(self) -> np.ndarray:
        """The current (φ, Ψ) [°] (after an episode: its final state)."""
        return self._obs()

    def _obs(self) -> np.ndarray:
        raw = np.array((self.phi, math.degrees(self.rig.psi)))
        return raw if self._scale is None else np.clip(raw / self._scale, -1.0, 1.0)

    def _info(self, obs: np.ndarray, action: str, reward: float, outcome: str) -> dict[str, Any]:
        info: dict[str, Any]
        terms = {"jack-knife": -1.0 if outcome == "jack-knife" else 0.0,
                 "diverged": -1.0 if outcome == DIVERGED else 0.0}
        if self.record or self.watch is not None or self.view is not None:
            poses = self.rig.poses()
            phi, psi = float(obs[0]), float(obs[1])
            extra = self.rig.readings() if isinstance(self.rig, TyreCaravanRig) else {}
            snap = Snapshot(step=self.steps, time=self.rig.time, poses=poses, steer=self.rig.phi,
                            state=(("φ", phi, "°"), ("Ψ", psi, "°")), action=action, reward=reward,
                            outcome=outcome, cell=self.describe(obs) if self.describe else "",
                            extra=extra)
            if self.watch is not None:
                self.watch(snap)
            if self.view is not None:
                self.view.add(snap, first=self.steps == 0)
        if self.record:
            info = {"snapshot": snap, "poses": poses, "reward_terms": terms,
                    "slip": self.rig.slip()}
            if extra:
                info["tyre"] = extra
        else:
            info = {"reward_terms": terms}
        if outcome:
            info["outcome"] = outcome
        return info

    def scene(self) -> Scene:
        """The scene of this rig (outlines to scale, a ground grid), for rendering."""
        return scene(self.rig_spec, self.max_steps)

    def render(self) -> np.ndarray | None:
        """The latest step's frame (``rgb_array``), or draw it in the window (``human``)."""
        from sim.render.env_view import render_view

        return render_view(self.view, self.render_mode)

    def close(self) -> None:
        """Close the human window, if any."""
        if self.view is not None:
            self.view.close()


def randomised(rig: RigSpec, drawn: Mapping[str, float]) -> RigSpec:
    """``rig`` with one episode's draws: q, the caravan's mass (a set tyre moment scaled), μ, stiffness."""
    t = rig.tyre
    tyre: dict[str, Any] = {}
    if "mu" in drawn:
        tyre["mu"] = drawn["mu"]
    if "stiffness" in drawn:
        k = drawn["stiffness"]
        tyre.update(front_stiffness=t.front_stiffness * k, rear_stiffness=t.rear_stiffness * k,
                    caravan_stiffness=t.caravan_stiffness * k)
    out: dict[str, Any] = {}
    if "speed" in drawn:
        out["speed"] = drawn["speed"]
    if "mass" in drawn:
        out["caravan_mass"] = drawn["mass"]
        if t.caravan_moment:
            tyre["caravan_moment"] = t.caravan_moment * drawn["mass"] / rig.caravan_mass
    return replace(rig, tyre=replace(t, **tyre), **out) if tyre else replace(rig, **out)


def _check_randomise(rig: RigSpec, model: str, randomise: PhysicsRanges) -> None:
    """ValueError (one line) for a key the model ignores or a range end the rig refuses."""
    ignored = sorted(set(randomise.ranges) & {"mu", "stiffness"}) if model != "tyre" else []
    if ignored:
        raise ValueError(f"randomise: {', '.join(ignored)} act on the tyre model only (model = {model!r})")
    for key, (lo, hi) in randomise.ranges.items():
        for end in (lo, hi):
            for field, problem in randomised(rig, {key: end}).problems():
                raise ValueError(f"randomise.{key}: at {end:g}, the rig's {field} {problem}")


def start_of(options: Mapping[str, Any] | None) -> tuple[float, float]:
    """(φ, Ψ) [°] from reset options: ``{"start": {"phi":, "psi":}}`` or ``{"start": (φ, Ψ)}``."""
    start = (options or {}).get("start")
    if start is None:
        return DEFAULT_START
    if isinstance(start, Mapping):
        unknown = sorted(map(str, set(start) - {"phi", "psi"}))
        if unknown:
            raise ValueError(f"reset options: start takes phi and psi, got {shown(unknown)}")
        phi, psi = start.get("phi", DEFAULT_START[0]), start.get("psi", DEFAULT_START[1])
    elif isinstance(start, Sequence | np.ndarray) and not isinstance(start, str | bytes) and len(start) == 2:
        phi, psi = start
    else:
        raise ValueError(f"reset options: start must be {{'phi': φ, 'psi': Ψ}} or a pair (φ, Ψ) [°], "
                         f"got {shown(start)}")
    return start_value(phi, "start.phi", -180.0, 180.0), start_value(psi, "start.psi", -180.0, 180.0)


def outlines(rig: RigSpec) -> tuple[BodyOutline, BodyOutline]:
    """Car (frame at the rear axle A) and caravan (frame at the tow ball B), to scale [m]."""
    wl, ww = 0.7, 0.25  # wheel outline [m]
    track = rig.car_width / 2 - ww
    car = BodyOutline(
        name="car", length=rig.car_length, width=rig.car_width,
        centre=(rig.car_length / 2 - rig.car_rear_overhang, 0.0),
        wheels=((0.0, track), (0.0, -track), (rig.wheelbase, track), (rig.wheelbase, -track)),
        steered=(2, 3), wheel_length=wl, wheel_width=ww, hitch=(-rig.hitch_offset, 0.0))
    vtrack = rig.caravan_width / 2 - ww
    van = BodyOutline(
        name="caravan", length=rig.caravan_body_length, width=rig.caravan_width,
        centre=(-(rig.drawbar + rig.caravan_body_length / 2), 0.0),
        wheels=((-rig.caravan_length, vtrack), (-rig.caravan_length, -vtrack)),
        wheel_length=wl, wheel_width=ww, hitch=(0.0, 0.0))
    return car, van


def scene(rig: RigSpec, max_steps: int = 150) -> Scene:
    """Scene for ``max_steps`` reversing steps from the origin: outlines, start line, 5 m grid."""
    reach = abs(rig.speed) * rig.dt * max_steps + rig.hitch_offset + rig.drawbar + rig.caravan_body_length
    front = rig.car_length - rig.car_rear_overhang + 1.0
    sign = -1.0 if rig.speed < 0 else 1.0
    x0, x1 = sorted((sign * reach, -sign * front))
    half = max(0.45 * (x1 - x0), 6.0)
    y0, y1 = -half, half
    lines = [Line((0.0, y0), (0.0, y1), "start")]
    step = 5.0
    for k in range(math.ceil(x0 / step), math.floor(x1 / step) + 1):
        if k:
            lines.append(Line((k * step, y0), (k * step, y1), "grid"))
    for k in range(math.ceil(y0 / step), math.floor(y1 / step) + 1):
        lines.append(Line((x0, k * step), (x1, k * step), "grid"))
    return Scene(name=rig.name, kerbs=(), lines=tuple(lines), bodies=outlines(rig), bounds=(x0, y0, x1, y1),
                 hitch_limit=math.radians(rig.jackknife))
