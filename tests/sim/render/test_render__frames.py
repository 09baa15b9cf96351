import math
from dataclasses import replace

import numpy as np
import pytest

import sim.render as render
from sim.render import learning_frames, render_frame, sample_episodes, style, validation_frames
from sim.render.camera import fit, rotate
from sim.render.films import frame_plan
from sim.render.synthetic import caravan_run, caravan_scene, track_run, track_scene
from sim.snapshot import Pose, Snapshot

SIZE = (320, 240)


def _has(frame: np.ndarray, colour: tuple[int, int, int], tol: int = 0) -> int:
    return int(np.sum(np.all(np.abs(frame.astype(int) - colour) <= tol, axis=2)))


def _snap(*poses: Pose, steer: float = 0.0) -> Snapshot:
    return Snapshot(step=3, time=0.3, poses=poses, steer=steer, state=(("φ", 2.0, "°"),),
                    action="+4°", reward=0.0)


def test_render__frame_size_and_not_blank():
    scene = track_scene()
    frame = render_frame(scene, track_run(20)[10], size=SIZE)
    assert frame.shape == (240, 320, 3) and frame.dtype == np.uint8
    assert _has(frame, style.KERB_RED) > 50
    assert _has(frame, style.POINT_FILL) > 10
    assert len(np.unique(frame.reshape(-1, 3), axis=0)) > 10


@pytest.mark.parametrize("pose", [Pose(-20.0, -3.0, 0.3), Pose(-5.0, 2.0, -2.5), Pose(0.0, -4.0, math.pi)])
def test_render__car_and_caravan_drawn_where_their_poses_say(pose):
    scene = caravan_scene(with_kerbs=True)
    car, van = scene.bodies
    hx, hy = rotate((car.hitch,), pose.angle, pose.x, pose.y)[0]
    van_angle = pose.angle + 0.4
    ax, ay = rotate(((-van.hitch[0], 0.0),), van_angle, hx, hy)[0]
    snap = _snap(pose, Pose(ax, ay, van_angle))
    frame = render_frame(scene, snap, size=SIZE, title="t")
    cam = fit(scene.bounds, SIZE)
    for outline, p in zip(scene.bodies, snap.poses, strict=True):
        cx, cy = rotate((outline.centre,), p.angle, p.x, p.y)[0]
        px, py = cam.px(cx, cy)
        assert tuple(frame[int(py), int(px)]) == style.BODY_FILL[outline.name], outline.name


