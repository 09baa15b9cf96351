"""The race's game car on tyre: Table 5.5.2 as steering targets, resolution, the box, its own state."""

import math
from dataclasses import replace

import numpy as np
import pytest

from learners.errors import InputError
from sim.commands.main import main
from sim.dynamics.tyre import DIVERGED, RaceTyres
from sim.race.env import RaceEnv
from sim.race.experiment import Validation, make_env, run_validation, setup
from sim.race.feasibility import feasibility
from sim.race.game_physics import GameRaceWorld, game_substeps
from sim.race.handcrafted import TablePolicy, reference_actions
from sim.race.reachable import depth_of, look_ahead, reachable_feasibility
from sim.race.spec import CarSettings, RaceExperimentSpec
from sim.race.starts import experiment_grid, start_feasibility, validation_starts
from sim.race.tyre_physics import TyreRaceWorld
from sim.scenario.schema import ScenarioError, loads


@pytest.fixture(scope="module")
def thesis():
    return setup("race_thesis", model="tyre")


def reference(thesis, **tyre) -> Validation:
    """Table 5.5.2's policy on the game car from the 25 validation starts."""
    spec, track = thesis
    spec = replace(spec, tyre=replace(spec.tyre, **tyre))
    grid = experiment_grid(spec, track)
    env = make_env(spec, track, grid)
    policy = TablePolicy(grid, reference_actions(env.actions))
    return run_validation(spec, env, grid, policy, keep=False)


def finished(thesis, **tyre) -> int:
    """How many of the 25 starts :func:`reference` finishes."""
    return reference(thesis, **tyre).finished


def world(thesis, **tyre) -> GameRaceWorld:
    spec, track = thesis
    spec = replace(spec, tyre=replace(spec.tyre, **tyre))
    return GameRaceWorld(track, spec.car_settings(), spec.tyre, spec.controls())


def place(w: GameRaceWorld, s: float, d: float, alpha: float) -> None:
    t = w.track
    w.reset(t.position(s, t.width / 2 - d), alpha)


def test_game_race__default_tyre_is_the_game_car_with_the_nudges_steady_steering(thesis):
    spec, track = thesis
    assert spec.game
    steering = [math.degrees(a) for a, _ in spec.controls()]
    assert steering == pytest.approx([-9.9003, 0.0, 9.9003], abs=1e-4)  # atan(L·Δα/(V·Δt)), Δα = ±20°
    assert {c for _, c in spec.controls()} == {"hold"}
    assert isinstance(make_env(spec, track).world, GameRaceWorld)
    thesis_actions = replace(spec, car_actions=replace(spec.car_actions, interface="thesis"))
    assert isinstance(make_env(thesis_actions, track).world, TyreRaceWorld)  # the old interface, old bytes


def test_game_race__reference_policy_finishes_and_falls_monotonically_with_grip(thesis):
    # acceptance: ≥ 21/25 at μ = 0.9, ≥ 19/25 at μ = 0.5, non-increasing as μ falls 1.5 → 0.1
    # (measured: 23 from 1.5 to 0.36, 19 at 0.3 … 0.2, 15 at 0.15, 2 at 0.1)
    validations = [reference(thesis, mu=mu) for mu in (1.5, 1.2, 0.9, 0.7, 0.5, 0.36, 0.3, 0.2, 0.15, 0.1)]
    counts = [v.finished for v in validations]
    assert counts[2] >= 21 and counts[4] >= 19
    for v in validations:  # the action search never calls a start the policy finished infeasible
        assert v.feasible_finished == v.finished
    assert all(a >= b for a, b in zip(counts, counts[1:], strict=False)), counts
    assert counts[-1] < 10  # ice


@pytest.mark.parametrize("mu", [0.36, 0.9])
def test_game_race__finishes_converge_in_the_substeps(thesis, mu):
    spec, _ = thesis
    default = game_substeps(spec.tyre, spec.car_settings())
    assert default == 8  # h = 12.5 ms ≤ m·V/C = 13.3 ms
    assert abs(finished(thesis, mu=mu) - finished(thesis, mu=mu, car_substeps=4 * default)) <= 1


def test_game_race__holds_v_on_a_straight_and_reads_its_own_state(thesis):
    w = world(thesis)
    place(w, 0.1, 0.25, math.pi / 2)
    x0, y0 = w.position
    assert w.act(1) == ""
    assert w.position == pytest.approx((x0, y0 + 0.1), abs=1e-9)  # rolling at V along the heading
    d, v = w.state()
    assert d == pytest.approx(0.25, abs=1e-9) and v == pytest.approx(0.0, abs=1e-12)
    place(w, 1.0, 0.25, math.pi / 2)
    w.act(2)  # steering to +9.9°: the car turns left, towards the left kerb (v < 0)
    d, v = w.state()
    vx, vy = w.reference_velocity()
    normal = w.left_kerb().normal
    assert v == pytest.approx(vx * normal[0] + vy * normal[1]) and v < 0  # P's own velocity, no command
    readings = w.readings()
    assert readings["steer"] == pytest.approx(math.radians(9.9003), abs=1e-5)  # slewed within the step
    assert readings["yaw_rate"] > 0
    assert all(isinstance(x, float) and math.isfinite(x) for x in readings.values())


