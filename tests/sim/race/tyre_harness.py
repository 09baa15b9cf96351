"""Helpers for the tyre race experiments (not a test): the reference policy on TyreRaceWorld.

Run as a script for the finish counts per μ (the issue's expectations: 21 ± 1 of 25 at μ = 0.9,
fewer than 10 at 0.1; the crude heading-rate cap gives 21 down to 0.36, 19 at 0.2, 15 at 0.15,
0 at 0.1)::

    PYTHONPATH=. python tests/sim/race/tyre_harness.py [μ ...]
"""

from __future__ import annotations

import math
import sys

from sim.dynamics.tyre import RaceTyres
from sim.race.bench import env_rate
from sim.race.env import RaceEnv
from sim.race.experiment import Validation, run_validation
from sim.race.handcrafted import TablePolicy, race_grid, reference_actions
from sim.race.spec import RaceExperimentSpec, load_experiment
from sim.race.tyre_physics import TyreRaceWorld
from sim.track.spec import load_track
from sim.track.track import Track

MUS = (0.9, 0.36, 0.2, 0.15, 0.1)
BIG = 1e9  # stiffness [N/rad] and drive [N] of the high-grip limit


def thesis() -> tuple[RaceExperimentSpec, Track]:
    """The thesis experiment and track."""
    return (load_experiment("scenarios/experiments/race_thesis.toml"),
            load_track("scenarios/tracks/thesis.toml").build())


def high_grip(**overrides: float) -> RaceTyres:
    """Very large μ, stiffness and drive: the no-slip limit."""
    return RaceTyres(mu=1e6, front_stiffness=BIG, rear_stiffness=BIG, drive_force=BIG,
                        **overrides)


def tyre_env(spec: RaceExperimentSpec, track: Track, tyre: RaceTyres | None) -> RaceEnv:
    """The thesis race env; its world swapped for a TyreRaceWorld (``tyre`` None: today's world)."""
    env = RaceEnv(track, spec.car_settings(), max_steps=spec.step_limit(track.length))
    if tyre is not None:
        env.world = TyreRaceWorld(track, env.car, tyre)
    return env


def reference_validation(spec: RaceExperimentSpec, env: RaceEnv, keep: bool = False) -> Validation:
    """Table 5.5.2's policy from all 25 validation starts."""
    grid = race_grid(env.track.width, spec.speed)
    return run_validation(spec, env, grid, TablePolicy(grid, reference_actions(env.actions)), keep=keep)


def finish_counts(mus: tuple[float, ...] = MUS, **overrides: float) -> dict[float, Validation]:
    """μ → the reference policy's validation on the tyre world."""
    spec, track = thesis()
    return {mu: reference_validation(spec, tyre_env(spec, track, RaceTyres(mu=mu, **overrides)))
            for mu in mus}


def point_car_runs(spec: RaceExperimentSpec, track: Track) -> list[tuple[dict, list, str]]:
    """Per start on today's world: (start, [(position, heading, s, action [rad]), ...], outcome)."""
    env = tyre_env(spec, track, None)
    grid = race_grid(track.width, spec.speed)
    policy = TablePolicy(grid, reference_actions(env.actions))
    from sim.race.starts import validation_starts
    out = []
    for start in validation_starts(grid, spec.validate_s):
        obs, _ = env.reset(options={"start": start})
        rec = []
        while True:
            pos = env.world.position
            a = policy(obs)
            rec.append((pos, env.world.heading, track.locate(pos).s, math.radians(env.actions[a])))
            obs, _, terminated, truncated, info = env.step(a)
            if terminated or truncated:
                break
        rec.append((env.world.position, env.world.heading, math.nan, 0.0))
        out.append((start, rec, info["outcome"]))
    return out


def bend_errors(tyre: RaceTyres, from_s: float = 4.8) -> list[float]:
    """Largest distance [m] of the tyre car from the point car through the bend, per finishing start.

    Both start at the point car's pose at its first step past ``from_s`` (the straight ends at
    5 m) and take the point car's actions (same start, same action sequence) until the point
    car finishes.
    """
    spec, track = thesis()
    world = TyreRaceWorld(track, spec.car_settings(), tyre)
    worst = []
    for _, rec, outcome in point_car_runs(spec, track):
        if outcome != "finish":
            continue
        k0 = next(i for i, r in enumerate(rec) if r[2] > from_s)
        world.reset(rec[k0][0], rec[k0][1])
        errs = []
        for k in range(k0, len(rec) - 1):
            if world.advance(rec[k][3]):
                break
            errs.append(math.dist(world.position, rec[k + 1][0]))
        worst.append(max(errs))
    return worst


def step_times(n: int = 3000, repeats: int = 7) -> tuple[float, float]:
    """(today's, tyre) race env step [µs], reference policy, no snapshots; best of interleaved repeats."""

    spec, track = thesis()
    envs = [tyre_env(spec, track, None), tyre_env(spec, track, RaceTyres())]
    grid = race_grid(track.width, spec.speed)
    best = [math.inf, math.inf]
    for _ in range(repeats):
        for i, env in enumerate(envs):
            env.record_default = False
            policy = TablePolicy(grid, reference_actions(env.actions))
            best[i] = min(best[i], 1e6 / env_rate(env, policy, n))  # [µs/step]
    return best[0], best[1]


if __name__ == "__main__":
    mus = tuple(float(x) for x in sys.argv[1:]) or MUS
    for mu, val in finish_counts(mus).items():
        outcomes = {}
        for r in val.runs:
            outcomes[r.outcome] = outcomes.get(r.outcome, 0) + 1
        print(f"μ = {mu:g}: {val.share}, failed starts {val.failed}, outcomes {outcomes}")
    print("high grip bend errors [mm]:", [round(e * 1000, 2) for e in bend_errors(high_grip())])
    spec, track = thesis()
    print("high grip, closed loop:", reference_validation(spec, tyre_env(spec, track, high_grip())).share)
    a, b = step_times()
    print(f"race env step: today's {a:.1f} µs, tyre {b:.1f} µs, ratio {b / a:.2f}")
