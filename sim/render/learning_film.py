"""Learning films: each episode plays over the fading trails of the earlier ones (Figure 5.7.1's look).

:class:`LearningFilm` draws episode by episode, so the same scene serves a file written after
learning (:func:`learning_frames`) and a live window fed while learning runs
(:class:`sim.render.live.LiveLearning`).
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence

import numpy as np

from sim.render import style
from sim.render.camera import content_bounds, fit
from sim.render.draw import Renderer
from sim.render.films import Episodes, frame_plan, picks
from sim.render.overlay import overlay_lines
from sim.render.pixels import Grabber
from sim.snapshot import Scene, Snapshot


class Strip:
    """The progress strip: one bar per episode length, the shown episodes coloured."""

    def __init__(self, ren: Renderer, size: tuple[int, int], last: int, top: float) -> None:
        pg = ren.pg
        self.ren, self.size, self.last, self.top = ren, size, max(last, 1), max(top, 1)
        self.surface = pg.Surface(size)
        self.surface.fill(style.PANEL)
        w, h = size
        self.fs = fs = max(10, round(13 * ren.factor))
        widest = f"episode {self.last + 1} of {self.last + 1}"
        key = "coloured: in the film"
        texts = ("episode length", widest, key)
        self.label_w = max(ren.text(t, fs, style.INK).get_width() for t in texts) + 12
        self.x0, self.x1, self.y0, self.y1 = self.label_w, w - 8, 6, h - 6
        pg.draw.line(self.surface, style.GRID_MAJOR, (0, 0), (w, 0))
        self.surface.blit(ren.text("episode length", fs, style.MUTED), (6, 6))
        self.surface.blit(ren.text(f"max {self.top:g} steps", fs, style.MUTED), (6, 6 + fs))
        if h >= 6 + 4 * fs:  # room for the key above the episode label
            self.surface.blit(ren.text(key, fs, style.MUTED), (6, 6 + 2 * fs))

    def _x(self, ep: float) -> float:
        return self.x0 + (self.x1 - self.x0) * ep / self.last

    def bar(self, ep: int, value: float, shown: bool) -> None:
        """Draw episode ``ep``'s bar (coloured by episode if ``shown``, else grey)."""
        colour = style.ramp(ep / self.last) if shown else style.GRID_MAJOR
        x = self._x(ep)
        top = self.y1 - (self.y1 - self.y0) * min(value, self.top) / self.top
        width = max(1, math.floor((self.x1 - self.x0) / (self.last + 1)))
        self.ren.pg.draw.rect(self.surface, colour,
                              (round(x), round(top), width, max(1, round(self.y1 - top))))

    def draw(self, target: object, pos: tuple[int, int], episode: int) -> None:
        """Blit the strip with a marker at ``episode``."""
        target.blit(self.surface, pos)  # type: ignore[attr-defined]
        x = round(self._x(episode)) + pos[0]
        pg = self.ren.pg
        pg.draw.line(target, style.INK, (x, pos[1] + 2), (x, pos[1] + self.size[1] - 2), 1)
        pg.draw.polygon(target, style.INK, [(x - 4, pos[1] + 1), (x + 4, pos[1] + 1), (x, pos[1] + 6)])
        label = self.ren.text(f"episode {episode} of {self.last + 1}", self.fs, style.INK)
        target.blit(label, (pos[0] + 6, pos[1] + self.size[1] - label.get_height() - 4))  # type: ignore[attr-defined]


