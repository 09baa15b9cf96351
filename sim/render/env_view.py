"""What a Gymnasium env's ``render()`` shows: its running episode, drawn as the validation films draw a run.

``render_mode="rgb_array"`` returns the frame of the current snapshot; ``"human"`` shows it in a
pygame window (an InputError, one line, without a display, unless ``SDL_VIDEODRIVER`` is
``dummy`` or ``offscreen``: an invisible window, as for running ``check_env`` headless). The drawing is
:func:`sim.render.films.sequence_step`, the sequence layout's: an env frame is, pixel for pixel,
the frame ``steer render --layout sequence`` draws for that step of a record of the episode
headed with the env's title and labelled ``episode N``.
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np

from learners.errors import InputError
from sim.render import style
from sim.render.draw import Renderer
from sim.render.films import run_text, sequence_step
from sim.render.overlay import overlay_lines
from sim.render.pixels import to_array
from sim.snapshot import Scene, Snapshot

RENDER_MODES: tuple[str, ...] = ("rgb_array", "human")
SIZE = (640, 480)  # [px] the films' default frame


def check_mode(render_mode: str | None) -> None:
    """InputError (one line) unless ``render_mode`` is None or one of :data:`RENDER_MODES`."""
    if render_mode is not None and render_mode not in RENDER_MODES:
        raise InputError(f"render_mode must be one of {', '.join(RENDER_MODES)} (or None), "
                         f"got {render_mode!r}")


class EnvView:
    """Keeps an env's episode (its snapshots) and draws its latest step.

    Args:
        scene: the env's scene (what does not move).
        mode: ``"rgb_array"`` or ``"human"``.
        fps: the human window's rate [frames/s] (one env step a frame).
        camera: ``"fit"`` (kerbed tracks) or ``"follow"`` (the caravan's open yard).
        title: the panel heading (the film's ``--title``).
    """

    def __init__(self, scene: Scene, mode: str, *, fps: float, camera: str = "fit", title: str = "") -> None:
        check_mode(mode)
        from sim.render.live import has_display

        asked_invisible = os.environ.get("SDL_VIDEODRIVER") in ("dummy", "offscreen")  # e.g. check_env in CI
        if mode == "human" and not has_display() and not asked_invisible:
            raise InputError("render_mode='human': no display (DISPLAY and WAYLAND_DISPLAY are unset); "
                             "use render_mode='rgb_array' (gymnasium.wrappers.RecordVideo films it)")
        self.scene, self.mode, self.fps, self.camera = scene, mode, fps, camera
        self.title = title or scene.name
        self.episode = 0
        self.snaps: list[Snapshot] = []
        self._ren: Renderer | None = None
        self._screen: Any = None
        self._clock: Any = None

    def add(self, snap: Snapshot, first: bool) -> None:
        """Record the env's latest snapshot (``first``: a reset, a new episode); human mode shows it."""
        if first:
            self.episode += 1
            self.snaps = []
        self.snaps.append(snap)
        if self.mode == "human":
            self.show()

    def label(self) -> str:
        """``"episode 3"``, ``"episode 3: finish"`` once the episode has ended."""
        outcome = self.snaps[-1].outcome if self.snaps else ""
        return f"episode {self.episode}" + (f": {outcome}" if outcome else "")

    def _surface(self) -> Any:
        if self._ren is None:
            self._ren = Renderer(self.scene, SIZE, self.camera)
            self._ren.start_history()  # as the sequence film: the first run draws on a fresh history
            self._frame = self._ren.pg.Surface(SIZE)
        ren, snaps = self._ren, tuple(self.snaps)  # a new object: the renderer caches paths by identity
        i = len(snaps) - 1
        lines = overlay_lines(snaps[i], title=self.title, run_label=run_text(self.label(), 0, 1, final=True),
                              scene=self.scene)
        sequence_step(ren, self._frame, snaps, i, style.ramp(0.0), lines)
        return self._frame

    def frame(self) -> np.ndarray:
        """The latest step as an (H, W, 3) uint8 RGB array (before any reset: InputError)."""
        if not self.snaps:
            raise InputError("render(): call reset() first (there is no state to draw)")
        surface = self._surface()
        assert self._ren is not None
        return to_array(self._ren.pg, surface).copy()

    def show(self) -> None:
        """Draw the latest step into the window (opened on first use) and keep it responsive."""
        from sim.render._pygame import load
        from sim.render.live import open_window, release_dummy_driver

        if self._screen is None:
            release_dummy_driver()
            pg = load(headless=False)
            self._screen = open_window(pg, SIZE)
            pg.display.set_caption(self.title)
            self._clock = pg.time.Clock()
        pg = load(headless=False)
        surface = self._surface()
        pg.event.pump()
        self._screen.blit(surface, (0, 0))
        pg.display.flip()
        self._clock.tick(self.fps)

    def close(self) -> None:
        """Close the window, if one is open."""
        if self._screen is not None:
            from sim.render._pygame import load

            load(headless=False).display.quit()
            self._screen = None



def render_view(view: EnvView | None, mode: str | None) -> np.ndarray | None:
    """What an env's ``render()`` returns: the frame (``rgb_array``), or None after drawing it (``human``).

    None with a warning when the env was made without a render mode.
    """
    if view is None:
        import gymnasium as gym

        gym.logger.warn("render() without a render_mode: make the env with render_mode='rgb_array'")
        return None
    if mode == "human":
        view.show()
        return None
    return view.frame()
