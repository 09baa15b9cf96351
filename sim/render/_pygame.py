"""The one place pygame is imported: lazily, headless unless a live window is asked for."""

from __future__ import annotations

import os
from types import ModuleType

_MODULE: ModuleType | None = None


def load(headless: bool = True) -> ModuleType:
    """Import pygame (``SDL_VIDEODRIVER=dummy`` unless ``headless`` is False) and init its fonts."""
    global _MODULE
    if _MODULE is None:
        if headless:
            os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
        os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
        import pygame

        pygame.font.init()
        _MODULE = pygame
    return _MODULE
