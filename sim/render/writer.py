"""Frames → MP4 (H.264, yuv420p) or GIF (palette, loop) by extension, written atomically.

The only module that imports imageio (and its ffmpeg backend). ffmpeg's own messages never reach
the terminal: its standard error goes to a file, and a failure (its exit status) is one
``OSError`` naming the film, e.g. ``validation.gif: No space left on device``.
"""

from __future__ import annotations

import contextlib
import errno
import itertools
import os
import re
import subprocess
import tempfile
from collections.abc import Iterable
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import IO

import numpy as np

from learners.errors import InputError
from sim.atomic import atomic_path, file_in_the_way

FORMATS = (".mp4", ".gif")


@dataclass(frozen=True)
class Written:
    """What :func:`write_video` wrote: the file, frames sent (counted in memory) and frame size."""

    path: Path
    frames: int
    size: tuple[int, int]  # (width, height) [px] as written


def check_path(path: str | Path) -> Path:
    """The path if its extension is a supported animation format, else InputError."""
    target = Path(path)
    if target.is_dir():
        raise InputError(f"{target}: is a folder; give the output file, e.g. {target / 'film.mp4'}")
    if target.suffix.lower() not in FORMATS:
        raise InputError(f"{target}: unsupported animation format {target.suffix or '(none)'!r}; "
                         f"use one of {', '.join(FORMATS)}")
    blocker = file_in_the_way(target.parent)
    if blocker is not None:
        raise InputError(f"{target}: cannot write it, {blocker} is a file, not a folder")
    return target


def _even(frame: np.ndarray) -> np.ndarray:
    """Pad a frame by edge replication to even width and height (yuv420p needs them)."""
    h, w = frame.shape[:2]
    if h % 2 == 0 and w % 2 == 0:
        return frame
    return np.pad(frame, ((0, h % 2), (0, w % 2), (0, 0)), mode="edge")


def _options(suffix: str) -> dict[str, object]:
    """The ffmpeg settings per format.

    H.264: x264 ``ultrafast`` (about 40 % less CPU than ``veryfast``, PSNR 37 dB on our frames,
    files about 3× larger: 0.5 MB per 10 s at 640×480) and fast bilinear colour conversion.
    GIF: frames spooled losslessly (FFV1), then one palette for the whole film, no dithering
    (flat drawings); see :func:`_gif_from_spool`.
    """
    if suffix == ".mp4":
        return {"codec": "libx264", "pix_fmt_out": "yuv420p", "quality": None,
                "output_params": ["-preset", "ultrafast", "-crf", "23", "-sws_flags", "fast_bilinear",
                                  "-movflags", "+faststart",
                                  "-map_metadata", "-1", "-fflags", "+bitexact"]}
    return {"codec": "ffv1", "pix_fmt_out": "bgr0", "quality": None,  # the lossless spool of a GIF
            "output_params": ["-map_metadata", "-1", "-fflags", "+bitexact"]}


PALETTE = "palettegen=stats_mode=full"
USE_PALETTE = "paletteuse=dither=none:diff_mode=rectangle"


def _gif_from_spool(spool: Path, gif: Path) -> None:
    """Two streaming ffmpeg passes over the lossless spool: the film's palette, then the GIF.

    One pass (``split`` into palettegen and paletteuse) would hold every frame in ffmpeg until the
    palette is known: 4.9 GB for 996 frames at 1280×960. Spooled, memory stays one frame's worth.
    """
    import imageio_ffmpeg

    ffmpeg = imageio_ffmpeg.get_ffmpeg_exe()
    palette = spool.with_suffix(".png")
    quiet = [ffmpeg, "-hide_banner", "-loglevel", "error", "-nostdin", "-y"]
    for command in ([*quiet, "-i", str(spool), "-vf", PALETTE, "-frames:v", "1", str(palette)],
                    [*quiet, "-i", str(spool), "-i", str(palette), "-lavfi", f"[0:v][1:v]{USE_PALETTE}",
                     "-loop", "0", "-f", "gif", str(gif)]):
        done = subprocess.run(command, capture_output=True, stdin=subprocess.DEVNULL)
        if done.returncode != 0:
            raise ffmpeg_error(done.stderr, gif)


_PREFIX = re.compile(r"^\[[^\]]*\]\s*")  # "[out#0/gif @ 0x55...] " before each ffmpeg message


def ffmpeg_error(stderr: bytes, film: Path) -> OSError:
    """One ``OSError`` for a failed ffmpeg run writing ``film``.

    Its system error if it names one (``No space left on device``), else its last message line
    (context prefix dropped, control characters escaped, at most 200 characters).
    """
    text = stderr.decode("utf-8", errors="replace")
    for code in (errno.ENOSPC, errno.EDQUOT, errno.EACCES, errno.EROFS, errno.EIO, errno.EFBIG):
        reason = os.strerror(code)
        if reason in text:
            return OSError(code, reason, str(film))
    lines = [_PREFIX.sub("", line).strip() for line in text.splitlines()]
    last = next((line for line in reversed(lines) if line), "ffmpeg failed without a message")
    shown = "".join(c if c.isprintable() else c.encode("unicode_escape").decode("ascii") for c in last)
    return OSError(errno.EIO, f"ffmpeg could not write the film ({shown[:200]})", str(film))


