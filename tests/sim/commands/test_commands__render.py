"""`steer render` and `steer watch`: records, sizes, frame caps and frame rates on edge input."""

import json
from pathlib import Path

import pytest
from command_helpers import one_line_error_with

from sim.commands.main import main
from sim.record import save_record
from sim.render.synthetic import caravan_run, caravan_scene


@pytest.fixture()
def learning_record(tmp_path: Path) -> Path:
    runs = [(f"episode {e}", caravan_run(6 + 2 * e, gain=0.5 * e)) for e in (0, 1)]
    return save_record(tmp_path / "learn.json", "learning", caravan_scene(), runs,
                       {"lengths": [6, 8], "title": "synthetic"})


def test_hunt__render_output_under_a_file_exits_2(tmp_path, learning_record, capsys):
    blocker = tmp_path / "a_file"
    blocker.write_text("x")
    assert main(["render", str(learning_record), "--max-frames", "2", "-o", str(blocker / "out.gif")]) == 2
    one_line_error_with(capsys, str(blocker))
    folder = tmp_path / "folder.gif"
    folder.mkdir()
    assert main(["render", str(learning_record), "--max-frames", "2", "-o", str(folder)]) == 2
    one_line_error_with(capsys, "is a folder")


def _edited(tmp_path: Path, record: Path, name: str, edit) -> Path:  # noqa: ANN001
    doc = json.loads(record.read_text())
    edit(doc)
    path = tmp_path / f"{name}.json"
    path.write_text(json.dumps(doc))  # json.dumps writes NaN/Infinity as Python's json reads them back
    return path


EDITS = {
    "pose-text": lambda d: d["runs"][0]["snapshots"][0]["poses"][0].update(x="a"),
    "pose-nan": lambda d: d["runs"][0]["snapshots"][1]["poses"][0].update(y=float("nan")),
    "steer-inf": lambda d: d["runs"][1]["snapshots"][0].update(steer=float("inf")),
    "bounds-three": lambda d: d["scene"].update(bounds=[0.0, 0.0, 1.0]),
    "bounds-inverted": lambda d: d["scene"].update(bounds=[5.0, 5.0, 0.0, 0.0]),
    "bounds-inf": lambda d: d["scene"].update(bounds=[0.0, 0.0, float("inf"), 1.0]),
    "lengths-text": lambda d: d["meta"].update(lengths="abc"),
    "lengths-mixed": lambda d: d["meta"].update(lengths=[3, "4"]),
}


@pytest.mark.parametrize("name", sorted(EDITS))
@pytest.mark.parametrize("camera", ["fit", "follow"])
def test_hunt__hand_edited_record_exits_2(name, camera, tmp_path, learning_record, capsys):
    path = _edited(tmp_path, learning_record, name, EDITS[name])
    out = tmp_path / "out.gif"
    assert main(["render", str(path), "--camera", camera, "--max-frames", "3", "--size", "64x48",
                 "-o", str(out)]) == 2
    one_line_error_with(capsys, str(path), "malformed record")
    assert not out.exists()


def test_hunt__watch_on_an_unreachable_display_exits_2(monkeypatch, tmp_path, learning_record, capsys):
    import sim.render._pygame as loader
    from learners.errors import InputError
    from sim.render.live import LiveLearning

    monkeypatch.setenv("DISPLAY", ":hunt-no-such-display")
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.delenv("SDL_VIDEODRIVER", raising=False)
    monkeypatch.setattr(loader, "_SET_DUMMY", False)
    assert main(["watch", str(learning_record), "--max-frames", "2", "--size", "64x48"]) == 2
    one_line_error_with(capsys, "cannot open a window", ":hunt-no-such-display")
    with pytest.raises(InputError, match="cannot open a window"):
        LiveLearning(caravan_scene(), episodes=2, max_steps=5)


@pytest.mark.parametrize("cap", [1, 3, 7, 40])
@pytest.mark.parametrize("layout", ["grid", "sequence"])
def test_hunt__render_max_frames_is_a_cap(cap, layout, tmp_path, learning_record, capsys):
    from sim.render.synthetic import track_run, track_scene

    val = save_record(tmp_path / "val.json", "validation", track_scene(),
                      [(f"start {i}: finish", track_run(12, d0=0.1 * i + 0.05)) for i in range(1, 5)], {})
    for record in (learning_record, val):
        capsys.readouterr()
        assert main(["render", str(record), "--max-frames", str(cap), "--size", "64x48", "--layout", layout,
                     "-o", str(tmp_path / "out.gif")]) == 0
        frames = int(capsys.readouterr().out.splitlines()[-1].split()[0])
        assert 1 <= frames <= cap


@pytest.mark.parametrize("size", ["32x32", "33x33", "4096x32", "32x40"])
def test_hunt__render_smallest_sizes_render_or_exit_2(size, tmp_path, learning_record, capsys):
    from sim.render.synthetic import track_run, track_scene

    val = save_record(tmp_path / "val.json", "validation", track_scene(),
                      [(f"start {i}: finish", track_run(4, d0=0.018 * i + 0.01)) for i in range(1, 26)], {})
    for record, layout in ((learning_record, "grid"), (val, "sequence")):
        assert main(["render", str(record), "--size", size, "--layout", layout, "--max-frames", "2",
                     "-o", str(tmp_path / "out.gif")]) == 0
    grid = ["render", str(val), "--size", "32x32", "--max-frames", "2", "-o", str(tmp_path / "g.gif")]
    assert main(grid) == 2
    one_line_error_with(capsys, "too small", "sequence layout")


def test_hunt__render_learning_record_numbering_an_episode_1e9_without_lengths(tmp_path, capsys):
    runs = [("episode 0", caravan_run(4)), ("episode 1000000000", caravan_run(5, gain=1.0))]
    record = save_record(tmp_path / "far.json", "learning", caravan_scene(), runs, {})
    assert main(["render", str(record), "--size", "64x48", "-o", str(tmp_path / "far.gif")]) == 0
    assert capsys.readouterr().out.splitlines()[-1].split()[0] != "0"


@pytest.mark.parametrize("fps", ["1e9", "1000", "0.001", "nan", "inf"])
def test_hunt__render_fps_out_of_range_exits_2(fps, tmp_path, learning_record, capsys):
    with pytest.raises(SystemExit) as stop:
        main(["render", str(learning_record), "--fps", fps, "-o", str(tmp_path / "x.mp4")])
    assert stop.value.code == 2
    one_line_error_with(capsys, "--fps", "0.1…120")
    assert main(["render", str(learning_record), "--fps", "120", "--max-frames", "2", "--size", "64x48",
                 "-o", str(tmp_path / "ok.mp4")]) == 0


def test_render__default_outputs_of_two_runs_do_not_collide(tmp_path):
    from sim.commands.render import default_output

    a = default_output(tmp_path / "race-learn" / "learning.record.json.gz")
    b = default_output(tmp_path / "caravan-learn" / "learning.record.json.gz")
    assert a != b
    assert (a.parent.name, a.name) == ("render", "race-learn-learning.mp4")
