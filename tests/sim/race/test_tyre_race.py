"""The tyre racing car: the point car at high grip, grip-limited sliding, health, determinism."""

import math

import numpy as np
import pytest
from tyre_harness import bend_errors, high_grip, reference_validation, thesis, tyre_env

from sim.dynamics.tyre import RaceTyres
from sim.race.spec import CarSettings
from sim.race.tyre_physics import DIVERGED, TyreRaceWorld, reference_heading, yaw_rates

V = 1.0


@pytest.fixture(scope="module")
def setup():
    return thesis()


def world(setup, tyre: RaceTyres, **kwargs) -> TyreRaceWorld:
    spec, track = setup
    return TyreRaceWorld(track, spec.car_settings(), tyre, **kwargs)


def place(w: TyreRaceWorld, s: float, d: float, alpha: float) -> None:
    t = w.track
    w.reset(t.position(s, t.width / 2 - d), alpha)


def test_tyre_race__reference_heading_keeps_the_point_cars_mean():
    # (1/Δt)∫θ* dτ = α_k for any pair of nudges: the rear axle's chord is the point car's move
    dt = 0.1
    for before, turn in ((0.0, -0.35), (0.35, -0.35), (-0.35, -0.35), (0.2, 0.0)):
        taus = np.linspace(0.0, dt, 2001)
        mean = np.trapezoid([reference_heading(1.0, before, turn, t, dt) for t in taus], taus) / dt
        assert mean == pytest.approx(1.0, abs=1e-9)
        w1, w2 = yaw_rates(before, turn, dt)
        swing = reference_heading(1.0, before, turn, dt, dt) - reference_heading(1.0, before, turn, 0.0, dt)
        assert swing == pytest.approx((w1 + w2) * dt / 2)
    assert yaw_rates(0.35, 0.35, dt) == pytest.approx((3.5, 3.5))  # a steady turn: Δα/Δt
    assert max(map(abs, yaw_rates(-0.35, 0.35, dt))) == pytest.approx(7.0)  # a reversal: twice that
    assert yaw_rates(-0.35, 0.35, dt, "bisector") == (0.0, 0.0)


def test_tyre_race__high_grip_follows_the_point_car_through_the_bend():
    # acceptance: within 1 cm of the point-vector car through a bend, same start and actions
    errors = bend_errors(high_grip())
    assert len(errors) == 21 and max(errors) < 0.01


def test_tyre_race__high_grip_closed_loop_finishes_as_the_point_car(setup):
    spec, track = setup
    validation = reference_validation(spec, tyre_env(spec, track, high_grip()))
    assert validation.failed == [1, 2, 24, 25]  # as today's world: only the infeasible starts


def test_tyre_race__grip_that_never_limits_loses_only_the_two_marginal_starts(setup):
    # At μ = 5 friction never binds; the tyres' compliance (C = 7.5 N/rad per axle) alone costs
    # starts 6 and 20, which clear the kerb by about 4 mm as a point car (a point car of 5 mm
    # radius already fails them): the first nudge swings the car towards the kerb and back
    # within 0.1 s and the car passes 3-4 mm closer.
    spec, track = setup
    validation = reference_validation(spec, tyre_env(spec, track, RaceTyres(mu=5.0)))
    assert validation.failed == [1, 2, 6, 20, 24, 25]


def test_tyre_race__dry_asphalt_costs_starts_where_reversals_ask_more_than_the_grip(setup):
    # The issue expects 21 ± 1 of 25 at μ = 0.9 from a crude cap of V·Δα/Δt = 0.36 g; following
    # the point car's corners asks more: a reversal of the nudge (−20° after +20°) asks for
    # 2·V·|Δα|/Δt = 0.71 g on the mean profile, and the knot between the halves a yaw
    # acceleration on top. So finishes fall as μ drops towards 0.7 (measured: 19 at μ ≥ 1.2,
    # 17 at 1.0, 14 at 0.9, 8 at 0.7, 0 at 0.6) and never rise above the no-binding 19.
    spec, track = setup
    finished = {mu: reference_validation(spec, tyre_env(spec, track, RaceTyres(mu=mu))).finished
                for mu in (5.0, 0.9, 0.6)}
    assert finished[5.0] >= finished[0.9] >= finished[0.6]
    assert 10 <= finished[0.9] < finished[5.0] and finished[0.6] < 5


def test_tyre_race__observation_is_the_point_cars_in_the_no_slip_limit(setup):
    # The learner's (d, v) must not show the steering profile's lag: at high grip the tyre
    # car's observations equal the point car's under the same actions.
    spec, track = setup
    big = 1e9
    tyre_env_ = tyre_env(spec, track, RaceTyres(mu=1e6, front_stiffness=big, rear_stiffness=big,
                                                drive_force=big))
    point_env = tyre_env(spec, track, None)
    actions = [2, 2, 1, 1, 0, 1, 1, 2, 1, 0, 0, 1, 2, 1]
    for env in (tyre_env_, point_env):
        env.reset(options={"record": False})
    for a in actions:
        ours, _, done, _, _ = tyre_env_.step(a)
        theirs, _, done_too, _, _ = point_env.step(a)
        assert ours == pytest.approx(theirs, abs=2e-3)
        assert done == done_too
        if done:
            break