def _ffmpeg_command(path: Path, size: tuple[int, int], fps: float, pix_in: str, options: dict) -> list[str]:
    """The command ``imageio_ffmpeg.write_frames`` runs for these settings (raw frames on stdin)."""
    import imageio_ffmpeg

    rate = str(Fraction(fps).limit_denominator())
    return [imageio_ffmpeg.get_ffmpeg_exe(), "-y", "-f", "rawvideo", "-vcodec", "rawvideo",
            "-s", f"{size[0]:d}x{size[1]:d}", "-pix_fmt", pix_in, "-r", rate, "-i", "-", "-an",
            "-vcodec", options["codec"], "-pix_fmt", options["pix_fmt_out"], "-v", "error",
            *options["output_params"], str(path)]


class _Encoder:
    """One ffmpeg process fed raw frames on stdin; its stderr kept in ``log``, its status checked."""

    def __init__(self, command: list[str], film: Path, log: IO[bytes]) -> None:
        self.film, self.log = film, log
        self.process = subprocess.Popen(command, stdin=subprocess.PIPE, stdout=subprocess.DEVNULL, stderr=log,
                                        start_new_session=True)  # Ctrl-C reaches us, and we stop ffmpeg

    def send(self, frame: np.ndarray) -> None:
        assert self.process.stdin is not None
        try:
            self.process.stdin.write(frame)  # type: ignore[call-overload]  # a C-contiguous uint8 array
        except (BrokenPipeError, OSError):
            self.process.wait()
            raise self._error() from None

    def finish(self) -> None:
        assert self.process.stdin is not None
        try:
            self.process.stdin.close()
        except (BrokenPipeError, OSError):
            pass
        if self.process.wait() != 0:
            raise self._error()

    def kill(self) -> None:
        if self.process.poll() is None:
            self.process.kill()
            self.process.wait()
        if self.process.stdin is not None:
            with contextlib.suppress(OSError):
                self.process.stdin.close()

    def _error(self) -> OSError:
        self.log.seek(0)
        return ffmpeg_error(self.log.read(), self.film)


def write_video(path: str | Path, frames: Iterable[np.ndarray], *, fps: float = 30,
                pixel_format: str = "rgb24") -> Written:
    """Stream (H, W, 3) RGB uint8 frames into an MP4 or GIF at ``fps`` frames per second.

    Frames of (H, W, 4) bytes are taken as ``pixel_format`` ("bgr0" or "rgb0", ffmpeg's names),
    which skips a conversion in Python.

    Frames are counted here, in memory (a GIF merges identical frames, so its file cannot tell).
    The file appears only once complete (temporary file, then rename).
    """
    target = check_path(path)
    stream = iter(frames)
    first = next(stream, None)
    if first is None:
        raise ValueError("write_video: no frames")
    suffix = target.suffix.lower()
    fix = _even if suffix == ".mp4" else (lambda f: f)
    first = fix(np.asarray(first, dtype=np.uint8))
    h, w = first.shape[:2]
    pix_in = "rgb24" if first.shape[2] == 3 else pixel_format
    count = 0
    with (atomic_path(target) as tmp, tempfile.TemporaryDirectory(prefix="steer-gif-") as work,
          tempfile.TemporaryFile(dir=work) as log):
        spool = Path(work) / "frames.mkv" if suffix == ".gif" else tmp
        encoder = _Encoder(_ffmpeg_command(spool, (w, h), fps, pix_in, _options(suffix)), target, log)
        try:
            for frame in itertools.chain((first,), stream):
                frame = fix(np.asarray(frame, dtype=np.uint8))
                if frame.shape != first.shape:
                    raise ValueError(f"frame {count} is {frame.shape}, expected {first.shape}")
                encoder.send(np.ascontiguousarray(frame))
                count += 1
            encoder.finish()
        finally:
            encoder.kill()  # after finish() a no-op; else ffmpeg is stopped at once
        if suffix == ".gif":
            _gif_from_spool(spool, tmp)
    return Written(target, count, (w, h))


def write_png(path: str | Path, frame: np.ndarray) -> Path:
    """One (H, W, 3) frame as a PNG, atomically (no metadata: same pixels, same bytes)."""
    import imageio.v3 as iio

    target = Path(path)
    with atomic_path(target) as tmp:
        iio.imwrite(tmp, np.asarray(frame, dtype=np.uint8), extension=".png")
    return target


def last_frame(path: str | Path, most: int = 2000) -> np.ndarray:
    """The last frame (at most the ``most``-th) of an MP4 or GIF as an (H, W, 3) uint8 array (a thumbnail).

    Raises ``OSError``/``RuntimeError``/``StopIteration`` (from the decoder) for a file that is not a film.
    """
    import imageio_ffmpeg

    frames = imageio_ffmpeg.read_frames(str(path), pix_fmt="rgb24")
    meta = next(frames)
    w, h = meta["size"]
    last = None
    for k, raw in enumerate(frames):
        last = raw
        if k + 1 >= most:
            break
    frames.close()
    if last is None:
        raise RuntimeError(f"{path}: no frames")
    return np.frombuffer(last, dtype=np.uint8).reshape(h, w, 3)
