"""Headless rendering of recorded snapshots: frames, learning and validation animations, stills.

pygame is imported lazily (``SDL_VIDEODRIVER=dummy``), only inside this package; no window is
opened (except by ``steer watch``, see :mod:`sim.render.live`).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from sim.render import style
from sim.render.camera import Camera, content_bounds
from sim.render.draw import Renderer
from sim.render.films import Episodes, Runs, sample_episodes, validation_grid, validation_sequence
from sim.render.learning_film import LearningFilm, learning_frames
from sim.render.overlay import overlay_lines
from sim.render.pixels import native_format, to_array
from sim.render.writer import Written, check_path, write_png, write_video
from sim.snapshot import Scene, Snapshot

__all__ = ["render_frame", "animate_learning", "animate_validation", "overlay_still",
           "sample_episodes", "learning_frames", "validation_frames", "write_video", "Written",
           "Renderer", "LearningFilm", "LAYOUTS"]

LAYOUTS = ("grid", "sequence")
_CACHE: dict[tuple[int, tuple[int, int], str], tuple[Scene, Renderer]] = {}


def _renderer(scene: Scene, size: tuple[int, int], camera: str) -> Renderer:
    """A renderer for this scene object (the static layer is drawn once and reused)."""
    key = (id(scene), (int(size[0]), int(size[1])), camera)
    hit = _CACHE.get(key)
    if hit is None or hit[0] is not scene:
        if len(_CACHE) > 8:
            _CACHE.clear()
        hit = (scene, Renderer(scene, (int(size[0]), int(size[1])), camera))
        _CACHE[key] = hit
    return hit[1]


def _as_snapshots(trail: Sequence[object]) -> list[Snapshot]:
    """Trail items as snapshots; bare (x, y) points become one-body snapshots."""
    from sim.snapshot import Pose

    out: list[Snapshot] = []
    for item in trail:
        if isinstance(item, Snapshot):
            out.append(item)
        else:
            x, y = item  # type: ignore[misc]
            out.append(Snapshot(step=0, time=0.0, poses=(Pose(float(x), float(y), 0.0),)))  # type: ignore[has-type]
    return out


def render_frame(scene: Scene, snapshot: Snapshot, *, size: tuple[int, int] = (640, 480),
                 camera: str = "fit", trail: Sequence[object] = (), ghosts: Sequence[Snapshot] = (),
                 show_cell: bool = False, title: str = "", run_label: str = "",
                 episode: int | None = None) -> np.ndarray:
    """One frame, (H, W, 3) uint8, of ``snapshot`` in ``scene``.

    Draws the scene, faded ``ghosts``, the ``trail`` (snapshots or (x, y) points), the vehicle
    and the overlay panel (optionally with the aggregation cell).
    """
    ren = _renderer(scene, size, camera)
    surf = ren.pg.Surface(ren.view)
    cam = ren.camera(snapshot)
    ren.background(surf, cam)
    for ghost in ghosts:
        ren.vehicle(surf, cam, ghost, fade=0.65)
    path = _as_snapshots(trail)
    if path:
        ren.trail(surf, cam, path, style.ramp(0.15), max(2, round(2 * ren.factor)), body=0)
    ren.dynamics(surf, cam, [*path, snapshot] if path else [snapshot], len(path) if path else 0)
    ren.vehicle(surf, cam, snapshot)
    lines = overlay_lines(snapshot, title=title or scene.name, run_label=run_label, episode=episode,
                          show_cell=show_cell, scene=scene)
    ren.panel(surf, lines, (6, 6))
    ren.legend(surf)
    return to_array(ren.pg, surf).copy()


def animate_learning(scene: Scene, episodes: Episodes, path: str | Path, *,
                     lengths: Sequence[int] | np.ndarray | None = None, fps: float = 30,
                     size: tuple[int, int] = (640, 480), max_frames: int | None = None,
                     camera: str = "fit", title: str = "") -> Path:
    """Learning film: ``episodes`` [(episode number, snapshots)] drawn over one another.

    ``max_frames=None`` caps the film at 20 s. Format by extension (.mp4 or .gif), atomic.
    """
    check_path(path)
    frames = learning_frames(scene, episodes, lengths=lengths, fps=fps, size=size,
                             max_frames=max_frames, camera=camera, title=title, raw=True)
    return write_video(path, frames, fps=fps, pixel_format=native_format()).path


def validation_frames(scene: Scene, runs: Runs, *, layout: str = "grid", fps: float = 30,
                      size: tuple[int, int] = (640, 480), camera: str = "fit",
                      max_frames: int | None = None, title: str = "",
                      raw: bool = False, show_cell: bool = False, legend: str = ""):  # noqa: ANN201 - iterator
    """Frames of a validation scene: ``"grid"`` (small multiples) or ``"sequence"`` (``legend``: a key)."""
    if layout not in LAYOUTS:
        raise ValueError(f"layout must be one of {LAYOUTS}, got {layout!r}")
    make = validation_grid if layout == "grid" else validation_sequence
    return make(scene, runs, fps=fps, size=size, camera=camera, max_frames=max_frames, title=title,
                raw=raw, show_cell=show_cell, legend=legend)


def animate_validation(scene: Scene, runs: Runs, path: str | Path, *, layout: str = "grid",
                       fps: float = 30, size: tuple[int, int] = (640, 480), camera: str = "fit",
                       max_frames: int | None = None, title: str = "", legend: str = "") -> Path:
    """Validation film: runs [(label like "start 3: finish", snapshots)] as a grid or in sequence.

    ``legend``: a line saying what the labels and frames mean, shown with the scene's legend.
    """
    check_path(path)
    frames = validation_frames(scene, runs, layout=layout, fps=fps, size=size, camera=camera,
                               max_frames=max_frames, title=title, raw=True, legend=legend)
    return write_video(path, frames, fps=fps, pixel_format=native_format()).path


def overlay_still(scene: Scene, episodes: Episodes, path: str | Path, *,
                  size: tuple[int, int] = (900, 700), title: str = "") -> Path:
    """Thesis Figure 5.7.1's look as a PNG: every episode's path over the scene, coloured by episode."""
    ren = Renderer(scene, (size[0], size[1]), "fit", content_bounds(scene, [s for _, s in episodes]))
    surf = ren.pg.Surface(size)
    cam: Camera = ren.layer_cam
    ren.background(surf, cam)
    last = max((ep for ep, _ in episodes), default=1) or 1
    for ep, snaps in episodes:
        ren.trail(surf, cam, snaps, style.ramp(ep / last), max(1, round(1.5 * ren.factor)), body=0)
    if episodes and episodes[-1][1]:
        ren.vehicle(surf, cam, episodes[-1][1][-1])
    heading = title or f"{scene.name}: {len(episodes)} episodes (cf. thesis Fig. 5.7.1)"
    ren.panel(surf, [(heading, style.INK), ("colour: first episode → last", style.MUTED)], (8, 8))
    ren.legend(surf)
    _legend(ren, surf, first=min(ep for ep, _ in episodes) if episodes else 0, last=last)
    return write_png(path, to_array(ren.pg, surf))


def _legend(ren: Renderer, surf: object, first: int, last: int) -> None:
    """A horizontal colour bar, bottom right: episode ``first`` → ``last``."""
    w, h = surf.get_size()  # type: ignore[attr-defined]
    bw, bh = round(180 * ren.factor), max(6, round(10 * ren.factor))
    x, y = w - bw - 16, h - bh - 28
    box = (x - 8, y - 6, bw + 16, bh + 30)
    ren.pg.draw.rect(surf, style.PANEL, box)
    for i in range(bw):
        ren.pg.draw.line(surf, style.ramp(i / max(bw - 1, 1)), (x + i, y), (x + i, y + bh))
    fs = max(11, round(14 * ren.factor))
    surf.blit(ren.text(f"episode {first}", fs, style.MUTED), (x, y + bh + 4))  # type: ignore[attr-defined]
    end = ren.text(f"{last}", fs, style.MUTED)
    surf.blit(end, (x + bw - end.get_width(), y + bh + 4))  # type: ignore[attr-defined]
