"""The rigid-body caravan against the thesis's ODE (A2.5.1) and the move-then-turn model."""

import math

import pytest

from sim.angles import wrap
from sim.caravan.kinematic import KinematicRig, exact_psi, integrate_psi, psi_rate
from sim.caravan.physics import CaravanRig
from sim.caravan.spec import RigSpec, load_rig
from sim.scenario.files import resolve


@pytest.fixture(scope="module")
def spec() -> RigSpec:
    return load_rig(resolve("thesis_caravan", "rigs"))


def worst_error(rig, spec: RigSpec, phi_deg: float, steps: int = 150, within: float = 360.0) -> float:
    """Largest |Ψ_rig − Ψ_ODE| [°] over ``steps`` reversing steps at constant steering, while |Ψ| < within."""
    phi, psi0 = math.radians(phi_deg), math.radians(2.0)
    rig.reset(phi, psi0)
    ref, worst = psi0, 0.0
    for _ in range(steps):
        rig.step(phi)
        ref = integrate_psi(spec, ref, phi, spec.dt, h=2e-3)
        if abs(math.degrees(ref)) >= within:
            break
        worst = max(worst, abs(math.degrees(wrap(rig.psi - ref))))
    return worst


@pytest.mark.parametrize("phi_deg", [-15, -5, 0, 5, 15])
def test_caravan__physics_follows_ode(spec, phi_deg):
    assert spec.speed < 0  # reversing
    assert worst_error(CaravanRig(spec), spec, phi_deg) < 0.5


def test_caravan__error_shrinks_with_substeps(spec):
    coarse = worst_error(CaravanRig(RigSpec(substeps=2)), spec, 5, steps=60)
    fine = worst_error(CaravanRig(RigSpec(substeps=8)), spec, 5, steps=60)
    assert fine < coarse / 2


def test_caravan__kinematic_model_follows_ode(spec):
    # one move per Δt (the thesis's scheme) is first order: close in the learning range, a few
    # degrees off after swings to 180°
    for phi_deg in (-15, -5, 0, 5, 15):
        assert worst_error(KinematicRig(spec), spec, phi_deg, within=15.0) < 0.5


def test_caravan__ode_signs():
    # reversing (q < 0): steering left (φ > 0) swings the caravan positive; Ψ > 0 grows unaided
    q, L, b, M = -1.0, 2.7, 1.0, 3.5
    assert psi_rate(0.0, math.radians(5), q, L, b, M) > 0
    assert psi_rate(math.radians(3), 0.0, q, L, b, M) > 0
    assert psi_rate(math.radians(3), 0.0, -q, L, b, M) < 0  # forward is stable


def test_caravan__steady_state_on_physics(spec):
    # the steady turn where all axles meet at one centre: Ψ' = 0 holds its angle
    rig = CaravanRig(spec)
    phi = math.radians(4)
    from scipy.optimize import brentq
    psi_ss = brentq(lambda p: psi_rate(p, phi, spec.speed, spec.wheelbase, spec.hitch_offset,
                                       spec.caravan_length), -1.0, 1.0)
    rig.reset(phi, psi_ss)
    for _ in range(20):
        rig.step(phi)
    assert abs(math.degrees(rig.psi - psi_ss)) < 0.05


def test_caravan__lock_clamps(spec):
    rig = CaravanRig(spec)
    rig.reset(math.radians(40), 0.0)
    assert math.degrees(rig.phi) == pytest.approx(spec.lock)
    rig.step(math.radians(-90))
    assert math.degrees(rig.phi) == pytest.approx(-spec.lock)


def test_caravan__replays_bit_for_bit(spec):
    def run() -> list[tuple]:
        rig = CaravanRig(spec)
        out = []
        for episode in range(2):
            rig.reset(math.radians(3), math.radians(2 + episode))
            for k in range(30):
                rig.step(math.radians(10 * math.sin(k / 5)))
                out.append((rig.psi, *rig.poses()))
        return out
    assert run() == run()


def test_caravan__reset_forgets_history(spec):
    fresh = CaravanRig(spec)
    fresh.reset(0.1, 0.05)
    fresh.step(0.1)
    used = CaravanRig(spec)
    used.reset(-0.2, 0.1)
    for _ in range(20):
        used.step(-0.2)
    used.reset(0.1, 0.05)
    used.step(0.1)
    assert used.psi == pytest.approx(fresh.psi, abs=1e-12)
    assert used.slip() == pytest.approx(fresh.slip(), abs=1e-9)


def test_caravan__no_slip_and_worked_answer(spec):
    rig = CaravanRig(spec)
    rig.reset(0.0, 0.0)
    for _ in range(20):  # straight back at 1 m/s for 2 s is 2 m
        rig.step(0.0)
    car, van = rig.poses()
    assert car.x == pytest.approx(-2.0, abs=1e-9) and abs(car.y) < 1e-9
    assert van.x == pytest.approx(-2.0 - spec.hitch_offset, abs=1e-6)
    assert abs(rig.slip()) < 1e-6


def test_caravan__fast_path_equals_public_api(spec):
    def run(fast: bool) -> list[tuple]:
        rig = CaravanRig(spec)
        rig.fast = fast and rig.fast
        rig.reset(math.radians(3), math.radians(2))
        out = []
        for k in range(40):
            rig.step(math.radians(12 * math.sin(k / 4)))
            out.append((rig.psi, *rig.poses(), rig.slip()))
        return out
    assert run(True) == run(False)


@pytest.mark.parametrize("phi_deg", [-15, -5, 0, 5, 15])
def test_caravan__closed_form_a2_7_1_matches_rk4(spec, phi_deg):
    phi, psi0 = math.radians(phi_deg), math.radians(2.0)
    for duration in (1.0, 4.0, 8.0):
        exact = exact_psi(spec, psi0, phi, duration)
        assert abs(wrap(exact - integrate_psi(spec, psi0, phi, duration))) < 1e-9
    forward = RigSpec(speed=1.0)  # the other branch (C² vs D²) and the stable direction
    assert abs(wrap(exact_psi(forward, psi0, phi, 5.0) - integrate_psi(forward, psi0, phi, 5.0))) < 1e-9


def test_caravan__physics_follows_closed_form(spec):
    rig = CaravanRig(spec)
    phi = math.radians(8)
    rig.reset(phi, 0.0)
    for k in range(1, 61):
        rig.step(phi)
        assert abs(math.degrees(wrap(rig.psi - exact_psi(spec, 0.0, phi, k * spec.dt)))) < 0.1
