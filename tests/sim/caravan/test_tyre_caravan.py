"""The tyre caravan rig: its no-slip limit against (A2.5.1), grip effects, health, determinism."""

import math
from dataclasses import replace

import pytest

from sim.angles import wrap
from sim.caravan.kinematic import exact_psi, integrate_psi
from sim.caravan.physics import CaravanRig
from sim.caravan.spec import CaravanTyres as RigTyres
from sim.caravan.spec import RigSpec, load_rig
from sim.caravan.tyre_physics import TyreCaravanRig

BIG = 1e9


@pytest.fixture(scope="module")
def spec() -> RigSpec:
    return load_rig("scenarios/rigs/thesis_caravan.toml")


def high_grip(**overrides) -> RigTyres:
    return RigTyres(mu=1e6, front_stiffness=BIG, rear_stiffness=BIG, caravan_stiffness=BIG,
                        drive_force=BIG, **overrides)


def worst_error(rig, spec: RigSpec, phi_deg: float, steps: int = 150) -> float:
    """Largest |Ψ_rig − Ψ_ODE| [°] over ``steps`` reversing steps at constant steering from Ψ = 2°."""
    phi, psi0 = math.radians(phi_deg), math.radians(2.0)
    rig.reset(phi, psi0)
    ref, worst = psi0, 0.0
    for _ in range(steps):
        rig.step(phi)
        ref = integrate_psi(spec, ref, phi, spec.dt, h=2e-3)
        worst = max(worst, abs(math.degrees(wrap(rig.psi - ref))))
    return worst


@pytest.mark.parametrize("phi_deg", [-15, -5, 0, 5, 15])
def test_tyre_caravan__high_grip_follows_a2_5_1(spec, phi_deg):
    # acceptance: within 0.5° over 150 reversing steps; measured 0.015° worst at 2 substeps (0.004° at 4)
    rig = TyreCaravanRig(spec, high_grip())
    assert spec.speed < 0
    assert worst_error(rig, spec, phi_deg) < 0.05
    assert not rig.diverged and rig.joint_gap() < 1e-4


def test_tyre_caravan__error_shrinks_with_substeps(spec):
    coarse = worst_error(TyreCaravanRig(spec, high_grip(substeps=2)), spec, 0, steps=100)
    fine = worst_error(TyreCaravanRig(spec, high_grip(substeps=8)), spec, 0, steps=100)
    assert fine < coarse / 4  # second order


def test_tyre_caravan__realistic_grip_at_thesis_speed_changes_little(spec):
    # a steady 8° turn at 1 m/s asks ≈ 0.05 m/s² of the car: dry asphalt's tyres slip by hundredths
    # of a degree (α = F/C, no saturation), and Ψ (unstable when reversing) departs from (A2.5.1) by
    # under 1.5 % of itself (0.64° at Ψ = 56° after 6 s; 1.14 % worst: the realistic caravan's axle
    # carries 93 % of its weight on the same stiffness, twice the slip of the 50 % tongue load's 0.79 %)
    rig = TyreCaravanRig(spec, RigTyres())
    phi = math.radians(8)
    rig.reset(phi, 0.0)
    for k in range(1, 61):
        rig.step(phi)
        exact = exact_psi(spec, 0.0, phi, k * spec.dt)
        assert abs(wrap(rig.psi - exact)) < 0.015 * abs(exact) + math.radians(0.01)
        assert not any(rig.saturated().values())
        assert max(abs(a) for a in rig.slip_angles().values()) < math.radians(0.2)


def test_tyre_caravan__straight_back_worked_answer(spec):
    rig = TyreCaravanRig(spec, RigTyres())
    rig.reset(0.0, 0.0)
    for _ in range(20):  # straight back at 1 m/s for 2 s is 2 m
        rig.step(0.0)
    car, van = rig.poses()
    assert car.x == pytest.approx(-2.0, abs=1e-6) and abs(car.y) < 1e-9
    assert van.x == pytest.approx(-2.0 - spec.hitch_offset, abs=1e-6)
    assert abs(rig.slip()) < 1e-9
    vx, vy = rig.velocities()["car"]
    assert vx == pytest.approx(-1.0, abs=1e-9)  # the drive holds q