def test_game_race__collides_as_a_box(thesis):
    w = world(thesis)
    # P 1 cm off the left kerb, heading along the track: the 3 cm wide box already overlaps it
    place(w, 1.0, 0.01, math.pi / 2)
    assert w.act(1) == "off track"
    place(w, 1.0, 0.02, math.pi / 2)  # 1.5 cm of half-width: clear
    assert w.act(1) == ""
    # square to the kerb 5 cm away: the box's nose (3.5 cm ahead of P) hits it within the step
    place(w, 1.0, 0.05, math.pi)
    assert w.act(1) == "off track"


def replay(w: GameRaceWorld, fast: bool) -> list:
    w.fast = fast
    out = []
    for episode in range(2):
        place(w, 0.1, 0.2 + 0.05 * episode, math.radians(80))
        for k in range(30):
            event = w.act(int(1 + np.sign(math.sin(k / 3))))
            out.append((event, w.position, w.heading, w.state(), *w.readings().values()))
            if event:
                break
    return out


@pytest.mark.parametrize("mu", [0.9, 0.15])
def test_game_race__replays_bit_for_bit_and_fast_path_equals_public_api(thesis, mu):
    w = world(thesis, mu=mu)
    fast = replay(w, True)
    assert fast == replay(w, True) == replay(world(thesis, mu=mu), True)
    assert fast == replay(w, False)


def _random_run(w: GameRaceWorld, fast: bool, saved: tuple) -> tuple:
    """One decision step of each of w's controls from ``saved``: everything the step leaves, as bits."""
    out = []
    for action in range(len(w.controls)):
        w.restore(saved)
        w.fast = fast
        event = w.act(action)
        out.append((event, w.divergence, w.position, w.body.angle, w._motion, w.car_model.memory(),
                    w.car_model._cd, w.car_model._k22, w.car_model._k12, tuple(w.skids)))
    return tuple(out)


def test_game_race__fast_loop_is_the_public_loop_bit_for_bit_from_random_states(thesis):
    """The fused fast loop (force model inline) against substep + pymunk's API over random states and cars."""
    spec, track = thesis
    rng = np.random.default_rng(5)
    seen = {"braked": 0, "saturated": 0, "slewed": 0, "unloaded": 0, "event": 0, "guard": 0, "throttle": 0}
    for _ in range(24):
        tyre = replace(spec.tyre, mu=float(10 ** rng.uniform(-1.5, 0.5)),
                       front_stiffness=float(rng.choice([0.0, 10 ** rng.uniform(-0.5, 2)])),
                       rear_stiffness=float(rng.choice([0.0, 10 ** rng.uniform(-0.5, 2)])),
                       cog_height=float(rng.choice([0.0, rng.uniform(0.0, 0.2)])),
                       power=float(rng.uniform(0.05, 3.0)), brake_balance=float(rng.uniform(0, 1)),
                       steer_rate=float(rng.uniform(20, 2000)), car_substeps=int(rng.integers(8, 13)))
        controls = tuple((float(rng.uniform(-1.2, 1.2)), c) for c in
                         ("hold", -1.0, float(rng.uniform(-1, 0)), 0.0, float(rng.uniform(0, 1)), 1.0))
        w = GameRaceWorld(track, spec.car_settings(), tyre, controls)
        for _ in range(6):
            s, d = float(rng.uniform(0.3, 3.0)), float(rng.uniform(0.1, 0.4))
            place(w, s, d, float(rng.uniform(0, 2 * math.pi)))
            speed, angle = float(rng.uniform(0, 2.5)), float(rng.uniform(-math.pi, math.pi))
            w.body.velocity = (speed * math.cos(angle), speed * math.sin(angle))
            w.body.angular_velocity = float(rng.uniform(-30, 30))
            w._motion = (*w.body.velocity, w.body.angular_velocity, w.body.angle)
            w.car_model.recall((float(rng.uniform(-0.6, 0.6)), float(rng.normal(0, 2)), (False, False),
                                (0.0, 0.0, 0.0)))
            saved = w.save()
            fast = _random_run(w, True, saved)
            assert fast == _random_run(w, False, saved)
            for event, divergence, *_, memory, _cd, _k22, _k12, skids in fast:
                seen["braked"] += memory[1] < 0
                seen["throttle"] += memory[1] > 0
                seen["saturated"] += any(skids)
                seen["slewed"] += memory[0] != saved[-1][0]
                seen["unloaded"] += min(w.car_model.loads()) == 0.0
                seen["event"] += event in ("off track", "finish")
                seen["guard"] += "guard" in divergence
    assert min(seen.values()) > 0 and seen["saturated"] > 50, seen  # every branch ran


