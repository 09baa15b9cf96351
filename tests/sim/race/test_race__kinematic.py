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


def test_normalised__a_policy_carries_over_in_d_over_w_and_v_over_v():
    import numpy as np

    from learners.aggregation import Axis, Grid
    from learners.errors import InputError
    from learners.policy import ActionSet, Policy
    from sim.race.handcrafted import race_grid
    from sim.race.pipeline import normalised

    grid = race_grid(0.5, 1.0)
    policy = Policy(grid, ActionSet("Δα", "°", (-20.0, 0.0, 20.0)), np.arange(75.0).reshape(25, 3),
                    np.zeros((25, 3)), {})
    assert normalised("p.json", policy, 0.5, 1.0) is policy  # the learnt setting: nothing changes
    wider = normalised("p.json", policy, 0.55, 2.0)
    assert wider.grid.axes[0].edges == pytest.approx(tuple(e * 1.1 for e in grid.axes[0].edges))
    assert wider.grid.axes[1].edges == pytest.approx(tuple(e * 2 for e in grid.axes[1].edges))
    for d, v in ((0.1, 0.3), (0.45, -0.9), (0.26, 0.0)):  # the same cell at the same d/W, v/V
        assert wider.grid.index((d * 1.1, v * 2)) == grid.index((d, v))
    odd = Policy(Grid([Axis("d", "m", (0.1, 0.3, 0.5)), Axis("v", "m/s", (-1.0, 0.0, 1.0))]),
                 policy.actions, np.zeros((4, 3)), np.zeros((4, 3)), {})
    with pytest.raises(InputError, match=r"cells span d ∈ \[0.1, 0.5\]"):
        normalised("p.json", odd, 0.5, 1.0)
