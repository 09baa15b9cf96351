"""The kerb-avoiding racing car as a Gymnasium env (thesis 5.1–5.2)."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import replace
from typing import Any

import gymnasium as gym
import numpy as np

from sim.dynamics.tyre import DIVERGED, RaceTyres
from sim.gym.checks import EpisodeOrder, action_index, shown, start_value
from sim.gym.distributions import PhysicsRanges, StartGrid, StartRanges
from sim.gym.observations import KINDS as OBSERVATIONS
from sim.gym.observations import LOOKAHEAD, Scales, curvature, scaled
from sim.gym.observations import space as observation_space
from sim.gym.pickling import packed, unpacked
from sim.race.game_physics import Control, GameRaceWorld
from sim.race.kinematic import KinematicRaceWorld
from sim.race.physics import CarSettings, RaceWorld
from sim.race.spec import RaceExperimentSpec
from sim.race.tyre_physics import TyreRaceWorld
from sim.snapshot import BodyOutline, Line, Pose, Scene, Snapshot
from sim.track.track import Track

MODELS: tuple[str, ...] = ("physics", "kinematic", "tyre")
# [m/s] most |v| of a start: the experiment file's speed bound (v clamps to ±V)
MAX_START_SPEED: float = next(f.metadata["le"] for f in dataclasses.fields(RaceExperimentSpec)
                              if f.name == "speed")

DEFAULT_START = {"s": 0.1, "d": 0.25, "angle": 50.0}
_TYRE_WORLDS = (TyreRaceWorld, GameRaceWorld)  # the worlds with tyre readings (a tuple: no union per step)


class RaceEnv(gym.Env):
    """Kerb-avoiding racing car on a segment-built pymunk track.

    Description:
        A point-vector car (a small disc) drives at constant speed V along its heading α.
        Each decision step it moves V·Δt along α (5.2.1), then turns α by the chosen nudge
        Δα (5.2.2). It sees only d, its distance to the left kerb, and v, its velocity away
        from that kerb (5.2.4–5.2.6), both read from the world. Models: ``"physics"`` (the
        pymunk world of sensors, :mod:`sim.race.physics`), ``"kinematic"`` (the same car on
        the exact geometry without an engine, :mod:`sim.race.kinematic`), ``"tyre"`` (a small
        dynamic car on tyres of finite grip whose steering follows the nudges,
        :mod:`sim.race.tyre_physics`). On ``tyre`` with ``controls`` (the experiment's default)
        the car is the game car of :mod:`sim.race.game_physics`: action i is a steering target
        and a longitudinal command, and (d, v) are read from the car's own motion.

    Action Space:
        ``Discrete(len(actions))``: index into the nudge set, default {−20°, 0°, +20°};
        positive turns anticlockwise. Anything but an integer in range (a bool, a float, a
        string, −1) is a one-line ``ValueError`` (:func:`sim.gym.checks.action_index`).
        ``continuous=True`` (the game car only): ``Box([−1, −1], [1, 1])`` float32, (steering
        target δ* = a₀·lock, longitudinal command c = a₁: > 0 throttle, 0 coast, < 0 brake, as
        fractions of the drive and brake limits); a value outside the box is a ``ValueError``.

    Observation Space:
        ``observation="raw"`` (the default): ``Box(2,)`` float64,

        | index | name | unit | range |
        |---|---|---|---|
        | 0 | d: distance to the left kerb | [m] | [0, W] on track; the Box: [−W, 4·W + 1] |
        | 1 | v: velocity away from the left kerb | [m/s] | [−V, V] (clipped) |

        The Box's d bounds are the nearest-point query's reach (d is clipped to it). ``"thesis"``,
        ``"state"`` and ``"lookahead"``: the same (d, v), the car's own state, and its state
        with curvature ahead, each scaled to [−1, 1] (:mod:`sim.gym.observations` states the
        bounds and why they hold).

    Rewards:
        −1 on touching a kerb (off track) or when the physics diverges (a failure, never
        better than a crash), +1 on crossing the finish line, 0 otherwise;
        ``info["reward_terms"]`` holds the three parts.

    Starting State:
        ``options={"start": {"s": 0.1, "d": 0.25, "v": 0.64}}``: arc length along the track [m],
        distance to the left kerb [m], and either v [m/s] or ``angle`` [°] between the heading
        and the left kerb's inward normal (90° = along the track). ``options={"start": k}``: the
        k-th start of ``starts`` (a :class:`~sim.gym.distributions.StartGrid`). Without a start
        option, a start drawn from ``starts`` with ``self.np_random`` (``reset(seed=…)`` seeds it;
        :mod:`sim.gym.distributions`), or ``start`` when ``starts`` is None (default
        ``DEFAULT_START``, the thesis listing: d = 0.25, α = 50°, 0.1 m past the start line).
        ``options={"record": False}`` leaves the snapshot, pose, piece and s out of ``info`` for
        that episode; the default is the attribute ``record_default`` (True here; ``gym.make``
        sets it from its ``record`` keyword, default False). A start value that is not a finite
        number in range (s in [0, length], d in the observation's range, |v| ≤ 100 m/s,
        |angle| ≤ 360°) is a one-line ``ValueError`` naming the key. ``randomise``: per-episode
        μ, V, mass and stiffness (:class:`~sim.gym.distributions.PhysicsRanges`), drawn after the
        start with ``self.np_random``; ``info["physics"]`` of reset holds the episode's values.

    Episode End:
        Terminated on touching a kerb or the start line ("off track") or crossing the finish
        ("finish"), or on ``tyre`` when the physics diverges ("physics diverged", reward −1);
        truncated after ``max_steps`` decision steps ("truncated"). A step after the end (or
        before the first reset) raises Gymnasium's ``ResetNeeded``. On ``tyre`` the snapshot's
        ``extra`` holds the slip angles, skids and velocity (:meth:`TyreRaceWorld.readings`).

    Arguments:
        track: geometry; car: speed, Δt, substeps, radius; model: ``"physics"``, ``"kinematic"``
        or ``"tyre"``; tyres: the tyre car (default :class:`RaceTyres`); actions: nudges [°];
        controls: on ``tyre``, the game car's actions (δ* [rad], command), one per nudge
        (:mod:`sim.race.game_physics`; None: the nudges drive the thesis's heading profile);
        max_steps: step limit; start: default start; describe: maps an observation to its
        aggregation cell's description for the snapshot overlay; render_mode: None,
        ``"rgb_array"`` (``render()`` returns the film frame of the latest step) or ``"human"``
        (a pygame window; InputError without a display), see :mod:`sim.render.env_view`;
        observation, continuous, starts, randomise: as above.

    Attribute ``watch``: a function given every reset's and step's snapshot (``--watch`` feeds a
    live window with it); it changes nothing else. The env pickles as its settings and episode
    counters: an unpickled env rebuilds its world and needs a ``reset()`` before its next step.
    """

    metadata = {"render_modes": ["rgb_array", "human"], "render_fps": 10}

    def __init__(self, track: Track, car: CarSettings | None = None, *, model: str = "physics",
                 tyres: RaceTyres | None = None, actions: Sequence[float] = (-20.0, 0.0, 20.0),
                 max_steps: int = 120, start: Mapping[str, float] | None = None,
                 describe: Callable[[np.ndarray], str] | None = None, render_mode: str | None = None,
                 controls: Sequence[Control] | None = None, observation: str = "raw",
                 continuous: bool = False, starts: StartGrid | StartRanges | None = None,
                 randomise: PhysicsRanges | None = None) -> None:
        if model not in MODELS:
            raise ValueError(f"model must be one of {', '.join(MODELS)}, got {model!r}")
        if observation not in OBSERVATIONS:
            raise ValueError(f"observation must be one of {', '.join(OBSERVATIONS)}, got {observation!r}")
        self.track, self.car, self.model = track, car or CarSettings(), model
        self.nominal_car, self.tyres = self.car, tyres or RaceTyres()
        self.render_mode, self.view = render_mode, None
        self.metadata = {**self.metadata, "render_fps": 1.0 / self.car.dt}  # one frame a decision step
        self.controls = tuple(controls) if controls is not None else None
        self.actions = tuple(float(a) for a in actions)
        self.randomise = randomise
        if randomise is not None and model != "tyre" and set(randomise.ranges) - {"speed"}:
            raise ValueError(f"randomise: {', '.join(sorted(set(randomise.ranges) - {'speed'}))} act on the "
                             f"tyre model only (model = {model!r})")
        self.world: RaceWorld | KinematicRaceWorld = self._build(self.car, self.tyres)
        if randomise is not None and "speed" in randomise.ranges:  # the fastest car must build too
            self._build(replace(self.car, speed=randomise.ranges["speed"][1]), self.tyres)
        self.game = isinstance(self.world, GameRaceWorld)
        if self.game and len(self.controls or ()) != len(self.actions):
            raise ValueError(f"controls: one per nudge ({len(self.actions)}), got {len(self.controls or ())}")
        self.continuous = bool(continuous)
        if self.continuous and not self.game:
            raise ValueError("continuous actions drive the game car only (model 'tyre' with controls)")
        if render_mode is not None:
            from sim.render.env_view import EnvView

            self.view = EnvView(self.scene(), render_mode, fps=1.0 / self.car.dt)
        self.max_steps = max_steps
        self.default_start = dict(start or DEFAULT_START)
        self.starts = starts
        self.describe = describe
        self.observation_kind = observation
        top = randomise.highest("speed", self.car.speed) if randomise else self.car.speed
        self.v_bound = top
        self.d_range = (-track.width, 4 * track.width + 1.0)
        lock = math.radians(self.tyres.lock)
        nudge = math.radians(max(abs(a) for a in self.actions)) or 1.0
        self.scales = Scales(track.width, top, 2 * top * math.tan(lock) / self.tyres.wheelbase
                             if self.model == "tyre" else nudge / self.car.dt,
                             lock if self.model == "tyre" else nudge)
        self.observation_space = observation_space(observation, (self.d_range[0], -top),
                                                   (self.d_range[1], top))
        self.action_space: gym.spaces.Space = (
            gym.spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32) if self.continuous
            else gym.spaces.Discrete(len(self.actions)))
        self.steps = 0
        self.outcome = ""
        self.record_default = True  # record snapshots when reset's options do not say
        self.record = True
        self.watch: Callable[[Snapshot], None] | None = None  # gets every snapshot (a live window)
        self.order = EpisodeOrder()
        self.physics = self._physics_of(self.car, self.tyres)
        self.episode_tyres = self.tyres
        self._turn = 0.0  # [rad] the point car's last nudge (its yaw rate and steering reading)
        self._labels: dict[Control, tuple[Control, str]] = {}  # _game_label's texts of the discrete controls

    def _build(self, car: CarSettings, tyres: RaceTyres) -> RaceWorld | KinematicRaceWorld:
        """The world of the model with ``car`` and ``tyres`` (rebuilt per episode when randomised)."""
        if self.model == "physics":
            return RaceWorld(self.track, car)
        if self.model == "kinematic":
            return KinematicRaceWorld(self.track, car)
        if self.controls is None:
            return TyreRaceWorld(self.track, car, tyres)
        return GameRaceWorld(self.track, car, tyres, self.controls)

    def _physics_of(self, car: CarSettings, tyres: RaceTyres) -> dict[str, float]:
        """The episode's physics as ``info["physics"]`` reports it (μ, mass, stiffness: tyre model)."""
        out = {"speed": car.speed}
        if self.model == "tyre":
            out.update(mu=tyres.mu, mass=tyres.mass, front_stiffness=tyres.front_stiffness,
                       rear_stiffness=tyres.rear_stiffness)
        return out

    def _randomised(self) -> None:
        """Draw this episode's physics and rebuild the world with it."""
        assert self.randomise is not None
        drawn = self.randomise.draw(self.np_random)
        car, t = self.nominal_car, self.tyres
        if "speed" in drawn:
            car = replace(car, speed=drawn["speed"])
        changes: dict[str, Any] = {}
        if "mu" in drawn:
            changes["mu"] = drawn["mu"]
        if "mass" in drawn:
            changes.update(mass=drawn["mass"], moment=t.moment * drawn["mass"] / t.mass)
        if "stiffness" in drawn:
            changes.update(front_stiffness=t.front_stiffness * drawn["stiffness"],
                           rear_stiffness=t.rear_stiffness * drawn["stiffness"])
        tyres = replace(t, **changes)
        self.car, self.episode_tyres, self.world = car, tyres, self._build(car, tyres)
        self.physics = self._physics_of(car, tyres)

    def start_pose(self, start: Mapping[str, float]) -> tuple[tuple[float, float], float]:
        """Position [m] and heading [rad] of a start given as s, d and v or angle."""
        unknown = set(start) - {"s", "d", "v", "angle"}
        if unknown or "d" not in start or ("v" in start) == ("angle" in start):
            raise ValueError(f"start needs d and one of v, angle (and optionally s), got {sorted(start)}")
        s = start_value(start.get("s", self.default_start.get("s", 0.1)), "start.s", 0.0, self.track.length)
        d = start_value(start["d"], "start.d", *self.d_range)
        if "v" in start:
            v = start_value(start["v"], "start.v", -MAX_START_SPEED, MAX_START_SPEED)
            ratio = min(1.0, max(-1.0, v / self.car.speed))
            angle = math.acos(ratio)
        else:
            angle = math.radians(start_value(start["angle"], "start.angle", -360.0, 360.0))
        point = self.track.position(s, self.track.width / 2 - d)
        return point, self.track.normal_at(s) + angle

    def _thesis_obs(self) -> np.ndarray:
        d, v = self.world.state()
        d = min(self.d_range[1], max(self.d_range[0], d))
        return np.array([d, min(self.v_bound, max(-self.v_bound, v))], dtype=np.float64)

    def _obs(self) -> np.ndarray:
        kind = self.observation_kind
        if kind == "raw":
            return self._thesis_obs()
        if kind == "thesis":
            return scaled(kind, self.world.state(), self.scales)
        values, s = self.car_state()
        kappas = [curvature(self.track, s + k * self.track.width) for k in range(1, LOOKAHEAD + 1)] \
            if kind == "lookahead" else []
        return scaled(kind, values, self.scales, kappas)

    def car_state(self) -> tuple[tuple[float, ...], float]:
        """The car's own state, :data:`~sim.gym.observations.STATE_NAMES` unscaled, and its arc length s [m].

        d [m], v [m/s] as (d, v); u [m/s] the velocity along the track's heading at the car's
        nearest centre-line point; yaw rate r [rad/s]; steering δ [rad] (the point car: its last
        nudge); speed [m/s]; slip angles α_f, α_r [rad] (0 for the point car).
        """
        world = self.world
        d, v = world.state()
        x, y = world.position
        where = self.track.locate((x, y))
        theta = self.track.heading_at(where.s)
        if isinstance(world, GameRaceWorld | TyreRaceWorld):
            vx, vy = world.reference_velocity()
            slips = world.slip_angles()
            a_f, a_r = slips["front"], slips["rear"]
            if isinstance(world, GameRaceWorld):
                r, steer = world._motion[2], world.car_model.steer
            else:
                r, steer = world.body.angular_velocity, world.steer
        else:
            speed = self.car.speed
            vx, vy = speed * math.cos(world.heading), speed * math.sin(world.heading)
            r, steer, a_f, a_r = self._turn / self.car.dt, self._turn, 0.0, 0.0
        u = vx * math.cos(theta) + vy * math.sin(theta)
        return (d, v, u, r, steer, math.hypot(vx, vy), a_f, a_r), where.s

    def _start(self, options: Mapping[str, Any]) -> tuple[Mapping[str, Any], int | None]:
        """This episode's start and its index in the grid (None if not a grid start)."""
        given = options.get("start")
        if given is not None and not isinstance(given, Mapping):
            if isinstance(self.starts, StartGrid) and not isinstance(given, bool | str):
                return self.starts.pick(given), int(given)
            raise ValueError(f"reset options: start must be a mapping of s, d and v or angle"
                             f"{' or a start index' if isinstance(self.starts, StartGrid) else ''}, "
                             f"got {shown(given)}")
        if given:
            return given, None
        if self.starts is None:
            return self.default_start, None
        if isinstance(self.starts, StartGrid):
            k = int(self.np_random.integers(len(self.starts.starts)))
            return self.starts.starts[k], k
        return self.starts.draw(self.np_random), None

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Put the car at the start (options["start"], else a draw from ``starts``); rebuilt if randomised."""
        super().reset(seed=seed)
        options = options or {}
        start, index = self._start(options)
        if self.randomise is not None:
            self._randomised()
        point, heading = self.start_pose(start)
        self.world.reset(point, heading)
        self.steps, self.outcome, self._turn = 0, "", 0.0
        self.record = bool(options.get("record", self.record_default))
        self.order.started()
        obs = self._obs()
        info = self._info(obs, "", 0.0, {"off_track": 0.0, "finish": 0.0, "diverged": 0.0})
        info["physics"], info["start"] = dict(self.physics), dict(start)
        if index is not None:
            info["start_index"] = index
        return obs, info

    def step(self, action: Any):
        """One decision step: move Δt, turn by the nudge (or drive the game car's action), read the state."""
        if not self.order.open:
            self.order.check()  # ResetNeeded
        world = self.world
        label: Any
        if self.continuous:
            assert isinstance(world, GameRaceWorld)
            label = control = self._control(action)
            world.controls = (control,)  # the one action this step drives
            event = world.act(0)
        else:
            if not (type(action) is int and 0 <= action < len(self.actions)):
                action = action_index(action, len(self.actions))
            if isinstance(world, GameRaceWorld):
                event = world.act(action)
                label = world.controls[action]
            else:
                label = turn = self.actions[action]
                self._turn = radians = math.radians(turn)
                event = world.advance(radians)
        self.steps += 1
        off, finish, diverged = event == "off track", event == "finish", event == DIVERGED
        terms = {"off_track": -1.0 if off else 0.0, "finish": 1.0 if finish else 0.0,
                 "diverged": -1.0 if diverged else 0.0}
        reward = 1.0 if finish else -1.0 if off or diverged else 0.0
        terminated = bool(event)
        truncated = not terminated and self.steps >= self.max_steps
        self.outcome = event if terminated else ("truncated" if truncated else "")
        if terminated or truncated:
            self.order.stepped(terminated, truncated)
        obs = self._thesis_obs() if self.observation_kind == "raw" else self._obs()
        return obs, reward, terminated, truncated, self._info(obs, label, reward, terms)

    def _label(self, label: Any) -> str:
        """The film's action text: ``+20°`` (a nudge) or ``δ* +9.9°, hold`` (the game car's control)."""
        if isinstance(label, str):
            return label
        return self._game_label(label) if isinstance(label, tuple) else f"{label:+g}°"

    def _control(self, action: Any) -> Control:
        """A continuous action (a₀, a₁) ∈ [−1, 1]² as (δ* = a₀·lock [rad], command a₁); else ValueError."""
        try:
            a = np.asarray(action, dtype=np.float64)
        except (TypeError, ValueError):
            a = np.full(1, np.nan)
        if a.shape != (2,) or not np.all(np.isfinite(a)) or np.any(np.abs(a) > 1.0):
            raise ValueError(f"action must be 2 finite numbers in [-1, 1] (steering target, longitudinal "
                             f"command), got {shown(action)}")
        return math.radians(self.tyres.lock) * float(a[0]), float(a[1])

    def _game_label(self, control: Control) -> str:
        """``δ* +9.9°, hold``: the game car's action as a film shows it (a discrete action's remembered)."""
        hit = self._labels.get(control)
        if hit is not None and hit[0] is control:  # the very tuple (an equal one may be −0.0 for +0.0)
            return hit[1]
        steer, command = control
        how = command if isinstance(command, str) else f"{command:+.3g}"
        text = f"δ* {math.degrees(steer):+.3g}°, {how}"
        if not self.continuous:  # a few fixed controls (a continuous action is a new tuple each step)
            self._labels[control] = (control, text)
        return text

    def _info(self, obs: np.ndarray, action: Any, reward: float, terms: dict) -> dict[str, Any]:
        if not self.record and self.watch is None and self.view is None:
            return {"reward_terms": terms, "outcome": self.outcome}
        action = self._label(action)  # formatted only for a snapshot
        x, y = self.world.position
        where = self.track.locate((x, y))
        d, v = self._thesis_obs() if self.observation_kind != "raw" else obs
        snap = Snapshot(
            step=self.steps, time=self.steps * self.car.dt, poses=(Pose(x, y, self.world.heading),),
            state=(("d", float(d), "m"), ("v", float(v), "m/s")), action=action,
            reward=reward, outcome=self.outcome, cell=self.describe(obs) if self.describe else "",
            extra={"s": where.s, "lateral": where.lateral, "piece": float(where.piece), **self._tyre()})
        if self.watch is not None:
            self.watch(snap)
        if self.view is not None:
            self.view.add(snap, first=self.steps == 0)
        return {"pose": (x, y, self.world.heading), "piece": where.piece, "s": where.s,
                "reward_terms": terms, "snapshot": snap, "outcome": self.outcome}

    def _tyre(self) -> dict[str, float]:
        world = self.world
        return world.readings() if isinstance(world, _TYRE_WORLDS) else {}

    def __getstate__(self) -> dict[str, Any]:
        """Settings and counters; the world (pymunk), the window and ``watch`` stay out."""
        state = packed(self.__dict__, ("world", "view", "watch"))
        state["render_mode"] = None
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        """Rebuild the world; the episode is closed (``reset()`` first)."""
        self.__dict__.update(unpacked(state))
        self.view, self.watch = None, None
        self.world = self._build(self.car, self.episode_tyres)
        self.order = EpisodeOrder()

    def scene(self) -> Scene:
        """Kerbs (left first), start/finish lines and the car's outline (:func:`scene`; a game car's box)."""
        world = self.world
        box = (world.tyre.length, world.tyre.width) if isinstance(world, GameRaceWorld) else None
        return scene(self.track, self.car, box)

    def render(self) -> np.ndarray | None:
        """The latest step's frame (``rgb_array``), or draw it in the window (``human``)."""
        from sim.render.env_view import render_view

        return render_view(self.view, self.render_mode)

    def close(self) -> None:
        """Close the human window, if any."""
        if self.view is not None:
            self.view.close()


def scene(track: Track, car: CarSettings, box: tuple[float, float] | None = None) -> Scene:
    """Kerbs (left first), start/finish lines and a point-car outline of ``track`` (no physics built).

    ``box``: (length, width) [m] of the game car's collision box, drawn instead of the point car.
    """
    t = track
    lines = []
    for s, kind in ((0.0, "start"), (t.length, "finish")):
        if t.closed and kind == "start":
            continue
        lines.append(Line(t.position(s, t.width / 2), t.position(s, -t.width / 2), kind))
    drawn = max(car.radius, t.width / 25)
    outline = (BodyOutline(name="car", length=0.0, width=0.0, radius=drawn) if box is None
               else BodyOutline(name="car", length=box[0], width=box[1]))
    return Scene(name=t.name, kerbs=(tuple(t.kerb("left")), tuple(t.kerb("right"))),
                 lines=tuple(lines), bodies=(outline,), bounds=t.bounds(margin=t.width / 2))
