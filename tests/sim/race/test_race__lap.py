"""The lap task (sim.race.lap): car files, the env's physics and timing, the seed task, the command."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from sim.dynamics.tyre import G
from sim.race.lap.car import load_car
from sim.race.lap.env import FINISH
from sim.race.lap.experiment import limits, make_env, setup, validation_starts
from sim.race.lap.pipeline import seed_task
from sim.tasks.executors import Processes
from sim.tasks.store import Runner


@pytest.fixture(scope="module")
def circuit():  # noqa: ANN201 - (spec, track, car, limits, env)
    """The shipped lap_circuit: the assisted interface (paces × trims)."""
    spec, track, car = setup("lap_circuit")
    lim = limits(car, track, spec.mu)
    return spec, track, car, lim, make_env(spec, track, car, lim)


@pytest.fixture(scope="module")
def direct():  # noqa: ANN201 - (spec, track, car, limits, env)
    """lap_circuit on the direct interface: steering targets × throttle/brake commands."""
    spec, track, car = setup("lap_circuit", interface="direct")
    lim = limits(car, track, spec.mu)
    return spec, track, car, lim, make_env(spec, track, car, lim)


def test_lap__car_files_and_froude_groups() -> None:
    """The hatchback brakes to 1 g, drives at 5000/(1200·g); the model car is the [tyre] table's default."""
    hatch, model = load_car("hatchback"), load_car("model_car")
    assert hatch.groups()["brakes B/(m·g)"] == pytest.approx(1.0, rel=1e-3)
    assert hatch.groups()["drive F/(m·g)"] == pytest.approx(5000 / (1200 * G))
    from sim.dynamics.tyre import RaceTyres

    assert model.tyres(0.9) == RaceTyres(mu=0.9)


def test_lap__throttle_from_rest_and_coasting(direct) -> None:  # noqa: ANN001
    """Throttle 0.4 (0.4 N, under the rear's traction) on the straight: v = (F/m)·t; coasting keeps v."""
    spec, track, car, lim, env = direct
    throttle = spec.controls().index((0.0, 0.4))
    coast = spec.controls().index((0.0, 0.0))
    env.reset(options={"start": {"s": 0.1}})
    for _ in range(25):
        obs, *_ = env.step(throttle)
    assert obs[2] == pytest.approx(0.4 / car.mass * 25 * spec.dt, rel=1e-3)
    for _ in range(10):
        obs2, reward, *_ = env.step(coast)
    assert obs2[2] == pytest.approx(obs[2], rel=1e-9)
    assert reward == pytest.approx(obs[2] * spec.dt, rel=1e-3)  # progress per step on the straight


def _steady_policy(env, lim, spec, track):  # noqa: ANN001, ANN202
    """A hand controller at 0.75 of the centre-line limit (it laps: a witness that the task is drivable)."""
    steer, nc = np.radians(spec.steering), len(spec.longitudinal)

    def policy(obs: np.ndarray) -> int:
        d, psi, v, *_ = obs
        e = -2.0 * (0.5 - d) * math.radians(1) - 0.5 * math.radians(psi)
        target = 0.75 * np.interp(env.s, lim.centre.s, lim.centre.v)
        command = (nc - 1 if v < 0.8 * target else nc - 2) if v < target else 0  # throttle, coast, brake
        return int(np.argmin(np.abs(steer - e))) * nc + command

    return policy


def test_lap__flying_lap_timed_at_the_crossings(direct) -> None:  # noqa: ANN001
    """A flying lap: timed from the first crossing to the second, within a step of the step count."""
    spec, track, car, lim, env = direct
    policy = _steady_policy(env, lim, spec, track)
    obs, _ = env.reset(options={"start": validation_starts(spec, track)[0], "flying": True})
    info: dict = {}
    total = 0.0
    while True:
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        total += reward
        if terminated or truncated:
            break
    assert env.outcome == FINISH
    assert lim.centre.time < info["lap_time"] < env.steps * spec.dt
    assert total == pytest.approx(track.length + spec.validate_back, abs=0.2)  # progress: approach + lap


