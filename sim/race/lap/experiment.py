"""The lap task composed: experiment, car, track, limits, env, grid; SARSA(0) and the flying-lap validation.

Learning: each episode starts at a station drawn uniformly round the lap, a lateral offset
within ±``learn_offset``·W, a heading offset within ±``learn_heading`` and a speed within
[0, ``learn_speed``] (one generator of the seed draws them, another explores), and ends at the
finish line, a kerb or the step limit. Rounds as ``race learn`` runs them: learn, validate
greedily from every start of the grid, stop once every start laps clean, else learn on; the
round with the fewest crashes (then the fastest slowest lap) is the policy kept.

Validation: every start of the grid (offsets × headings × speeds) sits ``validate_back``
before the line; the run crosses the line (the timer starts) and drives one flying lap to it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from learners.aggregation import Axis, Grid
from learners.episodes import LearningRecord, train
from learners.errors import InputError
from learners.sarsa import SarsaAgent
from learners.seeding import generators
from learners.selection import rule_for
from sim.dynamics.car import substeps_for
from sim.race.game_physics import car_model
from sim.race.lap.car import CarSpec, load_car
from sim.race.lap.env import FINISH, LapEnv, collision_substeps
from sim.race.lap.spec import LapExperimentSpec, load_lap_experiment
from sim.race.physics import CarSettings
from sim.track.laptime import Line, Profile, centre_profile, line_profile
from sim.track.track import Track

LIMIT_SPACING = 100  # stations per track width for the limit profiles (0.005 m on a 0.5 m track)


@dataclass(frozen=True)
class Limits:
    """The QSS limits of a car on a track: the centre line's and the racing line's (flying laps)."""

    centre: Profile
    line: Line
    racing: Profile

    @property
    def top_speed(self) -> float:
        """The racing line's top speed [m/s]."""
        return float(self.racing.v.max())


def limits(car: CarSpec, track: Track, mu: float) -> Limits:
    """Both limit profiles; the racing line keeps the box's half width and a kerb's margin off each kerb."""
    spacing = track.width / LIMIT_SPACING * 4
    centre = centre_profile(track, car.limit_car(mu), spacing)
    line, racing = line_profile(track, car.limit_car(mu), spacing, margin=car.width / 2 + track.width / 20)
    return Limits(centre, line, racing)


def setup(
    experiment: str = "lap_circuit",
    track: str | None = None,
    car: str | None = None,
    mu: float | None = None,
    **overrides: Any,
) -> tuple[LapExperimentSpec, Track, CarSpec]:
    """The experiment (``overrides`` not None replace its keys), its built track and its car."""
    from sim.scenario.files import resolve
    from sim.track.spec import load_track

    path = resolve(experiment, "experiments")
    spec = load_lap_experiment(path)
    spec = replace(spec, **{k: v for k, v in overrides.items() if v is not None})
    if mu is not None:
        spec = replace(spec, mu=mu)
    for key, problem in spec.problems():
        raise InputError(f"{path}: {key}: {problem} (with the options given)")
    built = load_track(
        resolve(track, "tracks") if track else resolve(spec.track, "tracks", beside=path.parent)
    ).build()
    if not built.closed:
        raise InputError(f"{built.name}: the lap task needs a closed circuit (the track is open)")
    car_spec = load_car(car or spec.car)
    if car_spec.width >= built.width / 2:
        raise InputError(
            f"{car_spec.name}: the car ({car_spec.width:g} m wide) is over half the width of "
            f"{built.name} (W = {built.width:g} m)"
        )
    return spec, built, car_spec


def make_env(spec: LapExperimentSpec, track: Track, car: CarSpec, lim: Limits) -> LapEnv:
    """The lap env: substeps from the guard speed (the spec's, else 1.5 × the racing line's top speed)."""
    guard = spec.guard_speed or 1.5 * lim.top_speed
    tyres = car.tyres(spec.mu)
    need = max(
        collision_substeps(tyres, spec.dt, guard, spec.kerb_thickness),
        substeps_for(car_model(tyres), guard, spec.dt),
    )
    n = spec.car_substeps or need
    if n < need:
        raise InputError(
            f"{spec.name}: car_substeps = {n}: the car could pass a kerb between substeps at "
            f"{guard:.3g} m/s; car_substeps = {need} would pass"
        )
    tyres = replace(tyres, car_substeps=n)
    settings = CarSettings(
        speed=guard * (1 - 1e-9),
        dt=spec.dt,
        substeps=n,
        radius=car.width / 2,
        kerb_thickness=spec.kerb_thickness,
    )
    steps = math.ceil(spec.max_laps * lim.centre.time / spec.dt)
    return LapEnv(
        track,
        settings,
        tyres,
        spec.controls(),
        max_steps=steps,
        crash_penalty=spec.crash_penalty,
        preview_time=spec.preview_time,
        preview_min=spec.preview_min,
        feedforward=spec.feedforward,
        stall_speed=spec.stall_speed,
        stall_time=spec.stall_time,
    )


