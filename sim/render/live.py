"""``steer watch``: play frames in a live pygame window (the one place a window opens)."""

from __future__ import annotations

import os
from collections.abc import Iterable

import numpy as np

from learners.errors import InputError
from sim.render._pygame import load, release_dummy_driver


def has_display() -> bool:
    """Whether an X11 or Wayland display is available."""
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def play(frames: Iterable[np.ndarray], *, fps: float, title: str, hold: bool = True) -> int:
    """Show RGB frames at ``fps`` in a window; space pauses, r replays, Esc or q closes.

    With ``hold`` the last frame stays until the window is closed; without, it returns after
    the last frame. Returns the number of frames shown. Raises InputError without a display.
    """
    if not has_display():
        raise InputError("steer watch: no display (DISPLAY and WAYLAND_DISPLAY are unset); "
                         "write a file instead: steer render RECORD -o out.mp4")
    release_dummy_driver()
    pg = load(headless=False)
    frames = list(frames)
    if not frames:
        return 0
    h, w = frames[0].shape[:2]
    pg.display.init()
    try:
        screen = pg.display.set_mode((w, h))
        pg.display.set_caption(title)
        return _loop(pg, screen, frames, fps, hold)
    finally:
        pg.display.quit()


def _loop(pg, screen, frames: list[np.ndarray], fps: float, hold: bool) -> int:  # noqa: ANN001
    clock, i, shown, paused = pg.time.Clock(), 0, 0, False
    while True:
        for event in pg.event.get():
            if event.type == pg.QUIT or (event.type == pg.KEYDOWN and event.key in (pg.K_ESCAPE, pg.K_q)):
                return shown
            if event.type == pg.KEYDOWN and event.key == pg.K_SPACE:
                paused = not paused
            if event.type == pg.KEYDOWN and event.key == pg.K_r:
                i = 0
        frame = frames[min(i, len(frames) - 1)]
        image = pg.image.frombuffer(np.ascontiguousarray(frame).tobytes(), frame.shape[1::-1], "RGB")
        screen.blit(image, (0, 0))
        pg.display.flip()
        if not paused and i < len(frames):
            i += 1
            shown += 1
        if not hold and i >= len(frames):
            return shown
        clock.tick(fps)
