"""Colours and sizes of the animations (one place, so the look can change without the logic)."""

from __future__ import annotations

Colour = tuple[int, int, int]

BACKGROUND: Colour = (246, 243, 236)
GRID_MINOR: Colour = (232, 228, 218)
GRID_MAJOR: Colour = (218, 213, 200)
TRACK: Colour = (206, 208, 212)
KERB: Colour = (58, 60, 66)
KERB_RED: Colour = (200, 55, 50)
KERB_WHITE: Colour = (250, 250, 250)
CENTRE: Colour = (250, 250, 250)
START: Colour = (46, 140, 87)
INK: Colour = (34, 36, 40)
MUTED: Colour = (110, 112, 118)
PANEL: Colour = (255, 255, 255)
GUTTER: Colour = (196, 192, 182)
WHEEL: Colour = (30, 30, 34)
HITCH: Colour = (20, 20, 20)

BODY_FILL: dict[str, Colour] = {"car": (43, 108, 176), "caravan": (242, 232, 207)}
BODY_EDGE: dict[str, Colour] = {"car": (22, 58, 100), "caravan": (120, 98, 60)}
POINT_FILL: Colour = (18, 150, 160)
POINT_EDGE: Colour = (6, 58, 66)
OTHER_FILL: Colour = (150, 150, 160)
OTHER_EDGE: Colour = (70, 70, 80)

OUTCOME: dict[str, Colour] = {"finish": (36, 140, 70), "jack-knife": (196, 40, 40),
                              "off track": (196, 40, 40), "truncated": (110, 112, 118),
                              "physics diverged": (150, 40, 170), "": INK}

# matplotlib's plasma over [0, 0.82] at nine stops: dark blue → magenta → orange, every colour
# dark enough to read on the grey road and the pale ground (viridis's yellow end is not).
_RAMP: tuple[Colour, ...] = ((13, 8, 135), (67, 3, 158), (108, 0, 168), (146, 15, 163),
                             (179, 44, 142), (206, 75, 117), (228, 105, 94), (244, 137, 72),
                             (253, 174, 50))


def ramp(t: float) -> Colour:
    """Episode colour at ``t`` in [0, 1] (0 = first episode, 1 = last)."""
    t = min(1.0, max(0.0, t)) * (len(_RAMP) - 1)
    i = min(int(t), len(_RAMP) - 2)
    f = t - i
    a, b = _RAMP[i], _RAMP[i + 1]
    return (round(a[0] + (b[0] - a[0]) * f), round(a[1] + (b[1] - a[1]) * f),
            round(a[2] + (b[2] - a[2]) * f))


def mix(a: Colour, b: Colour, f: float) -> Colour:
    """Blend ``a`` towards ``b`` by ``f`` in [0, 1]."""
    return (round(a[0] + (b[0] - a[0]) * f), round(a[1] + (b[1] - a[1]) * f),
            round(a[2] + (b[2] - a[2]) * f))
