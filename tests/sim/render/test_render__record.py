import gzip
import json

import imageio.v3 as iio
import pytest

from learners.errors import InputError
from sim.commands.main import main
from sim.record import load_record, save_record
from sim.render.synthetic import caravan_run, caravan_scene, track_run, track_scene


@pytest.fixture()
def learning_record(tmp_path):
    runs = [(f"episode {e}", caravan_run(8 + 4 * e, gain=0.5 * e)) for e in (0, 2, 5)]
    return save_record(tmp_path / "learn.json", "learning", caravan_scene(), runs,
                       {"lengths": [8, 9, 16, 10, 11, 28], "title": "synthetic"})


def test_render__record_round_trip(tmp_path, learning_record):
    rec = load_record(learning_record)
    assert rec.kind == "learning" and rec.scene == caravan_scene()
    assert [e for e, _ in rec.episodes()] == [0, 2, 5]
    assert rec.runs[1][1] == caravan_run(16, gain=1.0)
    runs = [("start 1: finish", track_run(4))]
    gz = save_record(tmp_path / "v.json.gz", "validation", track_scene(), runs, {})
    assert load_record(gz).runs[0][1] == track_run(4)
    again = save_record(tmp_path / "v2.json.gz", "validation", track_scene(), runs, {})
    assert gz.read_bytes() == again.read_bytes()


def _bad_files(tmp_path, good):
    text = good.read_text()
    doc = json.loads(text)
    cases = {
        "truncated.json": text[: len(text) // 2],
        "other-version.json": json.dumps({**doc, "version": 99}),
        "not-ours.json": json.dumps({"hello": "world"}),
        "not-json.json": "this is not json",
        "malformed.json": json.dumps({**doc, "runs": [{"label": "x"}]}),
        "empty.json": "",
        "no-runs.json": json.dumps({**doc, "runs": []}),
    }
    paths = []
    for name, body in cases.items():
        (tmp_path / name).write_text(body)
        paths.append(tmp_path / name)
    (tmp_path / "truncated.json.gz").write_bytes(gzip.compress(text.encode())[:200])
    paths.append(tmp_path / "truncated.json.gz")
    paths.append(tmp_path / "missing.json")
    return paths


def test_render__bad_records_one_line_exit_2(tmp_path, learning_record, capsys):
    expected = {"truncated.json": "truncated", "other-version.json": "version 99",
                "not-ours.json": "not a steer",
                "not-json.json": "not a steer", "malformed.json": "malformed", "empty.json": "truncated",
                "truncated.json.gz": "truncated", "missing.json": "no such", "no-runs.json": "no runs"}
    for path in _bad_files(tmp_path, learning_record):
        with pytest.raises(InputError, match=expected[path.name]):
            load_record(path)
        assert main(["render", str(path), "-o", str(tmp_path / "out.mp4")]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and str(path) in err and "Traceback" not in err
    assert not (tmp_path / "out.mp4").exists()


def test_render__render_command_writes_mp4_and_gif(tmp_path, learning_record, capsys):
    out = tmp_path / "learn.mp4"
    assert main(["render", str(learning_record), "-o", str(out), "--size", "160x120", "--fps", "10", "--cell",
                 "--still"]) == 0
    assert iio.imread(out).shape[1:] == (120, 160, 3) and out.with_suffix(".png").exists()
    val = save_record(tmp_path / "val.json", "validation", track_scene(),
                      [(f"start {i}: finish", track_run(5, d0=0.1 * i + 0.05)) for i in range(1, 5)], {})
    for layout in ("grid", "sequence"):
        gif = tmp_path / f"val-{layout}.gif"
        assert main(["render", str(val), "-o", str(gif), "--size", "160x120", "--layout", layout,
                     "--camera", "follow"]) == 0
        assert iio.imread(gif).shape[1:3] == (120, 160)
    assert main(["render", str(val), "-o", str(tmp_path / "x.avi")]) == 2
    assert "unsupported animation format" in capsys.readouterr().err


def test_render__bad_size_option_exits_2(tmp_path, learning_record, capsys):
    with pytest.raises(SystemExit) as stop:
        main(["render", str(learning_record), "--size", "10x10"])
    assert stop.value.code == 2 and "32" in capsys.readouterr().err


def test_render__watch_without_display_exits_2(monkeypatch, learning_record, capsys):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert main(["watch", str(learning_record)]) == 2
    err = capsys.readouterr().err
    assert "no display" in err and err.count("\n") == 1


def test_render__watch_plays_frames_in_a_window(monkeypatch):
    import sim.render._pygame as loader
    from sim.render import learning_frames
    from sim.render.live import play

    monkeypatch.setenv("DISPLAY", ":fake")
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")  # a window on SDL's dummy display
    monkeypatch.setattr(loader, "_SET_DUMMY", False)
    frames = list(learning_frames(caravan_scene(), [(0, caravan_run(4))], size=(64, 48)))
    assert play(frames, fps=1000, title="test", hold=False) == len(frames)


def test_render__live_learning_window(monkeypatch):
    import sim.render._pygame as loader
    from sim.render.live import LiveLearning

    monkeypatch.setenv("DISPLAY", ":fake")
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    monkeypatch.setattr(loader, "_SET_DUMMY", False)
    live = LiveLearning(caravan_scene(), episodes=3, max_steps=10, fps=1000, size=(96, 72))
    assert live.episode(0, caravan_run(5)) and live.episode(1, caravan_run(3), length=3)
    assert live.shown == 6 + 4
    live.close()
    assert not live.episode(2, caravan_run(3))


def test_render__live_learning_without_display_is_an_input_error(monkeypatch):
    from sim.render.live import LiveLearning

    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    with pytest.raises(InputError, match="no display"):
        LiveLearning(caravan_scene(), episodes=3, max_steps=10)


def test_render__demo_step_rerenders_saved_records(tmp_path, learning_record):
    from sim.commands.render import DEMO
    from sim.registry import RunContext

    val = save_record(tmp_path / "val" / "validation_record.json", "validation", track_scene(),
                      [(f"start {i}: finish", track_run(4, d0=0.1 * i + 0.05)) for i in range(1, 4)], {})
    junk = tmp_path / "junk_record.json"
    junk.write_text("{}")  # not a record: skipped
    save_record(tmp_path / "old" / "validation_record.json", "validation", track_scene(),
                [("start 1: finish", track_run(4, d0=0.15))], {})  # not written by this run: ignored
    files = DEMO[0].run(RunContext(seed=1, out=tmp_path, quick=True, written=(learning_record, junk, val)))
    assert sorted(p.name for p in files) == [f"{tmp_path.name}_learn_follow.mp4",
                                             "val_validation_record_sequence.mp4"]
    for p in files:
        assert iio.imread(p).shape[1:] == (360, 480, 3)


def test_hunt__watch_streams_frames_and_r_replays(monkeypatch):
    import numpy as np

    import sim.render._pygame as loader
    from sim.render.live import play

    monkeypatch.setenv("DISPLAY", ":fake")
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    monkeypatch.setattr(loader, "_SET_DUMMY", False)
    pg = loader.load(headless=False)
    calls = []

    def film():
        calls.append(1)
        for k in range(4):
            if k >= 1:  # drawn while the window shows: not all rendered before it opens
                assert pg.display.get_surface() is not None
            if len(calls) == 1 and k == 2:
                pg.event.post(pg.event.Event(pg.KEYDOWN, key=pg.K_r))
            yield np.full((24, 32, 3), 40 * k, dtype=np.uint8)
    assert play(film, fps=1000, title="test", hold=False) == 3 + 4
    assert len(calls) == 2
