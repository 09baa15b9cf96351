"""The hitch-angle holder and pure pursuit: closed forms and signs."""

import math

import pytest

from sim.caravan.kinematic import psi_rate
from sim.caravan.park.control import HitchHolder, equilibrium_steer, pursuit_setpoint
from sim.caravan.park.env import ParkEnv
from sim.caravan.park.spec import load_pitch
from sim.caravan.spec import load_rig


@pytest.fixture(scope="module")
def rig():
    return load_rig("scenarios/rigs/touring_caravan.toml")


@pytest.mark.parametrize("psi_deg", [-40, -20, -5, 0, 10, 30])
def test_control__equilibrium_steer_holds_psi_in_a2_5_1(rig, psi_deg):
    psi = math.radians(psi_deg)
    phi = equilibrium_steer(rig, psi)
    for q in (-1.0, 2.0):  # either direction
        rate = psi_rate(psi, phi, q, rig.wheelbase, rig.hitch_offset, rig.caravan_length)
        assert rate == pytest.approx(0, abs=1e-12)
    # the thesis rig's lock (15°) holds at most 25.9° (the README's figure)
    assert math.degrees(equilibrium_steer(rig, math.radians(-25.9))) == pytest.approx(15.0, abs=0.05)


def test_control__pursuit_turns_towards_the_line_and_is_bounded():
    # left of the line, aligned: turn left in the direction of travel (Ψ* > 0); mirrored: Ψ* < 0
    assert pursuit_setpoint(2.0, 0.0, 3.5, 4.0, 35.0) > 0 > pursuit_setpoint(-2.0, 0.0, 3.5, 4.0, 35.0)
    # on the line, heading turned left (travelling towards −y): turn right
    assert pursuit_setpoint(0.0, 10.0, 3.5, 4.0, 35.0) < 0
    # pointed at the look-ahead point (tan e = y/ℓ): straight
    assert pursuit_setpoint(1.0, math.degrees(math.atan(0.25)), 3.5, 4.0, 35.0) == pytest.approx(0, abs=1e-12)
    # κ = 2·y/(ℓ² + y²) = 0.2 /m: Ψ* = asin(3.5·0.2) = 44.4°, capped at 35°
    assert pursuit_setpoint(2.0, 0.0, 3.5, 4.0, 50.0) == pytest.approx(math.degrees(math.asin(0.7)))
    assert pursuit_setpoint(2.0, 0.0, 3.5, 4.0, 35.0) == pytest.approx(35.0)


def test_control__holder_reaches_its_setpoint_on_every_model(rig):
    pitch = load_pitch("scenarios/pitches/dock.toml")
    for model in ("kinematic", "physics", "tyre"):
        env = ParkEnv(pitch, rig, model=model)
        holder = HitchHolder(rig, env.nudges)
        obs, _ = env.reset(options={"start": (24.0, 0.0, 0.0, 0.0)})
        for _ in range(40):
            obs, *_ = env.step(holder.nudge(obs[0], obs[1], 15.0))
        assert obs[1] == pytest.approx(15.0, abs=1.5), model
