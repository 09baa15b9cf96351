import math

import numpy as np
import pytest

from sim.race.physics import CarSettings, RaceWorld
from sim.track.spec import load_track

V = 1.0


def world(name: str) -> RaceWorld:
    return RaceWorld(load_track(f"scenarios/tracks/{name}.toml").build(), CarSettings(speed=V))


def place(w: RaceWorld, s: float, d: float, alpha: float) -> tuple[float, float]:
    t = w.track
    point = t.position(s, t.width / 2 - d)
    w.reset(point, alpha)
    return point


def test_track__straight_d_and_v_match_5_2_4_and_5_2_5():
    w = world("thesis")
    rng = np.random.default_rng(1)
    kerb_origin = (6.0, 0.0)  # a point O on the left kerb; θ = 0 is its inward normal
    theta = 0.0
    for _ in range(40):
        s, d, alpha = rng.uniform(0.2, 4.8), rng.uniform(0.01, 0.49), rng.uniform(0, 2 * math.pi)
        x, y = place(w, s, d, alpha)
        dx, dy = x - kerb_origin[0], y - kerb_origin[1]
        d_closed = dx * math.cos(theta) + dy * math.sin(theta)  # (5.2.4)
        v_closed = V * math.cos(alpha - theta)  # (5.2.5)
        d_q, v_q = w.state()
        assert d_q == pytest.approx(d_closed, abs=1e-3)
        assert v_q == pytest.approx(v_closed, abs=1e-3)


def bend_case(name: str, piece: int) -> None:
    w = world(name)
    t = w.track
    bend = t.pieces[piece]
    cx, cy = bend.centre
    inner = bend.radius - t.width / 2
    left_is_inner = bend.turn == "left"
    rng = np.random.default_rng(2)
    for _ in range(40):
        s = t.offsets[piece] + rng.uniform(0.05, 0.95) * bend.length
        d, alpha = rng.uniform(0.01, 0.49), rng.uniform(0, 2 * math.pi)
        x, y = place(w, s, d, alpha)
        r = math.hypot(x - cx, y - cy)
        beta = math.atan2(y - cy, x - cx)
        if left_is_inner:  # (5.2.6): kerb nearest the origin
            d_closed, v_closed = r - inner, V * math.cos(alpha - beta)
        else:  # kerb opposite the origin
            d_closed, v_closed = t.width + inner - r, -V * math.cos(alpha - beta)
        d_q, v_q = w.state()
        assert d_q == pytest.approx(d_closed, abs=1e-3)
        assert v_q == pytest.approx(v_closed, abs=1e-3)


def test_track__right_bend_d_and_v_match_5_2_6():
    bend_case("thesis", 1)


def test_track__left_bend_d_and_v_match_5_2_6():
    bend_case("s_bend", 1)


def test_track__oval_bend_d_and_v_match_5_2_6():
    bend_case("oval", 3)


def test_track__straight_run_finishes_and_moves_v_dt():
    w = world("thesis")
    place(w, 0.1, 0.25, math.pi / 2)
    x0, y0 = w.position
    assert w.advance(0.0) == ""
    assert w.position == pytest.approx((x0, y0 + V * 0.1), abs=1e-12)  # (5.2.1)
    w.advance(math.radians(20))
    assert w.heading == pytest.approx(math.pi / 2 + 2 * math.radians(20) * 0.5)  # (5.2.2)


def test_track__kerb_touch_and_finish_are_collision_events():
    w = world("thesis")
    place(w, 1.0, 0.05, math.pi)  # heading straight at the left kerb
    assert w.advance(0.0) == "off track"
    assert w.state()[0] < w.car.radius + 1e-9
    place(w, 5.0 + math.pi / 2 - 0.05, 0.25, 0.0)  # just before the finish line, heading +x
    assert w.advance(0.0) == "finish"
    place(w, 0.05, 0.25, -math.pi / 2)  # backwards over the start line
    assert w.advance(0.0) == "off track"


def test_track__no_tunnelling_guard():
    t = load_track("scenarios/tracks/thesis.toml").build()
    with pytest.raises(ValueError, match="substep"):
        RaceWorld(t, CarSettings(radius=0.005, substeps=2))


def test_track__fast_small_car_does_not_tunnel():
    w = world("thesis")
    for d in np.linspace(0.02, 0.48, 9):
        place(w, 1.0, float(d), math.pi)
        events = [w.advance(0.0) for _ in range(8)]
        assert "off track" in events