def test_game_race__readings_and_state_are_the_properties_bit_for_bit(thesis):
    w = world(thesis, mu=0.15)  # low grip: slides, skids and slews all appear
    place(w, 0.1, 0.2, math.radians(80))
    seen = 0
    for k in range(40):
        event = w.act(int(1 + np.sign(math.sin(k / 3))))
        readings, (vx, vy), slips = w.readings(), w.reference_velocity(), w.slip_angles()
        d, (nx, ny) = w.kerb_d_normal()
        assert (readings["vx"], readings["vy"]) == (vx, vy)
        assert (readings["alpha_front"], readings["alpha_rear"]) == (slips["front"], slips["rear"])
        assert w.state() == (d, vx * nx + vy * ny)
        seen += slips["front"] != 0.0 and readings["yaw_rate"] != 0.0
        if event:
            break
    assert seen > 5


def test_game_race__film_labels_are_formatted_once_per_control(thesis):
    spec, track = thesis
    controls = ((0.0, "hold"), (-0.0, "hold"), (math.radians(9.9), -0.0), (0.1, 0.5))
    env = RaceEnv(track, spec.car_settings(), model="tyre", tyres=spec.tyre, controls=controls,
                  actions=(-1.0, 0.0, 1.0, 2.0))
    want = ["δ* +0°, hold", "δ* -0°, hold", "δ* +9.9°, -0", "δ* +5.73°, +0.5"]
    assert [env._game_label(c) for c in controls] == want == [env._game_label(c) for c in controls]
    assert env._game_label((-0.0, "hold")) == want[1] and env._game_label((0.0, -0.0)) == "δ* +0°, -0"


def test_game_race__commands_brake_and_throttle(thesis):
    spec, track = thesis
    controls = ((0.0, -1.0), (0.0, 0.0), (0.0, 1.0))
    w = GameRaceWorld(track, spec.car_settings(), spec.tyre, controls)
    speeds = []
    for action in range(3):
        place(w, 0.5, 0.25, math.pi / 2)
        w.act(action)
        speeds.append(math.hypot(*w.reference_velocity()))
    # brake 1.5 N (≥ μ·m·g = 0.88 N: locks, μg = 8.8 m/s²) stops 1 m/s within 0.1 s; coasting keeps V;
    # full throttle asks 1 N (P/u = 2 W allows more below 2 m/s): the rear spins at μ·N_r, N_r raised by
    # the transfer F·h_cg/L, so F = μ·m·g·(a_f/L)/(1 − μ·h_cg/L) = 0.538 N, 5.38 m/s² (less in the first
    # substep, which has no transfer yet)
    assert speeds[0] == pytest.approx(0.12, abs=0.02)
    assert speeds[1] == pytest.approx(1.0, abs=1e-9)
    assert speeds[2] == pytest.approx(1.0 + 0.1 * 0.9 * 9.81 * 0.5 / (1 - 0.9 * 0.2), abs=0.02)


@pytest.mark.parametrize("fast", [True, False])
def test_game_race__divergence_is_an_event_not_a_traceback(thesis, fast):
    spec, track = thesis
    env = make_env(spec, track)
    env.world.fast = fast
    env.reset(options={"start": {"s": 0.1, "d": 0.25, "angle": 90.0}})
    env.step(1)
    before = env.world.position
    env.world.body.velocity = (math.nan, 0.0)
    obs, reward, terminated, _, info = env.step(1)
    assert terminated and info["outcome"] == DIVERGED and reward == -1.0  # rewarded as a crash
    assert env.world.position == before and np.all(np.isfinite(obs))
    assert env.world.act(1) == DIVERGED


BAD_ACTIONS = [
    ("[car_actions]\nsteering = [-10, 0, 95]\n", "car_actions.steering", "95"),
    ("[car_actions]\nsteering = [-10, 10]\n", "car_actions.steering", "one value per nudge"),
    ("[car_actions]\nsteering = [-10, 0, 50]\n", "car_actions.steering", "within the lock"),
    ("[car_actions]\nlongitudinal = [1.5, 0, 0]\n", "car_actions.longitudinal", "1.5"),
    ("[car_actions]\ninterface = \"arcade\"\n", "car_actions.interface", "arcade"),
    ("[car_actions]\nsteering = [0, 0, 0]\nlongitudinal = [0, 0, 0]\n", "car_actions.steering", "distinct"),
    ("[tyre]\ncar_substeps = 2\n", "tyre.car_substeps", "travel"),
    ("[tyre]\nbrake_balance = 1.2\n", "tyre.brake_balance", "1.2"),
]


