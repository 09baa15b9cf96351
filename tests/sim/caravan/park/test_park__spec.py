"""Pitch files: the shipped ones load, and typos, a target inside an obstacle, an unreachable target fail."""

from pathlib import Path

import pytest
from command_helpers import one_line_error_with, run

from sim.caravan.park.spec import BoxSpec, PostSpec, WallSpec, load_pitch
from sim.scenario.files import shipped
from sim.scenario.schema import ScenarioError

DOCK = Path("scenarios/pitches/dock.toml")


def test_pitch__shipped_pitches_load_with_their_grids():
    names = {p.stem for p in shipped("pitches")}
    assert names == {"dock", "campsite"}
    dock = load_pitch(DOCK)
    assert len(dock.start.grid()) == 2 * 3 * 3 * 3
    assert dock.start.grid()[0] == (16.0, -6.0, -30.0, -4.0)
    assert dock.start.grid()[-1] == (24.0, 6.0, 30.0, 4.0)
    camp = load_pitch("scenarios/pitches/campsite.toml")
    assert [ob.shape for ob in camp.obstacles] == ["box", "box", "box", "post"]


def test_pitch__obstacle_distances_are_worked_answers():
    box = BoxSpec("box", x=0.0, y=0.0, length=4.0, width=2.0, angle=90.0)  # 2 m across x, 4 m along y
    assert box.distance((3.0, 0.0)) == pytest.approx(2.0)
    assert box.distance((0.0, 5.0)) == pytest.approx(3.0)
    assert box.distance((0.0, 0.0)) == pytest.approx(-1.0)
    assert PostSpec("post", x=1.0, y=1.0, radius=0.5).distance((4.0, 5.0)) == pytest.approx(4.5)
    wall = WallSpec("wall", start=(0.0, -1.0), end=(0.0, 1.0), thickness=0.2)
    assert wall.distance((3.0, 0.0)) == pytest.approx(2.9) and wall.distance((0.0, 4.0)) == pytest.approx(2.9)


def _variant(tmp_path: Path, old: str, new: str) -> Path:
    text = DOCK.read_text(encoding="utf-8")
    assert old in text
    path = tmp_path / "bad.toml"
    path.write_text(text.replace(old, new, 1), encoding="utf-8")
    return path


@pytest.mark.parametrize(("old", "new", "words"), [
    ("time_limit = 60.0", "time_limt = 60.0", ("time_limt", "time_limit")),
    ("x = 3.5 ", "x = 0.1 ", ("target", "inside obstacles[0] (dock)")),
    ("heading = 0.0            # [°] square", "heading = 180.0  # [°]", ("target", "unreachable", "dock")),
    ("y = [-6.0, 6.0]", "y = [-6.0, 26.0]", ("start", "outside the yard")),
    ('shape = "wall"', 'shape = "hedge"', ("shape",)),
])
def test_pitch__bad_file_is_a_one_line_error_exit_2(tmp_path, capsys, old, new, words):
    path = _variant(tmp_path, old, new)
    with pytest.raises(ScenarioError):
        load_pitch(path)
    assert run(["scenario", "check", str(path)]) == 2
    out = capsys.readouterr()
    assert "Traceback" not in out.err
    assert all(w in out.out + out.err for w in words), out


def test_pitch__scenario_check_and_preview(tmp_path, capsys):
    assert run(["scenario", "check", "dock", "campsite"]) == 0
    out = capsys.readouterr().out
    assert 'pitch "dock"' in out and "a grid of 54" in out and "2 boxes" not in out
    png = tmp_path / "campsite.png"
    assert run(["scenario", "preview", "scenarios/pitches/campsite.toml", "-o", str(png)]) == 0
    assert png.stat().st_size > 10_000


def test_park__grip_on_a_model_without_tyres_is_a_one_line_error(capsys, tmp_path):
    argv = ["caravan", "park", "dock", "--model", "physics", "--grip", "0.5", "--out", str(tmp_path)]
    assert run(argv) == 2
    one_line_error_with(capsys, "--grip")
