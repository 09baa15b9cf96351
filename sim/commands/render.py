"""``steer render`` and ``steer watch``: re-render a saved learning or validation record.

``--watch`` of the learning commands (:func:`add_watch_options`) shows learning live instead.

Also the rendering benchmark rows of ``steer bench`` (300 frames 640×480 → MP4 and GIF).
"""

from __future__ import annotations

import argparse
import itertools
import time
from pathlib import Path

from sim.commands.common import MEDIA, input_file, int_in, nonnegative_int, number_in, subcommand, wrote
from sim.registry import Benchmark, BenchRow, DemoStep, RunContext

SIZE_LIMITS = (32, 4096)
FPS_LIMITS = (0.1, 120.0)  # [frames/s]; ffmpeg rewrites an MP4 rate above a few hundred, a GIF caps at 100


def frame_rate(text: str) -> float:
    """Parse ``--fps`` [frames/s], in 0.1…120 (a film honours it: the printed rate is the file's)."""
    try:
        fps = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a frame rate [frames/s], got {text[:40]!r}") from None
    lo, hi = FPS_LIMITS
    if not lo <= fps <= hi:
        raise argparse.ArgumentTypeError(f"must be in {lo:g}…{hi:g} frames/s, got {text[:40]!r}")
    return fps


frame_rate.bounds = {"ge": FPS_LIMITS[0], "le": FPS_LIMITS[1]}  # type: ignore[attr-defined]


def frame_size(text: str) -> tuple[int, int]:
    """Parse ``WxH`` [px], each in 32…4096."""
    parts = text.lower().replace("×", "x").split("x")
    try:
        w, h = (int(p) for p in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected WIDTHxHEIGHT [px], e.g. 640x480, "
                                         f"got {text[:40]!r}") from None
    lo, hi = SIZE_LIMITS
    if not (lo <= w <= hi and lo <= h <= hi):
        raise argparse.ArgumentTypeError(f"width and height must be in {lo}…{hi} px, got {text[:40]!r}")
    return (w, h)


frame_size.bounds = {"ge": SIZE_LIMITS[0], "le": SIZE_LIMITS[1]}  # type: ignore[attr-defined]
frame_size.spell = lambda value: f"{value}x{value}"  # type: ignore[attr-defined] # a number as an option text


def _stem(path: Path) -> str:
    """``learning`` for ``learning.record.json.gz`` (the run folders' record names), else the name's stem."""
    name = path.name
    for suffix in (".record.json.gz", ".record.json", ".json.gz", ".json", ".gz"):
        if name.endswith(suffix):
            return name[: -len(suffix)]
    return path.stem


def default_output(record: Path) -> Path:
    """``media/render/<run folder>-<record>.mp4``: records of two runs (both ``learning``) do not collide."""
    folder = record.resolve().parent.name
    return MEDIA / "render" / (f"{folder}-{_stem(record)}.mp4" if folder else f"{_stem(record)}.mp4")


def frames_for(record, args: argparse.Namespace, raw: bool = False):  # noqa: ANN001, ANN201
    """The frames of a record with the command's look options, at most ``args.max_frames``."""
    frames = _frames(record, args, raw)
    return frames if args.max_frames is None else itertools.islice(frames, args.max_frames)


def _frames(record, args: argparse.Namespace, raw: bool):  # noqa: ANN001, ANN202
    from sim.render import learning_frames, sample_episodes, validation_frames

    size, fps = tuple(args.size), args.fps
    if record.kind == "learning":
        episodes = record.episodes()
        if args.sample and len(episodes) > args.sample:
            lengths = [len(s) - 1 for _, s in episodes]
            episodes = [episodes[i] for i in sample_episodes(lengths, args.sample)]
        lengths = record.meta.get("lengths")
        return learning_frames(record.scene, episodes, lengths=lengths, fps=fps, size=size,
                               max_frames=args.max_frames, camera=args.camera, raw=raw,
                               title=str(record.meta.get("title", "")), show_cell=args.cell)
    return validation_frames(record.scene, record.runs, layout=args.layout, fps=fps, size=size,
                             camera=args.camera, max_frames=args.max_frames, raw=raw,
                             title=str(record.meta.get("title", "")), show_cell=args.cell,
                             legend=str(record.meta.get("legend", "")))  # what the run labels mean


