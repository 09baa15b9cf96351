"""The lap task as a Gymnasium env: the game car driven round a closed circuit against the clock."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np

from sim.angles import wrap
from sim.dynamics.tyre import DIVERGED, G, RaceTyres
from sim.race.game_physics import Control, GameRaceWorld
from sim.race.lap.assist import Assist
from sim.race.physics import CarSettings
from sim.track.laptime import centre_curvature
from sim.track.pieces import Point
from sim.track.track import Track

OFF = "off track"
FINISH = "finish"
STALLED = "stalled"  # slower than the stall speed after the stall time: ends like a crash


class LapWorld(GameRaceWorld):
    """The race's game-car world without line sensors: the lap is timed from the centre-line station.

    :meth:`reset` takes a start speed (the race's world starts every episode at V).
    """

    steer_offset = 0.0  # [rad] added to the action's steering target (the curvature feed-forward)

    def act(self, action: int) -> str:
        """:meth:`GameRaceWorld.act` with the steering target moved by ``steer_offset``."""
        target, command = self.controls[action]
        return self.drive(target + self.steer_offset, command)

    @property
    def yaw_rate(self) -> float:
        """The car's yaw rate r [rad/s] after the last step."""
        return self._motion[2]

    def lines(self) -> list[tuple[Point, Point, int]]:
        """No start or finish sensors: a closed circuit's line is crossed where the station wraps."""
        return []

    def reset_moving(self, position: Point, heading: float, speed: float) -> None:
        """P at ``position`` [m], ``heading`` [rad], rolling straight at ``speed`` [m/s]."""
        self.reset(position, heading)
        vx, vy = speed * math.cos(heading), speed * math.sin(heading)
        self.body.velocity = (vx, vy)
        self._motion = (vx, vy, 0.0, heading)


def collision_substeps(tyre: RaceTyres, dt: float, guard: float, kerb: float) -> int:
    """Substeps per decision: the box's travel at the guard speed under its width plus the kerb thickness."""
    return math.floor(guard * dt / (tyre.width + kerb)) + 1


class LapEnv(gym.Env):
    """The game car on a closed circuit, rewarded for progress along the centre line.

    Description:
        The game car of :mod:`sim.dynamics.car` (steering slewed to a target within the lock,
        throttle, coast or brake, one friction circle per axle) in the race's pymunk world of
        sensor kerbs (:class:`LapWorld`). Each decision step Δt the learner picks a steering
        target δ* and a longitudinal command c; the world runs its collision substeps.

    Action Space:
        Direct (``assist`` None): ``Discrete(len(controls))``: action i is (δ*_i [rad], c_i), c > 0
        throttle (of the drive force), 0 coast, < 0 brake (of the brake force).
        Assisted: ``Discrete(len(assisted))``: action i is (trim_i [rad], pace index p_i); the aids
        (:class:`~sim.race.lap.assist.Assist`) give δ* and c from them each step.

    Observation Space:
        ``Box(5,)`` float64, read from the physics each step:

        | index | name | unit | range |
        |---|---|---|---|
        | 0 | d/W: distance of the box's centre to the left kerb over the width | [-] | [0, 1] on track |
        | 1 | ψ: heading − the centre line's heading (positive left) | [°] | (−180, 180] |
        | 2 | v: speed of the box's centre | [m/s] | [0, guard] |
        | 3 | demand v²·κ_p/(μ·g), κ_p below | [-] | > 0: a left bend |
        | 4 | s: the box centre's station along the centre line | [m] | [0, L) |

        κ_p: the sharpest signed curvature of the centre line within the preview max(p_min, v·t_p)
        ahead of the car's station.

    Rewards:
        r = Δs per step [m], the progress of the box's centre along the centre line (negative
        backwards), and −``crash_penalty`` [m] on touching a kerb, the physics diverging or
        stalling (under ``stall_speed`` after ``stall_time``: standing still is no refuge);
        ``info["reward_terms"]`` holds ``progress`` and ``crash``.

    Starting State:
        ``options={"start": {"s": .., "offset": .., "heading": .., "speed": ..}}``: centre-line
        station [m], lateral offset [m] (positive left), heading offset from the centre line [°],
        speed [m/s]. An episode is one lap from its start: it ends once the progress reaches the
        lap's length. ``options={"flying": True}``: the first crossing of the finish line (s = 0)
        starts the lap timer and the second ends the episode (the flying lap). On an open track
        the episode runs from its start to the track's end (``flying`` does not apply).

    Episode End:
        Terminated on a kerb, a diverged physics or a stall ("off track", "physics diverged",
        "stalled") or
        on completing the lap ("finish": one lap's progress, or the second crossing of the line
        when flying); ``info["lap_time"]`` is then the time [s] from the start (from the first
        crossing when flying), interpolated linearly in s within the step. Truncated after
        ``max_steps``.

    Arguments:
        track: a closed circuit; car: Δt, substeps, guard speed, kerb; tyres: the car at μ;
        controls: the actions; max_steps; crash_penalty [m]; preview_time [s]; preview_min [m];
        feedforward: add the centre line's steady steering atan(L·κ(s)) to every steering target
        (the learner then steers relative to the bend it is in); stall_speed [m/s], stall_time [s];
        assist: the driving aids of the assisted interface, assisted: its actions (trim, pace).
    """

    metadata = {"render_modes": []}

    def __init__(
        self,
        track: Track,
        car: CarSettings,
        tyres: RaceTyres,
        controls: Sequence[Control],
        *,
        max_steps: int,
        crash_penalty: float,
        preview_time: float,
        preview_min: float,
        feedforward: bool = False,
        stall_speed: float = 0.0,
        stall_time: float = 1.0,
        assist: Assist | None = None,
        assisted: Sequence[tuple[float, int]] = (),
    ) -> None:
        self.track, self.car, self.tyres = track, car, tyres
        self.controls = tuple(controls)
        self.world = LapWorld(track, car, tyres, self.controls)
        self.max_steps, self.penalty = max_steps, crash_penalty
        self.preview_time, self.preview_min = preview_time, preview_min
        self.grip = tyres.mu * G
        self.feedforward, self.stall_speed, self.stall_time = feedforward, stall_speed, stall_time
        self._step_s = min(track.width / 10, track.length / 200)
        n = math.ceil(track.length / self._step_s)
        self._step_s = track.length / n
        kappa = [centre_curvature(track, (i + 0.5) * self._step_s) for i in range(n)]
        # two laps: a preview window never wraps (an open track: straight on past its end)
        self._kappa = np.array(kappa + (kappa if track.closed else [0.0] * n))
        self._abs = np.abs(self._kappa)
        self._n = n
        self.assist, self.assisted = assist, tuple(assisted)
        if assist is not None and not self.assisted:
            raise ValueError("the assisted interface needs its actions (trim, pace)")
        self.n_actions = len(self.assisted) if assist is not None else len(self.controls)
        self.action_space = gym.spaces.Discrete(self.n_actions)
        high = np.array([np.inf, 180.0, np.inf, np.inf, np.inf])
        self.observation_space = gym.spaces.Box(-high, high, dtype=np.float64)
        self.steps, self.s, self.outcome, self.flying = 0, 0.0, "", False
        self.goal = track.length  # [m] the progress that finishes (reset sets it)
        self.timer: float | None = None  # [s] the first crossing of a flying lap
        self.progress = 0.0  # [m] along the centre line since the start
        self.trace: list[tuple[float, ...]] | None = None  # (t, x, y, v, s, a_x, a_y) per step when kept
        self._v = (0.0, 0.0)

    def start_pose(self, start: dict[str, float]) -> tuple[Point, float, float]:
        """(position [m], heading [rad], speed [m/s]) of a start (see the class docstring)."""
        s = float(start.get("s", 0.0)) % self.track.length
        point = self.track.position(s, float(start.get("offset", 0.0)))
        heading = self.track.heading_at(s) + math.radians(float(start.get("heading", 0.0)))
        return point, heading, float(start.get("speed", 0.0))

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Put the car at ``options["start"]`` (default: s = 0.1 m on the centre line, at rest)."""
        super().reset(seed=seed)
        options = options or {}
        point, heading, speed = self.start_pose(options.get("start") or {"s": 0.1})
        self.world.reset_moving(point, heading, speed)
        self.steps, self.outcome = 0, ""
        self.flying = bool(options.get("flying", False)) and self.track.closed  # open: start to end
        self.timer, self.progress = None, 0.0
        self.s = self.track.locate(self.world.position).s
        # the progress that ends the episode: a lap, or what is left of an open track
        self.goal = self.track.length if self.track.closed else self.track.length - self.s
        self.trace = [] if options.get("record") else None
        self._v = self.world.reference_velocity()
        obs = self._obs()
        self._keep(0.0, 0.0)
        return obs, {"reward_terms": {"progress": 0.0, "crash": 0.0}, "outcome": ""}

    def _obs(self) -> np.ndarray:
        world, track = self.world, self.track
        d = world.left_kerb().d / track.width
        psi = math.degrees(wrap(world.heading - track.heading_at(self.s)))
        vx, vy = world.reference_velocity()
        v = math.hypot(vx, vy)
        ahead = max(self.preview_min, v * self.preview_time)
        i0 = int(self.s / self._step_s) % self._n
        i1 = i0 + max(1, min(self._n, int(ahead / self._step_s)))
        k = i0 + int(np.argmax(self._abs[i0:i1]))
        return np.array([d, psi, v, v * v * float(self._kappa[k]) / self.grip, self.s])

    def step(self, action: int):
        """One decision step of action ``action``: progress, crossing and the next observation."""
        world, length, dt = self.world, self.track.length, self.car.dt
        if self.assist is not None:
            trim, pace = self.assisted[int(action)]
            (x, y), (vx, vy) = world.position, world.reference_velocity()
            target, command = self.assist.command(
                self.s, x, y, world.heading, math.hypot(vx, vy), world.yaw_rate, pace, trim
            )
            event = world.drive(target, command)
        else:
            if self.feedforward:  # the steady steering of the centre line here: δ = atan(L·κ(s))
                k = float(self._kappa[int(self.s / self._step_s) % self._n])
                world.steer_offset = math.atan(self.tyres.wheelbase * k)
            event = world.act(int(action))
        self.steps += 1
        s_new = self.track.locate(world.position).s
        ds = s_new - self.s
        crossed = self.track.closed and ds < -length / 2
        if crossed:
            ds += length
        elif self.track.closed and ds > length / 2:
            ds -= length
        s_old, self.s = self.s, s_new
        if not event and self.steps * dt > self.stall_time and self._speed() < self.stall_speed:
            event = STALLED
        crash = event in (OFF, DIVERGED, STALLED)
        terms = {"progress": ds, "crash": -self.penalty if crash else 0.0}
        info: dict[str, Any] = {"reward_terms": terms}
        terminated = crash
        if crash:
            self.outcome = event
        elif self.flying and crossed:
            at = (self.steps - 1) * dt + dt * (length - s_old) / ds if ds > 0 else self.steps * dt
            if self.timer is None:
                self.timer = at
            else:
                terminated, self.outcome = True, FINISH
                info["lap_time"] = at - self.timer
        elif not self.flying and self.progress + ds >= self.goal - (0.0 if self.track.closed else 1e-9):
            terminated, self.outcome = True, FINISH
            info["lap_time"] = (self.steps - 1) * dt + dt * (self.goal - self.progress) / ds
        self.progress += ds
        truncated = not terminated and self.steps >= self.max_steps
        if truncated:
            self.outcome = "truncated"
        info["outcome"] = self.outcome if (terminated or truncated) else ""
        obs = self._obs()
        self._keep(*self._accel())
        return obs, ds + terms["crash"], terminated, truncated, info

    def _speed(self) -> float:
        vx, vy = self.world.reference_velocity()
        return math.hypot(vx, vy)

    def _accel(self) -> tuple[float, float]:
        """(a_x, a_y) [m/s²] over the last step in the car's frame (longitudinal, lateral, left +)."""
        v0, v1 = self._v, self.world.reference_velocity()
        self._v = v1
        ax, ay = (v1[0] - v0[0]) / self.car.dt, (v1[1] - v0[1]) / self.car.dt
        h = self.world.heading
        c, s = math.cos(h), math.sin(h)
        return ax * c + ay * s, -ax * s + ay * c

    def _keep(self, a_x: float, a_y: float) -> None:
        if self.trace is not None:
            x, y = self.world.position
            vx, vy = self._v
            self.trace.append((self.steps * self.car.dt, x, y, math.hypot(vx, vy), self.s, a_x, a_y))
