"""Car files (``scenarios/cars/*.toml``, ``kind = "car"``): the game car's body, tyres, drive and brakes.

A car file is the race ``[tyre]`` table's car without the road: μ comes from the experiment
(or ``--grip``/``--surface``). :meth:`CarSpec.tyres` gives the table the world builds from,
:meth:`CarSpec.limit_car` the limits of the QSS lap time (:mod:`sim.track.laptime`).

Froude scaling. Two cars behave alike, at speeds in the ratio √λ and times in the ratio √λ
(λ the ratio of their lengths), when their dimensionless groups agree (gravity sets the scale,
Fr = v²/(g·L)): the accelerations F/(m·g) of drive and brakes, the cornering stiffness
C/(m·g) [1/rad], the power P/(m·g·√(g·L)), the inertia I/(m·L²), and the shape (cog/L,
h_cg/L, box/L). :meth:`CarSpec.groups` prints them; ``steer scenario check`` shows them for
each car, so a designer sees how far the thesis's model car is from a scaled hatchback.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from sim.dynamics.tyre import G, RaceTyres
from sim.scenario.schema import load, param
from sim.track.laptime import LimitCar, braking_limit, traction_limit


@dataclass(frozen=True)
class CarSpec:
    """A game car (:mod:`sim.dynamics.car`): dimensions, mass, tyres, drive, brakes and steering."""

    kind: Literal["car"] = param("file kind marker", default="car")
    name: str = param("car name", default="car")
    about: str = param("one line on what the car is", default="")
    wheelbase: float = param("wheelbase L", "m", default=0.05, ge=1e-3, le=10)
    cog: float = param(
        "rear axle to the centre of mass, inside (0, wheelbase)", "m", default=0.025, gt=0, le=10
    )
    cog_height: float = param(
        "height of the centre of mass (longitudinal load transfer)", "m", default=0.01, ge=0, le=10
    )
    mass: float = param("mass", "kg", default=0.1, ge=1e-3, le=1e4)
    moment: float = param(
        "moment of inertia about the centre of mass", "kg·m²", default=6.25e-5, ge=1e-9, le=1e5
    )
    front_stiffness: float = param(
        "front axle cornering stiffness (both tyres)", "N/rad", default=7.5, ge=0, le=1e10
    )
    rear_stiffness: float = param(
        "rear axle cornering stiffness (both tyres)", "N/rad", default=7.5, ge=0, le=1e10
    )
    drive_force: float = param("drive force limit at the rear (driven) axle", "N", default=1.0, gt=0, le=1e10)
    power: float = param("power limit of the drive (drive force ≤ P/u)", "W", default=2.0, gt=0, le=1e10)
    brake_force: float = param("brake force limit, both axles together", "N", default=1.5, ge=0, le=1e10)
    brake_balance: float = param("the front axle's share of the brake force", "", default=0.6, ge=0, le=1)
    lock: float = param("steering lock", "°", default=40.0, gt=0, lt=90)
    steer_rate: float = param("steering slew rate", "°/s", default=600.0, gt=0, le=1e6)
    length: float = param(
        "length of the collision box, centred between the axles", "m", default=0.07, gt=0, le=100
    )
    width: float = param("width of the collision box", "m", default=0.03, gt=0, le=100)

    def problems(self) -> list[tuple[str, str]]:
        """The centre of mass between the axles."""
        if not self.cog < self.wheelbase:
            return [("cog", f"must lie inside (0, wheelbase = {self.wheelbase:g} m), got {self.cog!r}")]
        return []

    def tyres(self, mu: float, car_substeps: int = 0) -> RaceTyres:
        """The race ``[tyre]`` table of this car at grip μ (``car_substeps``: 0 for the automatic count)."""
        keys = (
            "wheelbase",
            "cog",
            "cog_height",
            "mass",
            "moment",
            "front_stiffness",
            "rear_stiffness",
            "drive_force",
            "power",
            "brake_force",
            "brake_balance",
            "lock",
            "steer_rate",
            "length",
            "width",
        )
        return RaceTyres(mu=mu, car_substeps=car_substeps, **{k: getattr(self, k) for k in keys})

    def limit_car(self, mu: float) -> LimitCar:
        """The QSS limits at grip μ: drive, power, brakes and the rear axle's traction.

        The brakes stop short of locking an axle at the car's balance; both with load transfer.
        """
        locks = braking_limit(mu, self.mass, self.wheelbase, self.cog, self.cog_height, self.brake_balance)
        return LimitCar(
            mass=self.mass,
            mu=mu,
            drive_force=self.drive_force,
            power=self.power,
            brake_force=min(self.brake_force, locks),
            traction=traction_limit(mu, self.mass, self.wheelbase, self.cog, self.cog_height),
        )

    def groups(self) -> dict[str, float]:
        """The dimensionless groups of Froude similarity (module docstring)."""
        weight, length = self.mass * G, self.wheelbase
        return {
            "drive F/(m·g)": self.drive_force / weight,
            "brakes B/(m·g)": self.brake_force / weight,
            "power P/(m·g·√(g·L))": self.power / (weight * math.sqrt(G * length)),
            "stiffness C_f/(m·g) [1/rad]": self.front_stiffness / weight,
            "stiffness C_r/(m·g) [1/rad]": self.rear_stiffness / weight,
            "inertia I/(m·L²)": self.moment / (self.mass * length * length),
            "centre of mass cog/L": self.cog / length,
            "height h_cg/L": self.cog_height / length,
            "box length/L": self.length / length,
        }

    def summary(self, refs: Mapping[str, Any] | None = None, experiment: Any = None) -> list[str]:
        """The car in a few lines, with its Froude groups (``refs`` and ``experiment`` unused)."""
        groups = ", ".join(f"{k} {v:.3g}" for k, v in self.groups().items())
        return [
            f'car "{self.name}": {self.mass:g} kg, wheelbase {self.wheelbase:g} m, box {self.length:g} × '
            f"{self.width:g} m" + (f" ({self.about})" if self.about else ""),
            f"drive ≤ {self.drive_force:g} N, power {self.power:g} W, brakes {self.brake_force:g} N "
            f"({self.brake_balance:.0%} front), cornering stiffness {self.front_stiffness:g} / "
            f"{self.rear_stiffness:g} N/rad, lock ±{self.lock:g}° at {self.steer_rate:g}°/s",
            f"Froude groups: {groups}",
        ]


def load_car(name: str | Path) -> CarSpec:
    """A car by shipped name (``model_car``, ``hatchback``) or file; InputError if neither."""
    from sim.scenario.files import resolve

    return load(CarSpec, resolve(name, "cars"))
