"""Frozen specs of the reversing caravan: the rig (car + caravan) and the experiment (thesis 4.3).

Both load from TOML under ``scenarios/`` (``rigs/`` and ``experiments/``) with
:func:`sim.scenario.schema.load`; every field carries its unit and allowed range, so a bad value
(negative length, zero substeps, a lock ≤ 0, a jack-knife limit outside (0°, 180°)) is a
one-line error naming the file, line and key.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from learners.selection import RuleName
from sim.dynamics.tyre import G, RigTyres, towing_loads
from sim.scenario.schema import load, param

MIN_SPEED = 0.01  # [m/s] least |speed| of a rig (as the racing car's least speed); --speed takes the same

Model = Literal["physics", "kinematic", "tyre"]


@dataclass(frozen=True)
class CaravanTyres(RigTyres):
    """The rig's ``[tyre]`` table: :class:`RigTyres` plus the caravan's mass distribution on ``tyre``.

    The ``physics`` and ``kinematic`` models keep the rig's ``caravan_cog`` and the moment
    m·d·(M − d) (their bytes are the thesis reproductions'); on ``tyre`` the caravan is a real
    one: its tongue load T = share·m·g on the ball (real rigs 4–10 %), so its centre of mass
    sits d = M·(1 − share) behind the ball, and its yaw moment is its box's.
    """

    tongue_load: float = param("share of the caravan's weight carried by the tow ball (real rigs 4–10 %); "
                               "sets its centre of mass M·(1 − share) behind the ball", "",
                               default=0.07, gt=0, lt=1)
    caravan_moment: float = param("caravan's yaw moment about its centre of mass; 0: its box's, "
                                  "m·(l² + w²)/12 about the box's centre moved to the centre of mass",
                                  "kg·m²",
                                  default=0.0, ge=0, le=1e8)

    def summary_line(self) -> str:
        """The table in one line, with the caravan's tongue load."""
        return f"{super().summary_line()}, caravan tongue load {100 * self.tongue_load:g} %"


@dataclass(frozen=True)
class RigSpec:
    """A car towing a caravan (thesis Figure 4.3.1): F front axle, A rear axle, B tow ball, C axle.

    The thesis gives no dimensions; the shipped rig is a mid-size car and a 5 m caravan.
    """

    kind: Literal["rig"] = param("file kind marker", default="rig")
    name: str = param("rig name shown in titles", default="caravan")
    wheelbase: float = param("car wheelbase L, front axle F to rear axle A", "m", default=2.7, ge=0.1, le=20)
    hitch_offset: float = param("b: rear axle A to tow ball B", "m", default=1.0, ge=0.01, le=20)
    caravan_length: float = param("M: tow ball B to caravan axle C", "m", default=3.5, ge=0.1, le=50)
    caravan_cog: float = param("tow ball B to the caravan's centre of mass (inside (0, M)) on the physics "
                               "and kinematic models (tyre: [tyre] tongue_load)", "m",
                               default=1.75, gt=0, le=50)
    car_mass: float = param("car mass (the car is driven: informational)", "kg", default=1500.0, ge=1, le=1e6)
    caravan_mass: float = param("caravan mass", "kg", default=1200.0, ge=1, le=1e6)
    speed: float = param("q: speed at the front wheels; negative reverses", "m/s", default=-1.0,
                         ge=-50, le=50)
    lock: float = param("steering lock: |φ| never exceeds it", "°", default=15.0, gt=0, lt=90)
    jackknife: float = param("jack-knife limit: |Ψ| beyond it ends the episode (thesis: 7°)", "°",
                             default=7.0, gt=0, lt=180)
    dt: float = param("Δt: time of one decision step", "s", default=0.1, ge=0.001, le=10)
    substeps: int = param("physics substeps per decision step", default=4, ge=1, le=1000)
    car_length: float = param("car body length (drawing)", "m", default=4.4, gt=0, le=50)
    car_width: float = param("car body width (drawing)", "m", default=1.8, gt=0, le=50)
    car_rear_overhang: float = param("rear axle A to the rear bumper (drawing)", "m", default=0.8,
                                     ge=0, le=50)
    caravan_body_length: float = param("caravan box length (drawing)", "m", default=5.0, gt=0, le=50)
    caravan_width: float = param("caravan box width (drawing)", "m", default=2.2, gt=0, le=50)
    drawbar: float = param("tow ball B to the front of the caravan box (drawing)", "m", default=0.9,
                           ge=0, le=50)
    tyre: CaravanTyres = param("the tyre model's grip, stiffness, car inertia and the caravan's tongue load "
                               "and moment (a [tyre] table; used by model = \"tyre\")",
                               default=CaravanTyres())

    def problems(self) -> list[tuple[str, str]]:
        """Cross-field checks."""
        found: list[tuple[str, str]] = []
        if self.speed == 0:
            found.append(("speed", "must not be 0 (the rig would never move)"))
        elif abs(self.speed) < MIN_SPEED:
            found.append(("speed", f"|speed| must be ≥ {MIN_SPEED:g} m/s, got {self.speed!r} (slower, "
                          "the rig barely moves and its LQR baseline has no solution)"))
        if not 0 < self.caravan_cog < self.caravan_length:
            found.append(("caravan_cog", f"must lie inside (0, caravan_length = {self.caravan_length}),"
                          f" got {self.caravan_cog}"))
        if abs(self.speed) * self.dt > self.caravan_length:
            found.append(("speed", f"|speed|·dt = {abs(self.speed) * self.dt:g} m per decision step exceeds "
                          f"caravan_length = {self.caravan_length:g} m (lower |speed| or dt)"))
        if self.car_rear_overhang > self.car_length:
            found.append(("car_rear_overhang", "must not exceed car_length"))
        if not self.tyre.car_cog < self.wheelbase:
            found.append(("tyre.car_cog", f"must lie inside (0, wheelbase = {self.wheelbase:g} m), "
                          f"got {self.tyre.car_cog:g}"))
        else:
            front, _, _ = towing_loads(self.car_mass, self.tyre.car_cog, self.wheelbase, self.hitch_offset,
                                       self.caravan_mass, self.tyre_caravan_cog, self.caravan_length)
            if front <= 0:
                found.append(("tyre.car_cog", f"the caravan's tongue load lifts the car's front axle (load "
                              f"{front:.4g} N): move car_cog forward or raise car_mass"))
        return found

    def summary(self, refs: Mapping[str, Any] | None = None, experiment: Any = None) -> list[str]:
        """Dimensions, masses, speed, steering and stepping of the rig (``refs``, ``experiment`` unused)."""
        turning = self.wheelbase / math.tan(math.radians(self.lock))
        return [
            f'rig "{self.name}": car wheelbase {self.wheelbase:g} m, hitch offset {self.hitch_offset:g} m, '
            f"caravan tow ball to axle {self.caravan_length:g} m",
            f"car {self.car_length:g} × {self.car_width:g} m, {self.car_mass:g} kg; caravan "
            f"{self.caravan_body_length:g} × {self.caravan_width:g} m, {self.caravan_mass:g} kg",
            f"speed {self.speed:g} m/s ({'reversing' if self.speed < 0 else 'forwards'}), "
            f"lock ±{self.lock:g}° (car turning radius {turning:.3g} m), "
            f"jack-knife at |Ψ| > {self.jackknife:g}°",
            f"decision step {self.dt:g} s in {self.substeps} physics substeps of "
            f"{self.dt / self.substeps:.3g} s",
            self.tyre.summary_line() + f" ({self.tyre_caravan_cog:.4g} m behind the ball, "
            f"{self.tyre_caravan_moment:.4g} kg·m²)",
        ]

    def clamp_steering(self, phi: float) -> float:
        """Steering φ [rad] clamped to the lock (the thesis reports 19° past a 15° lock; we do not)."""
        lock = math.radians(self.lock)
        return lock if phi > lock else -lock if phi < -lock else phi

    @property
    def substep_dt(self) -> float:
        """Physics time step [s]."""
        return self.dt / self.substeps

    @property
    def caravan_moment(self) -> float:
        """Caravan moment of inertia about its centre of mass [kg m²], m·d·(M − d).

        With it, the caravan axle is the centre of percussion of the tow ball: a sideways
        impulse at the ball leaves the axle's sideways velocity unchanged, as a caravan whose
        wheels do not slip needs (see :mod:`sim.caravan.physics`).
        """
        d = self.caravan_cog
        return self.caravan_mass * d * (self.caravan_length - d)

    @property
    def tyre_caravan_cog(self) -> float:
        """Distance d [m] on ``tyre``: tow ball to the caravan's centre of mass, M·(1 − tongue share).

        The tongue load (the ball's share of the caravan's weight) is (M − d)/M, moments about
        the axle.
        """
        return self.caravan_length * (1.0 - self.tyre.tongue_load)

    @property
    def tyre_caravan_moment(self) -> float:
        """Caravan yaw moment [kg·m²] about its centre of mass on ``tyre``: the table's, or its box's.

        The box (``caravan_body_length`` l × ``caravan_width`` w, front ``drawbar`` behind the
        ball) as a uniform slab: m·(l² + w²)/12 about its centre, plus m·e² for its centre's
        offset e from the centre of mass (parallel axes). The shipped rig: 1200 kg, 5.0 × 2.2 m,
        centre 3.4 m and centre of mass 3.255 m behind the ball: 2984 + 25 = 3009 kg·m² (the
        ``physics`` rig's m·d·(M − d) is 3675 kg·m² with d = M/2).
        """
        if self.tyre.caravan_moment > 0:
            return self.tyre.caravan_moment
        m, length, w = self.caravan_mass, self.caravan_body_length, self.caravan_width
        offset = self.drawbar + length / 2 - self.tyre_caravan_cog
        return m * (length * length + w * w) / 12.0 + m * offset * offset

    @property
    def tongue_load(self) -> float:
        """The tongue load [N] of the ``tyre`` model's caravan: share · m · g."""
        return self.tyre.tongue_load * self.caravan_mass * G


_RANGE = "a range [lo, hi] (lo ≤ hi), drawn uniformly once per episode by the env (absent: fixed)"


@dataclass(frozen=True)
class CaravanRandomise:
    """The ``[randomise]`` table: per-episode physics of the env made from the experiment.

    Each key is a range [lo, hi] with the bounds of the rig key it randomises; the env draws each
    value uniformly from its episode's stream (:class:`sim.gym.distributions.PhysicsRanges`).
    ``mu`` and ``stiffness`` act on the ``tyre`` model only. Learning and validation (``steer
    caravan``) do not read the table.
    """

    mu: tuple[float, ...] = param(f"tyre-road friction μ (the rig's [tyre] mu): {_RANGE}", "", default=(),
                                  min_items=2, max_items=2, gt=0, le=1e6)
    speed: tuple[float, ...] = param(f"q, the rig's speed (speed; negative reverses, one sign): {_RANGE}",
                                     "m/s", default=(), min_items=2, max_items=2, ge=-50, le=50)
    mass: tuple[float, ...] = param(f"the caravan's mass (caravan_mass; a set [tyre] caravan_moment scales "
                                    f"with it): {_RANGE}", "kg", default=(), min_items=2, max_items=2,
                                    ge=1, le=1e6)
    stiffness: tuple[float, ...] = param(f"a factor on the three axles' cornering stiffness: {_RANGE}", "",
                                         default=(), min_items=2, max_items=2, ge=1e-3, le=1e3)

    def ranges(self) -> dict[str, tuple[float, float]]:
        """The given keys as {key: (lo, hi)} (empty when nothing is randomised)."""
        return {k: (float(v[0]), float(v[1])) for k, v in vars(self).items() if v}

    def problems(self) -> list[tuple[str, str]]:
        """Each range's lo ≤ hi; the speed range one-signed, |q| ≥ the least speed."""
        found = [(k, f"must be a range [lo, hi] with lo ≤ hi, got [{v[0]:g}, {v[1]:g}]")
                 for k, v in vars(self).items() if v and v[0] > v[1]]
        if self.speed and not found and not (self.speed[0] >= MIN_SPEED or self.speed[1] <= -MIN_SPEED):
            found.append(("speed", f"must lie within [-50, -{MIN_SPEED:g}] or [{MIN_SPEED:g}, 50] m/s "
                          f"(one sign, |q| ≥ {MIN_SPEED:g}), got [{self.speed[0]:g}, {self.speed[1]:g}]"))
        return found


@dataclass(frozen=True)
class ExperimentSpec:
    """TD SARSA(0) on the reversing caravan, thesis 4.3 (defaults as the thesis)."""

    kind: Literal["caravan-experiment"] = param(
        "file kind marker (\"experiment\" is the race experiment's)", default="caravan-experiment")
    name: str = param("experiment name", default="caravan")
    rig: str = param("rig file (path or shipped stem under scenarios/rigs)", default="thesis_caravan",
                     ref="rigs")
    model: Model = param("backend: rigid-body physics without slip, the thesis's move-then-turn kinematics, "
                         "or tyres of finite grip (the rig's [tyre] table)",
                         default="physics")
    phi_edges: tuple[float, ...] = param(
        "φ sub-range boundaries (Table 4.3.1 rows); φ stays within the lock", "°",
        default=(-15.0, -6.0, -2.0, 0.0, 2.0, 6.0, 15.0), min_items=2, max_items=200, ge=-90, le=90)
    psi_edges: tuple[float, ...] = param(
        "inner Ψ sub-range boundaries (Table 4.3.1 columns); the end cells are open (±∞)", "°",
        default=(-7.0, -3.0, -1.0, 0.0, 1.0, 3.0, 7.0), min_items=1, max_items=200, ge=-180, le=180)
    actions: tuple[float, ...] = param("steering nudges Δφ", "°", default=(-4.0, -1.0, 1.0, 4.0),
                                       min_items=2, max_items=100, ge=-180, le=180)
    rule: RuleName = param("action selection rule", default="egreedy")
    epsilon: float = param("ε of ε-greedy", default=0.2, ge=0, le=1)
    eta: int = param("η of η-UCB (see learners.selection.EtaUCB)", default=4, ge=1, le=1_000_000)
    gamma: float = param("discount γ", default=0.9, ge=0, le=1)
    epochs: int = param("independent learning epochs", default=15, ge=1, le=10_000)
    episodes: int = param("episodes per epoch", default=100, ge=1, le=1_000_000)
    max_steps: int = param("step limit of a learning episode", default=150, ge=1, le=1_000_000)
    start_phi: float = param("learning start steering φ", "°", default=3.0, ge=-90, le=90)
    start_psi: float = param("learning start car–caravan angle Ψ", "°", default=2.0, ge=-180, le=180)
    validate_steps: int = param("step limit of a validation run (Table 4.3.3)", default=100, ge=1,
                                le=1_000_000)
    exploring_starts: bool = param(
        "every other learning episode starts from the next Table 4.3.3 start in turn (the thesis's "
        "suggested improvement, end of 4.3); false: all from the learning start", default=False)
    randomise: CaravanRandomise = param("per-episode ranges of μ, speed, caravan mass and stiffness for the "
                                        "env made from the experiment (a [randomise] table; absent: none)",
                                        default=CaravanRandomise())

    def problems(self) -> list[tuple[str, str]]:
        """Cross-field checks: increasing boundaries, a closed Ψ cell, distinct actions."""
        found = []
        for key in ("phi_edges", "psi_edges"):
            edges = getattr(self, key)
            if any(b <= a for a, b in zip(edges, edges[1:], strict=False)):
                found.append((key, f"must be strictly increasing, got {list(edges)}"))
        if len(self.psi_edges) < 2:
            found.append(("psi_edges", f"needs at least 2 inner boundaries (a closed Ψ cell: Table 4.3.3's "
                          f"starts are the closed cells' midpoints), got {list(self.psi_edges)}"))
        if len(set(self.actions)) != len(self.actions):
            found.append(("actions", "must be distinct"))
        return found


    def summary(self, refs: Mapping[str, Any] | None = None, experiment: Any = None) -> list[str]:
        """What it learns on, with which grid, actions and budget (``refs``, ``experiment`` unused)."""
        rows, cols = len(self.phi_edges) - 1, len(self.psi_edges) + 1
        return [f'experiment "{self.name}", rig {self.rig}, model {self.model}, rule {self.rule}',
                f"grid {rows} × {cols} = {rows * cols} states (φ × Ψ), "
                f"actions {', '.join(f'{a:+g}°' for a in self.actions)}",
                f"budget: {self.epochs} epochs × {self.episodes} episodes × {self.max_steps} max steps"]


def load_rig(path: str | Path, *, quote: bool = True) -> RigSpec:
    """Load a rig TOML file (``quote=False``: one an experiment names; messages leave its values out)."""
    return load(RigSpec, path, quote=quote)


def load_experiment(path: str | Path) -> ExperimentSpec:
    """Load an experiment TOML file."""
    return load(ExperimentSpec, path)
