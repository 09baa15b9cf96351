"""The pitch's world in pymunk: static obstacles and the rig's two footprints (the park task's physics).

- Obstacles are static shapes: a wall a segment of radius thickness/2, a box a polygon, a
  post a circle; the yard's four walls are segments of radius 5 cm.
- The car and the caravan are boxes (issue 25 item 5): the car's ``car_length`` ×
  ``car_width`` with its rear bumper ``car_rear_overhang`` behind the rear axle A, the
  caravan's ``caravan_body_length`` × ``caravan_width`` starting ``drawbar`` behind the tow
  ball B, each a sensor polygon on its own kinematic body that :meth:`Yard.place` puts at the
  rig's poses. The rigs' own bodies are not touched, so the thesis models keep their bytes.
- A contact is Chipmunk's own collision test (``Space.shape_query``, which tests shapes
  whatever their bodies' types: a kinematic body's shapes are not otherwise tested against
  static ones). The footprints share a group, so car and caravan never collide with each
  other (the drawbar joins them; a jack-knife ends the episode first).

Contacts are tested at each decision step's end pose. At 1 m/s and Δt = 0.1 s a footprint moves
10 cm between tests, so an obstacle thinner than that could be passed through at a corner;
the shipped pitches' thinnest obstacle is a 0.3 m post (diameter).
"""

from __future__ import annotations

import pymunk

from sim.caravan.park.spec import BoxSpec, PitchSpec, PostSpec, WallSpec
from sim.caravan.spec import RigSpec
from sim.snapshot import Pose

YARD_WALL = 0.05  # [m] radius of the yard's boundary segments
_RIG_GROUP = 1


class Yard:
    """Static obstacles of a pitch and the footprints of one rig; answers "what does the rig touch?".

    Args:
        pitch: the pitch (its obstacles and yard walls).
        rig: the rig (footprint dimensions).
    """

    def __init__(self, pitch: PitchSpec, rig: RigSpec) -> None:
        self.space = space = pymunk.Space()
        self.names: dict[pymunk.Shape, str] = {}
        static = space.static_body
        for i, (a, b) in enumerate(pitch.walls()):
            self._add(pymunk.Segment(static, a, b, YARD_WALL), f"yard wall {i + 1}")
        for i, ob in enumerate(pitch.obstacles):
            self._add(_shape(static, ob), f"{ob.name} (obstacles[{i}])")
        self.car_body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        self.van_body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        back = -rig.car_rear_overhang
        car = pymunk.Poly(self.car_body, _rect(back, back + rig.car_length, rig.car_width / 2))
        front = -rig.drawbar
        van = pymunk.Poly(self.van_body, _rect(front - rig.caravan_body_length, front, rig.caravan_width / 2))
        rig_filter = pymunk.ShapeFilter(group=_RIG_GROUP)
        for shape in (car, van):
            shape.sensor, shape.filter = True, rig_filter
        self.car, self.van = car, van
        space.add(self.car_body, car, self.van_body, van)

    def _add(self, shape: pymunk.Shape, name: str) -> None:
        self.names[shape] = name
        self.space.add(shape)

    def place(self, car: Pose, van: Pose) -> None:
        """Put the footprints at the car's pose (rear axle A) and the caravan's (tow ball B)."""
        for body, pose in ((self.car_body, car), (self.van_body, van)):
            body.position, body.angle = (pose.x, pose.y), pose.angle
            self.space.reindex_shapes_for_body(body)

    def contacts(self) -> list[str]:
        """What the footprints touch, as "car: hedge (obstacles[0])", in car-then-caravan order."""
        found = []
        for label, shape in (("car", self.car), ("caravan", self.van)):
            for hit in self.space.shape_query(shape):
                if hit.shape is not None and hit.shape in self.names:
                    found.append(f"{label}: {self.names[hit.shape]}")
        return sorted(set(found), key=found.index)

    def touches(self, car: Pose, van: Pose) -> list[str]:
        """:meth:`place` then :meth:`contacts`."""
        self.place(car, van)
        return self.contacts()


def _rect(x0: float, x1: float, half: float) -> list[tuple[float, float]]:
    return [(x0, -half), (x1, -half), (x1, half), (x0, half)]


def _shape(static: pymunk.Body, ob: BoxSpec | PostSpec | WallSpec) -> pymunk.Shape:
    if isinstance(ob, WallSpec):
        return pymunk.Segment(static, ob.start, ob.end, ob.thickness / 2)
    if isinstance(ob, PostSpec):
        return pymunk.Circle(static, ob.radius, (ob.x, ob.y))
    return pymunk.Poly(static, ob.corners())
