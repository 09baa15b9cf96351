"""pymunk's own cffi binding into Chipmunk, or None: the one place the physics modules take it from.

``lib.cpBodyGetPosition(body._body)`` and friends are the C functions that the ``Body`` and
``Space`` properties call, without building a ``Vec2d`` per access: 3–5× less overhead per call.
Each physics module keeps a public-API twin of its fast loop, tested bit for bit against it, and
falls back to that twin when ``lib`` is None (another pymunk layout).
"""

from __future__ import annotations

from typing import Any

lib: Any
try:
    from pymunk._chipmunk_cffi import lib
except ImportError:  # pragma: no cover - another pymunk layout: the physics modules use the public API
    lib = None
