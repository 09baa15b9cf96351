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
POINT_FILL: Colour = (232, 112, 30)
POINT_EDGE: Colour = (120, 50, 10)
OTHER_FILL: Colour = (150, 150, 160)
OTHER_EDGE: Colour = (70, 70, 80)

OUTCOME: dict[str, Colour] = {"finish": (36, 140, 70), "jack-knife": (196, 40, 40),
                              "off track": (196, 40, 40), "truncated": (110, 112, 118), "": INK}

# Viridis at nine stops (matplotlib's, sampled): episode colour runs dark purple → yellow.
_VIRIDIS: tuple[Colour, ...] = ((68, 1, 84), (71, 45, 123), (59, 82, 139), (44, 114, 142),
                                (33, 145, 140), (39, 173, 129), (92, 200, 99), (170, 220, 50),
                                (253, 231, 37))


def ramp(t: float) -> Colour:
    """Viridis colour at ``t`` in [0, 1] (0 = first episode, 1 = last)."""
    t = min(1.0, max(0.0, t)) * (len(_VIRIDIS) - 1)
    i = min(int(t), len(_VIRIDIS) - 2)
    f = t - i
    a, b = _VIRIDIS[i], _VIRIDIS[i + 1]
    return (round(a[0] + (b[0] - a[0]) * f), round(a[1] + (b[1] - a[1]) * f),
            round(a[2] + (b[2] - a[2]) * f))


def mix(a: Colour, b: Colour, f: float) -> Colour:
    """Blend ``a`` towards ``b`` by ``f`` in [0, 1]."""
    return (round(a[0] + (b[0] - a[0]) * f), round(a[1] + (b[1] - a[1]) * f),
            round(a[2] + (b[2] - a[2]) * f))