def run_render(args: argparse.Namespace) -> int:
    """Render RECORD to an MP4 or GIF (and optionally the overlay still)."""
    from sim.record import load_record
    from sim.render import overlay_still
    from sim.render.pixels import native_format
    from sim.render.writer import check_path, write_video

    out = check_path(args.output or default_output(args.record))
    record = load_record(args.record)
    written = write_video(out, frames_for(record, args, raw=True), fps=args.fps,
                          pixel_format=native_format())
    paths = [written.path]
    if args.still and record.kind == "learning":
        paths.append(overlay_still(record.scene, record.episodes(), out.with_suffix(".png")))
    wrote(paths)
    print(f"{written.frames} frames, {written.size[0]}×{written.size[1]} px, {args.fps:g} fps")
    return 0


def run_watch(args: argparse.Namespace) -> int:
    """Replay RECORD in a live window (exit 2 without a display)."""
    from learners.errors import InputError
    from sim.record import load_record
    from sim.render.live import has_display, play

    if not has_display():
        raise InputError("watch: no display (DISPLAY and WAYLAND_DISPLAY are unset); "
                         "write a file instead: steer render RECORD -o out.mp4")
    record = load_record(args.record)
    play(lambda: frames_for(record, args), fps=args.fps, title=f"steer watch {args.record}")
    return 0


def _look_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("record", type=input_file("record"),
                   help="record file (.json or .json.gz) written by a learning or validation command")
    p.add_argument("--fps", type=frame_rate, default=30.0, help="frame rate [frames/s], 0.1…120")
    p.add_argument("--size", type=frame_size, default="640x480", help="frame size WIDTHxHEIGHT [px]")
    p.add_argument("--camera", choices=("fit", "follow"), default="fit",
                   help="fit: whole scene in view; follow: centred on the vehicle")
    p.add_argument("--layout", choices=("grid", "sequence"), default="grid",
                   help="validation records: all starts as small multiples, or one after another")
    p.add_argument("--sample", type=nonnegative_int, default=12,
                   help="learning records: show this many episodes (first, last, turning points); "
                        "0 = every episode in the record")
    p.add_argument("--cell", action="store_true",
                   help="show the aggregation cell the state is in, in the overlay panel")
    p.add_argument("--max-frames", type=int_in(1, 1_000_000), default=None,
                   help="cap on the number of frames [frames] (under 2 per shown run, the later runs are cut "
                        "off); none given: 20 s of film")


