"""The caravan rig's car coasting on its tyres never gains kinetic energy (issue 25 items 3 and 6).

The car is the one :class:`~sim.caravan.tyre_physics.TyreCaravanRig` builds (its mass, moment,
cornering stiffness and the axle loads with the realistic caravan's 7 % tongue load), with a
drive limit of 1 µN: coasting. Tyre impulses are dissipative (backward Euler, each opposing its
axle's slip), so the kinetic energy ½·m·v² + ½·I·r² [J] may only fall, substep by substep;
the clamp-and-resolve friction solve broke this at the limit (issue 25: 8 of 2000 runs, worst
+11 %).
"""

import math

import numpy as np

from sim.caravan.spec import CaravanTyres, load_rig
from sim.caravan.tyre_physics import TyreCaravanRig

RUNS, SUBSTEPS = 2000, 40
TOLERANCE = 1e-9  # relative rise of the kinetic energy allowed per substep (rounding)


def coasting_runs(runs: int = RUNS, seed: int = 2026) -> list[float]:
    """Each run's worst relative rise of the kinetic energy in one substep (≤ 0 if it never rose).

    In range: speed 0.3–5 m/s forwards or reversing, the centre of mass's sideways velocity up
    to 40 % of it, yaw rate up to |u|/3 m, steering within the rig's lock, μ 0.1–1.0, 2 or 4
    substeps per 0.1 s.
    """
    spec = load_rig("scenarios/rigs/thesis_caravan.toml")
    rng = np.random.default_rng(np.random.SeedSequence(seed))
    lock = math.radians(spec.lock)
    worst = []
    cars: dict[tuple[float, int], TyreCaravanRig] = {}
    for _ in range(runs):
        mu, substeps = float(rng.choice([0.1, 0.2, 0.5, 0.9, 1.0])), int(rng.choice([2, 4]))
        rig = cars.get((mu, substeps))
        if rig is None:
            rig = cars[mu, substeps] = TyreCaravanRig(spec, CaravanTyres(mu=mu, drive_force=1e-6,
                                                                         substeps=substeps))
        bike = rig.bike
        bike.reset()
        u = float(rng.uniform(0.3, 5.0)) * float(rng.choice([-1.0, 1.0]))
        lateral, r = float(rng.uniform(-0.4, 0.4)) * abs(u), float(rng.uniform(-1, 1)) * abs(u) / 3.0
        theta, steer = float(rng.uniform(-math.pi, math.pi)), float(rng.uniform(-lock, lock))
        c, s = math.cos(theta), math.sin(theta)
        vx, vy = u * c - lateral * s, u * s + lateral * c
        m, moment = spec.car_mass, rig.tyre.car_moment
        energy = 0.5 * m * (vx * vx + vy * vy) + 0.5 * moment * r * r
        rise = -math.inf
        for _ in range(SUBSTEPS):
            vx, vy, r = bike.solve(vx, vy, r, theta, steer, 0.0)
            theta += r * rig._h
            new = 0.5 * m * (vx * vx + vy * vy) + 0.5 * moment * r * r
            rise = max(rise, (new - energy) / energy)
            energy = new
            if energy < 1e-12:
                break
        worst.append(rise)
    return worst


def test_caravan_car__coasting_never_gains_kinetic_energy():
    worst = coasting_runs()
    gaining = [w for w in worst if w > TOLERANCE]
    assert not gaining, f"{len(gaining)} of {RUNS} coasting runs gain energy, worst {max(gaining):+.3g}"
