"""Gymnasium env of backing the caravan into a pitch (issue 28), on any of the three rig models."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import gymnasium as gym
import numpy as np

from sim.angles import wrap
from sim.caravan.kinematic import KinematicRig
from sim.caravan.park.physics import Yard
from sim.caravan.park.spec import PitchSpec
from sim.caravan.physics import CaravanRig
from sim.caravan.spec import Model, RigSpec
from sim.caravan.tyre_physics import TyreCaravanRig
from sim.dynamics.tyre import DIVERGED
from sim.snapshot import Pose

PARKED, CRASH, JACKKNIFE, MISSED, TIME = "parked", "crash", "jack-knife", "missed", "time limit"
OUTCOMES = (PARKED, CRASH, JACKKNIFE, MISSED, TIME, DIVERGED)
Start = tuple[float, float, float, float]  # caravan axle x, y [m], caravan heading [°], Ψ [°]


def make_rig(rig: RigSpec, model: Model) -> CaravanRig | KinematicRig | TyreCaravanRig:
    """The rig of ``model`` (as :class:`sim.caravan.env.CaravanEnv` builds it)."""
    if model == "physics":
        return CaravanRig(rig)
    if model == "kinematic":
        return KinematicRig(rig)
    return TyreCaravanRig(rig, rig.tyre)


def car_pose(rig: RigSpec, start: Start) -> tuple[float, float, float, float]:
    """The car's rear axle (x, y) [m], heading [rad] and Ψ [rad] of a start given at the caravan's axle."""
    x, y, heading, psi = start
    van, hitch = math.radians(heading), math.radians(psi)
    car = van - hitch
    bx, by = x + rig.caravan_length * math.cos(van), y + rig.caravan_length * math.sin(van)
    return bx + rig.hitch_offset * math.cos(car), by + rig.hitch_offset * math.sin(car), car, hitch


class ParkEnv(gym.Env):
    """Reverse a car and caravan onto a pitch's target without touching an obstacle.

    Description:
        The rig reverses at its constant speed q; each Δt the agent nudges the steering φ
        (the thesis's interface). The caravan's axle C must reach the target pose.

    Action Space:
        ``Discrete(len(nudges))``: add ``nudges[i]`` degrees to φ (clamped to the lock).

    Observation Space:
        ``Box`` float64, shape (5,):

        | index | variable | unit |
        |---|---|---|
        | 0 | φ, steering (left positive) | ° |
        | 1 | Ψ, caravan heading − car heading | ° |
        | 2 | lateral offset of the axle C from the target line (left of the target heading positive) | m |
        | 3 | heading error, caravan heading − target heading | ° |
        | 4 | along: distance of C ahead of the target along its heading (still to reverse) | m |

    Rewards:
        0 per step; +1 parked, −1 crash, jack-knife, missed (``info["reward_terms"]``).

    Starting State:
        ``options={"start": (x, y, heading, Ψ)}``: the caravan's axle [m], its heading [°] and
        Ψ [°]; φ = 0.

    Episode End:
        Terminated: "crash" (a footprint touches an obstacle or the yard's wall; ``info["contacts"]``
        names them, ``info["step"]`` the step), "jack-knife" (|Ψ| past the rig's limit),
        "physics diverged" (tyre), or on reaching the target's depth (along ≤ 0: the driver stops
        at the mark; the pose there is interpolated within the step): "parked" if the axle is
        within the target's position and heading tolerances and |Ψ| within its hitch tolerance,
        else "missed". Truncated at the pitch's time limit ("time limit").

    Arguments:
        pitch, rig, model (``"physics"``, ``"kinematic"``, ``"tyre"``), nudges [°].
    """

    metadata = {"render_modes": []}

    def __init__(self, pitch: PitchSpec, rig: RigSpec, *, model: Model = "physics",
                 nudges: tuple[float, ...] = (-8.0, -4.0, -1.0, 0.0, 1.0, 4.0, 8.0)) -> None:
        self.pitch, self.rig_spec, self.model = pitch, rig, model
        self.nudges = tuple(float(n) for n in nudges)
        self.rig = make_rig(rig, model)
        self.yard = Yard(pitch, rig)
        self.action_space = gym.spaces.Discrete(len(self.nudges))
        big = np.full(5, np.inf)
        self.observation_space = gym.spaces.Box(-big, big, dtype=np.float64)
        self.max_steps = max(1, round(pitch.time_limit / rig.dt))
        t = pitch.target
        self._target = (t.x, t.y, math.radians(t.heading))
        self._limit = math.radians(rig.jackknife)
        self.steps, self.phi = 0, 0.0
        self.final: dict[str, float] = {}
        self.trace: list[tuple[Pose, Pose, float]] = []  # (car, caravan, φ [°]) per step, when recorded

    def reset(self, *, seed: int | None = None, options: Mapping[str, Any] | None = None):
        """Place the rig at ``options["start"]`` (the caravan's axle, heading, Ψ) with φ = 0."""
        super().reset(seed=seed)
        start = (options or {}).get("start")
        if start is None:
            s = self.pitch.start
            start = tuple(float(np.mean(r)) for r in (s.x, s.y, s.heading, s.psi))
        x, y, heading, psi = car_pose(self.rig_spec, tuple(float(v) for v in start))  # type: ignore[arg-type]
        self.rig.reset(0.0, psi, x, y, heading)
        self.steps, self.phi, self.final = 0, 0.0, {}
        self.record = bool((options or {}).get("record", False))
        self.trace = [(*self.rig.poses(), self.phi)] if self.record else []
        obs = self._obs()
        self._last = obs
        return obs, {}

    def relative(self) -> tuple[float, float, float]:
        """The caravan axle's (lateral [m], heading error [°], along [m]) in the target's frame."""
        car, van = self.rig.poses()
        m = self.rig_spec.caravan_length
        cx, cy = van.x - m * math.cos(van.angle), van.y - m * math.sin(van.angle)
        tx, ty, th = self._target
        c, s = math.cos(th), math.sin(th)
        dx, dy = cx - tx, cy - ty
        return -dx * s + dy * c, math.degrees(wrap(van.angle - th)), dx * c + dy * s

    def _obs(self) -> np.ndarray:
        lateral, error, along = self.relative()
        return np.array((self.phi, math.degrees(self.rig.psi), lateral, error, along))

    def step(self, action: int):
        """Nudge the steering, reverse Δt, then test contacts, the hitch and the target's depth."""
        lock = self.rig_spec.lock
        self.phi = min(lock, max(-lock, self.phi + self.nudges[int(action)]))
        self.rig.step(math.radians(self.phi))
        self.steps += 1
        obs = self._obs()
        if self.record:
            self.trace.append((*self.rig.poses(), self.phi))
        info: dict[str, Any] = {"step": self.steps}
        outcome = self._outcome(obs, info)
        self._last = obs
        reward = 1.0 if outcome == PARKED else -1.0 if outcome in (CRASH, JACKKNIFE, MISSED) else 0.0
        truncated = outcome == TIME
        if outcome:
            info["outcome"] = outcome
            self.final = {"lateral": float(info.get("lateral", obs[2])),
                          "heading": float(info.get("heading", obs[3])), "psi": float(obs[1]),
                          "step": float(self.steps)}
        info["reward_terms"] = {outcome or "step": reward}
        return obs, reward, bool(outcome) and not truncated, truncated, info

    def _outcome(self, obs: np.ndarray, info: dict[str, Any]) -> str:
        if self.rig.diverged:
            return DIVERGED
        car, van = self.rig.poses()
        contacts = self.yard.touches(car, van)
        if contacts:
            info["contacts"] = contacts
            return CRASH
        if abs(math.radians(obs[1])) > self._limit:
            return JACKKNIFE
        if obs[4] <= 0.0:
            last = self._last
            share = last[4] / (last[4] - obs[4]) if last[4] > obs[4] else 1.0  # where along = 0
            info["lateral"] = lateral = last[2] + share * (obs[2] - last[2])
            info["heading"] = heading = last[3] + share * (obs[3] - last[3])
            t = self.pitch.target
            ok = (abs(lateral) <= t.position_tolerance and abs(heading) <= t.heading_tolerance
                  and abs(obs[1]) <= t.hitch_tolerance)
            return PARKED if ok else MISSED
        if self.steps >= self.max_steps:
            return TIME
        return ""
