import math

from hypothesis import given, settings
from hypothesis import strategies as st

from sim.render.camera import content_bounds, fit, follow, follow_scale, rotate
from sim.render.synthetic import caravan_run, caravan_scene, track_scene

finite = st.floats(-1e3, 1e3, allow_nan=False)
span = st.floats(1e-2, 1e3, allow_nan=False)
sizes = st.tuples(st.integers(32, 1920), st.integers(32, 1080))


@settings(max_examples=60, deadline=None)
@given(finite, finite, span, span, sizes)
def test_render__fit_shows_the_whole_bounds_centred(x, y, w, h, size):
    cam = fit((x, y, x + w, y + h), size)
    (left, top), (right, bottom) = cam.px(x, y + h), cam.px(x + w, y)
    tol = 1e-6 * max(size)
    assert -tol <= left and right <= size[0] + tol and -tol <= top and bottom <= size[1] + tol
    cx, cy = cam.px(x + w / 2, y + h / 2)
    assert math.isclose(cx, size[0] / 2, abs_tol=1e-6 * size[0]) and math.isclose(cy, size[1] / 2,
                                                                                abs_tol=1e-6 * size[1])
    # y up in the world is y down on the screen
    assert cam.px(x, y + h)[1] <= cam.px(x, y)[1]


@settings(max_examples=60, deadline=None)
@given(finite, finite, st.floats(0.1, 500), sizes, finite, finite)
def test_render__follow_centres_its_point_and_keeps_scale(x, y, scale, size, dx, dy):
    cam = follow((x, y), scale, size)
    px, py = cam.px(x, y)
    assert math.isclose(px, size[0] / 2, abs_tol=1e-6) and math.isclose(py, size[1] / 2, abs_tol=1e-6)
    qx, qy = cam.px(x + dx, y + dy)
    assert math.isclose(qx - px, dx * scale, rel_tol=1e-9, abs_tol=1e-6)
    assert math.isclose(qy - py, -dy * scale, rel_tol=1e-9, abs_tol=1e-6)


@given(st.floats(-10, 10), st.floats(-10, 10), st.floats(-math.pi, math.pi))
def test_render__rotate_keeps_distances(px, py, angle):
    (wx, wy), = rotate(((px, py),), angle, 3.0, -2.0)
    assert math.isclose(math.hypot(wx - 3.0, wy + 2.0), math.hypot(px, py), abs_tol=1e-9)


def test_render__follow_zooms_in_and_content_bounds_cover_the_runs():
    for scene in (caravan_scene(True), track_scene()):
        assert follow_scale(scene, (640, 480)) >= fit(scene.bounds, (640, 480)).scale
    yard = caravan_scene()
    runs = [caravan_run(30, gain=2.0)]
    xmin, ymin, xmax, ymax = content_bounds(yard, runs)
    for s in runs[0]:
        for p in s.poses:
            assert xmin <= p.x <= xmax and ymin <= p.y <= ymax
    assert (xmax - xmin) < (yard.bounds[2] - yard.bounds[0])  # tighter than the open yard
    assert content_bounds(track_scene(), runs) == track_scene().bounds  # kerbs: the whole track
