"""Lap experiment files (``scenarios/experiments/lap_*.toml``, ``kind = "lap-experiment"``).

The race's lap task (issue 26): a car file and a track, the decision step, the collision
substeps, the preview, the aggregation cells, the interface and its actions (assisted: steering
trims × paces; direct: steering targets × longitudinal commands), the learner and the validation
grid of starts. Every key but ``kind`` has a default
that works on the shipped ``circuit`` with the model car::

    kind = "lap-experiment"
    track = "circuit"
    car = "model_car"
    mu = 0.9
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from learners.selection import RuleName
from sim.scenario.schema import load, param


@dataclass(frozen=True)
class LapExperimentSpec:
    """SARSA(0) lap driving on the game car: steering and throttle/brake each Δt, reward = progress."""

    kind: Literal["lap-experiment"] = param("file kind marker")
    name: str = param("experiment name", default="lap")
    track: str = param(
        "track file (path or shipped stem under scenarios/tracks)", default="circuit", ref="tracks"
    )
    car: str = param("car file (path or shipped stem under scenarios/cars)", default="model_car", ref="cars")
    mu: float = param("tyre–road friction coefficient μ", "", default=0.9, gt=0, le=10)
    dt: float = param(
        "Δt: decision step (chosen so the car moves about W/3 per decision at the racing line's top "
        "limit speed, 7.4 m/s × 0.02 s = 0.15 m on a 0.5 m track; at 0.03 s the direct interface's "
        "laps crashed on 9 of 18 starts against 4 at 0.02 s)",
        "s",
        default=0.02,
        ge=0.001,
        le=1,
    )
    car_substeps: int = param(
        "force and collision substeps per decision step (0: the fewest that keep the "
        "box's travel per substep under its width plus the kerb thickness at the guard "
        "speed, and h ≤ m·V/C)",
        default=0,
        ge=0,
        le=1000,
    )
    guard_speed: float | None = param(
        "the tunnelling guard's speed: faster ends the episode as 'physics "
        "diverged' (absent: 1.5 × the top speed of the racing line's limit)",
        "m/s",
        default=None,
        gt=0,
        le=1000,
    )
    kerb_thickness: float = param("thickness of the kerb segments", "m", default=0.01, gt=0, le=10)
    preview_time: float = param(
        "preview: the curvature read ahead over max(preview_min, v·preview_time)",
        "s",
        default=1.0,
        ge=0,
        le=100,
    )
    preview_min: float = param("preview: the least distance read ahead", "m", default=0.5, ge=0, le=1e4)
    interface: Literal["assisted", "direct"] = param(
        "assisted: the learner picks a pace (a share of the grip) and a steering trim, the driving aids "
        "of sim.race.lap.assist steer along the racing line and hold the pace's speed inside the grip; "
        "direct: the learner picks a steering target and a throttle/brake command itself",
        default="assisted",
    )
    paces: tuple[float, ...] = param(
        "assisted: the paces, each a share p of the grip: the speed target is the racing line's QSS "
        "limit at grip p·μ (no more than 0.95: at 1.0 the aids' car left the track at every start)",
        "",
        default=(0.6, 0.7, 0.8, 0.9, 0.95),
        min_items=1,
        max_items=20,
        gt=0,
        le=1,
    )
    trims: tuple[float, ...] = param(
        "assisted: steering trims added to the racing line's pursuit (each paired with every pace; "
        "with (−1°, 0°, +1°) on circuit no start lapped on any of 10 seeds)",
        "°",
        default=(0.0,),
        min_items=1,
        max_items=20,
        ge=-45,
        le=45,
    )
    pursuit_time: float = param(
        "assisted: the pursuit's aim point v·pursuit_time ahead on the racing line (at 0.15 s "
        "starts off the line crashed rejoining it)",
        "s",
        default=0.25,
        gt=0,
        le=10,
    )
    pursuit_min: float = param("assisted: the aim point's least distance, in wheelbases", "", default=4.0,
                               gt=0, le=1000)
    speed_lead: float = param("assisted: the speed target is read v·speed_lead ahead", "s", default=0.1,
                              ge=0, le=10)
    speed_band: float = param(
        "assisted: full throttle or brake once the speed is this share off its target", "", default=0.05,
        gt=0, le=10,
    )
    grip_margin: float = param(
        "assisted: the grip aids use this share of the friction circle left after cornering", "",
        default=0.9, gt=0, le=1,
    )
    station_cell: float = param(
        "length of a station cell along the centre line, in track widths (0: no station axis); the "
        "assisted learner's state is the cell it is in (pace notes: one pace per stretch of track)",
        "",
        default=2.0,
        ge=0,
        le=1e6,
    )
    d_cells: tuple[float, ...] = param(
        "inner cell edges of d/W (distance to the left kerb over the width)",
        "",
        default=(),
        min_items=0,
        max_items=50,
        ge=-10,
        le=10,
    )
    heading_cells: tuple[float, ...] = param(
        "inner cell edges of the heading error ψ (heading − track heading, positive left)",
        "°",
        default=(),
        min_items=0,
        max_items=50,
        ge=-180,
        le=180,
    )
    speed_cells: tuple[float, ...] = param(
        "inner cell edges of the speed",
        "m/s",
        default=(),
        min_items=0,
        max_items=50,
        ge=0,
        le=1000,
    )
    demand_cells: tuple[float, ...] = param(
        "inner cell edges of the preview demand v²·κ_p/(μ·g) (κ_p the sharpest signed curvature within the "
        "preview; > 0 a left bend)",
        "",
        default=(),
        min_items=0,
        max_items=50,
        ge=-100,
        le=100,
    )
    steering: tuple[float, ...] = param(
        "steering targets δ* (each paired with every longitudinal command)",
        "°",
        default=(-2.0, -0.7, 0.0, 0.7, 2.0),
        min_items=1,
        max_items=30,
        ge=-89,
        le=89,
    )
    longitudinal: tuple[float, ...] = param(
        "longitudinal commands: > 0 throttle, 0 coast, < 0 brake (of the limits)",
        "",
        default=(-0.4, 0.0, 0.4),
        min_items=1,
        max_items=10,
        ge=-1,
        le=1,
    )
    feedforward: bool = param(
        "direct: add the centre line's steady steering atan(L·κ(s)) at the car's station to every "
        "steering target (the learner steers relative to the bend it is in)",
        default=True,
    )
    stall_speed: float = param(
        "slower than this after stall_time ends the episode as a crash ('stalled')",
        "m/s",
        default=0.3,
        ge=0,
        le=1000,
    )
    stall_time: float = param("the stall rule's grace from the start", "s", default=1.0, ge=0, le=1000)
    rule: RuleName = param("action selection rule (UCB: ε-greedy's random steering jolts spin the car "
                           "near the limit)", default="ucb")
    epsilon: float = param("ε of ε-greedy", default=0.1, ge=0, le=1)
    eta: int = param("η of η-UCB", default=4, ge=1, le=1_000_000)
    gamma: float = param(
        "discount γ (0.995: a horizon of about 200 decisions, 4 s at Δt = 0.02 s; at 0.98 the learnt "
        "laps crashed on 2 of 10 seeds)", default=0.995, ge=0, le=1
    )
    alpha: float = param("constant step size α of the SARSA(0) update (0: α = 1/n(s, a), the thesis's; "
                         "0.1: the values follow the improving policy)", default=0.1, ge=0, le=1)
    episodes: int = param("learning episodes of a round", default=200, ge=1, le=10_000_000)
    greedy_episodes: int = param(
        "greedy episodes after each round's exploring ones, learning as they go (SARSA then values the "
        "policy validation drives)",
        default=50,
        ge=0,
        le=10_000_000,
    )
    replays: int = param(
        "after a round whose validation crashed, learn greedily from each crashed start this many times",
        default=3,
        ge=0,
        le=1000,
    )
    crash_penalty: float = param(
        "reward on touching a kerb, in metres of progress (negated)", "m", default=20.0, ge=0, le=1e6
    )
    learn_speed: float = param(
        "learning starts: the largest start speed (drawn uniformly from 0)", "m/s", default=2.0, ge=0, le=1000
    )
    learn_offset: float = param(
        "learning starts: the largest |lateral offset| over W", "", default=0.2, ge=0, lt=0.5
    )
    learn_heading: float = param(
        "learning starts: the largest |heading offset|", "°", default=5.0, ge=0, le=45
    )
    validate_back: float = param(
        "validation starts: this distance before the finish line", "m", default=3.0, gt=0, le=1e5
    )
    validate_offsets: tuple[float, ...] = param(
        "validation starts: lateral offsets over W (positive left)",
        "",
        default=(-0.2, 0.0, 0.2),
        min_items=1,
        max_items=20,
        gt=-0.5,
        lt=0.5,
    )
    validate_headings: tuple[float, ...] = param(
        "validation starts: heading offsets",
        "°",
        default=(-5.0, 0.0, 5.0),
        min_items=1,
        max_items=20,
        ge=-45,
        le=45,
    )
    validate_speeds: tuple[float, ...] = param(
        "validation starts: start speeds", "m/s", default=(0.0, 2.0), min_items=1, max_items=20, ge=0, le=1000
    )
    max_laps: float = param(
        "an episode's step limit in laps at the centre-line limit's mean speed", "", default=3.0, gt=0, le=100
    )
    rounds: int = param(
        "validation-aware rounds: learn, validate, and go on learning (episodes each) until "
        "every validation start laps clean, at most this many rounds",
        default=4,
        ge=1,
        le=100,
    )

    def problems(self) -> list[tuple[str, str]]:
        """Increasing cell edges, distinct steering targets, commands, paces and trims."""
        found = []
        for key in ("d_cells", "heading_cells", "speed_cells", "demand_cells"):
            edges = getattr(self, key)
            if any(b <= a for a, b in zip(edges, edges[1:], strict=False)):
                found.append((key, f"must increase, got {list(edges)}"))
        for key in ("steering", "longitudinal", "paces", "trims"):
            if len(set(getattr(self, key))) != len(getattr(self, key)):
                found.append((key, "must be distinct"))
        return found

    def controls(self) -> tuple[tuple[float, float], ...]:
        """The actions (δ* [rad], command c): every steering target with every command, steering slowest."""
        return tuple((math.radians(d), c) for d in self.steering for c in self.longitudinal)

    def assisted(self) -> tuple[tuple[float, int], ...]:
        """The assisted actions (trim [rad], pace index): every trim with every pace, trim slowest."""
        return tuple((math.radians(t), i) for t in self.trims for i in range(len(self.paces)))

    def n_actions(self) -> int:
        """The number of actions of the interface."""
        return len(self.assisted() if self.interface == "assisted" else self.controls())

    def labels(self) -> list[str]:
        """``pace 0.8, trim +0°`` (assisted) or ``δ* +2.5°, +1`` (direct) per action."""
        if self.interface == "assisted":
            return [f"pace {p:g}, trim {t:+g}°" for t in self.trims for p in self.paces]
        return [f"δ* {d:+g}°, {c:+g}" for d in self.steering for c in self.longitudinal]

    def axes(self) -> list[tuple[str, str, tuple[float, ...]]]:
        """(name, unit, inner edges) of the state's axes: d/W, ψ, v, demand, station (one cell if empty)."""
        return [
            ("d/W", "", self.d_cells),
            ("ψ", "°", self.heading_cells),
            ("v", "m/s", self.speed_cells),
            ("demand", "", self.demand_cells),
            ("station", "W", ()),
        ]

    def summary(self, refs: Mapping[str, Any], experiment: Any = None) -> list[str]:
        """Track, car, steps, cells, actions and learner (``refs``: the checked track and car)."""
        track, car = refs.get("track"), refs.get("car")
        where = f'track "{track.name}"' if track is not None else f"track {self.track}"
        who = f'car "{car.name}"' if car is not None else f"car {self.car}"
        cells = (
            len(self.d_cells) + 1,
            len(self.heading_cells) + 1,
            len(self.speed_cells) + 1,
            len(self.demand_cells) + 1,
        )
        if track is not None and not hasattr(track, "length") and hasattr(track, "build"):
            track = track.build()  # a checked track file: its length comes from its pieces
        length, width = getattr(track, "length", None), getattr(track, "width", None)
        stations = (
            station_count(length, width, self.station_cell)
            if length and width and self.station_cell > 0
            else 1
        )
        if self.interface == "assisted":
            acting = (
                f"assisted: {len(self.trims)} steering trims × {len(self.paces)} paces "
                f"({', '.join(f'{p:g}' for p in self.paces)} of the grip) = {self.n_actions()} actions; "
                f"racing-line pursuit v·{self.pursuit_time:g} s ahead, grip aids at {self.grip_margin:g}"
            )
        else:
            acting = (
                f"direct: {len(self.steering)} steering targets × {len(self.longitudinal)} commands = "
                f"{len(self.controls())} actions"
            )
        return [
            f'lap experiment "{self.name}": {who} on {where}, μ = {self.mu:g}',
            f"Δt = {self.dt:g} s, collision substeps {self.car_substeps or 'automatic'}, preview "
            f"max({self.preview_min:g} m, v·{self.preview_time:g} s)",
            f"cells d/W × ψ × v × demand × station = {' × '.join(map(str, (*cells, stations)))} = "
            f"{math.prod(cells) * stations} states"
            + (f" (station cells of {self.station_cell:g} W)" if self.station_cell > 0 else ""),
            acting,
            f"rule {self.rule}, γ = {self.gamma:g}, {self.episodes} episodes a round "
            f"(+{self.greedy_episodes} greedy), "
            f"≤ {self.rounds} rounds, "
            f"crash penalty {self.crash_penalty:g} m",
        ]


def station_count(length: float, width: float, cell: float) -> int:
    """Station cells on a lap of ``length`` [m]: cells of about ``cell`` track widths (at least 1)."""
    return max(1, round(length / (cell * width))) if cell > 0 else 1


def load_lap_experiment(path: str | Path) -> LapExperimentSpec:
    """Load and check a lap experiment file."""
    return load(LapExperimentSpec, path)