class LearningFilm:
    """Draws a learning film episode by episode.

    Args:
        scene: what does not move.
        last: the highest episode number (sets the colour ramp and the strip's scale).
        top: the strip's full-scale episode length [steps].
        size: frame (width, height) [px].
        camera: ``"fit"`` or ``"follow"``.
        bounds: what a fit camera shows [m] (default: the scene's bounds).
        title: panel heading (default: "<scene>: learning").
        show_cell: show the aggregation cell in the panel.
        raw: frames as the surface's raw bytes in one reused buffer (the writer's fast path).
    """

    def __init__(self, scene: Scene, *, last: int, top: float, size: tuple[int, int] = (640, 480),
                 camera: str = "fit", bounds: tuple[float, float, float, float] | None = None,
                 title: str = "", show_cell: bool = False, raw: bool = False) -> None:
        w, h = size
        strip_h = min(max(36, round(0.14 * h)), h // 3)  # h // 3 binds only under 108 px
        self.view = (w, h - strip_h)
        self.ren = ren = Renderer(scene, self.view, camera, bounds)
        self.frame = ren.pg.Surface(size)
        self.area = self.frame.subsurface((0, 0) + self.view)
        self.grab = Grabber(ren.pg, raw)
        self.strip = Strip(ren, (w, strip_h), last, top)
        self.last, self.show_cell = max(last, 1), show_cell
        self.heading = title or f"{scene.name}: learning"
        ren.start_history()

    def episode(self, ep: int, snaps: Sequence[Snapshot], stride: int = 1,
                hold: int = 0) -> Iterator[np.ndarray]:
        """Frames of episode ``ep`` (every ``stride``-th step, the last frame held ``hold`` more).

        Afterwards the episode's trail joins the faded history under the next episodes.
        """
        ren, area = self.ren, self.area
        colour = style.ramp(ep / self.last)
        chosen = picks(len(snaps), stride)
        for i in chosen + [chosen[-1]] * hold if chosen else []:
            cam = ren.camera(snaps[i])
            ren.background(area, cam)
            ren.trail(area, cam, snaps, colour, max(2, round(2 * ren.factor)), upto=i + 1)
            ren.dynamics(area, cam, snaps, i)
            ren.vehicle(area, cam, snaps[i])
            lines = overlay_lines(snaps[i], title=self.heading, episode=ep, show_cell=self.show_cell,
                                  scene=ren.scene)
            ren.panel(area, lines, (6, 6))
            ren.legend(area)
            self.strip.draw(self.frame, (0, self.view[1]), ep)
            yield self.grab(self.frame)
        ren.fade_history(0.12)
        ren.keep_trail(snaps, colour, max(1, round(1.5 * ren.factor)))


def learning_frames(scene: Scene, episodes: Episodes, *,
                    lengths: Sequence[int] | np.ndarray | None = None, fps: float = 30,
                    size: tuple[int, int] = (640, 480), max_frames: int | None = None,
                    camera: str = "fit", title: str = "", raw: bool = False,
                    show_cell: bool = False) -> Iterator[np.ndarray]:
    """Frames of learning: each episode plays over the fading trails of the earlier ones.

    Colour runs with the episode number (thesis Figure 5.7.1's look); the strip below shows
    every episode's length (``lengths``, default: the given episodes') with the shown episodes
    coloured. ``raw``: yield the surface's own 4-byte pixels (see
    :func:`sim.render.draw.native_format`) in one reused buffer (valid until the next frame),
    the writer's fast path.
    """
    numbers = [ep for ep, _ in episodes]
    if lengths is None:  # bars of the given episodes only (a label may number an episode 10⁹)
        bars = {ep: max(len(snaps) - 1, 0) for ep, snaps in episodes}
        last = max(numbers, default=0)
    else:
        bars = dict(enumerate(lengths))
        last = max(len(lengths) - 1, max(numbers, default=0))
    bounds = content_bounds(scene, [s for _, s in episodes])
    film = LearningFilm(scene, last=last, top=max(bars.values(), default=1), size=size, camera=camera,
                        bounds=bounds, title=title, show_cell=show_cell, raw=raw)
    if camera == "fit" and episodes and episodes[0][1]:
        lines = overlay_lines(episodes[0][1][0], title=film.heading, episode=episodes[0][0],
                              show_cell=show_cell, scene=scene)
        clear = clear_of_panel(bounds, film.view, film.ren.panel_size(lines))
        if clear != bounds:  # the panel would cover the track: fit the track beside it
            film = LearningFilm(scene, last=last, top=max(bars.values(), default=1), size=size, camera=camera,
                                bounds=clear, title=title, show_cell=show_cell, raw=raw)
    shown = set(numbers)
    for ep, value in sorted(bars.items()):
        film.strip.bar(ep, value, ep in shown)
    stride, hold = frame_plan([len(s) for _, s in episodes], fps, max_frames)
    for ep, snaps in episodes:
        yield from film.episode(ep, snaps, stride, hold)


def clear_of_panel(bounds: tuple[float, float, float, float], view: tuple[int, int],
                   panel: tuple[int, int], at: int = 6) -> tuple[float, float, float, float]:
    """``bounds`` widened left or up so that a fit camera leaves the top-left panel (``panel`` [px]) clear.

    Unchanged when the fitted content already misses the panel; else the widening (left or up)
    that keeps the larger scale.
    """
    xmin, ymin, xmax, ymax = bounds
    cam = fit(bounds, view)
    left, top = cam.px(xmin, ymax)
    if left >= at + panel[0] or top >= at + panel[1]:
        return bounds
    best, best_scale = bounds, 0.0
    for side in ("left", "up"):
        grown = bounds
        for _ in range(4):  # the widening in metres depends on the scale it gives: iterate
            scale = fit(grown, view).scale
            if side == "left":
                grown = (xmin - (at + panel[0]) / scale, ymin, xmax, ymax)
            else:
                grown = (xmin, ymin, xmax, ymax + (at + panel[1]) / scale)
        scale = fit(grown, view).scale
        if scale > best_scale:
            best, best_scale = grown, scale
    return best
