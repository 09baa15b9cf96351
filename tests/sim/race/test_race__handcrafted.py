import numpy as np
import pytest

from learners.episodes import validate
from sim.race.env import RaceEnv
from sim.race.experiment import run_validation, thesis_index
from sim.race.feasibility import feasibility, turning_radius
from sim.race.handcrafted import TablePolicy, linear_policy, linear_table, race_grid, reference_actions
from sim.race.spec import load_experiment
from sim.race.starts import validation_starts
from sim.race.tables import THESIS_5_5_1
from sim.track.spec import load_track


@pytest.fixture(scope="module")
def thesis():
    spec = load_experiment("scenarios/experiments/race_thesis.toml")
    return spec, load_track("scenarios/tracks/thesis.toml").build()


def test_race__linear_policy_matches_table_5_5_1():
    table = linear_table(race_grid(3.0, 6.0, 9, 6), max_nudge=9.0)
    assert np.abs(table - np.array(THESIS_5_5_1)).max() <= 0.051
    assert table[3, 1] == pytest.approx(-3.25)  # the thesis's example Δα^π(1.15, −3.0) = −3.3


def test_race__turning_radius_5_7_1():
    assert turning_radius(0.1, 1.0, 20.0) == pytest.approx(0.288, abs=5e-4)
    assert turning_radius(0.1, 1.0, 20.0) == pytest.approx(0.05 / np.sin(np.radians(10)))


def test_race__feasibility_marks_the_thesis_extreme_starts():
    grid = race_grid(0.5, 1.0)
    bad = [s + 1 for s, st in enumerate(validation_starts(grid, 0.1))
           if not feasibility(st["d"], st["v"], width=0.5, speed=1.0, dt=0.1, turn_deg=20).feasible]
    assert bad == [1, 2, 24, 25]
    assert thesis_index(grid, grid.index((0.05, -0.8))) == 1
    assert thesis_index(grid, grid.index((0.45, 0.8))) == 25


def test_race__reference_policy_finishes_21_of_25_failing_only_where_infeasible(thesis):
    spec, track = thesis
    grid = race_grid(track.width, spec.speed)
    env = RaceEnv(track, spec.car_settings(), max_steps=spec.step_limit(track.length))
    policy = TablePolicy(grid, reference_actions(env.actions))
    validation = run_validation(spec, env, grid, policy, keep=False)
    assert validation.share == "21/25 (84 %)"
    assert validation.failed == validation.infeasible == [1, 2, 24, 25]
    assert min(r.length for r in validation.runs if r.outcome == "finish") >= 60


def test_race__bigger_car_touches_sooner_and_the_test_says_where(thesis):
    spec, track = thesis
    from dataclasses import replace
    big = replace(spec, car_radius=0.005)
    grid = race_grid(track.width, spec.speed)
    env = RaceEnv(track, big.car_settings(), max_steps=big.step_limit(track.length))
    validation = run_validation(big, env, grid, TablePolicy(grid, reference_actions(env.actions)), keep=False)
    assert validation.failed == validation.infeasible == [1, 2, 6, 20, 24, 25]


def test_race__linear_policy_fig_5_5_1_only_6_fails_early(thesis):
    spec, track = thesis
    grid = race_grid(track.width, 0.7, 9, 6)
    early = []
    for nudge in (6.0, 9.0, 12.0, 15.0, 18.0):
        policy, values = linear_policy(grid, max_nudge=nudge)
        from dataclasses import replace
        env = RaceEnv(track, replace(spec, speed=0.7).car_settings(), actions=values, max_steps=300)
        start = {"s": 0.01, "d": grid.axis_midpoints(0)[2], "angle": 50.0}
        run = validate(env, policy, starts=[start], max_steps=300)[0]
        if run.trajectory[-1].extra["s"] < 1.0:
            early.append(nudge)
    assert early == [6.0]
