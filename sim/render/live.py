"""Live windows, the only place one opens: ``steer watch`` replays, :class:`LiveLearning` during learning.

:class:`LiveLearning` serves ``steer caravan learn --watch`` and ``steer race learn --watch``.
"""

from __future__ import annotations

import itertools
import os
from collections.abc import Callable, Iterable, Iterator

import numpy as np

from learners.errors import InputError
from sim.render._pygame import load, release_dummy_driver


def has_display() -> bool:
    """Whether an X11 or Wayland display is available."""
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def check_watch(executor: str) -> None:
    """``--watch``: InputError (one line) unless a live window can show in-process learning."""
    if executor != "inprocess":
        raise InputError(f"--watch: only with --executor inprocess (the window shows the learning in this "
                         f"process), got --executor {executor}")
    if not has_display():
        raise InputError("--watch: no display (DISPLAY and WAYLAND_DISPLAY are unset); learn without "
                         "--watch and open the film it writes, or replay a record: steer watch RECORD")


def open_window(pg, size: tuple[int, int]):  # noqa: ANN001, ANN201 - pygame module → Surface
    """Open the window; InputError (one line) if it cannot show on the display.

    With DISPLAY set but no server reachable, SDL falls back to its offscreen driver and the
    window would show nowhere (``steer watch`` then waits, invisibly, for a key). A dummy or
    offscreen driver is accepted only when SDL_VIDEODRIVER asks for it.
    """
    where = os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
    asked = os.environ.get("SDL_VIDEODRIVER")
    try:
        pg.display.init()
        screen = pg.display.set_mode(size)
    except pg.error as error:
        pg.display.quit()
        raise InputError(f"watch: cannot open a window on display {where!r} ({error})") from None
    driver = pg.display.get_driver()
    if driver in ("offscreen", "dummy") and driver != asked:
        pg.display.quit()
        raise InputError(f"watch: cannot open a window on display {where!r} (no display server answers; "
                         f"SDL fell back to its {driver} driver)")
    return screen


def play(frames: Iterable[np.ndarray] | Callable[[], Iterable[np.ndarray]], *, fps: float, title: str,
         hold: bool = True) -> int:
    """Show RGB frames at ``fps`` in a window; space pauses, r replays, Esc or q closes.

    ``frames`` may be a callable giving a fresh iterable: the frames are then drawn as they are
    shown (the window opens at once, memory holds one frame, not the film) and r calls it again.
    A plain iterable is kept in a list for the replays. With ``hold`` the last frame stays until
    the window is closed; without, it returns after the last frame. Returns the number of frames
    shown. Raises InputError without a display.
    """
    if not has_display():
        raise InputError("watch: no display (DISPLAY and WAYLAND_DISPLAY are unset); "
                         "write a file instead: steer render RECORD -o out.mp4")
    release_dummy_driver()
    pg = load(headless=False)
    if callable(frames):
        source = frames
    else:
        kept = list(frames)
        source = lambda: kept  # noqa: E731
    stream = iter(source())
    first = next(stream, None)
    if first is None:
        return 0
    h, w = first.shape[:2]
    screen = open_window(pg, (w, h))
    try:
        pg.display.set_caption(title)
        return _loop(pg, screen, source, itertools.chain((first,), stream), fps, hold)
    finally:
        pg.display.quit()


def _loop(pg, screen, source: Callable[[], Iterable[np.ndarray]], stream: Iterator[np.ndarray],  # noqa: ANN001
          fps: float, hold: bool) -> int:
    clock, shown, paused, frame = pg.time.Clock(), 0, False, None
    while True:
        fresh = False
        for event in pg.event.get():
            if event.type == pg.QUIT or (event.type == pg.KEYDOWN and event.key in (pg.K_ESCAPE, pg.K_q)):
                return shown
            if event.type == pg.KEYDOWN and event.key == pg.K_SPACE:
                paused = not paused
            if event.type == pg.KEYDOWN and event.key == pg.K_r:
                stream, fresh = iter(source()), True
        if fresh or not paused or frame is None:
            following = next(stream, None)
            if following is not None:
                frame, shown = np.ascontiguousarray(following), shown + 1
            elif not hold:
                return shown
        if frame is None:  # an empty film: nothing to hold on
            return shown
        image = pg.image.frombuffer(frame.tobytes(), frame.shape[1::-1], "RGB")
        screen.blit(image, (0, 0))
        pg.display.flip()
        clock.tick(fps)


