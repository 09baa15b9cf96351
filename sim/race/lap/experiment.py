"""The lap task composed: experiment, car, track, limits, env, grid; SARSA(0) and the flying-lap validation.

Learning: each episode starts at a station drawn uniformly round the lap, a lateral offset
within ±``learn_offset``·W, a heading offset within ±``learn_heading`` and a speed within
[0, ``learn_speed``] (one generator of the seed draws them, another explores), and ends at the
finish line, a kerb or the step limit. Rounds as ``race learn`` runs them: learn (``episodes``
exploring by the rule, then ``greedy_episodes`` greedy ones, SARSA updating throughout), validate
greedily from every start of the grid, stop once every start laps clean, else learn greedily
``replays`` times from each start that crashed and go on; the round with the fewest crashes (then
the fastest slowest lap) is the policy kept.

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
from learners.selection import make_rule, rule_for
from sim.dynamics.car import substeps_for
from sim.race.game_physics import car_model
from sim.race.lap.assist import make_assist
from sim.race.lap.car import CarSpec, load_car
from sim.race.lap.env import FINISH, LapEnv, collision_substeps
from sim.race.lap.spec import LapExperimentSpec, load_lap_experiment, station_count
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
    assist = None
    if spec.interface == "assisted":
        assist = make_assist(
            lim.line,
            [car.limit_car(p * spec.mu) for p in spec.paces],
            tyres,
            lookahead_min=spec.pursuit_min * car.wheelbase,
            pursuit_time=spec.pursuit_time,
            speed_lead=spec.speed_lead,
            speed_band=spec.speed_band,
            grip_margin=spec.grip_margin,
        )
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
        assist=assist,
        assisted=spec.assisted() if assist is not None else (),
    )


def make_grid(spec: LapExperimentSpec, track: Track) -> Grid:
    """d/W × ψ × v × demand × station, the spec's inner edges between ±inf (no edges: one cell).

    Station cells split the lap [0, L) into :func:`station_count` equal cells.
    """
    inf = math.inf
    n = station_count(track.length, track.width, spec.station_cell)
    stations = tuple(track.length * i / n for i in range(1, n))
    return Grid(
        [
            Axis("d/W", "", (-inf, *spec.d_cells, inf)),
            Axis("ψ", "°", (-inf, *spec.heading_cells, inf)),
            Axis("v", "m/s", (-inf, *spec.speed_cells, inf)),
            Axis("demand", "", (-inf, *spec.demand_cells, inf)),
            Axis("station", "m", (-inf, *stations, inf)),
        ]
    )


def tie_order(spec: LapExperimentSpec) -> list[int]:
    """Actions in the order ties go (an unlearnt state drives the first).

    Assisted: the slowest pace, then the smallest |trim|; direct: the smallest |δ*|, then |c|.
    """
    if spec.interface == "assisted":
        acts = spec.assisted()
        return sorted(range(len(acts)), key=lambda i: (acts[i][1], abs(acts[i][0]), i))
    controls = spec.controls()
    return sorted(range(len(controls)), key=lambda i: (abs(controls[i][0]), abs(controls[i][1]), i))


def greedy_table(agent: SarsaAgent, spec: LapExperimentSpec) -> np.ndarray:
    """Each state's greedy action, ties broken by :func:`tie_order`."""
    order = tie_order(spec)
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


def learning_start(spec: LapExperimentSpec, track: Track, u: np.ndarray) -> dict[str, float]:
    """A learning start from 4 uniform draws ``u`` in [0, 1).

    A station round the lap, an offset within ±``learn_offset``·W, a heading offset within
    ±``learn_heading`` [°], a speed in [0, ``learn_speed``].
    """
    return {
        "s": float(u[0] * track.length),
        "offset": float((2 * u[1] - 1) * spec.learn_offset * track.width),
        "heading": float((2 * u[2] - 1) * spec.learn_heading),
        "speed": float(u[3] * spec.learn_speed),
    }


def validation_starts(spec: LapExperimentSpec, track: Track) -> list[dict[str, float]]:
    """The grid of starts: offsets × headings × speeds, ``validate_back`` before the finish line.

    An open track: on its start line at rest (its limit is a standing start's), the run timed from
    there to its end.
    """
    s = track.length - spec.validate_back if track.closed else 0.0
    speeds = spec.validate_speeds if track.closed else (0.0,)
    return [
        {"s": s, "offset": o * track.width, "heading": h, "speed": v}
        for o in spec.validate_offsets
        for h in spec.validate_headings
        for v in speeds
    ]


