"""Free-form centre-line pieces (issue 8 item 1): geometry, checks, physics and learning on them."""

import json
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sim.commands.main import main
from sim.race.physics import CarSettings, RaceWorld
from sim.record import load_record
from sim.scenario.schema import ScenarioError, from_mapping
from sim.track.centreline import KERB_CHORD, Centreline
from sim.track.pieces import Bend, StartPose, Straight
from sim.track.spec import TrackSpec, load_track

START = StartPose(1.0, 2.0, 0.7)
W = 0.5


def arc_points(radius, angle, n, sign):
    """Points on a circle leaving the origin along +x, turning left (sign 1) or right (-1)."""
    return tuple((radius * math.sin(angle * i / n), sign * radius * (1 - math.cos(angle * i / n)))
                 for i in range(1, n + 1))


@pytest.mark.parametrize("turn, sign", [("left", 1.0), ("right", -1.0)])
def test_centreline__points_on_an_arc_reproduce_the_bend(turn, sign):
    radius, angle = 1.5, math.radians(120)
    free = Centreline(START, arc_points(radius, angle, 12, sign), W, sign * angle)
    bend = Bend(START, radius, angle, turn, W)
    assert free.length == pytest.approx(bend.length, abs=1e-4)
    end, exact = free.end, bend.end
    assert (end.x, end.y, end.heading) == pytest.approx((exact.x, exact.y, exact.heading), abs=1e-12)
    for s in np.linspace(0.0, bend.length, 41):
        assert free.heading_at(s) == pytest.approx(bend.heading_at(s), abs=1e-3)
        for lateral in (-W / 2, 0.0, W / 2):
            assert math.dist(free.position(s, lateral), bend.position(s, lateral)) < 1e-4
    assert free.min_radius()[0] == pytest.approx(radius, rel=0.01)


def test_centreline__points_on_a_line_give_the_straight():
    free = Centreline(START, ((1.0, 0.0), (2.0, 0.0), (3.5, 0.0)), W)
    straight = Straight(START, 3.5, W)
    assert free.length == pytest.approx(3.5, abs=1e-12)
    assert free.min_radius()[0] == math.inf
    for s in np.linspace(-0.5, 4.0, 19):  # beyond its ends it runs on as the tangent straight
        assert free.heading_at(s) == pytest.approx(straight.heading_at(s), abs=1e-12)
        assert free.position(s, 0.2) == pytest.approx(straight.position(s, 0.2), abs=1e-12)
        point = straight.position(s, -0.1)
        assert free.local_coordinates(point) == pytest.approx(straight.local_coordinates(point), abs=1e-12)
    assert free.kerb_stations(W / 2, 5e-4)[-1] == pytest.approx(3.5)


CHICANE = load_track("scenarios/tracks/chicane.toml").build()


@settings(max_examples=80, deadline=None)
@given(st.floats(0.0, 1.0), st.floats(-W / 2, W / 2))
def test_centreline__local_coordinates_invert_position(fraction, lateral):
    piece = CHICANE.pieces[1]
    s = fraction * piece.length
    assert piece.local_coordinates(piece.position(s, lateral)) == pytest.approx((s, lateral), abs=1e-9)
    where = CHICANE.locate(CHICANE.position(CHICANE.offsets[1] + s, lateral))
    assert where.on_track and where.lateral == pytest.approx(lateral, abs=1e-9)
    assert where.s == pytest.approx(CHICANE.offsets[1] + s, abs=1e-9)