@pytest.mark.parametrize("table, key, words", BAD_ACTIONS)
def test_game_race__bad_actions_and_tyre_values_are_one_line_errors(tmp_path, capsys, table, key, words):
    text = 'kind = "experiment"\ntrack = "thesis"\nmodel = "tyre"\n' + table
    with pytest.raises(ScenarioError) as caught:
        loads(RaceExperimentSpec, text, source="exp.toml")
    assert len(caught.value.problems) == 1 and key in str(caught.value) and words in str(caught.value)
    path = tmp_path / "exp.toml"
    path.write_text(text)
    argv = ["race", "handcrafted", "thesis", "--experiment", str(path), "--out", str(tmp_path / "o")]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and key.split(".")[-1] in err


def test_game_race__box_must_fit_and_controls_match_the_nudges(thesis):
    _, track = thesis
    with pytest.raises(InputError, match="tyre.width"):
        setup("race_thesis", model="tyre", tyre=RaceTyres(width=0.6))
    with pytest.raises(ValueError, match="one per nudge"):
        RaceEnv(track, CarSettings(), model="tyre", controls=((0.0, "hold"),))


def test_game_race__feasibility_is_the_action_search_on_tyre(thesis):
    # acceptance: starts 6 and 20 of the thesis track are finished on dry asphalt and, where the grip
    # cannot turn the car in time (μ = 0.2), reported infeasible with the reason
    spec, track = thesis
    for mu, infeasible in ((0.9, [1, 25]), (0.2, [1, 2, 6, 20, 24, 25])):
        on = replace(spec, tyre=replace(spec.tyre, mu=mu))
        grid = experiment_grid(on, track)
        env = make_env(on, track, grid)
        policy = TablePolicy(grid, reference_actions(env.actions))
        validation = run_validation(on, env, grid, policy, keep=False)
        assert validation.infeasible == infeasible
        assert validation.feasible_finished == validation.n_feasible  # every feasible start finished
        reasons = validation.infeasible_reasons()
        assert len(reasons) == len(infeasible) and all("no sequence of the 3 actions" in r for r in reasons)
        assert validation.test_short == "tyre action search"
    physics = replace(spec, model="physics")
    assert start_feasibility(physics, validation_starts(grid, 0.1), track.width, physics.actions, track) == [
        feasibility(st["d"], st["v"], width=track.width, speed=1.0, dt=0.1, turn_deg=20.0, car_radius=0.001)
        for st in validation_starts(grid, 0.1)]  # kinematic/physics keep the turning-radius test


def test_game_race__feasibility_search_is_cached_and_says_moving_along(thesis):
    spec, track = thesis
    starts = [{"s": 0.1, "d": 0.25, "v": 0.0}, {"s": 0.1, "d": 0.05, "v": -0.8}]
    first = reachable_feasibility(spec, track, starts)
    assert first[0].feasible and "along the kerbs" in first[0].reason and not first[1].feasible
    assert all(a is b for a, b in zip(first, reachable_feasibility(spec, track, starts), strict=True))
    assert look_ahead(spec, -0.8) == 4 and look_ahead(spec, 0.4) == 3  # 1 + ⌈53.1°/20°⌉, 1 + ⌈23.6°/20°⌉
    assert depth_of(spec, -0.8) == 4 + 3  # β·V/(μ·g·Δt) = 0.927/0.883 → 2 steps < K
    ice = replace(spec, tyre=replace(spec.tyre, mu=0.1))
    assert depth_of(ice, -0.8) == 10 + 3  # 0.927 rad at ≤ 0.981 rad/s: 10 steps


def test_game_race__restore_continues_as_if_never_left(thesis):
    w = world(thesis)
    place(w, 0.5, 0.25, math.radians(80))
    w.act(2)
    saved = w.save()
    w.act(0)
    w.act(2)
    after = (w.position, w.heading, w.state(), w.reference_velocity())
    w.restore(saved)
    w.act(1)  # elsewhere, then back
    w.restore(saved)
    w.act(0)
    w.act(2)
    again = (w.position, w.heading, w.state(), w.reference_velocity())
    flat = [np.concatenate([np.ravel(x) for x in values]) for values in (after, again)]
    assert np.allclose(flat[0], flat[1], rtol=0, atol=1e-12)
