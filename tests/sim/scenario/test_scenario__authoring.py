"""Authoring without guesswork (issue 16, items 5–6), each from a file an author could plausibly write.

Tight pieces for a car (check --experiment, race learn's warning), a circuit that does not close,
typos reported with the geometry, a tunnelling car, and preview of an invalid track.
"""

import numpy as np
from command_helpers import run
from matplotlib.image import imread

HAIRPIN = """\
# my first track: a straight, a tight hairpin and back
kind = "track"
name = "tight"
width = 0.5

[start]
heading = 90

[[pieces]]
kind = "straight"
length = 2.0

[[pieces]]
kind = "bend"
radius = 0.3
angle = 180
turn = "right"

[[pieces]]
kind = "straight"
length = 2.0
"""

FAST = """\
kind = "experiment"
name = "fast"
track = "tight.toml"
speed = 2.0
substeps = 24
"""

SHORT_OVAL = """\
kind = "track"
name = "short_oval"
width = 0.5
closed = true

[[pieces]]
kind = "straight"
length = 2.21

[[pieces]]
kind = "bend"
radius = 1.5
angle = 180
turn = "left"

[[pieces]]
kind = "straight"
length = 4.0

[[pieces]]
kind = "bend"
radius = 1.5
angle = 180
turn = "left"
"""

TIGHT_LINE = ("pieces[1].radius: a 180° right bend of radius 0.3 m is tighter than the car's turning radius "
              "R = 0.576 m (V = 2 m/s, Δt = 0.1 s, Δα = 20°, thesis 5.7.1): even the widest line through it "
              "(along the outer kerb: radius 0.549 m) is tighter, so no policy gets round; a radius of at "
              "least 0.327 m, or V ≤ 1.91 m/s (the option --speed), would pass")


def _files(tmp_path, **texts):
    for name, text in texts.items():
        (tmp_path / f"{name}.toml").write_text(text)
    return tmp_path


def _steer(capsys, *argv):
    status = run([str(a) for a in argv])
    out, err = capsys.readouterr()
    assert "Traceback" not in out + err
    return status, out, err


def test_check_with_experiment_flags_a_bend_tighter_than_the_car_turns(capsys, tmp_path):
    _files(tmp_path, tight=HAIRPIN, fast=FAST)
    track = tmp_path / "tight.toml"
    status, out, err = _steer(capsys, "scenario", "check", track)
    assert status == 0 and "R = 0.288 m" in out  # the thesis car gets round
    status, out, err = _steer(capsys, "scenario", "check", track, "--experiment", tmp_path / "fast.toml")
    assert status == 2
    assert err.splitlines() == [f"{track}:15: {TIGHT_LINE}"]
    status, out, err = _steer(capsys, "scenario", "check", tmp_path / "fast.toml")  # its own car
    assert status == 2 and err.splitlines() == [f"{track}:15: {TIGHT_LINE}"]


def test_check_warns_where_only_a_line_using_the_width_gets_round(capsys, tmp_path):
    _files(tmp_path, tight=HAIRPIN.replace("radius = 0.3", "radius = 0.5"), fast=FAST)
    status, out, err = _steer(capsys, "scenario", "check", tmp_path / "tight.toml",
                              "--experiment", tmp_path / "fast.toml")
    assert status == 0
    assert out.splitlines()[0].endswith("ok (track), 1 warning")
    assert "R = 0.576 m" in out  # start feasibility for this car, not the thesis's
    [line] = err.splitlines()
    assert line.startswith(f"warning: {tmp_path / 'tight.toml'}:15: pieces[1].radius: a 180° right bend of "
                           "radius 0.5 m is tighter than the car's turning radius R = 0.576 m")
    assert line.endswith("radius up to 0.749 m) gets round; radius ≥ 0.576 m, or V ≤ 1.74 m/s, lets the car "
                         "follow the centre line")


def test_check_experiment_option_must_name_a_race_experiment(capsys, tmp_path):
    status, _, err = _steer(capsys, "scenario", "check", "thesis", "--experiment", "caravan_thesis")
    assert status == 2
    assert err.strip().endswith("caravan_thesis.toml is a caravan-experiment file, not a race experiment "
                                '(kind = "experiment")')


def test_race_learn_warns_before_learning_on_a_track_no_policy_finishes(capsys, tmp_path):
    _files(tmp_path, tight=HAIRPIN, fast=FAST)
    status, out, err = _steer(capsys, "race", "learn", tmp_path / "tight.toml", "--experiment",
                              tmp_path / "fast.toml", "--episodes", "1", "--films", "none",
                              "--out", tmp_path / "out")
    assert status == 0
    lines = err.splitlines()
    assert lines[0] == f"warning: track tight: {TIGHT_LINE}"
    assert lines[1].startswith("warning: no policy can finish on tight with this car")


