"""The yard's footprints: boxes of the rig's dimensions, touching obstacles, never each other."""

import math

import pytest

from sim.caravan.park.env import car_pose
from sim.caravan.park.physics import Yard
from sim.caravan.park.spec import load_pitch
from sim.caravan.physics import CaravanRig
from sim.caravan.spec import load_rig
from sim.snapshot import Pose


@pytest.fixture(scope="module")
def rig():
    return load_rig("scenarios/rigs/touring_caravan.toml")


def poses(rig, x: float, y: float, heading: float = 0.0, psi: float = 0.0) -> tuple[Pose, Pose]:
    """(car, caravan) poses of a rig whose caravan axle is at (x, y)."""
    ax, ay, car, hitch = car_pose(rig, (x, y, heading, psi))
    bx, by = ax - rig.hitch_offset * math.cos(car), ay - rig.hitch_offset * math.sin(car)
    return Pose(ax, ay, car), Pose(bx, by, car + hitch)


def test_yard__caravan_box_rear_touches_the_dock_within_a_centimetre(rig):
    yard = Yard(load_pitch("scenarios/pitches/dock.toml"), rig)
    # the box's rear is drawbar + body − M = 0.9 + 5 − 3.5 = 2.4 m behind the axle; the dock's face is at 0.15
    assert yard.touches(*poses(rig, 2.56, 0.0)) == []
    assert yard.touches(*poses(rig, 2.54, 0.0)) == ["caravan: dock (obstacles[0])"]


def test_yard__car_box_touches_a_post_and_names_it(rig):
    camp = load_pitch("scenarios/pitches/campsite.toml")
    yard = Yard(camp, rig)
    post = camp.obstacles[3]
    # the car's nose is M + b + L + front overhang = 3.5 + 1 + 2.7 + 0.9 = 8.1 m ahead of the caravan axle;
    # the rig faces west (180°) from the site road towards the post
    clear = yard.touches(*poses(rig, post.x + 8.1 + post.radius + 0.02, post.y, 180.0))
    hit = yard.touches(*poses(rig, post.x + 8.1 + post.radius - 0.02, post.y, 180.0))
    assert clear == [] and hit == ["car: hook-up post (obstacles[3])"]


def test_yard__car_and_caravan_never_collide_with_each_other_and_open_ground_is_clear(rig):
    yard = Yard(load_pitch("scenarios/pitches/dock.toml"), rig)
    for psi in (0.0, 30.0, -60.0, 90.0):  # boxes overlapping at the hitch
        assert yard.touches(*poses(rig, 20.0, 0.0, 10.0, psi)) == []
    assert "yard wall" in yard.touches(*poses(rig, 20.0, 15.5))[0]


def test_yard__leaves_the_physics_rig_bit_for_bit(rig):
    pitch = load_pitch("scenarios/pitches/dock.toml")
    alone, beside = CaravanRig(rig), CaravanRig(rig)
    yard = Yard(pitch, rig)
    for r in (alone, beside):
        r.reset(0.05, 0.02, 20.0, 1.0, 0.1)
    for k in range(60):
        phi = math.radians(10 * math.sin(k / 7))
        alone.step(phi)
        beside.step(phi)
        yard.touches(*beside.poses())
        assert alone.poses() == beside.poses()
