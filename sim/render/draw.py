"""Draw a :class:`~sim.snapshot.Snapshot` (vehicles, trails, overlay panel) on an off-screen surface."""

from __future__ import annotations

import importlib.util
import math
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from sim.render import style
from sim.render._pygame import load
from sim.render.camera import Camera, fit, focus, follow, follow_scale, rotate
from sim.render.dynamics import draw_dynamics, skid_marks
from sim.render.track import draw_static
from sim.snapshot import BodyOutline, Pose, Scene, Snapshot

CAMERAS = ("fit", "follow")
# Smooth thick lines: antialiased polylines drawn at these pixel offsets, per width 1, 2, 3.
_THICK = (((0, 0),), ((0, 0), (1, 0), (0, 1)), ((0, 0), (1, 0), (0, 1), (1, 1), (-1, 0), (0, -1)))


class Renderer:
    """Draws one scene into views of one size; the static layer is drawn once and blitted.

    Args:
        scene: what does not move.
        view: (width, height) of the scene view [px].
        camera: ``"fit"`` (whole scene) or ``"follow"`` (centred on the vehicle).
        bounds: what ``"fit"`` shows [m] (default: the scene's bounds).
    """

    def __init__(self, scene: Scene, view: tuple[int, int], camera: str = "fit",
                 bounds: tuple[float, float, float, float] | None = None) -> None:
        if camera not in CAMERAS:
            raise ValueError(f"camera must be one of {CAMERAS}, got {camera!r}")
        self.pg = load()
        self.scene, self.view, self.mode = scene, view, camera
        self.factor = min(view[0] / 640, view[1] / 480)
        self._fonts: dict[int, Any] = {}
        self._text: dict[tuple[str, int, tuple[int, int, int]], Any] = {}
        self._boxes: dict[tuple[int, int], Any] = {}
        if camera == "fit":
            self.layer_cam = fit(bounds or scene.bounds, view)
        else:
            scale = follow_scale(scene, view)
            xmin, ymin, xmax, ymax = scene.bounds
            pad = max(view) / scale
            size = (math.ceil((xmax - xmin + 2 * pad) * scale), math.ceil((ymax - ymin + 2 * pad) * scale))
            self.layer_cam = Camera(scale, xmin - pad, ymax + pad, size)
        self.layer = self.pg.Surface(self.layer_cam.size)
        draw_static(self.pg, self.layer, self.layer_cam, scene, self.factor)
        self.history: Any = None
        self._runs: dict[tuple[str, int], tuple[Sequence[Snapshot], Any]] = {}  # what, run → (run, value)

    # -- background -------------------------------------------------------------------------
    def start_history(self) -> None:
        """Keep a copy of the static layer on which finished trails accumulate."""
        self.history = self.layer.copy()

    def fade_history(self, amount: float) -> None:
        """Fade kept trails towards the static layer by ``amount`` in [0, 1]."""
        if self.history is not None and amount > 0:
            self.layer.set_alpha(round(255 * amount))
            self.history.blit(self.layer, (0, 0))
            self.layer.set_alpha(None)

    def keep_trail(self, snapshots: Sequence[Snapshot], colour: style.Colour, width: int = 1) -> None:
        """Draw a finished trail onto the history layer."""
        if self.history is not None:
            self.trail(self.history, self.layer_cam, snapshots, colour, width)

    def camera(self, snapshot: Snapshot | None) -> Camera:
        """The view camera for this snapshot (fixed for fit, centred on the vehicle for follow)."""
        if self.mode == "fit" or snapshot is None or not snapshot.poses:
            return self.layer_cam if self.mode == "fit" else self.layer_cam.shifted(0, 0, self.view)
        return follow(focus(snapshot, self.scene.bodies), self.layer_cam.scale, self.view)

    def background(self, target: Any, cam: Camera) -> None:
        """Blit the static (or history) layer so that it lines up with ``cam``."""
        source = self.history if self.history is not None else self.layer
        if self.mode == "fit":
            target.blit(source, (0, 0))
            return
        target.fill(style.BACKGROUND)
        dx = (self.layer_cam.x0 - cam.x0) * cam.scale
        dy = (cam.y0 - self.layer_cam.y0) * cam.scale
        target.blit(source, (round(dx), round(dy)))

    # -- moving things ----------------------------------------------------------------------
    def _per_run(self, what: str, snapshots: Sequence[Snapshot],
                 build: Callable[[Sequence[Snapshot]], Any]) -> Any:
        """``build(snapshots)``, computed once per run (cached for the run's sequence object)."""
        key = (what, id(snapshots))
        hit = self._runs.get(key)
        if hit is None or hit[0] is not snapshots:
            if len(self._runs) > 128:
                self._runs.clear()
            hit = (snapshots, build(snapshots))
            self._runs[key] = hit
        return hit[1]

    def _world(self, snapshots: Sequence[Snapshot]) -> np.ndarray:
        """(T, bodies, 2) reference points of a run [m], once per run."""
        def points(run: Sequence[Snapshot]) -> np.ndarray:
            n_bodies = min(len(s.poses) for s in run)
            arr = np.array([[(p.x, p.y) for p in s.poses[:n_bodies]] for s in run], dtype=float)
            return arr.reshape(len(run), n_bodies, 2)
        return self._per_run("world", snapshots, points)

    def trail(self, target: Any, cam: Camera, snapshots: Sequence[Snapshot], colour: style.Colour,
              width: int = 1, body: int | None = None, upto: int | None = None) -> None:
        """The path of each body's reference point (body 0 at ``width``, the others thinner).

        ``upto``: draw only the first ``upto`` points (the run so far).
        """
        count = len(snapshots) if upto is None else min(upto, len(snapshots))
        if count < 2:
            return
        world = self._world(snapshots)
        for b in range(world.shape[1]) if body is None else (body,):
            px = cam.many(world[:count, b])
            offsets = _THICK[min(width, len(_THICK)) - 1] if b == 0 else _THICK[0]
            for dx, dy in offsets:
                self.pg.draw.aalines(target, colour, False, (px + (dx, dy)).tolist())

    def dynamics(self, target: Any, cam: Camera, snapshots: Sequence[Snapshot], i: int) -> None:
        """Skid marks (steps ≤ ``i``) and the velocity arrow (step ``i``) of the tyre model."""
        marks = self._per_run("skids", snapshots, lambda run: skid_marks(self.scene, run))
        draw_dynamics(self.pg, target, cam, self.scene, snapshots, i, self.factor, marks)

    def vehicle(self, target: Any, cam: Camera, snapshot: Snapshot, fade: float = 0.0) -> None:
        """Every body of the snapshot, to scale, wheels and hitch included; ``fade`` → paler."""
        hitches = []
        for outline, pose in zip(self.scene.bodies, snapshot.poses, strict=False):
            if outline.length <= 0:
                self._disc(target, cam, outline, pose, fade)
                continue
            self._body(target, cam, outline, pose, snapshot.steer, fade)
            if outline.hitch is not None:
                hitches.append(rotate((outline.hitch,), pose.angle, pose.x, pose.y)[0])
        if self.scene.hitch_limit > 0 and fade == 0.0 and len(snapshot.poses) >= 2:
            self._hitch_limit(target, cam, snapshot)
        r = max(1.5, 3 * self.factor)
        for h in hitches:
            self.pg.draw.circle(target, style.mix(style.HITCH, style.BACKGROUND, fade), cam.px(*h), r)

    def _hitch_limit(self, target: Any, cam: Camera, snapshot: Snapshot) -> None:
        """The hitch angle's limit (:attr:`Scene.hitch_limit`): two red rays at ±limit from the car's axis.

        They start at the tow ball and reach past the caravan's box; the caravan's axis is drawn
        between them, red once outside (a jack-knife).
        """
        car, van = snapshot.poses[0], snapshot.poses[1]
        body = self.scene.bodies[1]
        reach = 1.15 * (abs(body.centre[0]) + body.length / 2)  # [m] past the caravan's far end
        back = car.angle + math.pi
        psi = math.remainder(van.angle - car.angle, math.tau)
        outside = abs(psi) > self.scene.hitch_limit
        limit = style.OUTCOME["jack-knife"]
        width = max(1, round(2 * self.factor))
        origin = cam.px(van.x, van.y)
        for sign in (-1.0, 1.0):
            a = back + sign * self.scene.hitch_limit
            end = cam.px(van.x + reach * math.cos(a), van.y + reach * math.sin(a))
            self.pg.draw.line(target, style.mix(limit, style.BACKGROUND, 0.25), origin, end, width)
        a = van.angle + math.pi
        end = cam.px(van.x + reach * math.cos(a), van.y + reach * math.sin(a))
        self.pg.draw.line(target, limit if outside else style.INK, origin, end, width)

    def _body(self, target: Any, cam: Camera, o: BodyOutline, pose: Pose, steer: float,
              fade: float) -> None:
        pg = self.pg
        fill = style.mix(style.BODY_FILL.get(o.name, style.OTHER_FILL), style.BACKGROUND, fade)
        edge = style.mix(style.BODY_EDGE.get(o.name, style.OTHER_EDGE), style.BACKGROUND, fade)
        wheel = style.mix(style.WHEEL, style.BACKGROUND, fade)
        cx, cy = o.centre
        if o.hitch is not None:
            hx, hy = o.hitch
            end = (cx + math.copysign(o.length / 2, hx - cx), cy)
            a, b = rotate((end, (hx, hy)), pose.angle, pose.x, pose.y)
            pg.draw.line(target, edge, cam.px(*a), cam.px(*b), max(1, round(2 * self.factor)))
        shell = cam.pts(_rect(cx, cy, o.length, o.width, pose, pose.angle))
        pg.draw.polygon(target, fill, shell)
        if fade == 0.0:
            self._details(target, cam, o, pose, edge)
        pg.draw.aalines(target, edge, True, shell)
        for i, (wx, wy) in enumerate(o.wheels):  # on top: a chassis view, steering visible
            turn = pose.angle + (steer if i in o.steered else 0.0)
            pts = cam.pts(_rect(wx, wy, o.wheel_length, o.wheel_width, pose, turn))
            pg.draw.polygon(target, wheel, pts)
            pg.draw.aalines(target, wheel, True, pts)

    def _details(self, target: Any, cam: Camera, o: BodyOutline, pose: Pose,
                 edge: style.Colour) -> None:
        """Windscreen (car: shows which way is forward) or window band (caravan)."""
        cx, cy = o.centre
        if o.name == "car":
            x = cx + 0.18 * o.length
            pts = _rect(x, cy, 0.16 * o.length, 0.8 * o.width, pose, pose.angle)
            self.pg.draw.polygon(target, style.mix(edge, (200, 225, 245), 0.55), cam.pts(pts))
        elif o.name == "caravan":  # front window, on the drawbar's side
            front = 1.0 if o.hitch is None else math.copysign(1.0, o.hitch[0] - cx)
            pts = _rect(cx + front * 0.38 * o.length, cy, 0.07 * o.length, 0.7 * o.width,
                        pose, pose.angle)
            self.pg.draw.polygon(target, style.mix(edge, style.BODY_FILL["caravan"], 0.35),
                                 cam.pts(pts))

    def _disc(self, target: Any, cam: Camera, o: BodyOutline, pose: Pose, fade: float) -> None:
        """A point-like car: a disc (at least a few pixels) with a heading tick."""
        r = max(cam.metres(o.radius), 6 * self.factor, 3.0)
        c = cam.px(pose.x, pose.y)
        fill = style.mix(style.POINT_FILL, style.BACKGROUND, fade)
        edge = style.mix(style.POINT_EDGE, style.BACKGROUND, fade)
        self.pg.draw.circle(target, fill, c, r)
        self.pg.draw.aacircle(target, edge, c, r, max(1, round(r / 4)))
        u = (math.cos(pose.angle), -math.sin(pose.angle))
        rim = (c[0] + r * u[0], c[1] + r * u[1])
        tip = (c[0] + 1.9 * r * u[0], c[1] + 1.9 * r * u[1])
        self.pg.draw.line(target, edge, rim, tip, max(1, round(r / 3)))

    # -- text -------------------------------------------------------------------------------
    def font(self, size: int) -> Any:
        """DejaVu Sans (shipped with matplotlib; has φ, Ψ, ∈) or pygame's own font, cached."""
        if size not in self._fonts:
            path = font_file()
            self._fonts[size] = self.pg.font.Font(path, size if path is None else round(size * 0.8))
        return self._fonts[size]

    def text(self, line: str, size: int, colour: style.Colour = style.INK) -> Any:
        """A rendered text surface (cached: overlays repeat)."""
        key = (line, size, colour)
        surf = self._text.get(key)
        if surf is None:
            if len(self._text) > 4000:
                self._text.clear()
            surf = self.font(size).render(line, True, colour)
            self._text[key] = surf
        return surf

    def fitted(self, line: str, size: int, width: float, colour: style.Colour = style.INK) -> Any:
        """Text no wider than ``width`` px: smaller type first (down to 70 %), then an ellipsis."""
        for sz in range(size, max(8, round(size * 0.7)) - 1, -1):
            surf = self.text(line, sz, colour)
            if surf.get_width() <= width:
                return surf
        cut = line
        while len(cut) > 1 and surf.get_width() > width:
            cut = cut[: max(1, int(len(cut) * width / surf.get_width()) - 1)]
            surf = self.text(cut.rstrip() + "…", sz, colour)
        return surf

    def _box(self, w: int, h: int) -> Any:
        """The panel's translucent white box of this size (cached: panels repeat every frame)."""
        box = self._boxes.get((w, h))
        if box is None:
            if len(self._boxes) > 256:
                self._boxes.clear()
            box = self.pg.Surface((w, h))
            box.fill(style.PANEL)
            box.set_alpha(215)
            self._boxes[(w, h)] = box
        return box

    def panel_size(self, lines: Sequence[tuple[str, style.Colour]],
                   size: int | None = None) -> tuple[int, int]:
        """The (width, height) [px] :meth:`panel` would draw for ``lines``."""
        size = size or max(11, round(17 * self.factor))
        surfs = [self.text(t, size, c) for t, c in lines if t]
        pad = max(3, size // 3)
        return ((max(s.get_width() for s in surfs) + 2 * pad, sum(s.get_height() for s in surfs) + 2 * pad)
                if surfs else (0, 0))

    def panel(self, target: Any, lines: Sequence[tuple[str, style.Colour]], pos: tuple[int, int],
              size: int | None = None) -> tuple[int, int]:
        """A translucent white box with text lines at ``pos``; returns its (width, height)."""
        size = size or max(11, round(17 * self.factor))
        surfs = [self.text(t, size, c) for t, c in lines if t]
        if not surfs:
            return (0, 0)
        pad = max(3, size // 3)
        w = max(s.get_width() for s in surfs) + 2 * pad
        h = sum(s.get_height() for s in surfs) + 2 * pad
        target.blit(self._box(w, h), pos)
        y = pos[1] + pad
        for s in surfs:
            target.blit(s, (pos[0] + pad, y))
            y += s.get_height()
        return (w, h)


    def legend(self, target: Any, extra: Sequence[str] = ()) -> None:
        """The scene's legend (:func:`sim.render.overlay.scene_legend`) and ``extra`` lines, bottom left.

        Smaller than the overlay panel; left out of views under 200 px high, where it would hide the
        scene (a grid film's footer carries it instead).
        """
        from sim.render.overlay import scene_legend

        lines = [(t, style.MUTED) for t in (*scene_legend(self.scene), *extra) if t]
        width, height = target.get_size()
        if not lines or height < 200:
            return
        size = max(10, round(13 * self.factor))
        surfs = [self.fitted(t, size, width - 24, c) for t, c in lines]
        pad = max(3, size // 4)
        h = sum(s.get_height() for s in surfs) + 2 * pad
        w = max(s.get_width() for s in surfs) + 2 * pad
        y = height - h - 4
        target.blit(self._box(w, h), (4, y))
        y += pad
        for s in surfs:
            target.blit(s, (4 + pad, y))
            y += s.get_height()


def font_file() -> str | None:
    """Path of DejaVu Sans from matplotlib's data (found without importing matplotlib), or None."""
    spec = importlib.util.find_spec("matplotlib")
    if spec is None or spec.origin is None:
        return None
    path = Path(spec.origin).parent / "mpl-data" / "fonts" / "ttf" / "DejaVuSans.ttf"
    return str(path) if path.is_file() else None


def _rect(cx: float, cy: float, length: float, width: float, pose: Pose,
          angle: float) -> list[tuple[float, float]]:
    """World corners of a body-frame rectangle centred at (cx, cy), turned to ``angle``."""
    ox, oy = rotate(((cx, cy),), pose.angle, pose.x, pose.y)[0]
    c, s = math.cos(angle), math.sin(angle)
    hl, hw = length / 2, width / 2
    return [(ox + c * dx - s * dy, oy + s * dx + c * dy)
            for dx, dy in ((hl, hw), (-hl, hw), (-hl, -hw), (hl, -hw))]
