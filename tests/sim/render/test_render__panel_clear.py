"""A learning film's info panel (top left) never covers the fitted track (issue 27, small items)."""

from sim.render.camera import fit
from sim.render.learning_film import clear_of_panel


def _left_top(bounds, view):
    cam = fit(bounds, view)
    return cam.px(bounds[0], bounds[3])


def test_panel_clear__a_tall_track_is_left_alone_a_wide_one_moves_clear() -> None:
    view, panel = (640, 412), (255, 80)
    tall = (0.0, 0.0, 1.0, 4.0)  # fitted in the middle: far right of the panel
    assert clear_of_panel(tall, view, panel) == tall
    wide = (0.0, 0.0, 6.0, 3.0)  # fills the width: its top-left corner is under the panel
    x, y = _left_top(wide, view)
    assert x < 6 + panel[0] and y < 6 + panel[1]
    moved = clear_of_panel(wide, view, panel)
    assert moved != wide
    x0, y0 = fit(moved, view).px(wide[0], wide[3])  # the track's own corner, in the new fit
    assert x0 >= 6 + panel[0] - 1 or y0 >= 6 + panel[1] - 1
    assert fit(moved, view).scale > 0.7 * fit(wide, view).scale  # it shrinks a little, not much