def test_closure_error_names_the_direction_and_the_fix(capsys, tmp_path):
    _files(tmp_path, oval=SHORT_OVAL)
    status, _, err = _steer(capsys, "scenario", "check", tmp_path / "oval.toml")
    assert status == 2
    assert err.splitlines() == [f"{tmp_path / 'oval.toml'}:20: pieces[3]: a closed track must end at its "
                                "start: ends 1.79 m short along the start heading: lengthen pieces[0] by "
                                "1.79 m or add a straight"]
    _files(tmp_path, oval=SHORT_OVAL.replace("length = 2.21", "length = 4.0"))
    assert _steer(capsys, "scenario", "check", tmp_path / "oval.toml")[0] == 0  # the fix closes it
    _files(tmp_path, oval=SHORT_OVAL.replace("length = 2.21", "length = 4.5"))
    assert "ends 0.5 m past the start along the start heading: shorten pieces[0] by 0.5 m" in \
        _steer(capsys, "scenario", "check", tmp_path / "oval.toml")[2]
    turned = SHORT_OVAL.replace("length = 2.21", "length = 4.0").replace("angle = 180", "angle = 170", 1)
    _files(tmp_path, oval=turned)
    assert "its turns add up to 350°, not 360°: change the bends by +10° in all" in \
        _steer(capsys, "scenario", "check", tmp_path / "oval.toml")[2]


def test_typos_and_geometry_problems_are_reported_together(capsys, tmp_path):
    text = HAIRPIN.replace("width = 0.5", "widht = 0.7").replace("length = 2.0", "lenght = 2.0", 1)
    _files(tmp_path, t=text)
    status, _, err = _steer(capsys, "scenario", "check", tmp_path / "t.toml")
    path = tmp_path / "t.toml"
    assert status == 2
    assert err.splitlines() == [
        f'{path}:4: widht: unknown key (did you mean "width"?)',
        f'{path}:11: pieces[0].lenght: unknown key (did you mean "length"?)',
        f"{path}:15: pieces[1].radius: bend radius 0.3 m is under W/2 = 0.35 m "
        "(the inner kerb would fold over)"]


def test_tunnelling_error_points_at_the_line_and_the_value_that_passes(capsys, tmp_path):
    quick = 'kind = "experiment"\nname = "quick"\ntrack = "thesis"\nspeed = 3.0\n'
    _files(tmp_path, quick=quick, slow=quick + "substeps = 4\n")
    expected = ("the car travels {} m per substep (V·Δt/substeps = 3 m/s × 0.1 s / {}), not under its "
                "diameter plus the kerb thickness (0.012 m), so it could pass through a kerb unseen: "
                "substeps = 26 (the option --substeps 26) would pass")
    status, _, err = _steer(capsys, "scenario", "check", tmp_path / "quick.toml")
    assert status == 2
    assert err.splitlines() == [f"{tmp_path / 'quick.toml'}:4: speed: " + expected.format(0.025, 12)]
    status, _, err = _steer(capsys, "scenario", "check", tmp_path / "slow.toml")
    assert status == 2 and err.splitlines() == [f"{tmp_path / 'slow.toml'}:5: substeps: "
                                                + expected.format(0.075, 4)]
    for n, ok in ((25, 2), (26, 0)):  # the value it names is the first that passes
        _files(tmp_path, fixed=quick + f"substeps = {n}\n")
        assert _steer(capsys, "scenario", "check", tmp_path / "fixed.toml")[0] == ok


def test_preview_draws_an_invalid_track_with_its_problems_marked(capsys, tmp_path):
    _files(tmp_path, oval=SHORT_OVAL)
    png = tmp_path / "oval.png"
    status, out, err = _steer(capsys, "scenario", "preview", tmp_path / "oval.toml", "-o", png)
    assert status == 2
    assert out.splitlines() == [f"wrote {png}", f"{tmp_path / 'oval.toml'}: 1 problem, marked in the picture"]
    assert err.splitlines()[0].startswith(f"{tmp_path / 'oval.toml'}:20: pieces[3]: a closed track must end")
    pixels = imread(png)
    orange = (pixels[..., 0] > 0.9) & (np.abs(pixels[..., 1] - 0.55) < 0.15) & (pixels[..., 2] < 0.3)
    assert orange.sum() > 200  # the marked piece
    _files(tmp_path, good=SHORT_OVAL.replace("length = 2.21", "length = 4.0"))
    assert _steer(capsys, "scenario", "preview", tmp_path / "good.toml", "-o", tmp_path / "g.png")[0] == 0
    good = imread(tmp_path / "g.png")
    assert ((good[..., 0] > 0.9) & (np.abs(good[..., 1] - 0.55) < 0.15) & (good[..., 2] < 0.3)).sum() < 50