def ice_and_dry(spec: RigSpec, **mass) -> tuple[TyreCaravanRig, TyreCaravanRig, bool]:
    """The rig at 4 m/s, full lock, 10 steps on dry asphalt and on ice; whether ice slid at the front."""
    fast = replace(spec, speed=-4.0)
    dry, ice = TyreCaravanRig(fast, RigTyres(**mass)), TyreCaravanRig(fast, RigTyres.on("ice", **mass))
    phi = math.radians(15)  # full lock asks q²·sin φ/L ≈ 1.5 m/s² > μg on ice (0.98)
    slid = False
    for rig in (dry, ice):
        rig.reset(phi, 0.0)
        for _ in range(10):
            rig.step(phi)
            slid = slid or (rig is ice and rig.saturated()["front"])
    return dry, ice, slid


def test_tyre_caravan__ice_at_4_m_s_slides(spec):
    dry, ice, slid = ice_and_dry(spec)
    assert slid and ice.saturated()["rear"]
    assert not any(dry.saturated().values())
    # the realistic caravan's 7 % tongue load leaves the car's rear axle 782 kg (1489 kg under the 50 %
    # load): reversing, that axle leads, and on ice it slides too, so the car yaws less than on dry
    # (17.1° against 21.2° after 10 steps) and the caravan swings less (Ψ 31° against 44°)
    assert abs(dry.car.angle) - abs(ice.car.angle) > math.radians(2)
    assert abs(dry.psi) - abs(ice.psi) > math.radians(5)
    assert abs(ice.slip_angles()["front"]) > math.radians(1)


def test_tyre_caravan__ice_with_a_50_percent_tongue_load_swings_the_trailing_front_out(spec):
    # the old rig's mass (d = M/2, I = m·d·(M − d)): the rear axle grips, the steered front axle trails:
    # sliding, it swings out, so the car yaws a little more than on dry (0.14° after 10 steps; the
    # clamp-and-resolve solve, whose capped force could push along the slide, had it turn 0.7° less)
    dry, ice, slid = ice_and_dry(spec, tongue_load=0.5, caravan_moment=3675.0)
    assert slid
    assert abs(ice.car.angle) - abs(dry.car.angle) > math.radians(0.05)
    assert abs(ice.slip_angles()["front"]) > math.radians(1)


def test_tyre_caravan__same_interface_as_physics_rig(spec):
    tyre, physics = TyreCaravanRig(spec, high_grip()), CaravanRig(spec)
    for rig in (tyre, physics):
        rig.reset(math.radians(40), 0.0)
        assert math.degrees(rig.phi) == pytest.approx(spec.lock)
        rig.step(math.radians(3))
    assert tyre.time == physics.time and tyre.psi == pytest.approx(physics.psi, abs=2e-4)
    assert tyre.poses()[0].x == pytest.approx(physics.poses()[0].x, abs=1e-5)  # the car (physics' caravan
    # starts at rest and its joint stretches 1.5 cm in the first step; the tyre rig starts it rolling)
    dry = TyreCaravanRig(spec, RigTyres())
    dry.reset(0.05, 0.02)
    dry.step(0.05)
    readings = dry.readings()
    assert set(readings) >= {"alpha_front", "alpha_rear", "alpha_caravan", "skid_front", "skid_rear",
                             "skid_caravan", "vx_car", "vy_car", "vx_caravan", "vy_caravan", "diverged"}
    assert all(math.isfinite(v) for v in readings.values())


def run(spec: RigSpec, fast: bool, tyre: RigTyres) -> list:
    rig = TyreCaravanRig(spec, tyre)
    rig.fast = fast and rig.fast
    out = []
    for episode in range(2):
        rig.reset(math.radians(3), math.radians(2 + episode))
        for k in range(40):
            rig.step(math.radians(12 * math.sin(k / 4)))
            out.append((rig.psi, *rig.poses(), rig.slip(), *rig.readings().values()))
    return out


def test_tyre_caravan__replays_bit_for_bit_and_fast_path_equals_public_api(spec):
    for tyre in (RigTyres(), RigTyres(mu=0.1), high_grip()):
        fast = run(spec, True, tyre)
        assert fast == run(spec, True, tyre)
        assert fast == run(spec, False, tyre)


def test_tyre_caravan__reset_forgets_history(spec):
    fresh = TyreCaravanRig(spec, RigTyres(mu=0.2))
    fresh.reset(0.1, 0.05)
    fresh.step(0.1)
    used = TyreCaravanRig(spec, RigTyres(mu=0.2))
    used.reset(-0.2, 0.1)
    for _ in range(20):
        used.step(-0.2)
    used.reset(0.1, 0.05)
    used.step(0.1)
    assert used.psi == fresh.psi and used.poses() == fresh.poses()