class LiveLearning:
    """A live window fed while learning runs: call :meth:`episode` from the loop's ``on_episode``.

    The same scene as the learning film (episodes over the fading trails of earlier ones, the
    strip of episode lengths filling in). Closing the window stops the drawing, not the learning.
    Fed from an env and the training loop: give :meth:`snapshot` as the env's ``watch`` (it gets
    every ``info["snapshot"]``) and call :meth:`finished` from ``on_episode``; :meth:`begin`
    starts a fresh film (a new epoch).

    Args:
        scene: what does not move.
        episodes: how many episodes the run has (sets the colour ramp and the strip).
        max_steps: the longest possible episode [steps] (the strip's full scale).
        fps: playback rate [frames/s]; learning waits for the window, so keep it high.
        stride: draw every ``stride``-th step.
        size: window (width, height) [px].
        title: panel heading and window caption.
    """

    def __init__(self, scene, *, episodes: int, max_steps: int, fps: float = 120,  # noqa: ANN001
                 stride: int = 1, size: tuple[int, int] = (640, 480), title: str = "") -> None:
        from sim.render.learning_film import LearningFilm

        if not has_display():
            raise InputError("watch: no display (DISPLAY and WAYLAND_DISPLAY are unset)")
        release_dummy_driver()
        self.pg = pg = load(headless=False)
        self.screen = open_window(pg, size)
        self._film = lambda heading: LearningFilm(scene, last=max(episodes - 1, 1), top=max_steps, size=size,
                                                  title=heading, raw=True)
        self.name = scene.name
        self.film = self._film(title)
        pg.display.set_caption(title or f"{scene.name}: learning")
        self.clock, self.fps, self.stride, self.open = pg.time.Clock(), fps, stride, True
        self.shown = 0
        self.pending: list = []  # the snapshots of the episode running now

    def begin(self, title: str) -> None:
        """Start a fresh film (no trails, an empty strip) headed ``title``, e.g. for the next epoch."""
        if self.open:
            self.film = self._film(title)
            self.pg.display.set_caption(title or f"{self.name}: learning")
        self.pending = []

    def snapshot(self, snap) -> None:  # noqa: ANN001
        """Collect one snapshot of the running episode (an env's ``watch`` hook)."""
        if self.open:
            self.pending.append(snap)

    def finished(self, ep: int) -> bool:
        """Play the collected snapshots as episode ``ep`` (call it from ``on_episode``)."""
        snaps, self.pending = self.pending, []
        return self.episode(ep, snaps)

    def episode(self, ep: int, snapshots, length: int | None = None) -> bool:  # noqa: ANN001
        """Play one finished episode; returns False once the window has been closed."""
        if not self.open or not snapshots:
            return self.open
        pg = self.pg
        self.film.strip.bar(ep, len(snapshots) - 1 if length is None else length, True)
        for _ in self.film.episode(ep, snapshots, self.stride):
            for event in pg.event.get():
                if event.type == pg.QUIT or (event.type == pg.KEYDOWN and event.key in (pg.K_ESCAPE, pg.K_q)):
                    self.close()
                    return False
            self.screen.blit(self.film.frame, (0, 0))
            pg.display.flip()
            self.shown += 1
            self.clock.tick(self.fps)
        return True

    def close(self) -> None:
        """Close the window (learning may go on)."""
        if self.open:
            self.open = False
            self.pg.display.quit()