def test_lap__assisted_constant_pace_laps_within_the_limits(circuit) -> None:  # noqa: ANN001
    """Pace 0.8 everywhere (no learning): a clean flying lap, slower than the racing line's limit at μ
    and faster than that limit at 0.8·μ scaled by √0.8 would allow no more; the aids never leave [−1, 1]."""
    from sim.race.lap.experiment import make_grid, validate

    spec, track, car, lim, env = circuit
    assert env.action_space.n == len(spec.paces) * len(spec.trims) == spec.n_actions()
    pace = spec.paces.index(0.8)
    grid = make_grid(spec, track)
    runs = validate(env, grid, np.full(grid.n_states, pace), validation_starts(spec, track)[:2])
    assert [r.outcome for r in runs] == [FINISH, FINISH]
    for r in runs:  # the line at 0.8 of the grip: corners at √0.8 of their speed, straights alike
        assert lim.racing.time < r.lap_time < lim.racing.time / math.sqrt(0.8) * 1.15


def test_lap__aids_hold_the_command_inside_the_friction_circle(circuit) -> None:  # noqa: ANN001
    """Straight ahead (no cornering): throttle up to the rear's traction, brakes up to the first lock,
    both at the grip margin (closed forms of sim.track.laptime); in a bend at μg nothing is left."""
    from sim.track.laptime import braking_limit, traction_limit

    spec, track, car, lim, env = circuit
    aids, k = env.assist, spec.grip_margin * spec.mu
    drive = aids.longitudinal(10.0, 1.0, 0.0)  # far below the target: full throttle asked
    assert drive == pytest.approx(
        min(1.0, traction_limit(k, car.mass, car.wheelbase, car.cog, car.cog_height) / car.drive_force))
    brake = aids.longitudinal(0.1, 5.0, 0.0)  # far above it: full brake asked
    locks = braking_limit(k, car.mass, car.wheelbase, car.cog, car.cog_height, car.brake_balance)
    assert brake == pytest.approx(-min(1.0, locks / car.brake_force))
    v = 2.0
    assert aids.longitudinal(0.1, v, spec.mu * G / v) == 0.0  # a_y = v·r = μg: the circle is spent
    assert aids.longitudinal(v, v, 0.0) == 0.0  # on target: coast


def test_lap__starts_faster_than_their_bend_are_infeasible(circuit) -> None:  # noqa: ANN001
    """A start over its station's cornering limit is set apart; the shipped grid's all feasible."""
    from sim.race.lap.experiment import split_starts, start_limit

    spec, track, car, lim, _ = circuit
    starts = validation_starts(spec, track)
    assert split_starts(starts, lim) == (starts, [])
    bend = {"s": 8.5, "offset": 0.0, "heading": 0.0}  # in the first 90° bend, R = 1.5 m
    limit = math.sqrt(spec.mu * G * 1.5)
    assert start_limit(bend, lim) == pytest.approx(limit, rel=0.1)  # the racing line's radius is larger
    fast, slow = {**bend, "speed": 1.2 * start_limit(bend, lim)}, {**bend, "speed": 0.9 * limit}
    assert split_starts([fast, slow], lim) == ([slow], [fast])


def test_lap__seed_task_is_the_same_in_a_worker(circuit) -> None:  # noqa: ANN001
    """One seed's arrays are byte-identical in process and on a worker process."""
    spec, track, car, *_ = circuit
    small = replace(spec, episodes=20, greedy_episodes=3, rounds=2, validate_offsets=(0.0,),
                    validate_headings=(0.0,), validate_speeds=(2.0,))
    here = seed_task((small, track, car), 7)
    there = Runner(Processes(1), progress=False).map(seed_task, [(small, track, car)], seeds=[7])[0]
    assert set(here) == set(there)
    for key in here:
        assert np.array_equal(np.asarray(here[key]), there[key], equal_nan=True), key


