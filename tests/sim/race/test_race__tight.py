"""The widest line through a bend and the pieces tighter than a car turns (sim.race.feasibility, 5.7.1)."""

import math

import pytest

from sim.race.feasibility import tight_pieces, turning_radius, widest_line
from sim.scenario.files import resolve, shipped
from sim.track.spec import load_track


@pytest.mark.parametrize("angle", [30.0, 90.0, 150.0])
def test_widest_line_leaves_the_outer_kerb_touches_the_apex_and_returns(angle):
    r, width = 1.0, 0.5
    big = widest_line(r, angle, width)
    inner, outer = r - width / 2, r + width / 2
    half = math.radians(angle) / 2
    e = big - inner  # its centre lies e behind the bend's centre on the bisector: tangent to the inner kerb
    assert big - e * math.cos(half) == pytest.approx(outer)  # back on the outer kerb, along the straights


def test_widest_line_of_a_bend_of_half_a_turn_or_more_is_the_outer_kerb():
    assert widest_line(0.5, 180.0, 0.55) == pytest.approx(0.775)
    assert widest_line(0.5, 200.0, 0.55, car_radius=0.001) == pytest.approx(0.774)


def test_no_shipped_track_is_too_tight_for_the_thesis_car():
    for path in shipped("tracks"):
        assert tight_pieces(load_track(path).build(), speed=1.0, dt=0.1, turn_deg=20.0) == [], path


def test_a_centre_line_tighter_than_the_car_names_its_points():
    track = load_track(resolve("chicane", "tracks")).build()
    radius = min(p.min_radius()[0] for p in track.pieces if hasattr(p, "min_radius"))
    speed = 1.05 * 2 * radius * math.sin(math.radians(10.0)) / 0.1  # R just over that radius
    assert turning_radius(0.1, speed, 20.0) > radius
    [tight] = tight_pieces(track, speed=speed, dt=0.1, turn_deg=20.0)
    assert tight.piece == 1 and tight.key.startswith("pieces[1].points")
    assert tight.radius == pytest.approx(radius) and 0 < tight.angle < 180 and not tight.impossible