def make_grid(spec: LapExperimentSpec) -> Grid:
    """d/W × ψ × v × demand, the spec's inner edges between ±inf."""
    inf = math.inf
    return Grid(
        [
            Axis("d/W", "", (-inf, *spec.d_cells, inf)),
            Axis("ψ", "°", (-inf, *spec.heading_cells, inf)),
            Axis("v", "m/s", (-inf, *spec.speed_cells, inf)),
            Axis("demand", "", (-inf, *spec.demand_cells, inf)),
        ]
    )


def greedy_table(agent: SarsaAgent, spec: LapExperimentSpec) -> np.ndarray:
    """Each state's greedy action; ties go to the smallest |δ*|, then |c| (an unlearnt state coasts on)."""
    controls = spec.controls()
    order = sorted(range(len(controls)), key=lambda i: (abs(controls[i][0]), abs(controls[i][1]), i))
    q = agent.q
    best = np.empty(q.shape[0], dtype=np.int64)
    for s in range(q.shape[0]):
        top = q[s].max()
        best[s] = next(i for i in order if q[s, i] == top)
    return best


@dataclass
class LapRun:
    """One validation run: its start, outcome, flying-lap time [s] (nan if none) and trace."""

    start: dict[str, float]
    outcome: str
    lap_time: float
    steps: int
    trace: list[tuple[float, ...]] = field(default_factory=list)


def validation_starts(spec: LapExperimentSpec, track: Track) -> list[dict[str, float]]:
    """The grid of starts: offsets × headings × speeds, ``validate_back`` before the finish line."""
    s = track.length - spec.validate_back
    return [
        {"s": s, "offset": o * track.width, "heading": h, "speed": v}
        for o in spec.validate_offsets
        for h in spec.validate_headings
        for v in spec.validate_speeds
    ]


def validate(
    env: LapEnv, grid: Grid, table: np.ndarray, starts: list[dict[str, float]], keep: bool = False
) -> list[LapRun]:
    """The greedy policy from each start: one flying lap (class docstring of :class:`LapEnv`)."""
    runs = []
    index = grid.index
    for start in starts:
        obs, _ = env.reset(options={"start": start, "flying": True, "record": keep})
        info: dict[str, Any] = {}
        while True:
            obs, _, terminated, truncated, info = env.step(int(table[index(obs)]))
            if terminated or truncated:
                break
        runs.append(
            LapRun(
                dict(start),
                env.outcome,
                float(info.get("lap_time", math.nan)),
                env.steps,
                list(env.trace or []),
            )
        )
    return runs


@dataclass
class Learnt:
    """A seed's learning: the agent, its greedy table, rounds, episodes, the last validation."""

    agent: SarsaAgent
    table: np.ndarray
    rounds: int
    episodes: int
    records: list[LearningRecord]
    runs: list[LapRun]

    @property
    def crashes(self) -> int:
        """Validation runs that did not finish their flying lap."""
        return sum(r.outcome != FINISH for r in self.runs)


def learn(spec: LapExperimentSpec, track: Track, env: LapEnv, seed: int, keep: bool = False) -> Learnt:
    """SARSA(0) in validation-aware rounds (module docstring); ``keep``: traces of the last validation."""
    grid = make_grid(spec)
    explore, draw = generators(seed, 2)
    agent = SarsaAgent(
        grid.n_states,
        len(spec.controls()),
        rule=rule_for(spec.rule, epsilon=spec.epsilon, eta=spec.eta),
        gamma=spec.gamma,
        alpha=spec.alpha or None,
    )
    width, length = track.width, track.length

    def start(_: int) -> dict[str, Any]:
        u = draw.random(4)
        return {
            "start": {
                "s": float(u[0] * length),
                "offset": float((2 * u[1] - 1) * spec.learn_offset * width),
                "heading": float((2 * u[2] - 1) * spec.learn_heading),
                "speed": float(u[3] * spec.learn_speed),
            }
        }

    visits = np.zeros(grid.n_states, dtype=np.int64)
    records, starts = [], validation_starts(spec, track)
    runs: list[LapRun] = []
    table = greedy_table(agent, spec)
    best: tuple[int, float] | None = None
    done = 0
    for _ in range(spec.rounds):
        records.append(
            train(
                env,
                agent,
                grid,
                episodes=spec.episodes,
                max_steps=env.max_steps,
                rng=explore,
                reset_options=start,
                env_seed=0,
                visits=visits,
            )
        )
        done += 1
        candidate = greedy_table(agent, spec)
        tried = validate(env, grid, candidate, starts, keep=False)
        score = _score(tried)
        if best is None or score < best:  # keep the best round's policy, as race learn does
            best, table, runs = score, candidate, tried
        if score[0] == 0:
            break
    if keep:
        runs = validate(env, grid, table, starts, keep=True)
    return Learnt(agent, table, done, sum(rec.episodes for rec in records), records, runs)


def _score(runs: list[LapRun]) -> tuple[int, float]:
    """(crashes, slowest lap [s]) of a validation: fewer crashes first, then the faster."""
    times = [r.lap_time for r in runs if r.outcome == FINISH]
    return sum(r.outcome != FINISH for r in runs), max(times) if times else math.inf