def test_tyre_race__ice_fails_and_slides(setup):
    spec, track = setup
    env = tyre_env(spec, track, RaceTyres.on("ice"))
    validation = reference_validation(spec, env, keep=False)
    assert validation.finished < 10  # acceptance: fewer than 10 of 25 at μ = 0.1 (measured 0)
    assert all(r.outcome in ("off track", "truncated") for r in validation.runs)
    w = env.world
    obs, _ = env.reset(options={"start": {"s": 0.1, "d": 0.25, "angle": 90.0}})
    slid = drift = 0.0
    for _ in range(4):
        obs, _, terminated, _, _ = env.step(0)  # −20° nudges: 0.36 g asked, 0.1 g there
        readings = w.readings()
        slid = max(slid, readings["skid_front"])
        course = math.atan2(readings["vy"], readings["vx"])
        drift = max(drift, abs(math.remainder(course - readings["heading"], 2 * math.pi)))
        if terminated:
            break
    assert slid == 1.0
    assert drift > math.radians(3)  # the velocity leaves the heading


def test_tyre_race__straight_run_moves_v_dt(setup):
    w = world(setup, RaceTyres())
    place(w, 0.1, 0.25, math.pi / 2)
    x0, y0 = w.position
    assert w.advance(0.0) == ""
    assert w.position == pytest.approx((x0, y0 + V * 0.1), abs=1e-12)  # (5.2.1)
    d, v = w.state()
    assert d == pytest.approx(0.25, abs=1e-9) and v == pytest.approx(0.0, abs=1e-12)


def test_tyre_race__kerb_and_finish_events(setup):
    w = world(setup, RaceTyres())
    place(w, 1.0, 0.05, math.pi)  # heading straight at the left kerb
    assert w.advance(0.0) == "off track"
    place(w, 5.0 + math.pi / 2 - 0.05, 0.25, 0.0)  # just before the finish line, heading +x
    assert w.advance(0.0) == "finish"
    place(w, 0.05, 0.25, -math.pi / 2)  # backwards over the start line
    assert w.advance(0.0) == "off track"


def test_tyre_race__no_tunnelling(setup):
    spec, track = setup
    with pytest.raises(ValueError, match="substep"):
        TyreRaceWorld(track, CarSettings(radius=0.005, substeps=2), RaceTyres(substeps=2))
    w = world(setup, RaceTyres())
    for d in np.linspace(0.02, 0.48, 9):
        place(w, 1.0, float(d), math.pi)
        assert "off track" in [w.advance(0.0) for _ in range(8)]


def actions_run(w: TyreRaceWorld, fast: bool) -> list:
    w.fast = fast
    out = []
    for episode in range(2):
        place(w, 0.1, 0.2 + 0.05 * episode, math.radians(80))
        for k in range(30):
            event = w.advance(math.radians(20 * math.sin(k / 3)))
            out.append((event, w.position, w.heading, w.state(), *w.readings().values()))
            if event:
                break
    return out


@pytest.mark.parametrize("mu", [0.9, 0.15])
def test_tyre_race__replays_bit_for_bit_and_fast_path_equals_public_api(setup, mu):
    w = world(setup, RaceTyres(mu=mu))
    fast = actions_run(w, True)
    assert fast == actions_run(w, True) == actions_run(world(setup, RaceTyres(mu=mu)), True)
    assert fast == actions_run(w, False)


@pytest.mark.parametrize("fast", [True, False])
@pytest.mark.parametrize("bad", [math.nan, 50.0])
def test_tyre_race__divergence_is_an_event_not_a_traceback(setup, fast, bad):
    spec, track = setup
    env = tyre_env(spec, track, RaceTyres())
    env.world.fast = fast
    env.reset(options={"start": {"s": 0.1, "d": 0.25, "angle": 90.0}})
    env.step(1)
    before = env.world.position
    env.world.body.velocity = (bad, 0.0)
    obs, reward, terminated, truncated, info = env.step(1)
    assert terminated and info["outcome"] == DIVERGED and reward == -1.0  # rewarded as a crash
    assert env.world.position == before and np.all(np.isfinite(obs))  # bad velocities never reach pymunk
    assert env.world.advance(0.0) == DIVERGED
    assert "tunnelling guard" in env.world.divergence or "finite" in env.world.divergence


def test_tyre_race__readings_are_plain_finite_floats(setup):
    w = world(setup, RaceTyres())
    place(w, 0.5, 0.25, math.pi / 2)
    w.advance(math.radians(20))
    readings = w.readings()
    assert set(readings) == {"alpha_front", "alpha_rear", "skid_front", "skid_rear", "vx", "vy", "heading",
                             "target", "steer", "diverged"}
    assert all(isinstance(v, float) and math.isfinite(v) for v in readings.values())
    assert readings["target"] == pytest.approx(math.pi / 2 + math.radians(20))


def test_tyre_race__bad_values_raise(setup):
    with pytest.raises(ValueError, match="divide"):
        world(setup, RaceTyres(substeps=8))
    with pytest.raises(ValueError, match="profile"):
        world(setup, RaceTyres(), profile="smooth")
    with pytest.raises(ValueError, match="mu"):
        world(setup, RaceTyres(mu=0.0))