def add_watch_options(parser: argparse.ArgumentParser) -> None:
    """Add ``--watch`` and ``--watch-fps`` to a learning command (a live window while it learns).

    Neither is a setting: the output files do not change.
    """
    from sim.commands.runs import run_only

    run_only(parser, "watch", "watch_fps")
    parser.add_argument("--watch", action="store_true",
                        help="show every episode in a live window as it is learnt (needs a display and "
                        "--executor inprocess; the output files do not change)")
    parser.add_argument("--watch-fps", type=number_in(ge=0.1, le=1e6), default=120.0,
                        help="frame rate of the --watch window; learning waits for it [frames/s]")


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``steer render`` and ``steer watch``."""
    p = subcommand(sub, "render", "re-render a saved learning/validation record to MP4 or GIF",
                   run_render, description="Re-render a saved record with another look (size, frame "
                   "rate, camera, layout) without relearning. Output format by extension.")
    _look_options(p)
    p.add_argument("-o", "--output", "--out", type=Path, default=None,
                   help="output file, .mp4 (H.264) or .gif (default: media/render/<run folder>-<record>.mp4)")
    p.add_argument("--still", action="store_true",
                   help="learning records: also write the Figure 5.7.1-style overlay still (.png)")
    w = subcommand(sub, "watch", "replay a saved record in a live window (needs a display)", run_watch,
                   description="Replay a record in a pygame window: space pauses, r replays, Esc quits. "
                   "Without a display (DISPLAY/WAYLAND_DISPLAY unset) it says so and exits 2.")
    _look_options(w)


# -- benchmark ---------------------------------------------------------------------------------
def _best(work, repeats: int = 2) -> float:  # noqa: ANN001 - a callable
    """Best wall time of ``repeats`` runs [s] (the machine is shared: the minimum is the signal)."""
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        work()
        times.append(time.perf_counter() - t0)
    return min(times)


def _bench(quick: bool) -> list[BenchRow]:
    """300 frames 640×480 of a synthetic caravan scene, drawn and written, against writing only.

    Each timing is the best of two runs, baseline and measurement alike.
    """
    import tempfile

    from sim.render import learning_frames
    from sim.render.pixels import native_format
    from sim.render.synthetic import caravan_run, caravan_scene
    from sim.render.writer import write_video

    n, repeats = (60, 1) if quick else (300, 2)
    scene = caravan_scene(with_kerbs=True)
    episodes = [(e, caravan_run(150, gain=0.6 * e, phi0=0.1)) for e in range(1, 5)]
    fmt = native_format()
    note = " (quick: not judged)" if quick else ""

    def frames():  # noqa: ANN202
        gen = learning_frames(scene, episodes, size=(640, 480), max_frames=10_000, raw=True,
                              lengths=[150] * 5)
        return itertools.islice(gen, n)

    t0 = time.perf_counter()
    made = [f.copy() for f in frames()]
    draw = time.perf_counter() - t0
    rows = [BenchRow(f"draw {n} frames 640×480 (no writing)", draw, "s", target="informational")]
    with tempfile.TemporaryDirectory() as tmp:
        for suffix, target in ((".mp4", 2.5), (".gif", 6.0)):
            bare_path, full_path = Path(tmp) / f"bare{suffix}", Path(tmp) / f"full{suffix}"
            bare = _best(lambda p=bare_path: write_video(p, made, fps=30, pixel_format=fmt), repeats)
            full = _best(lambda p=full_path: write_video(p, frames(), fps=30, pixel_format=fmt), repeats)
            rows.append(BenchRow(f"render+write {n} frames 640×480 → {suffix[1:].upper()}", full, "s",
                                 baseline="write the same pre-made frames", baseline_value=bare,
                                 target=f"< {target:g} s at 300 frames" + note,
                                 ok=None if quick else full < target))
    return rows


BENCHMARKS = [Benchmark("render: 300 frames 640×480 to MP4 and GIF", _bench)]


# -- demo --------------------------------------------------------------------------------------
def _demo(ctx: RunContext) -> list[Path]:
    """Re-render the records the earlier steps of this demo run saved, with another look.

    Only ``ctx.written`` is read (not older files under ``--out``); no relearning. Learning
    records get the follow camera, validation records the one-after-another layout.
    """
    from learners.errors import InputError
    from sim.record import load_record
    from sim.render.pixels import native_format
    from sim.render.writer import write_video

    out = Path(ctx.out) / "render"
    records = [p for p in ctx.written if p.name.endswith((".json", ".json.gz")) and out not in p.parents]
    written: list[Path] = []
    done = {"learning": 0, "validation": 0}
    for path in records:
        try:
            record = load_record(path)
        except InputError:
            continue
        if done[record.kind] >= 2:
            continue
        done[record.kind] += 1
        learning = record.kind == "learning"
        look = argparse.Namespace(size=(480, 360) if ctx.quick else (640, 480), fps=30.0, sample=8,
                                  max_frames=300 if ctx.quick else None, cell=True,
                                  camera="follow" if learning else "fit", layout="sequence")
        name = f"{path.parent.name}_{_stem(path)}_{'follow' if learning else 'sequence'}.mp4"
        frames = frames_for(record, look, raw=True)
        written.append(write_video(out / name, frames, fps=look.fps, pixel_format=native_format()).path)
    return written


DEMO = [DemoStep(90, "re-render saved records with another look (steer render)", _demo)]