INFEASIBLE = "faster than the corner allows"  # why a start is infeasible (Verdict.why_infeasible)


def start_limit(start: dict[str, float], lim: Limits) -> float:
    """The cornering limit √(μg/|κ|) [m/s] at a start's station.

    The larger of the centre line's and the racing line's (inf on a straight).
    """
    s = float(start["s"])
    centre = lim.centre
    i = min(int(np.searchsorted(centre.s, s)), len(centre.v_lim) - 1)
    arc = float(np.interp(s, lim.line.s, lim.racing.s))
    j = min(int(np.searchsorted(lim.racing.s, arc)), len(lim.racing.v_lim) - 1)
    return max(float(centre.v_lim[i]), float(lim.racing.v_lim[j]))


def split_starts(
    starts: list[dict[str, float]], lim: Limits
) -> tuple[list[dict[str, float]], list[dict[str, float]]]:
    """(feasible, infeasible) starts.

    A start faster than the cornering limit where it stands cannot hold its bend at any steering,
    so no policy is held to save it (as the race's 5.7.1 test).
    """
    feasible: list[dict[str, float]] = []
    infeasible: list[dict[str, float]] = []
    for start in starts:
        (feasible if float(start.get("speed", 0.0)) <= start_limit(start, lim) else infeasible).append(start)
    return feasible, infeasible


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


def learn(
    spec: LapExperimentSpec,
    track: Track,
    env: LapEnv,
    seed: int,
    keep: bool = False,
    lim: Limits | None = None,
) -> Learnt:
    """SARSA(0) in validation-aware rounds (module docstring); ``keep``: traces of the last validation.

    ``lim``: validate from the feasible starts only (:func:`split_starts`); None: from every start.
    """
    grid = make_grid(spec, track)
    explore, draw = generators(seed, 2)
    agent = SarsaAgent(
        grid.n_states,
        spec.n_actions(),
        rule=rule_for(spec.rule, epsilon=spec.epsilon, eta=spec.eta),
        gamma=spec.gamma,
        alpha=spec.alpha or None,
    )

    def start(_: int) -> dict[str, Any]:
        return {"start": learning_start(spec, track, draw.random(4))}

    visits = np.zeros(grid.n_states, dtype=np.int64)
    records, starts = [], validation_starts(spec, track)
    if lim is not None:
        starts = split_starts(starts, lim)[0]
    runs: list[LapRun] = []
    table = greedy_table(agent, spec)
    best: tuple[int, float] | None = None
    done = 0
    rule, greedy = agent.rule, make_rule("greedy")

    def learn_on(episodes: int, options: Any) -> None:
        records.append(
            train(env, agent, grid, episodes=episodes, max_steps=env.max_steps, rng=explore,
                  reset_options=options, env_seed=0, visits=visits)
        )

    for _ in range(spec.rounds):
        learn_on(spec.episodes, start)
        if spec.greedy_episodes:  # SARSA on the greedy policy: the values of what validation drives
            agent.rule = greedy
            learn_on(spec.greedy_episodes, start)
            agent.rule = rule
        done += 1
        candidate = greedy_table(agent, spec)
        tried = validate(env, grid, candidate, starts, keep=False)
        score = _score(tried)
        if best is None or score < best:  # keep the best round's policy, as race learn does
            best, table, runs = score, candidate, tried
        if score[0] == 0:
            break
        crashed = [r.start for r in tried if r.outcome != FINISH]
        if spec.replays and done < spec.rounds:  # learn greedily where this round's policy crashed
            agent.rule = greedy
            for _ in range(spec.replays):
                learn_on(len(crashed), lambda i, c=crashed: {"start": c[i % len(c)], "flying": True})
            agent.rule = rule
    if keep:
        runs = validate(env, grid, table, starts, keep=True)
    return Learnt(agent, table, done, sum(rec.episodes for rec in records), records, runs)


def _score(runs: list[LapRun]) -> tuple[int, float]:
    """(crashes, slowest lap [s]) of a validation: fewer crashes first, then the faster."""
    times = [r.lap_time for r in runs if r.outcome == FINISH]
    return sum(r.outcome != FINISH for r in runs), max(times) if times else math.inf