def test_centreline__chicane_joins_its_straights_and_kerb_chords_stay_within_tolerance():
    assert CHICANE.pieces[1].start == CHICANE.pieces[0].end
    assert CHICANE.end.heading == pytest.approx(math.pi / 2, abs=1e-12)  # end_heading = 0: straight on
    for side, lateral in (("left", W / 2), ("right", -W / 2)):
        pts = CHICANE.kerb(side)
        for p in pts:
            assert CHICANE.locate(p).lateral == pytest.approx(lateral, abs=1e-9)
        worst = max(abs(CHICANE.locate(((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)).lateral - lateral)
                    for a, b in zip(pts[:-1], pts[1:], strict=True))
        assert worst <= CHICANE.kerb_tolerance < 0.01 * W
        assert np.hypot(*np.diff(np.asarray(pts), axis=0).T).min() > 1e-3  # shared vertices once, no slivers
        chords = np.diff(CHICANE.pieces[1].kerb_stations(lateral, CHICANE.kerb_tolerance))
        assert chords.max() <= KERB_CHORD * W + 1e-12 and chords.min() > 0.5 * chords.max()


def test_centreline__physics_d_and_v_match_the_geometry():
    world = RaceWorld(CHICANE, CarSettings(speed=1.0))
    piece, offset = CHICANE.pieces[1], CHICANE.offsets[1]
    rng = np.random.default_rng(3)
    for _ in range(40):
        s = offset + rng.uniform(0.02, 0.98) * piece.length
        d, alpha = rng.uniform(0.01, 0.49), rng.uniform(0, 2 * math.pi)
        world.reset(CHICANE.position(s, W / 2 - d), alpha)
        d_q, v_q = world.state()
        assert d_q == pytest.approx(d, abs=1e-3)  # the left kerb is the offset curve at lateral W/2
        assert v_q == pytest.approx(math.cos(alpha - CHICANE.normal_at(s)), abs=1e-3)  # (5.2.5) at the foot


def check(capsys, tmp_path, text):
    path = tmp_path / "t.toml"
    path.write_text(text)
    status = main(["scenario", "check", str(path)])
    out, err = capsys.readouterr()
    assert "Traceback" not in out + err
    return status, out, err.replace(str(path), "t.toml").splitlines()


TRACK = 'kind = "track"\nwidth = 0.5\n\n[[pieces]]\nkind = "straight"\nlength = 1.0\n\n[[pieces]]\n' \
        'kind = "centreline"\n'


def test_centreline__radius_of_curvature_under_half_width(capsys, tmp_path):
    status, _, err = check(capsys, tmp_path, TRACK + "points = [[0.4, 0.3], [0.8, -0.3], [1.2, 0.0]]\n")
    assert (status, err) == (2, [
        "t.toml:10: pieces[1].points[0]: centre line radius of curvature 0.0587 m near this point is under "
        "W/2 = 0.25 m (the inner kerb would fold over)"])


@pytest.mark.parametrize("points, message", [
    ("[[1.0, 0.0]]", "t.toml:10: pieces[1].points: expected 2 to 1000 items, got 1"),
    ("[[1.0, nan], [2.0, 0.0]]", "t.toml:10: pieces[1].points[0][1]: must be a finite number, got nan"),
    ("[[1.0, 0.0], [2.0, -inf]]", "t.toml:10: pieces[1].points[1][1]: must be a finite number, got -inf"),
    ("[[1.0, 0.0], [1.0, 0.0], [2.0, 0.0]]",
     "t.toml:10: pieces[1].points[1]: repeats points[0]: consecutive points must be at least 1e-06 m apart"),
    ("[[0.0, 0.0], [1.0, 0.0]]", "t.toml:10: pieces[1].points[0]: repeats the piece's start [0, 0] "
     "(implied: list only the points after it): consecutive points must be at least 1e-06 m apart"),
    ("[[1.0, 0.0], [2.0]]", "t.toml:10: pieces[1].points[1]: expected 2 items, got 1"),
    ("[1.0, 2.0]", "t.toml:10: pieces[1].points[0]: expected an array, got 1.0"),
    ('"here"', 't.toml:10: pieces[1].points: expected an array, got "here"'),
    ("[[1.0, 0.0], [2.0, 1e9]]",
     "t.toml:10: pieces[1].points[1][1]: must be in [-10000, 10000], got 1000000000.0"),
])
def test_centreline__bad_points_give_one_line_each(capsys, tmp_path, points, message):
    status, _, err = check(capsys, tmp_path, TRACK + f"points = {points}\n")
    assert status == 2
    assert err[0] == message


def test_centreline__a_loop_through_points_crosses_itself(capsys, tmp_path):
    loop = [[2 * math.sin(a), 2 * (1 - math.cos(a))] for a in np.radians(np.arange(30, 421, 30))]
    status, _, err = check(capsys, tmp_path, TRACK + f"points = {json.dumps(loop)}\n")
    assert status == 2 and len(err) == 1
    assert err[0].startswith("t.toml:8: pieces[1]: the track crosses itself or its kerbs touch")


values = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.floats(-3, 3), st.integers(-5, 5),
                   st.just(0.0), st.text(max_size=3), st.booleans())


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.one_of(st.lists(st.one_of(st.lists(values, max_size=3), values), max_size=6),
                st.lists(st.lists(st.floats(-3, 3), min_size=2, max_size=2), max_size=6)),
       st.one_of(st.none(), values))
