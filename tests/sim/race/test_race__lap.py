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
    spec, track, car = setup("lap_circuit")
    lim = limits(car, track, spec.mu)
    return spec, track, car, lim, make_env(spec, track, car, lim)


def test_lap__car_files_and_froude_groups() -> None:
    """The hatchback brakes to 1 g, drives at 5000/(1200·g); the model car is the [tyre] table's default."""
    hatch, model = load_car("hatchback"), load_car("model_car")
    assert hatch.groups()["brakes B/(m·g)"] == pytest.approx(1.0, rel=1e-3)
    assert hatch.groups()["drive F/(m·g)"] == pytest.approx(5000 / (1200 * G))
    from sim.dynamics.tyre import RaceTyres

    assert model.tyres(0.9) == RaceTyres(mu=0.9)


def test_lap__throttle_from_rest_and_coasting(circuit) -> None:  # noqa: ANN001
    """Throttle 0.4 (0.4 N, under the rear's traction) on the straight: v = (F/m)·t; coasting keeps v."""
    spec, track, car, lim, env = circuit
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
        d, psi, v, _ = obs
        e = -2.0 * (0.5 - d) * math.radians(1) - 0.5 * math.radians(psi)
        target = 0.75 * np.interp(env.s, lim.centre.s, lim.centre.v)
        command = (nc - 1 if v < 0.8 * target else nc - 2) if v < target else 0  # throttle, coast, brake
        return int(np.argmin(np.abs(steer - e))) * nc + command

    return policy


def test_lap__flying_lap_timed_at_the_crossings(circuit) -> None:  # noqa: ANN001
    """A flying lap: timed from the first crossing to the second, within a step of the step count."""
    spec, track, car, lim, env = circuit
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


def test_lap__seed_task_is_the_same_in_a_worker(circuit) -> None:  # noqa: ANN001
    """One seed's arrays are byte-identical in process and on a worker process."""
    spec, track, car, *_ = circuit
    small = replace(spec, episodes=20, rounds=1, validate_offsets=(0.0,), validate_headings=(0.0,))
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
