"""Upper and lower bounds on every scenario value (issue 19, cases 6 and 8): what check calls ok runs."""

import time

import pytest
from command_helpers import copy_with, one_line_error_with, run

CASES = [  # (shipped file, key, value) that crashed learning or hung check/preview on main 3a298f8
    ("tracks/thesis.toml", "length", "1e7"),
    ("tracks/thesis.toml", "radius", "1e6"),
    ("tracks/thesis.toml", "width", "0.5\nkerb_tolerance = 1e-12"),  # the key is not in the file
    ("tracks/thesis.toml", "width", "1e300"),
    ("tracks/thesis.toml", "x", "1e300"),
    ("tracks/thesis.toml", "heading", "1e300"),
    ("experiments/race_thesis.toml", "dt", "1e-300"),
    ("experiments/race_thesis.toml", "speed", "1e-300"),
    ("experiments/race_thesis.toml", "actions", "[-1e300, 0.0, 1e300]"),
    ("experiments/race_thesis.toml", "kerb_thickness", "1e300"),
    ("rigs/thesis_caravan.toml", "caravan_mass", "1e-300"),
    ("rigs/thesis_caravan.toml", "car_mass", "1e300"),
    ("rigs/thesis_caravan.toml", "caravan_length", "1e300"),
    ("rigs/thesis_caravan.toml", "dt", "1e-300"),
    ("rigs/thesis_caravan.toml", "wheelbase", "1e-300"),
    ("rigs/thesis_caravan.toml", "car_width", "1e300"),
    ("rigs/thesis_caravan.toml", "caravan_width", "1e300"),
    ("experiments/caravan_thesis.toml", "actions", "[-1e300, 1e300]"),
    ("experiments/caravan_thesis.toml", "epochs", "1000000000000"),
    ("experiments/caravan_thesis.toml", "episodes", "1000000000000"),
    ("experiments/caravan_thesis.toml", "max_steps", "1000000000000"),
]


@pytest.mark.parametrize(("shipped", "key", "value"), CASES)
def test_scenario__out_of_bounds_values_are_refused(tmp_path, capsys, shipped, key, value):
    path = copy_with(tmp_path, shipped, key, value)
    started = time.monotonic()
    assert run(["scenario", "check", str(path)]) == 2
    assert time.monotonic() - started < 10
    err = capsys.readouterr().err
    assert value.split("\n")[-1].split(" = ")[0] in err or key in err, err
    lines = err.splitlines()  # one line per problem, each naming the file
    assert "Traceback" not in err and all(str(path) in line for line in lines), err


def _track(tmp_path, pieces: str, name="many"):
    path = tmp_path / f"{name}.toml"
    path.write_text(f'kind = "track"\nname = "{name}"\nwidth = 0.5\n' + pieces)
    return path


def test_scenario__too_many_pieces_refused_fast(tmp_path, capsys):
    straights = _track(tmp_path, '[[pieces]]\nkind = "straight"\nlength = 1.0\n' * 100_000)
    bends = _track(tmp_path, '[[pieces]]\nkind = "bend"\nradius = 1.0\nangle = 10\nturn = "left"\n'
                   '[[pieces]]\nkind = "bend"\nradius = 1.0\nangle = 10\nturn = "right"\n' * 10_000, "bends")
    for path in (straights, bends):
        started = time.monotonic()
        assert run(["scenario", "check", str(path)]) == 2
        assert time.monotonic() - started < 10
        assert "pieces" in capsys.readouterr().err


def test_scenario__long_track_for_its_width_refused(tmp_path, capsys):
    path = _track(tmp_path, '[[pieces]]\nkind = "straight"\nlength = 900.0\n' * 3)
    assert run(["scenario", "check", str(path)]) == 2
    one_line_error_with(capsys, "pieces", "× W")


def test_scenario__long_and_empty_names_refused(tmp_path, capsys):
    path = copy_with(tmp_path, "tracks/thesis.toml", "name", '"' + "x" * 10_000 + '"')
    assert run(["scenario", "check", str(path)]) == 2
    one_line_error_with(capsys, "name", "characters")


def test_scenario__caravan_nudges_beyond_the_lock_refused(tmp_path, capsys):
    path = copy_with(tmp_path, "experiments/caravan_thesis.toml", "actions", "[-100.0, 100.0]")
    path = path.rename(tmp_path / "exp.toml")
    assert run(["caravan", "learn", "--experiment", str(path), "--epochs", "1", "--episodes", "1",
                "--no-films", "--out", str(tmp_path / "o")]) == 2
    one_line_error_with(capsys, "actions", "lock")


def test_scenario__shipped_files_still_check_ok(capsys):
    from command_helpers import SCENARIOS

    files = sorted(str(p) for p in SCENARIOS.rglob("*.toml"))
    assert run(["scenario", "check", *files]) == 0, capsys.readouterr().err
