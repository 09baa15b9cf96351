"""The QSS lap-time limit against closed forms (sim.track.laptime)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sim.dynamics.tyre import G
from sim.scenario.files import resolve
from sim.track.laptime import LimitCar, centre_profile, line_profile, qss_profile, traction_limit
from sim.track.pieces import Bend, StartPose, Straight
from sim.track.spec import load_track
from sim.track.track import Track

REL = 0.005  # the acceptance's 0.5 %


def test_laptime__circle_at_the_cornering_speed() -> None:
    """A circle of radius R, flying lap: v = √(μ·g·R), T = 2πR/v."""
    r, mu = 10.0, 0.9
    track = Track([Bend(StartPose(0.0, 0.0, 0.0), r, 2 * math.pi, "left", 2.0)], closed=True)
    car = LimitCar(mass=1000.0, mu=mu, drive_force=5000.0, power=50_000.0, brake_force=9000.0)
    p = centre_profile(track, car, 0.1)
    v = math.sqrt(mu * G * r)
    assert p.v == pytest.approx(np.full_like(p.v, v), rel=REL)
    assert p.time == pytest.approx(2 * math.pi * r / v, rel=REL)


def test_laptime__straight_from_rest_under_the_drive() -> None:
    """l = 100 m from rest at a = F/m = 3 m/s² (under μg, no power limit): T = √(2l/a), v = √(2al)."""
    length, a = 100.0, 3.0
    car = LimitCar(mass=1000.0, mu=0.9, drive_force=a * 1000.0)
    s = np.linspace(0.0, length, 201)
    p = qss_profile(car, s, np.zeros(200))
    assert p.time == pytest.approx(math.sqrt(2 * length / a), rel=REL)
    assert p.v[-1] == pytest.approx(math.sqrt(2 * a * length), rel=REL)


def test_laptime__straight_under_the_power_limit() -> None:
    """Power P alone from v0 (P/v0 < μ·m·g): m·v·dv/ds = P/v, so v³ = v0³ + 3·P·l/m, T = m·(v² − v0²)/(2P)."""
    length, m, power, v0 = 200.0, 1000.0, 40_000.0, 10.0
    car = LimitCar(mass=m, mu=0.9, drive_force=1e9, power=power)
    p = qss_profile(car, np.linspace(0.0, length, 2001), np.zeros(2000), v0=v0)
    v = (v0 ** 3 + 3 * power * length / m) ** (1 / 3)
    assert p.v[-1] == pytest.approx(v, rel=REL)
    assert p.time == pytest.approx(m * (v * v - v0 * v0) / (2 * power), rel=REL)


def test_laptime__braking_point_before_a_hairpin() -> None:
    """Straight l from rest, then a hairpin R: peak speed v_p and braking point s_b = v_p²/(2·a_d).

    v_p²/(2a_d) + (v_p² − v_h²)/(2a_b) = l with v_h = √(μgR) and a_b = μg (brakes stronger than
    the grip); the time is v_p/a_d + (v_p − v_h)/a_b + πR/v_h.
    """
    length, r, mu, a_d = 150.0, 12.0, 0.9, 4.0
    a_b, v_h = mu * G, math.sqrt(mu * G * r)
    car = LimitCar(mass=1000.0, mu=mu, drive_force=a_d * 1000.0, brake_force=2 * mu * G * 1000.0)
    track = Track([Straight(StartPose(0.0, 0.0, 0.0), length, 20.0),
                   Bend(StartPose(length, 0.0, 0.0), r, math.pi, "left", 20.0)])
    p = centre_profile(track, car, 0.05)
    vp2 = (length + v_h ** 2 / (2 * a_b)) / (1 / (2 * a_d) + 1 / (2 * a_b))
    peak = int(np.argmax(p.v))
    assert p.s[peak] == pytest.approx(vp2 / (2 * a_d), rel=REL)
    assert p.v[peak] == pytest.approx(math.sqrt(vp2), rel=REL)
    vp = math.sqrt(vp2)
    assert p.time == pytest.approx(vp / a_d + (vp - v_h) / a_b + math.pi * r / v_h, rel=REL)


def test_laptime__the_circle_is_shared() -> None:
    """Every segment's (a_x, a_y) lies inside the μg circle (to the discretisation)."""
    track = load_track(resolve("circuit", "tracks")).build()
    car = LimitCar(mass=0.1, mu=0.9, drive_force=1.0, power=2.0, brake_force=1.5)
    ax, ay = centre_profile(track, car, 0.02).accelerations()
    assert np.hypot(ax, ay).max() <= 0.9 * G * 1.02


def test_laptime__traction_limit_closed_form() -> None:
    """F = μ·m·g·a_f/(L − μ·h): without a centre of mass height it is μ times the rear's static load."""
    assert traction_limit(0.9, 1000.0, 2.5, 1.0, 0.0) == pytest.approx(0.9 * 1000.0 * G * 1.5 / 2.5)
    assert traction_limit(0.9, 1000.0, 2.5, 1.0, 0.5) > traction_limit(0.9, 1000.0, 2.5, 1.0, 0.0)


def test_laptime__racing_line_beats_the_centre_line() -> None:
    """On ``circuit`` the minimum-curvature line's limit lap is at most the centre line's."""
    track = load_track(resolve("circuit", "tracks")).build()
    car = LimitCar(mass=0.1, mu=0.9, drive_force=1.0, power=2.0, brake_force=1.5)
    centre = centre_profile(track, car, 0.05)
    line, racing = line_profile(track, car, 0.05, margin=0.05)
    assert racing.time <= centre.time
    assert np.abs(line.offset).max() <= track.width / 2 - 0.05 + 1e-9
