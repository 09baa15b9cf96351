import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sim.scenario.schema import ScenarioError, from_mapping
from sim.track.spec import TrackSpec, load_track
from sim.track.track import Track


def track(name: str) -> Track:
    return load_track(f"scenarios/tracks/{name}.toml").build()


def test_track__thesis_closed_forms():
    t = track("thesis")
    assert t.length == pytest.approx(5.0 + math.pi / 2)
    assert not t.closed
    assert t.heading_at(2.0) == pytest.approx(math.pi / 2)
    assert t.heading_at(5.0 + math.pi / 4) == pytest.approx(math.pi / 4)
    end = t.end
    assert (end.x, end.y, end.heading) == pytest.approx((7.25, 6.0, 0.0), abs=1e-12)
    # the left kerb of the straight is the line x = 6, as in the thesis listings (p0 = [6 + d, y])
    assert t.position(3.0, 0.25) == pytest.approx((6.0, 3.0))
    assert t.normal_at(1.0) == pytest.approx(0.0)


def test_track__s_bend_closed_forms():
    t = track("s_bend")
    assert t.length == pytest.approx(3.0 + 2 * math.pi / 3)
    # two opposite 60° bends of radius 1 shift the line by 2R(1 - cos 60°) = 1
    end = t.end
    assert (end.x, end.y) == pytest.approx((-1.0, 3.0 + 2 * math.sin(math.pi / 3)))
    assert end.heading == pytest.approx(math.pi / 2)
    assert t.heading_at(1.5 + math.pi / 3) == pytest.approx(math.pi / 2 + math.pi / 3)


def test_track__oval_is_closed():
    t = track("oval")
    assert t.closed
    assert t.length == pytest.approx(8.0 + 3.0 * math.pi)
    gap, turn = t.closure_gap()
    assert gap < 1e-9 and turn < 1e-9
    assert t.kerb("left")[0] == t.kerb("left")[-1]
    assert t.too_close() is None


@pytest.mark.parametrize("name", ["thesis", "s_bend", "oval"])
def test_track__kerb_vertices_on_kerb_and_chords_within_tolerance(name):
    t = track(name)
    for side, lateral in (("left", t.width / 2), ("right", -t.width / 2)):
        pts = t.kerb(side)
        for p in pts:
            assert t.locate(p).lateral == pytest.approx(lateral, abs=1e-9)
        worst = max(abs(t.locate(((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)).lateral - lateral)
                    for a, b in zip(pts[:-1], pts[1:], strict=True))
        assert worst <= t.kerb_tolerance + 1e-12
        assert worst < 0.01 * t.width


@settings(max_examples=60, deadline=None)
@given(st.sampled_from(["thesis", "s_bend", "oval"]), st.floats(0.0, 1.0), st.floats(-0.25, 0.25))
def test_track__local_coordinates_invert_position(name, fraction, lateral):
    t = track(name)
    s = fraction * t.length * 0.999
    where = t.locate(t.position(s, lateral))
    assert where.on_track
    assert where.s == pytest.approx(s, abs=1e-9) or (t.closed and abs(where.s - s) > t.length - 1e-6)
    assert where.lateral == pytest.approx(lateral, abs=1e-9)


BASE = {"kind": "track", "width": 0.5}


def problems(pieces, **extra):
    with pytest.raises(ScenarioError) as error:
        from_mapping(TrackSpec, {**BASE, **extra, "pieces": pieces})
    return str(error.value)


def test_track__spec_errors_name_the_piece():
    bend = {"kind": "bend", "radius": 0.2, "angle": 90.0, "turn": "left"}
    assert "pieces[1].radius" in problems([{"kind": "straight", "length": 1.0}, bend])
    assert "under W/2" in problems([bend])
    assert "pieces[0].length" in problems([{"kind": "straight", "length": 0.0}])
    assert "pieces[0].kind" in problems([{"kind": "loop", "length": 1.0}])
    assert "width" in problems([{"kind": "straight", "length": 1.0}], width=-1.0)
    spiral = [{"kind": "straight", "length": 3.0},
              {"kind": "bend", "radius": 0.5, "angle": 270.0, "turn": "left"},
              {"kind": "straight", "length": 3.0}]
    message = problems(spiral)
    assert "pieces[2]" in message and "crosses itself" in message and len(message.splitlines()) == 1


def test_track__closed_track_must_meet_its_start():
    message = problems([{"kind": "straight", "length": 4.0},
                        {"kind": "bend", "radius": 1.5, "angle": 180.0, "turn": "left"}], closed=True)
    assert "pieces[1]" in message and "must end at its start" in message
