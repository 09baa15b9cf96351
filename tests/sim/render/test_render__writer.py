import imageio.v3 as iio
import numpy as np
import pytest

from learners.errors import InputError
from sim.render import animate_learning, animate_validation, learning_frames, overlay_still
from sim.render.pixels import native_format
from sim.render.synthetic import caravan_run, caravan_scene, track_run, track_scene
from sim.render.writer import write_video


def _frames(n: int, size=(160, 120)) -> list[np.ndarray]:
    frames = []
    for i in range(n):
        f = np.full((size[1], size[0], 3), 240, np.uint8)
        f[20:60, 4 * i:4 * i + 30] = (200, 40, 40)
        frames.append(f)
    return frames


@pytest.mark.parametrize("suffix", [".mp4", ".gif"])
def test_render__writer_30_frames_read_back(tmp_path, suffix):
    path = tmp_path / f"clip{suffix}"
    written = write_video(path, iter(_frames(30)), fps=30)
    assert written.frames == 30 and written.size == (160, 120)
    back = iio.imread(path)
    assert back.shape[1:3] == (120, 160)
    if suffix == ".mp4":
        assert back.shape[0] == 30
    else:
        assert 1 <= back.shape[0] <= 30  # GIF may merge identical frames; counted in memory
    assert [p.name for p in tmp_path.iterdir()] == [path.name]  # no temporary file left


def test_render__writer_pads_odd_sizes_for_mp4_and_rejects_bad_input(tmp_path):
    written = write_video(tmp_path / "odd.mp4", _frames(4, size=(161, 121)), fps=10)
    assert written.size == (162, 122)
    assert iio.imread(tmp_path / "odd.mp4").shape == (4, 122, 162, 3)
    with pytest.raises(InputError, match="unsupported animation format"):
        write_video(tmp_path / "x.avi", _frames(2))
    with pytest.raises(ValueError, match="no frames"):
        write_video(tmp_path / "none.mp4", [])


def test_render__interrupted_write_leaves_no_file(tmp_path):
    def broken():
        yield from _frames(3)
        raise RuntimeError("stop")

    with pytest.raises(RuntimeError):
        write_video(tmp_path / "broken.mp4", broken())
    assert list(tmp_path.iterdir()) == []


def test_render__raw_frames_match_rgb_frames(tmp_path):
    scene = caravan_scene()
    eps = [(0, caravan_run(5))]
    rgb = next(learning_frames(scene, eps, size=(160, 120)))
    raw = next(learning_frames(scene, eps, size=(160, 120), raw=True))
    if native_format() == "bgr0":
        assert np.array_equal(raw[:, :, 2::-1], rgb)
    elif native_format() == "rgb0":
        assert np.array_equal(raw[:, :, :3], rgb)


def test_render__animations_and_still(tmp_path):
    scene = caravan_scene()
    eps = [(0, caravan_run(12)), (3, caravan_run(12, gain=2.0))]
    mp4 = animate_learning(scene, eps, tmp_path / "learn.mp4", size=(160, 120), lengths=[12, 5, 8, 12])
    assert iio.imread(mp4).shape[1:] == (120, 160, 3)
    runs = [(f"start {i}: finish", track_run(6, d0=0.1 * i + 0.05)) for i in range(4)]
    gif = animate_validation(track_scene(), runs, tmp_path / "val.gif", size=(160, 120))
    assert iio.imread(gif).shape[1:3] == (120, 160)
    png = overlay_still(scene, eps, tmp_path / "still.png", size=(300, 200))
    assert iio.imread(png).shape == (200, 300, 3)


def test_render__same_record_same_file_bytes(tmp_path):
    scene = caravan_scene()
    eps = [(0, caravan_run(10)), (2, caravan_run(10, gain=2.0))]
    for suffix in (".mp4", ".gif"):
        a = animate_learning(scene, eps, tmp_path / f"a{suffix}", size=(160, 120))
        b = animate_learning(scene, eps, tmp_path / f"b{suffix}", size=(160, 120))
        assert a.read_bytes() == b.read_bytes()


def test_render__bench_rows_quick():
    from sim.commands.render import BENCHMARKS

    rows = BENCHMARKS[0].run(True)
    assert [r.unit for r in rows] == ["s", "s", "s"]
    assert all(r.value > 0 for r in rows) and all(r.ok is None for r in rows)
    assert rows[1].baseline_value > 0 and "MP4" in rows[1].name and "GIF" in rows[2].name


@pytest.mark.parametrize("suffix", [".mp4", ".gif"])
def test_render__writer_full_device_is_one_error_naming_the_film_and_no_ffmpeg_line(tmp_path, monkeypatch,
                                                                                    capfd, suffix):
    """ffmpeg writing to /dev/full (a full disk for the GIF; an unusable file for the MP4): its messages
    stay out of the terminal (issue 24, item 12) and the failure is one OSError naming the film."""
    import contextlib
    from pathlib import Path

    import sim.render.writer

    @contextlib.contextmanager
    def full(path):  # noqa: ANN001, ANN202 - the film's temporary file is the full device
        yield Path("/dev/full")

    monkeypatch.setattr(sim.render.writer, "atomic_path", full)
    film = tmp_path / f"clip{suffix}"
    with pytest.raises(OSError) as caught:
        write_video(film, _frames(6))
    error = caught.value
    assert "\n" not in str(error.strerror)
    if suffix == ".gif":  # the GIF pass writes to the temporary file itself
        assert error.strerror == "No space left on device"
    else:
        assert error.filename == str(film) and error.strerror.startswith("ffmpeg could not write the film")
    assert capfd.readouterr().err == ""


def test_render__writer_ffmpeg_messages_become_one_line():
    from pathlib import Path

    from sim.render.writer import ffmpeg_error

    full = (b"[out#0/gif @ 0x5585e59f6e00] Error writing trailer: No space left on device\n"
            b"[out#0/gif @ 0x5585e59f6e00] Error closing file: No space left on device\n")
    error = ffmpeg_error(full, Path("v.gif"))
    assert (error.errno, error.strerror, error.filename) == (28, "No space left on device", "v.gif")
    odd = ffmpeg_error(b"[h264 @ 0x1] first\n[mp4 @ 0x2] Could not \x1b[31mdo\x07 it\n\n", Path("v.mp4"))
    assert odd.strerror == "ffmpeg could not write the film (Could not \\x1b[31mdo\\x07 it)"
    assert ffmpeg_error(b"", Path("v.mp4")).strerror == "ffmpeg could not write the film (ffmpeg failed " \
                                                        "without a message)"