def test_render__point_car_disc_at_pose_and_follow_camera_centres_it():
    scene = track_scene()
    snap = _snap(Pose(2.5, -0.4, -0.5))
    frame = render_frame(scene, snap, size=SIZE)
    px, py = fit(scene.bounds, SIZE).px(2.5, -0.4)
    assert tuple(frame[round(py), round(px)]) == style.POINT_FILL
    follow = render_frame(scene, snap, size=SIZE, camera="follow")
    assert tuple(follow[SIZE[1] // 2, SIZE[0] // 2]) == style.POINT_FILL


def test_render__steered_wheels_follow_steer_and_cell_overlay_changes_frame():
    scene = caravan_scene()
    run = caravan_run(5, gain=2.0)
    straight = render_frame(scene, run[2], size=SIZE)
    turned = render_frame(scene, Snapshot(**{**run[2].__dict__, "steer": 0.5}), size=SIZE)
    assert not np.array_equal(straight, turned)
    with_cell = render_frame(scene, run[2], size=SIZE, show_cell=True)
    assert not np.array_equal(straight, with_cell)


def test_render__deterministic_frames():
    scene = caravan_scene(with_kerbs=True)
    run = caravan_run(30, gain=2.0, phi0=0.1)
    a = render_frame(scene, run[20], size=SIZE, trail=run[:21], ghosts=run[:3])
    render._CACHE.clear()
    b = render_frame(scene, run[20], size=SIZE, trail=run[:21], ghosts=run[:3])
    assert a.tobytes() == b.tobytes()
    eps = [(0, run), (4, caravan_run(20))]
    f1 = [f.tobytes() for f in learning_frames(scene, eps, size=SIZE, lengths=[30, 9, 9, 9, 20])]
    f2 = [f.tobytes() for f in learning_frames(scene, eps, size=SIZE, lengths=[30, 9, 9, 9, 20])]
    assert f1 == f2


def test_render__learning_frames_counted_and_capped():
    scene = caravan_scene()
    eps = [(0, caravan_run(10)), (1, caravan_run(20, gain=2.0))]
    stride, hold = frame_plan([11, 21], 30, None)
    frames = list(learning_frames(scene, eps, size=SIZE))
    assert stride == 1 and len(frames) == 11 + 21 + 2 * hold
    capped = list(learning_frames(scene, [(e, caravan_run(100, gain=2.0)) for e in range(6)],
                                  size=SIZE, max_frames=60))
    assert 0 < len(capped) <= 60 + 6
    raw = next(learning_frames(scene, eps, size=SIZE, raw=True))
    assert raw.shape[:2] == (240, 320) and raw.shape[2] in (3, 4)


@pytest.mark.parametrize("layout", ["grid", "sequence"])
def test_render__validation_frames(layout):
    scene = track_scene()
    runs = [(f"start {i + 1}: finish", track_run(8 + i, d0=0.05 + 0.1 * i)) for i in range(5)]
    frames = list(validation_frames(scene, runs, layout=layout, size=SIZE))
    assert frames and all(f.shape == (240, 320, 3) for f in frames)
    assert _has(frames[-1], style.POINT_FILL) > 0
    if layout == "grid":
        assert _has(frames[-1], style.OUTCOME["finish"]) > 20  # finished cells are framed green


def test_render__sample_episodes():
    assert sample_episodes([5, 6, 7], k=12) == [0, 1, 2]
    lengths = [20] * 40 + list(range(20, 150, 5)) + [150] * 234
    picks = sample_episodes(lengths, k=12)
    assert picks[0] == 0 and picks[-1] == len(lengths) - 1
    assert len(picks) == 12 and picks == sorted(set(picks))
    assert any(38 <= p <= 45 for p in picks)  # the turning point where learning starts


def test_render__overlay_text_has_units_and_signs():
    from sim.render.overlay import fmt_value, overlay_lines

    assert fmt_value(3.0, "°") == "+3.0°" and fmt_value(-0.25, "m") == "−0.250 m"
    assert fmt_value(12.345, "m/s") == "+12.3 m/s"
    snap = Snapshot(step=7, time=0.7, poses=(Pose(0, 0, 0),), state=(("φ", -2.0, "°"), ("Ψ", 1.5, "°")),
                    action="-4°", reward=-1.0, outcome="jack-knife", cell="φ ∈ [-2°, 0°)")
    text = [t for t, _ in overlay_lines(snap, title="T", run_label="R", episode=3, show_cell=True)]
    assert text == ["T", "R", "episode 3   step 7 (0.7 s)", "steering angle φ −2.0°", "hitch angle Ψ +1.5°",
                    "action: nudge −4°   reward −1", "jack-knife", "cell φ ∈ [-2°, 0°)"]
    assert "cell" not in " ".join(t for t, _ in overlay_lines(snap))
    limited = replace(caravan_scene(), hitch_limit=math.radians(7.0))  # issue 15: the limit beside the angle
    assert "hitch angle Ψ +1.5° (jack-knife beyond ±7°)" in [t for t, _ in overlay_lines(snap, scene=limited)]


def test_render__scene_legend_says_what_the_marks_are():
    from sim.render.overlay import scene_legend

    track = " ".join(scene_legend(track_scene()))
    assert "green line: start" in track and "chequered line: finish" in track and "kerbs" in track
    caravan = scene_legend(replace(caravan_scene(), hitch_limit=math.radians(7.0)))
    assert any("limit ±7°" in line for line in caravan)
    assert not any("limit" in line for line in scene_legend(caravan_scene()))


def test_render__hitch_limit_rays_are_drawn_at_the_hitch():
    scene = caravan_scene()
    snap = caravan_run(10)[-1]
    plain = render_frame(scene, snap, size=(640, 480))
    limited = render_frame(replace(scene, hitch_limit=math.radians(7.0)), snap, size=(640, 480))
    red = style.OUTCOME["jack-knife"]
    assert _has(limited, red, tol=60) > _has(plain, red, tol=60)


def test_hunt__frame_plan_fits_the_cap_when_it_allows_two_frames_per_run():
    from sim.render.films import frame_plan, picks

    for counts in ([150] * 12, [3, 200, 41, 7], [11, 21], [1, 1, 1]):
        for cap in range(2 * len(counts), 700, 37):
            stride, hold = frame_plan(counts, 30, cap)
            assert sum(len(picks(c, stride)) + hold for c in counts) <= cap, (counts, cap)