@pytest.mark.parametrize("fast", [True, False])
@pytest.mark.parametrize("bad", [math.nan, 1e6])
def test_tyre_caravan__divergence_is_detected_not_raised(spec, fast, bad):
    rig = TyreCaravanRig(spec, RigTyres())
    rig.fast = fast and rig.fast
    rig.reset(0.0, 0.0)
    rig.step(0.0)
    before = rig.poses()
    rig.caravan.velocity = (bad, 0.0)  # a blown-up solver
    rig.step(0.0)
    assert rig.diverged and rig.divergence
    assert rig.poses() == before  # the bad velocity never reached pymunk
    rig.step(0.0)  # further steps are ignored, never raise
    assert rig.poses() == before and math.isfinite(rig.psi)
    assert rig.readings()["diverged"] == 1.0
    rig.reset(0.0, 0.0)
    assert not rig.diverged


def test_tyre_caravan__joint_drifting_apart_is_divergence(spec):
    rig = TyreCaravanRig(spec, RigTyres())
    rig.reset(0.0, 0.0)
    rig.caravan.position = (rig.caravan.position.x - 0.2, rig.caravan.position.y)
    rig.step(0.0)
    assert rig.diverged and "joint" in rig.divergence


def test_tyre_caravan__bad_values_raise(spec):
    with pytest.raises(ValueError, match="car_cog"):
        TyreCaravanRig(spec, RigTyres(car_cog=3.0))
    with pytest.raises(ValueError, match="mu"):
        TyreCaravanRig(spec, RigTyres(mu=-1.0))


def test_tyre_env__a_non_finite_state_ends_the_episode_physics_diverged():
    from sim.caravan.env import DIVERGED, CaravanEnv
    from sim.caravan.experiment import survivors

    env = CaravanEnv(load_rig("scenarios/rigs/thesis_caravan.toml"), model="tyre")
    env.reset(options={"start": (3.0, 2.0)})
    env.step(1)
    env.rig.caravan.velocity = (math.nan, 0.0)  # what an exploding solver leaves behind
    obs, reward, terminated, truncated, info = env.step(1)
    assert terminated and not truncated and reward == -1.0  # a failure, rewarded as a jack-knife
    assert info["outcome"] == DIVERGED and "non-finite" in env.rig.divergence
    assert info["snapshot"].outcome == DIVERGED and info["tyre"]["diverged"] == 1.0

    class Run:
        outcome = DIVERGED
    assert survivors([Run()]) == 0  # a diverged validation run counts as a failure


def test_tyre_caravan__shipped_rig_has_a_real_caravans_mass(spec):
    # acceptance (issue 25 item 6): tongue load 5–10 % of the caravan's weight; yaw moment of its box
    rig = TyreCaravanRig(spec, spec.tyre)
    weight = spec.caravan_mass * 9.81
    n_f, n_r, n_c = rig.loads
    tongue = weight - n_c
    assert 0.05 <= tongue / weight <= 0.10 and tongue / weight == pytest.approx(0.07)
    assert n_f + n_r == pytest.approx(spec.car_mass * 9.81 + tongue)
    assert n_r / 9.81 == pytest.approx(782, abs=1)  # [kg] on the car's rear axle (1489 kg at 50 %)
    # box 5.0 × 2.2 m, 1200 kg: 1200·(25 + 4.84)/12 = 2984 kg·m² about its centre (3.4 m behind the
    # ball), + 1200·0.145² = 25 for the centre of mass 3.255 m behind the ball
    assert rig.van_cog == pytest.approx(3.255)
    assert rig.van_moment == pytest.approx(2984 + 1200 * 0.145 ** 2)
    assert rig.caravan.moment == pytest.approx(rig.van_moment)
    percussion = spec.caravan_mass * rig.van_cog * (spec.caravan_length - rig.van_cog)
    assert rig.van_moment != pytest.approx(percussion)
    # the thesis models keep the centre of percussion (their bytes are the reproductions')
    assert CaravanRig(spec).caravan.moment == spec.caravan_moment == 1200 * 1.75 * 1.75


def test_tyre_caravan__high_grip_limit_does_not_depend_on_mass(spec):
    # the kinematic limit: within 0.5° of (A2.5.1) over 150 steps for the 50 % and 7 % caravans and a
    # point-like one (measured 0.016° worst at 2 substeps)
    for mass in ({}, {"tongue_load": 0.5, "caravan_moment": 3675.0},
                 {"tongue_load": 0.2, "caravan_moment": 50.0}):
        assert worst_error(TyreCaravanRig(spec, high_grip(**mass)), spec, 5) < 0.05
