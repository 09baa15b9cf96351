"""The ``steer`` command: the one composition root.

Every module in this package (except ``main``, ``common`` and ``runs``) is a command module: it defines
``register(subparsers)`` and optionally ``REPRODUCTIONS``, ``BENCHMARKS`` and ``DEMO``
(see :mod:`sim.registry`). Modules are discovered, so adding a command touches no shared file.
Command modules import heavy libraries (pygame, matplotlib, pymunk) inside functions only.
"""

from __future__ import annotations

import importlib
import pkgutil
from types import ModuleType

_NOT_COMMANDS = {"main", "common", "runs", "vehicle"}


def command_modules() -> list[ModuleType]:
    """Import and return every command module, sorted by name."""
    names = sorted(m.name for m in pkgutil.iter_modules(__path__) if m.name not in _NOT_COMMANDS)
    return [importlib.import_module(f"{__name__}.{name}") for name in names]
