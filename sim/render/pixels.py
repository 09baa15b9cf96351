"""Frame pixels out of pygame surfaces: RGB arrays, or raw bytes for the writer's fast path."""

from __future__ import annotations

from typing import Any

import numpy as np

from sim.render._pygame import load

_RAW = {(0xFF0000, 0xFF00, 0xFF): "bgr0", (0xFF, 0xFF00, 0xFF0000): "rgb0"}


def raw_format(surface: Any) -> str | None:
    """The ffmpeg name for the surface's 32-bit pixel layout, or None if it has no fast path."""
    if surface.get_bytesize() != 4:
        return None
    return _RAW.get(tuple(surface.get_masks()[:3]))


def native_format() -> str:
    """The raw layout frames have when drawn with ``raw=True`` ("rgb24" if no fast path)."""
    return raw_format(load().Surface((2, 2))) or "rgb24"


def to_raw(surface: Any, out: np.ndarray) -> np.ndarray:
    """Copy the (H, W, 4) bytes of a 32-bit surface, in its own layout (:func:`raw_format`), into ``out``.

    ``out`` is an (H, W, 4) uint8 array, returned: reusing one buffer avoids allocating 1.2 MB
    per 640×480 frame.
    """
    w, h = surface.get_size()
    proxy = surface.get_buffer()
    try:
        src = np.frombuffer(proxy, dtype=np.uint8).reshape(h, surface.get_pitch() // 4, 4)[:, :w]
        np.copyto(out, src)
        return out
    finally:
        del src
        proxy = None  # releases the surface lock


class Grabber:
    """Frame pixels out of a surface: RGB copies, or raw bytes in one reused buffer.

    Raw frames (``raw=True``) are valid until the next grab: copy them to keep them.
    """

    def __init__(self, pg: Any, raw: bool) -> None:
        self.pg, self.raw = pg, raw
        self.buffer: np.ndarray | None = None

    def __call__(self, surface: Any) -> np.ndarray:
        """The surface's current pixels."""
        if not self.raw or raw_format(surface) is None:
            return to_array(self.pg, surface)
        w, h = surface.get_size()
        if self.buffer is None or self.buffer.shape[:2] != (h, w):
            self.buffer = np.empty((h, w, 4), dtype=np.uint8)
        return to_raw(surface, self.buffer)


def to_array(pg: Any, surface: Any) -> np.ndarray:
    """The surface's pixels as a read-only (H, W, 3) RGB array."""
    w, h = surface.get_size()
    return np.frombuffer(pg.image.tobytes(surface, "RGB"), dtype=np.uint8).reshape(h, w, 3)
