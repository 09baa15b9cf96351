"""The kerb-avoiding racing car as a Gymnasium env (thesis 5.1–5.2)."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import gymnasium as gym
import numpy as np

from sim.dynamics.tyre import RaceTyres
from sim.gym.checks import EpisodeOrder, action_index, shown, start_value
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

    Observation Space:
        ``Box(2,)`` float64:

        | index | name | unit | range |
        |---|---|---|---|
        | 0 | d: distance to the left kerb | [m] | [0, W] on track |
        | 1 | v: velocity away from the left kerb | [m/s] | [−V, V] |

    Rewards:
        −1 on touching a kerb (off track), +1 on crossing the finish line, 0 otherwise;
        ``info["reward_terms"]`` holds the two parts.

    Starting State:
        ``options={"start": {"s": 0.1, "d": 0.25, "v": 0.64}}``: arc length along the track [m],
        distance to the left kerb [m], and either v [m/s] or ``angle`` [°] between the heading
        and the left kerb's inward normal (90° = along the track). Default ``DEFAULT_START``
        (the thesis listing: d = 0.25, α = 50°, 0.1 m past the start line).
        ``options={"record": False}`` leaves the snapshot, pose, piece and s out of ``info`` for
        that episode (learning skips them for the episodes it does not keep); the default is
        the attribute ``record_default`` (True). A start value that is not a finite number in
        range (s in [0, length], d in the observation's range, |v| ≤ 100 m/s, |angle| ≤ 360°)
        is a one-line ``ValueError`` naming the key.

    Episode End:
        Terminated on touching a kerb or the start line ("off track") or crossing the finish
        ("finish"), or on ``tyre`` when the physics diverges ("physics diverged", reward 0);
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
        (a pygame window; InputError without a display), see :mod:`sim.render.env_view`.

    Attribute ``watch``: a function given every reset's and step's snapshot (``--watch`` feeds a
    live window with it); it changes nothing else.
    """

    metadata = {"render_modes": ["rgb_array", "human"], "render_fps": 10}

    def __init__(self, track: Track, car: CarSettings | None = None, *, model: str = "physics",
                 tyres: RaceTyres | None = None, actions: Sequence[float] = (-20.0, 0.0, 20.0),
                 max_steps: int = 120, start: Mapping[str, float] | None = None,
                 describe: Callable[[np.ndarray], str] | None = None, render_mode: str | None = None,
                 controls: Sequence[Control] | None = None) -> None:
        if model not in MODELS:
            raise ValueError(f"model must be one of {', '.join(MODELS)}, got {model!r}")
        self.track, self.car, self.model = track, car or CarSettings(), model
        self.render_mode, self.view = render_mode, None
        self.metadata = {**self.metadata, "render_fps": 1.0 / self.car.dt}  # one frame a decision step
        self.world: RaceWorld | KinematicRaceWorld = (
            RaceWorld(track, self.car) if model == "physics" else KinematicRaceWorld(track, self.car)
            if model == "kinematic" else TyreRaceWorld(track, self.car, tyres or RaceTyres())
            if controls is None else GameRaceWorld(track, self.car, tyres or RaceTyres(), tuple(controls)))
        self.actions = tuple(float(a) for a in actions)
        self.game = isinstance(self.world, GameRaceWorld)
        self.controls = tuple(controls or ())
        if self.game and len(tuple(controls or ())) != len(self.actions):
            raise ValueError(f"controls: one per nudge ({len(self.actions)}), got "
                             f"{len(tuple(controls or ()))}")
        if render_mode is not None:
            from sim.render.env_view import EnvView

            self.view = EnvView(self.scene(), render_mode, fps=1.0 / self.car.dt)
        self.max_steps = max_steps
        self.default_start = dict(start or DEFAULT_START)
        self.describe = describe
        v = self.car.speed
        self.d_range = (-track.width, 4 * track.width + 1.0)
        self.observation_space = gym.spaces.Box(np.array([self.d_range[0], -v]),
                                                np.array([self.d_range[1], v]), dtype=np.float64)
        self.action_space = gym.spaces.Discrete(len(self.actions))
        self.steps = 0
        self.outcome = ""
        self.record_default = True  # record snapshots when reset's options do not say
        self.record = True
        self.watch: Callable[[Snapshot], None] | None = None  # gets every snapshot (a live window)
        self.order = EpisodeOrder()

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

    def _obs(self) -> np.ndarray:
        d, v = self.world.state()
        d = min(self.d_range[1], max(self.d_range[0], d))
        return np.array([d, min(self.car.speed, max(-self.car.speed, v))], dtype=np.float64)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Put the car at the start (options["start"]); the world is not rebuilt."""
        super().reset(seed=seed)
        start = (options or {}).get("start") or self.default_start
        if not isinstance(start, Mapping):
            raise ValueError(f"reset options: start must be a mapping of s, d and v or angle, "
                             f"got {shown(start)}")
        point, heading = self.start_pose(start)
        self.world.reset(point, heading)
        self.steps, self.outcome = 0, ""
        self.record = bool((options or {}).get("record", self.record_default))
        self.order.started()
        obs = self._obs()
        return obs, self._info(obs, "", 0.0, {"off_track": 0.0, "finish": 0.0})

    def step(self, action: int):
        """One decision step: move Δt, turn by the nudge, read (d, v)."""
        self.order.check()
        action = action_index(action, len(self.actions))
        turn = self.actions[action]
        world = self.world
        if isinstance(world, GameRaceWorld):
            event = world.act(action)
        else:
            event = world.advance(math.radians(turn))
        self.steps += 1
        terms = {"off_track": -1.0 if event == "off track" else 0.0,
                 "finish": 1.0 if event == "finish" else 0.0}
        reward = terms["off_track"] + terms["finish"]
        terminated = bool(event)
        truncated = not terminated and self.steps >= self.max_steps
        self.outcome = event if terminated else ("truncated" if truncated else "")
        self.order.stepped(terminated, truncated)
        obs = self._obs()
        label = self._game_label(int(action)) if self.game else f"{turn:+g}°"
        return obs, reward, terminated, truncated, self._info(obs, label, reward, terms)

    def _game_label(self, action: int) -> str:
        """``δ* +9.9°, hold``: the game car's action as a film shows it."""
        steer, command = self.controls[action]
        how = command if isinstance(command, str) else f"{command:+g}"
        return f"δ* {math.degrees(steer):+.3g}°, {how}"

    def _info(self, obs: np.ndarray, action: str, reward: float, terms: dict) -> dict[str, Any]:
        if not self.record and self.watch is None and self.view is None:
            return {"reward_terms": terms, "outcome": self.outcome}
        x, y = self.world.position
        where = self.track.locate((x, y))
        snap = Snapshot(
            step=self.steps, time=self.steps * self.car.dt, poses=(Pose(x, y, self.world.heading),),
            state=(("d", float(obs[0]), "m"), ("v", float(obs[1]), "m/s")), action=action,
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
        return world.readings() if isinstance(world, TyreRaceWorld | GameRaceWorld) else {}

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