def test_centreline__fuzzed_points_raise_only_scenario_errors(points, end_heading):
    piece = {"kind": "centreline", "points": points}
    if end_heading is not None:
        piece["end_heading"] = end_heading
    data = {"kind": "track", "width": W, "pieces": [{"kind": "straight", "length": 1.0}, piece]}
    try:
        spec = from_mapping(TrackSpec, data)
    except ScenarioError as error:
        assert all(p.message and "\n" not in p.message for p in error.problems)
        return
    track = spec.build()
    assert track.length > 1.0 and all(math.isfinite(v) for v in track.position(track.length, W / 2))


def test_centreline__chicane_checks_learns_and_validates_end_to_end(capsys, tmp_path):
    assert main(["scenario", "check", "chicane"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[1] == '  track "chicane": 3 pieces (2 straight, 0 left bends, 0 right bends, 1 centre line ' \
                     'through points)'
    assert out[2] == "  length 10.47 m, width W = 0.5 m, min radius 0.881 m"
    assert main(["scenario", "preview", "chicane", "-o", str(tmp_path / "p.png")]) == 0
    learn = tmp_path / "learn"
    assert main(["race", "learn", "scenarios/tracks/chicane.toml", "--episodes", "12", "--films", "none",
                 "--out", str(learn)]) == 0
    record = load_record(learn / "learning.record.json.gz")
    lengths = record.meta["lengths"]
    assert len(lengths) == 12
    for episode, snaps in record.episodes():  # labels index meta["lengths"] (0-based)
        assert lengths[episode] == len(snaps) - 1
    capsys.readouterr()
    assert main(["race", "validate", str(learn / "policy.json"), "chicane", "--films", "none",
                 "--out", str(tmp_path / "val")]) == 0
    assert " on chicane: finished " in capsys.readouterr().out


def test_centreline__learnt_policy_finishes_every_feasible_start_of_the_chicane():
    from sim.race.experiment import learn, run_validation
    from sim.race.spec import RaceExperimentSpec
    from sim.scenario.files import resolve
    from sim.scenario.schema import load

    spec = load(RaceExperimentSpec, resolve("race_thesis", "experiments"))  # ε-greedy, 200 episodes
    learnt = learn(spec, CHICANE, 2026)
    act = learnt.policy.controller("smallest-nudge")
    validation = run_validation(spec, learnt.env, learnt.grid, act, keep=False)
    assert validation.infeasible == [1, 2, 24, 25]  # as on the thesis track: the first piece is a straight
    assert validation.finished >= 20  # issue 7: at least 80 % (10 seeds measured: 21/25 every time)


def test_centreline__closes_a_circuit_as_the_oval_bend_would():
    semicircle = [list(p) for p in arc_points(1.5, math.pi, 12, 1.0)]
    semicircle[-1] = [0.0, 3.0]  # exactly opposite the piece's start
    pieces = [{"kind": "straight", "length": 4.0},
              {"kind": "bend", "radius": 1.5, "angle": 180.0, "turn": "left"},
              {"kind": "straight", "length": 4.0},
              {"kind": "centreline", "points": semicircle, "end_heading": 180.0}]
    track = from_mapping(TrackSpec, {"kind": "track", "width": W, "closed": True, "pieces": pieces}).build()
    gap, turn = track.closure_gap()
    assert gap < 1e-12 and turn < 1e-12
    assert track.length == pytest.approx(8.0 + 3.0 * math.pi, abs=1e-4)
    assert track.kerb("left")[0] == track.kerb("left")[-1]
    where = track.locate(track.position(track.length - 0.01, 0.1))
    assert where.piece == 3 and where.lateral == pytest.approx(0.1, abs=1e-9)