def test_lap__command_leads_with_the_lap_time(tmp_path, capsys) -> None:  # noqa: ANN001
    """``race learn circuit --task lap``: the verdict (starts lapped), then the lap time and the limits."""
    from verdict_helpers import _check

    from sim.commands.main import main

    out = tmp_path / "lap"
    assert main(["race", "learn", "circuit", "--task", "lap", "--episodes", "5", "--out", str(out)]) == 0
    verdict = _check(out, capsys.readouterr().out)  # one verdict for console, summary.md and page (issue 27)
    assert verdict.kind == "race learn --task lap" and verdict.done == "lapped" and verdict.total == 18
    text = (out / "summary.md").read_text(encoding="utf-8").splitlines()
    assert text[3].startswith("- lap time")
    assert "on the centre line" in text[4] and "racing line" in text[4]
    assert (out / "speed_distance.png").stat().st_size > 0 and (out / "lap.json").is_file()
    # the page in headless Chromium: no console message, every link resolves, the verdict heads it,
    # the three figures and the film (the learnt lap beside the limit's ghost) are on it
    from page_browser import visit

    seen = visit(out / "index.html", budget_ms=4000)
    assert seen.problems == []
    assert seen.dom.headings[0] == ("h1", verdict.headline())
    assert {"speed_distance.png", "gg.png", "line.png"} <= set(seen.dom.links)  # img src counts as a link
    films = {f["src"]: float(f["data-duration"]) for f in seen.dom.films}
    assert "lap.mp4" in films and films["lap.mp4"] > 0


def test_lap__bad_experiment_key_is_one_line(tmp_path, capsys) -> None:  # noqa: ANN001
    """A lap experiment with a misspelt key: exit status 2, one line naming the file, its line and the key."""
    from sim.commands.main import main

    bad = tmp_path / "lap_bad.toml"
    bad.write_text('kind = "lap-experiment"\ntrack = "circuit"\nepisods = 3\n', encoding="utf-8")
    assert (
        main(["race", "learn", "--task", "lap", "--experiment", str(bad), "--out", str(tmp_path / "o")]) == 2
    )
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "lap_bad.toml:3: episods: unknown key" in err[0]


def test_lap__film_shows_the_car_and_the_ghost(circuit, tmp_path) -> None:  # noqa: ANN001
    """lap.mp4 of a lap driven on the limit itself: the ghost keeps station with it, frames not blank."""
    import imageio.v3 as iio

    from sim.race.lap.outputs import ghost_station, write_film
    from sim.race.lap.pipeline import LapStudy, SeedResult

    spec, track, car, lim, _ = circuit
    t = np.linspace(0.0, lim.centre.time, 60)
    s = np.interp(t, lim.centre.t, lim.centre.s)
    s[-1] = 0.01  # past the line again
    xy = np.array([track.position(v) for v in s])
    rows = np.column_stack([t + 0.1, xy, np.interp(s, lim.centre.s, lim.centre.v), s, 0 * t, 0 * t])
    before = np.array([[0.0, *track.position(track.length - 0.3), 3.6, track.length - 0.3, 0.0, 0.0]])
    trace = np.vstack([before, rows])
    assert ghost_station(lim.centre.s, lim.centre.t, 1.0, track.length) == pytest.approx(
        float(np.interp(1.0, lim.centre.t, lim.centre.s)))
    result = SeedResult(1, np.array([lim.centre.time]), ["finish"], trace, 1, 1, 1)
    study = LapStudy(spec, track, car, lim, [result])
    (path,) = write_film(study, tmp_path)
    frames = iio.imread(path)
    assert len(frames) >= 50 and frames[30].std() > 10 and not np.array_equal(frames[5], frames[40])


def test_lap__open_track_runs_from_rest_to_its_end() -> None:
    """An open track: validated from rest on its start line, timed to its end, held against the
    standing start's limit; a constant pace 0.8 finishes slower than that limit, within 1.3 × it."""
    from sim.race.lap.experiment import make_grid, validate

    spec, track, car = setup("lap_circuit", "s_bend")
    assert not track.closed
    lim = limits(car, track, spec.mu)
    assert lim.centre.v[0] == 0.0 and lim.racing.time <= lim.centre.time  # from rest; the line no slower
    starts = validation_starts(spec, track)
    assert {s["s"] for s in starts} == {0.0} and {s["speed"] for s in starts} == {0.0}
    env = make_env(spec, track, car, lim)
    grid = make_grid(spec, track)
    runs = validate(env, grid, np.full(grid.n_states, spec.paces.index(0.8)), starts[:3])
    assert [r.outcome for r in runs] == [FINISH] * 3
    for r in runs:
        assert lim.racing.time < r.lap_time < 1.3 * lim.centre.time
