"""Race experiment files: ``scenarios/experiments/race_*.toml`` (thesis 5.6–5.8).

An experiment file names a track and sets the car, the aggregation, the learner and the
starts; every key is optional except ``kind`` and ``track``::

    kind = "experiment"
    name = "race_thesis"
    track = "thesis"          # a shipped track stem or a path
    rule = "egreedy"          # egreedy | ucb | eta-ucb
    episodes = 200            # absent: 200 for ε-greedy, 300 for UCB rules (thesis 5.7)

Car: speed V, decision step Δt, physics substeps, collision radius, kerb thickness.
Aggregation: nd × nv equispaced cells of d ∈ [0, W] and v ∈ [−V, V] (5.3); nudges in degrees.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from learners.selection import RuleName
from sim.dynamics.tyre import RaceTyres
from sim.scenario.schema import load, param


@dataclass(frozen=True)
class CarSettings:
    """The point-vector car of 5.2 as a small disc.

    Attributes:
        speed: V, constant speed along the heading [m/s].
        dt: Δt, decision step [s].
        substeps: physics substeps per decision step.
        radius: collision radius [m] (the thesis's car is a point: keep it small).
        kerb_thickness: thickness of the kerb segments [m].
    """

    speed: float = 1.0
    dt: float = 0.1
    substeps: int = 12
    radius: float = 0.005
    kerb_thickness: float = 0.01

    def tunnelling_margin(self) -> float:
        """Travel per substep [m] minus the car's diameter plus the kerb's thickness (< 0 is safe)."""
        return self.speed * self.dt / self.substeps - (2 * self.radius + self.kerb_thickness)

    @property
    def tunnelling_speed(self) -> float:
        """The speed [m/s] whose travel per substep equals the car's diameter plus the kerb's thickness."""
        return (2 * self.radius + self.kerb_thickness) * self.substeps / self.dt



RaceModel = Literal["physics", "kinematic", "tyre"]


_RANGE = "a range [lo, hi] (lo ≤ hi), drawn uniformly once per episode by the env (absent: fixed)"


@dataclass(frozen=True)
class RaceRandomise:
    """The ``[randomise]`` table: per-episode physics of the env made from the experiment.

    Each key is a range [lo, hi] with the bounds of the key it randomises; the env draws each
    value uniformly from its episode's stream (:class:`sim.gym.distributions.PhysicsRanges`).
    ``mu``, ``mass`` and ``stiffness`` act on the ``tyre`` model only. Learning and validation
    (``steer race``) do not read the table.
    """

    mu: tuple[float, ...] = param(f"tyre-road friction μ ([tyre] mu): {_RANGE}", "", default=(),
                                  min_items=2, max_items=2, gt=0, le=1e6)
    speed: tuple[float, ...] = param(f"V, the car's speed (speed): {_RANGE}", "m/s", default=(),
                                     min_items=2, max_items=2, ge=0.01, le=100)
    mass: tuple[float, ...] = param(f"the tyre car's mass m ([tyre] mass; its moment scales with it): "
                                    f"{_RANGE}", "kg", default=(), min_items=2, max_items=2, ge=1e-3, le=1e4)
    stiffness: tuple[float, ...] = param(f"a factor on both axles' cornering stiffness: {_RANGE}", "",
                                         default=(), min_items=2, max_items=2, ge=1e-3, le=1e3)

    def ranges(self) -> dict[str, tuple[float, float]]:
        """The given keys as {key: (lo, hi)} (empty when nothing is randomised)."""
        return {k: (float(v[0]), float(v[1])) for k, v in vars(self).items() if v}

    def problems(self) -> list[tuple[str, str]]:
        """Each range's lo ≤ hi."""
        return [(k, f"must be a range [lo, hi] with lo ≤ hi, got [{v[0]:g}, {v[1]:g}]")
                for k, v in vars(self).items() if v and v[0] > v[1]]


@dataclass(frozen=True)
class CarActions:
    """The ``[car_actions]`` table: what an action is on the ``tyre`` model.

    ``interface = "game"`` (the default): action i is the pair (steering target δ*_i,
    longitudinal command c_i) of the game car (:mod:`sim.race.game_physics`); its index is nudge
    i's, so a policy table (Table 5.5.2 among them) carries over. ``interface = "thesis"``: the
    thesis's nudges through the reference heading (:mod:`sim.race.tyre_physics`).
    """

    interface: Literal["game", "thesis"] = param(
        "on the tyre model: the game car (a steering target and a longitudinal command per action) or the "
        "thesis's heading nudges", default="game")
    steering: tuple[float, ...] = param(
        "steering target δ* of each action, one per nudge (absent: each nudge's steady steering "
        "atan(L·Δα/(V·Δt)))", "°", default=(), max_items=100, ge=-89, le=89)
    longitudinal: tuple[float, ...] = param(
        "longitudinal command of each action, one per nudge, as a fraction of the limits: > 0 throttle "
        "(of the drive force), 0 coast, < 0 brake (of the brake force); absent: hold V (throttle, coast or "
        "brake, chosen each substep)", default=(), max_items=100, ge=-1, le=1)


@dataclass(frozen=True)
class RaceExperimentSpec:
    """SARSA(0) kerb avoidance on a track, thesis 5.6–5.8 (defaults as the thesis's listing)."""

    kind: Literal["experiment"] = param("file kind marker")
    track: str = param("track file (path or shipped stem under scenarios/tracks)", ref="tracks")
    name: str = param("experiment name", default="race")
    speed: float = param("V: car speed", "m/s", default=1.0, ge=0.01, le=100)
    dt: float = param("Δt: decision step", "s", default=0.1, ge=0.001, le=10)
    substeps: int = param("physics substeps per decision step", default=12, ge=1, le=1000)
    car_radius: float = param("car collision radius (the thesis's car is a point)", "m",
                              default=0.001, ge=0, le=10)
    kerb_thickness: float = param("thickness of the kerb segments", "m", default=0.01, gt=0, le=10)
    nd: int = param("Nd: cells of d over [0, W]", default=5, ge=1, le=100)
    nv: int = param("Nv: cells of v over [−V, V]", default=5, ge=1, le=100)
    actions: tuple[float, ...] = param("steering nudges Δα (positive anticlockwise)", "°",
                                       default=(-20.0, 0.0, 20.0), min_items=2, max_items=100,
                                       ge=-180, le=180)
    rule: RuleName = param("action selection rule", default="egreedy")
    first_action: Literal["rule", "round-robin"] = param(
        "each learning episode's first action: by the selection rule, or round-robin (Σₐ n(s₀, a) mod Na, "
        "a line of the 5.6 listing; it gives ≈ 27 % fewer learning steps than the thesis's 9035 and "
        "6309, which the rule reproduces)", default="rule")
    epsilon: float = param("ε of ε-greedy", default=0.2, ge=0, le=1)
    eta: int = param("η of η-UCB", default=4, ge=1, le=1_000_000)
    gamma: float = param("discount γ", default=0.9, ge=0, le=1)
    episodes: int | None = param("learning episodes (absent: 200 ε-greedy, 300 UCB)", default=None, ge=1,
                                  le=10_000_000)
    max_steps: int | None = param("step limit of an episode (absent: 2·length/(V·Δt), at least 120)",
                                  default=None, ge=1, le=1_000_000)
    stop_p21: float | None = param("stop learning once P̄21 ≥ this (5.8.3); absent: never",
                                   default=None, gt=0, le=1)
    start_s: float = param("learning start: distance along the track", "m", default=0.1, ge=0, le=1e6)
    start_d: float = param("learning start: distance to the left kerb", "m", default=0.25, ge=-1e3, le=1e3)
    start_angle: float = param("learning start: heading from the left kerb's normal (α of 5.6)", "°",
                               default=50.0, gt=0, lt=180)
    validate_s: float = param("validation starts: distance along the track", "m", default=0.1, ge=0, le=1e6)
    model: RaceModel = param("backend: the point car on rigid-body sensors (the thesis's car), the same "
                             "car without a physics engine (geometry only), or a small car on tyres of "
                             "finite grip (the [tyre] table)", default="physics")
    tyre: RaceTyres = param("the tyre model's car: grip, dimensions, mass, stiffness (a [tyre] table; "
                            "used by model = \"tyre\")", default=RaceTyres())
    car_actions: CarActions = param("what an action is on the tyre model (a [car_actions] table)",
                                    default=CarActions())
    randomise: RaceRandomise = param("per-episode ranges of μ, V, mass and stiffness for the env made from "
                                     "the experiment (a [randomise] table; absent: none)",
                                     default=RaceRandomise())

    def problems(self) -> list[tuple[str | tuple[str, ...], str]]:
        """Cross-field checks: distinct nudges, no tunnelling between substeps.

        A key may be a tuple: the keys that can set the value, the first the file sets is named.
        """
        found: list[tuple[str | tuple[str, ...], str]] = []
        if len(set(self.actions)) != len(self.actions):
            found.append(("actions", "must be distinct"))
        if self.car_settings().tunnelling_margin() >= 0:
            gap = 2 * self.car_radius + self.kerb_thickness
            need = self.least_substeps()
            fix = (f"substeps = {need} (the option --substeps {need}) would pass" if need <= 1000
                   else "lower speed or dt")
            # the key the file sets: substeps itself, else the setting that made the default too few
            found.append((("substeps", "speed", "dt", "car_radius", "kerb_thickness"),
                          f"the car travels {self.speed * self.dt / self.substeps:.3g} m per substep "
                          f"(V·Δt/substeps = {self.speed:g} m/s × {self.dt:g} s / {self.substeps}), not "
                          f"under its diameter plus the kerb thickness ({gap:.3g} m), so it could pass "
                          f"through a kerb unseen: {fix}"))
        found.extend(self._game_problems())
        if self.model == "tyre" and self.substeps % self.tyre.substeps:
            found.append(("tyre.substeps", f"{self.tyre.substeps} must divide substeps = {self.substeps} "
                          "(the tyre model's updates fall on collision substeps)"))
        return found

    def _game_problems(self) -> list[tuple[str | tuple[str, ...], str]]:
        """One steering target and command per nudge, targets within the lock."""
        found: list[tuple[str | tuple[str, ...], str]] = []
        ca, n = self.car_actions, len(self.actions)
        for key, values in (("steering", ca.steering), ("longitudinal", ca.longitudinal)):
            if values and len(values) != n:
                found.append((f"car_actions.{key}", f"needs one value per nudge ({n}), got {len(values)}"))
        reach = self.tyre.width + self.kerb_thickness  # [m] the most the box may travel in a substep
        if self.game and self.tyre.car_substeps and self.speed * self.dt / self.tyre.car_substeps >= reach:
            found.append(("tyre.car_substeps", f"{self.tyre.car_substeps} lets the game car's box travel "
                          f"{self.speed * self.dt / self.tyre.car_substeps:.3g} m per substep, not under its "
                          f"width plus the kerb thickness ({reach:.3g} m): raise it, or 0 for the default"))
        beyond = [a for a in ca.steering if abs(a) > self.tyre.lock]
        if beyond:
            found.append(("car_actions.steering", f"targets must lie within the lock ±{self.tyre.lock:g}°, "
                          f"got {', '.join(f'{a:g}' for a in beyond)}"))
        if found:
            return found
        pairs = list(zip(self.steering_targets(), ca.longitudinal or [math.nan] * n, strict=True))
        if len({(a, "hold" if b != b else b) for a, b in pairs}) != n:
            found.append(("car_actions.steering", "the actions (steering, longitudinal) must be distinct"))
        return found

    @property
    def game(self) -> bool:
        """The tyre model's game car drives (``model = "tyre"`` and ``car_actions.interface = "game"``)."""
        return self.model == "tyre" and self.car_actions.interface == "game"

    def steering_targets(self) -> tuple[float, ...]:
        """δ*_i [°]: the table's, else each nudge's steady steering atan(L·Δα/(V·Δt)) (kinematic bicycle)."""
        if self.car_actions.steering:
            return tuple(self.car_actions.steering)
        wheelbase, step = self.tyre.wheelbase, self.speed * self.dt
        return tuple(math.degrees(math.atan(wheelbase * math.radians(a) / step)) for a in self.actions)

    def controls(self) -> tuple[tuple[float, float | str], ...]:
        """The game car's actions: (δ* [rad], command c or ``"hold"``), one per nudge."""
        commands: list[float | str] = list(self.car_actions.longitudinal) or ["hold"] * len(self.actions)
        return tuple((math.radians(d), c) for d, c in zip(self.steering_targets(), commands, strict=True))

    def least_substeps(self, at_least: int = 1) -> int:
        """The fewest substeps (≥ ``at_least``) with V·Δt/substeps under 2·radius + kerb thickness.

        On the ``tyre`` model, rounded up to a multiple of the tyre updates (they must divide it).
        """
        reach = 2 * self.car_radius + self.kerb_thickness  # [m] the most one substep may travel
        need = max(at_least, math.floor(self.speed * self.dt / reach) + 1)
        if self.model == "tyre":
            need = -(-need // self.tyre.substeps) * self.tyre.substeps
        return need

    def summary(self, refs: Mapping[str, Any], experiment: Any = None) -> list[str]:
        """Track, car, grid and learner of the experiment (its start feasibility: ``steer scenario check``).

        ``refs["track"]``: the checked track spec the file names (``sim.scenario.kinds.Checked.references``);
        ``experiment`` is unused (the experiment is its own car).
        """
        track = refs["track"].build()
        episodes = self.episodes if self.episodes is not None else "200 (ε-greedy) / 300 (UCB)"
        return [
            f'race experiment "{self.name}" on track "{track.name}" '
            f"({track.length:.4g} m, W = {track.width:g} m)",
            f"car V = {self.speed:g} m/s, Δt = {self.dt:g} s in {self.substeps} substeps, radius "
            f"{self.car_radius:g} m; grid {self.nd} × {self.nv} (d × v), nudges "
            f"{', '.join(f'{a:+g}°' for a in self.actions)}",
            f"rule {self.rule} (first action: {self.first_action}), γ = {self.gamma:g}, episodes {episodes}",
            f"model {self.model}; {self.tyre.summary_line()}",
        ] + ([self.game_line()] if self.game else [])

    def game_line(self) -> str:
        """The game car's actions in one line (``model = "tyre"``, ``interface = "game"``)."""
        commands = self.car_actions.longitudinal or ("hold V",) * len(self.actions)
        pairs = ", ".join(f"({d:+.3g}°, {c if isinstance(c, str) else f'{c:+g}'})"
                          for d, c in zip(self.steering_targets(), commands, strict=True))
        t = self.tyre
        return (f"game car actions (δ*, command): {pairs}; steering ≤ {t.steer_rate:g}°/s, power "
                f"{t.power:g} W, brakes {t.brake_force:g} N ({t.brake_balance:.0%} front), box "
                f"{t.length:g} × {t.width:g} m")

    def car_settings(self) -> CarSettings:
        """The world's car settings."""
        return CarSettings(speed=self.speed, dt=self.dt, substeps=self.substeps, radius=self.car_radius,
                           kerb_thickness=self.kerb_thickness)

    @property
    def episode_count(self) -> int:
        """Episodes to learn: the file's, else the thesis's 200 (ε-greedy) or 300 (UCB)."""
        if self.episodes is not None:
            return self.episodes
        return 200 if self.rule == "egreedy" else 300

    def step_limit(self, track_length: float) -> int:
        """Episode step limit: the file's, else 2·length/(V·Δt) and at least 120 (the listing's T)."""
        if self.max_steps is not None:
            return self.max_steps
        return max(120, math.ceil(2 * track_length / (self.speed * self.dt)))

    @property
    def max_nudge(self) -> float:
        """The largest |Δα| [°] (the turning-radius test's lock)."""
        return max(abs(a) for a in self.actions)


def load_experiment(path: str | Path) -> RaceExperimentSpec:
    """Load and check a race experiment file."""
    return load(RaceExperimentSpec, path)
