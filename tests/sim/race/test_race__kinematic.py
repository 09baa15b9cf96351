"""The race's ``kinematic`` model: the point car on the exact geometry agrees with the pymunk world."""

import math
from dataclasses import replace

import pytest

from sim.race.experiment import setup
from sim.race.kinematic import KinematicRaceWorld
from sim.race.reference import reference_runs


@pytest.fixture(scope="module")
def thesis():
    return setup("race_thesis")


def test_kinematic__moves_exactly_as_5_2_1_and_turns_as_5_2_2(thesis):
    spec, track = thesis
    world = KinematicRaceWorld(track, spec.car_settings())
    (x, y), h = track.position(0.1), track.heading_at(0.1)
    world.reset((x, y), h)
    assert world.advance(math.radians(20)) == ""
    step = spec.speed * spec.dt
    assert world.position == pytest.approx((x + step * math.cos(h), y + step * math.sin(h)), abs=1e-12)
    assert world.heading == pytest.approx(h + math.radians(20))  # moved along α, then turned
    d, v = world.state()
    where = track.locate(world.position)
    assert d == pytest.approx(track.width / 2 - where.lateral)
    assert v == pytest.approx(spec.speed * math.sin(track.heading_at(where.s) - world.heading))
    assert v == pytest.approx(-spec.speed * math.sin(math.radians(20)), abs=1e-3)  # on a straight


@pytest.mark.parametrize("turn, event", [(90.0, "off track"), (-90.0, "off track"), (180.0, "off track")])
def test_kinematic__touching_a_kerb_or_the_start_line_is_off_track(thesis, turn, event):
    spec, track = thesis
    world = KinematicRaceWorld(track, spec.car_settings())
    world.reset(track.position(0.1), track.heading_at(0.1) + math.radians(turn))
    outcome = ""
    for _ in range(20):
        outcome = world.advance(0.0)
        if outcome:
            break
    assert outcome == event


def test_kinematic__agrees_with_physics_on_table_5_5_2s_policy(thesis):
    spec, track = thesis
    runs = {m: reference_runs(replace(spec, model=m), track)[1].runs for m in ("physics", "kinematic")}
    assert [r.outcome for r in runs["kinematic"]] == [r.outcome for r in runs["physics"]]
    finished = [r.outcome == "finish" for r in runs["physics"]]
    assert sum(finished) == 21  # thesis 21/25
    for a, b in zip(runs["kinematic"], runs["physics"], strict=True):
        assert abs(a.length - b.length) <= 1  # a contact seen at most one step apart
