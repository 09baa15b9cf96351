"""Generated track files: long tracks for benchmarks and tests of ``steer scenario check``."""

from __future__ import annotations


def zigzag_track(pieces: int, *, width: float = 0.5, straight: float = 1.0, radius: float = 1.5,
                 angle: float = 30.0) -> str:
    """TOML text of an open track of ``pieces`` pieces that never comes near itself.

    Straights alternate with bends of ``angle`` degrees turning left, right, right, left, so
    the heading swings within ±``angle`` and the track makes steady progress.
    """
    lines = ['kind = "track"', f'name = "zigzag{pieces}"', f"width = {width!r}", "closed = false", "",
             "[start]", "x = 0.0", "y = 0.0", "heading = 0.0", ""]
    turns = ("left", "right", "right", "left")
    for i in range(pieces):
        lines.append("[[pieces]]")
        if i % 2 == 0:
            lines += ['kind = "straight"', f"length = {straight!r}"]
        else:
            lines += ['kind = "bend"', f"radius = {radius!r}", f"angle = {angle!r}",
                      f'turn = "{turns[(i // 2) % 4]}"']
        lines.append("")
    return "\n".join(lines)
