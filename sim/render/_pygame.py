"""The one place pygame is imported: lazily, headless unless a live window is asked for."""

from __future__ import annotations

import os
from types import ModuleType

_MODULE: ModuleType | None = None
_SET_DUMMY = False


def load(headless: bool = True) -> ModuleType:
    """Import pygame (``SDL_VIDEODRIVER=dummy`` unless ``headless`` is False) and init its fonts."""
    global _MODULE, _SET_DUMMY
    if _MODULE is None:
        if headless and "SDL_VIDEODRIVER" not in os.environ:
            os.environ["SDL_VIDEODRIVER"] = "dummy"
            _SET_DUMMY = True
        os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
        import pygame

        pygame.font.init()
        _MODULE = pygame
    return _MODULE


def release_dummy_driver() -> None:
    """Undo our ``SDL_VIDEODRIVER=dummy`` so a live window can open (``steer watch`` only)."""
    global _SET_DUMMY
    if _SET_DUMMY and os.environ.get("SDL_VIDEODRIVER") == "dummy":
        del os.environ["SDL_VIDEODRIVER"]
    _SET_DUMMY = False
