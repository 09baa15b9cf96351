"""Film planning (episode sampling, frame budget) and validation scenes (grid or sequence).

Learning films are in :mod:`sim.render.learning_film`.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence

import numpy as np

from learners.errors import InputError
from sim.render import style
from sim.render.camera import content_bounds
from sim.render.draw import Renderer
from sim.render.overlay import overlay_lines
from sim.render.pixels import Grabber
from sim.snapshot import Scene, Snapshot

Episodes = Sequence[tuple[int, Sequence[Snapshot]]]
Runs = Sequence[tuple[str, Sequence[Snapshot]]]
MIN_CELL = 3  # smallest small-multiple cell of the grid layout [px] (a 1 px view inside its border)
SECONDS_CAP = 20  # max_frames=None: at most this long a film [s]


def sample_episodes(lengths: Sequence[int], k: int = 12) -> list[int]:
    """Up to ``k`` episode indices worth watching: first, last, turning points, evenly spaced rest.

    Turning points are the episodes where the (lightly smoothed) learning curve changes most.
    """
    n = len(lengths)
    if n <= k:
        return list(range(n))
    chosen = {0, n - 1}
    y = np.asarray(lengths, dtype=float)
    win = max(1, n // 50)
    padded = np.pad(y, (win // 2, win - 1 - win // 2), mode="edge")
    smooth = np.convolve(padded, np.ones(win) / win, mode="valid")
    bend = np.abs(np.diff(smooth, 2))
    gap = max(1, n // (2 * k))
    for i in np.argsort(-bend, kind="stable"):
        if len(chosen) >= 2 + k // 3 or bend[i] <= 0:
            break
        if all(abs(int(i) + 1 - c) >= gap for c in chosen):
            chosen.add(int(i) + 1)
    for i in np.linspace(0, n - 1, 4 * k).round().astype(int):
        if len(chosen) >= k:
            break
        if all(abs(int(i) - c) >= gap for c in chosen):
            chosen.add(int(i))
    return sorted(chosen)


def frame_plan(counts: Sequence[int], fps: float, max_frames: int | None) -> tuple[int, int]:
    """(step stride, hold frames per run) so that the film fits ``max_frames``.

    A run of ``c`` snapshots shows ``len(picks(c, stride)) ≤ c / stride + 2`` frames (the rounded-up
    pick and the always-shown last step), plus ``hold``: so the film fits whenever the cap allows
    two frames per run. Below that every run shows its first and last step only.
    """
    cap = max_frames if max_frames is not None else int(SECONDS_CAP * fps)
    hold = max(1, round(0.4 * fps))
    n = max(len(counts), 1)
    hold = max(0, min(hold, cap // (3 * n)))
    steps = sum(counts)
    room = cap - hold * n - 2 * n
    if room <= 0:
        return max(1, max(counts, default=1)), hold
    return max(1, math.ceil(steps / room)), hold


def picks(count: int, stride: int) -> list[int]:
    """Step indices of a run of ``count`` snapshots at ``stride``, always ending on the last."""
    idx = list(range(0, count, stride))
    if idx and idx[-1] != count - 1:
        idx.append(count - 1)
    return idx


def grid_shape(n: int, size: tuple[int, int], aspect: float) -> tuple[int, int]:
    """(columns, rows) of small multiples making each view as large as possible."""
    best, best_area = (1, n), 0.0
    for cols in range(1, n + 1):
        rows = math.ceil(n / cols)
        cw, ch = size[0] / cols, size[1] / rows
        scale = min(cw / aspect, ch)
        if scale * scale * aspect > best_area:
            best, best_area = (cols, rows), scale * scale * aspect
    return best


def _outcome(snaps: Sequence[Snapshot]) -> str:
    return snaps[-1].outcome if snaps else ""


def outcome_summary(runs: Runs) -> str:
    """``"25 starts: 21 finish, 4 off track"`` (outcomes by count, most frequent first)."""
    counts: dict[str, int] = {}
    for _, snaps in runs:
        key = _outcome(snaps) or "running"
        counts[key] = counts.get(key, 0) + 1
    parts = ", ".join(f"{n} {k}" for k, n in sorted(counts.items(), key=lambda kv: (-kv[1], kv[0])))
    return f"{len(runs)} starts: {parts}" if parts else f"{len(runs)} starts"


def tile_lines(ren: Renderer, text: str, size: int, width: float) -> list[str]:
    """A grid view's label as lines no wider than ``width`` px where possible.

    ``"start 3 (φ 4°, Ψ 2°)"`` → ``["start 3", "φ 4°, Ψ 2°"]``: the words before the bracket, then
    the bracket's comma-separated parts, packed greedily into lines.
    """
    head, bracket, rest = text.partition(" (")
    if not bracket:
        return [text]
    lines = [head]
    for part in (rest[:-1] if rest.endswith(")") else rest).split(", "):
        joined = f"{lines[-1]}, {part}" if len(lines) > 1 else ""
        if joined and ren.text(joined, size).get_width() <= width:
            lines[-1] = joined
        else:
            lines.append(part)
    return lines


def legend_lines(scene: Scene, legend: str = "") -> list[str]:
    """The scene's legend (:func:`sim.render.overlay.scene_legend`) and the film's own ``legend``."""
    from sim.render.overlay import scene_legend

    return [*scene_legend(scene), *([legend] if legend else [])]


def validation_grid(scene: Scene, runs: Runs, *, fps: float = 30, size: tuple[int, int] = (640, 480),
                    camera: str = "fit", max_frames: int | None = None,
                    title: str = "", raw: bool = False, show_cell: bool = False,
                    legend: str = "") -> Iterator[np.ndarray]:
    """Every validation run at once, as a grid of small views playing in step.

    Each view names its run (:func:`tile_lines`: ``"start 3"``, then what the label's brackets
    hold) and, at the run's end, its outcome; a footer holds the scene's legend and ``legend``.
    The views are too small for the overlay panel, so ``show_cell`` has no effect here.
    """
    w, h = size
    if not runs:
        raise ValueError("validation_grid: no runs")
    head_h = max(18, round(0.05 * h))
    notes = legend_lines(scene, legend)
    note_fs = max(11, round(0.028 * h))
    foot_h = round(len(notes) * note_fs * 1.05) + 4 if notes and h >= 120 else 0
    bounds = content_bounds(scene, [s for _, s in runs])
    xmin, ymin, xmax, ymax = bounds
    cols, rows = grid_shape(len(runs), (w, h - head_h - foot_h),
                            max(xmax - xmin, 1e-9) / max(ymax - ymin, 1e-9))
    cw, ch = w // cols, (h - head_h - foot_h) // rows
    if min(cw, ch) < MIN_CELL:
        raise InputError(f"frame size {w}x{h} px is too small for {len(runs)} runs side by side (views of "
                         f"{cw}x{ch} px, under {MIN_CELL}); use a larger size or the sequence layout")
    ren = Renderer(scene, (cw - 2, ch - 2), camera, bounds)
    pg = ren.pg
    frame = pg.Surface(size)
    grab = Grabber(pg, raw)
    longest = max((len(s) for _, s in runs), default=1)
    stride, hold = frame_plan([longest], fps, max_frames)
    hold = hold if max_frames is not None else max(hold, round(1.5 * fps))  # time to read outcomes
    head = title or f"{scene.name}: validation, {outcome_summary(runs)}"
    fs = max(12, round(12 * ren.factor * max(cols, rows) ** 0.5))  # DejaVu at 0.8 × this: ≥ 9.6 px
    steps = picks(longest, stride)
    # The gutter, the heading and the footer never change, and every frame redraws each cell whole.
    frame.fill(style.GUTTER)
    frame.fill(style.PANEL, (0, 0, w, head_h))
    frame.blit(ren.fitted(head, max(12, round(head_h * 0.7)), w - 12, style.INK), (6, 2))
    if foot_h:
        frame.fill(style.PANEL, (0, h - foot_h, w, foot_h))
        for n, note in enumerate(notes):
            y = h - foot_h + 2 + round(n * note_fs * 1.05)
            frame.blit(ren.fitted(note, note_fs, w - 12, style.MUTED), (6, y))
    cells = [frame.subsurface(((k % cols) * cw + 1, head_h + (k // cols) * ch + 1, cw - 2, ch - 2))
             for k in range(len(runs))]
    for t in steps + [steps[-1]] * hold:
        for k, ((label, snaps), cell) in enumerate(zip(runs, cells, strict=True)):
            i = min(t, len(snaps) - 1)
            cam = ren.camera(snaps[i])
            ren.background(cell, cam)
            done = t >= len(snaps) - 1
            colour = style.OUTCOME.get(_outcome(snaps), style.INK) if done else style.INK
            ren.trail(cell, cam, snaps, style.ramp(k / max(len(runs) - 1, 1)), 1, body=0, upto=i + 1)
            ren.dynamics(cell, cam, snaps, i)
            ren.vehicle(cell, cam, snaps[i])
            start, _, end = label.partition(": ")
            naming = tile_lines(ren, start, fs, cw - 8)
            inked = [(line, style.MUTED if n else style.INK) for n, line in enumerate(naming)]
            _tile_text(ren, cell, inked, fs, top=True)
            if done:
                pg.draw.rect(cell, colour, cell.get_rect(), 2)
                ending = tile_lines(ren, end or _outcome(snaps), fs, cw - 8)
                _tile_text(ren, cell, [(line, colour) for line in ending], fs, top=False)
        yield grab(frame)


def _tile_text(ren: Renderer, cell: object, lines: list[tuple[str, style.Colour]], size: int,
               top: bool) -> None:
    """Text lines on a pale band at the top (or bottom) of a grid view, each fitted to its width."""
    width, height = cell.get_size()  # type: ignore[attr-defined]
    surfs = [ren.fitted(text, size, width - 6, colour) for text, colour in lines]
    band = sum(s.get_height() for s in surfs) + 2
    y = 1 if top else height - band - 1
    box = ren.pg.Surface((width - 4, band))
    box.fill(style.PANEL)
    box.set_alpha(170)
    cell.blit(box, (2, y))  # type: ignore[attr-defined]
    for s in surfs:
        cell.blit(s, (3, y + 1))  # type: ignore[attr-defined]
        y += s.get_height()


def validation_sequence(scene: Scene, runs: Runs, *, fps: float = 30, size: tuple[int, int] = (640, 480),
                        camera: str = "fit", max_frames: int | None = None,
                        title: str = "", raw: bool = False, show_cell: bool = False,
                        legend: str = "") -> Iterator[np.ndarray]:
    """The validation runs one after another; earlier paths stay, faded (thesis Figure 5.7.3).

    The scene's legend and ``legend`` are at the bottom left.
    """
    ren = Renderer(scene, size, camera, content_bounds(scene, [s for _, s in runs]))
    pg = ren.pg
    frame = pg.Surface(size)
    grab = Grabber(pg, raw)
    stride, hold = frame_plan([len(s) for _, s in runs], fps, max_frames)
    ren.start_history()
    heading = title or f"{scene.name}: validation, {outcome_summary(runs)}"
    for k, (label, snaps) in enumerate(runs):
        colour = style.ramp(k / max(len(runs) - 1, 1))
        steps = picks(len(snaps), stride)
        for j, i in enumerate(steps + [steps[-1]] * hold if steps else []):
            run = run_text(label, k, len(runs), final=j >= len(steps) - 1)
            lines = overlay_lines(snaps[i], title=heading, run_label=run, show_cell=show_cell,
                                  scene=ren.scene)
            sequence_step(ren, frame, snaps, i, colour, lines, legend)
            yield grab(frame)
        ren.fade_history(0.05)
        ren.keep_trail(snaps, colour, max(1, round(1.5 * ren.factor)))


def run_text(label: str, k: int, n: int, final: bool) -> str:
    """A run's panel line: ``"start 3"`` while it runs, ``"start 3: finish"`` at its end.

    ``label`` is ``"<run>: <ending>"``; with several runs the counter ``(k+1/n)`` follows.
    """
    text = label if final else label.partition(": ")[0]
    return f"{text}   ({k + 1}/{n})" if n > 1 else text


def sequence_step(ren: Renderer, target: object, snaps: Sequence[Snapshot], i: int,
                  colour: style.Colour, lines: list[tuple[str, style.Colour]], legend: str = "") -> None:
    """Draw step ``i`` of a run as the sequence layout shows it: scene, run so far, vehicle, panel, legend.

    The Gymnasium envs' ``render()`` draws with this too (:mod:`sim.render.env_view`), so an env
    frame has the film's pixels.
    """
    cam = ren.camera(snaps[i])
    ren.background(target, cam)
    ren.trail(target, cam, snaps, colour, max(2, round(2 * ren.factor)), upto=i + 1)
    ren.dynamics(target, cam, snaps, i)
    ren.vehicle(target, cam, snaps[i])
    ren.panel(target, lines, (6, 6))
    ren.legend(target, [legend])
