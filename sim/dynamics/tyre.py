"""The tyre law of the ``tyre`` model: slip angle, a linear-then-saturated lateral force, loads.

Sign conventions (every axle, steered or not, forwards or reversing):

- The axle frame: ``e`` the wheel's rolling direction (the body heading, plus the steering
  angle at a steered axle), ``n`` = ``e`` turned +90° (to the wheel's left). For the velocity
  ``v`` of the axle centre, v_long = v·e and v_lat = v·n [m/s].
- Slip angle α = atan2(v_lat, |v_long|) [rad], in (−π/2, π/2]: positive when the axle slides
  to its left, whichever way the wheel rolls. Reversing (v_long < 0) uses |v_long|, so the
  sign of α always names the side the tyre slides to, and the force below always opposes it.
- Lateral force along ``n``: F = −C·α while |C·α| ≤ μ·N, else −sign(α)·μ·N [N]: linear up to
  the friction limit, then flat (the simplest saturating law; no brush-model curvature and no
  drop past the peak). C [N/rad] is the axle's cornering stiffness (both tyres), μ the
  friction coefficient [-], N = m·g·share the axle's static normal load [N] (the world is
  top-down; g only sets the load).
- A driven axle shares one friction circle, F_x² + F_y² ≤ (μ·N)²: the drive force takes what
  it needs first (up to its own limit), the lateral force gets √((μN)² − F_x²).

Discrete form, substep h [s] (:func:`lateral_impulse`): the lateral velocity in the law is the
one *after* the impulse (backward Euler), J = F·h = −C·h·v_lat⁺/|v_long| with
v_lat⁺ = v_lat + J/m_eff, so J = −v_lat / (1/m_eff + |v_long|/(C·h)), then clamped to ±μ·N·h.
m_eff is the effective mass of the body at the axle along ``n`` (translation plus rotation,
:func:`effective_mass`). This is unconditionally stable for any C, never exceeds m_eff·|v_lat|
(the impulse that cancels the slip within one substep), so C → ∞ is exactly the no-slip
constraint; for C·h ≪ m_eff·|v_long| it is the explicit F = −C·α. The steady slip angle it
settles to is the physical one, α = F/C. The implicit step linearises α ≈ v_lat/|v_long|,
which is exact to O(α³) and irrelevant once the force saturates.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from sim.scenario.schema import broken_bound, load, param

G = 9.81  # [m/s²] gravity: sets the normal loads only (the world is top-down, gravity off)

def slip_angle(v_lat: float, v_long: float) -> float:
    """Slip angle α = atan2(v_lat, |v_long|) [rad]; velocities [m/s] in the axle frame.

    Positive when the axle slides to the wheel's left, forwards or reversing; ±π/2 for a
    sideways slide at standstill, 0 at rest.
    """
    return math.atan2(v_lat, abs(v_long))


def lateral_force(alpha: float, stiffness: float, mu_n: float) -> float:
    """F = −C·α [N] limited to ±μN (linear then saturated); α [rad], C [N/rad], μN [N]."""
    f = -stiffness * alpha
    return mu_n if f > mu_n else -mu_n if f < -mu_n else f


def normal_load(mass: float, share: float, g: float = G) -> float:
    """N = m·g·share [N]: the part ``share`` [-] of the weight of ``mass`` [kg] that an axle carries."""
    return mass * g * share


def axle_shares(cog_from_rear: float, wheelbase: float) -> tuple[float, float]:
    """(front, rear) static shares [-] of a two-axle body: front = a_r/L, rear = a_f/L.

    Args:
        cog_from_rear: a_r, rear axle to the centre of mass [m], inside (0, L).
        wheelbase: L [m].
    """
    front = cog_from_rear / wheelbase
    return front, 1.0 - front


def towing_loads(car_mass: float, cog_from_rear: float, wheelbase: float, hitch: float, van_mass: float,
                 van_cog: float, van_length: float, g: float = G) -> tuple[float, float, float]:
    """Static normal loads (front, rear, caravan axle) [N] of a car towing a single-axle caravan.

    The caravan's weight splits between its axle (share d/M) and the tow ball (the tongue
    load T = m_c·g·(M − d)/M); the ball sits b behind the car's rear axle, so T loads the rear
    axle by T·(L + b)/L and lifts the front by T·b/L (moments about each axle).

    Args:
        car_mass: car mass [kg].
        cog_from_rear: a_r, the car's rear axle to its centre of mass [m].
        wheelbase: L [m].
        hitch: b, rear axle to the tow ball [m].
        van_mass: caravan mass [kg].
        van_cog: d, tow ball to the caravan's centre of mass [m].
        van_length: M, tow ball to the caravan axle [m].
        g: gravity [m/s²].
    """
    front_share, rear_share = axle_shares(cog_from_rear, wheelbase)
    tongue = van_mass * g * (van_length - van_cog) / van_length
    front = normal_load(car_mass, front_share, g) - tongue * hitch / wheelbase
    rear = normal_load(car_mass, rear_share, g) + tongue * (wheelbase + hitch) / wheelbase
    return front, rear, van_mass * g * van_cog / van_length


def effective_mass(mass: float, moment: float, arm: float) -> float:
    """m_eff = 1/(1/m + r²/I) [kg] of a free body for an impulse whose line passes ``arm`` from its centre.

    Translation gives 1/m, rotation r²/I (r the perpendicular distance [m] of the impulse's
    line from the centre of mass, I [kg·m²] the moment about it).
    """
    return 1.0 / (1.0 / mass + arm * arm / moment)


def compliance(v_long: float, stiffness: float, h: float) -> float:
    """|v_long|/(C·h) [1/kg]: the backward-Euler tyre as a soft constraint on v_lat (inf for C = 0)."""
    if stiffness <= 0.0:
        return math.inf
    return abs(v_long) / (stiffness * h)


def lateral_impulse(v_lat: float, v_long: float, stiffness: float, eff_mass: float, mu_n: float,
                    h: float) -> float:
    """Lateral tyre impulse J [N·s] over one substep h [s], backward Euler, clamped to ±μN·h.

    J = −v_lat / (1/m_eff + |v_long|/(C·h)) (module docstring): velocities [m/s], C [N/rad],
    m_eff [kg] (:func:`effective_mass`), μN [N].
    """
    if stiffness <= 0.0:
        return 0.0
    j = -v_lat / (1.0 / eff_mass + abs(v_long) / (stiffness * h))
    cap = mu_n * h
    return cap if j > cap else -cap if j < -cap else j


def friction_circle(mu_n: float, fx: float) -> float:
    """√((μN)² − F_x²) [N]: the lateral force left at an axle transmitting F_x [N] (0 if none)."""
    left = mu_n * mu_n - fx * fx
    return math.sqrt(left) if left > 0.0 else 0.0


def tyre_readings(slip_angles: dict[str, float], saturated: dict[str, bool]) -> dict[str, float]:
    """``alpha_<axle>`` [rad] and ``skid_<axle>`` (1.0 if saturated) for a film's snapshot ``extra``."""
    out = {f"alpha_{k}": v for k, v in slip_angles.items()}
    out.update({f"skid_{k}": float(v) for k, v in saturated.items()})
    return out


DIVERGED = "physics diverged"  # the outcome of an episode whose physics blew up (:func:`health` said why)


def health(values: Iterable[float], speeds: Iterable[float], max_speed: float,
           joint_gap: float = 0.0, max_gap: float = math.inf) -> str:
    """Why the physics diverged, or "" if it did not.

    Args:
        values: every state number to check for NaN/inf (positions, angles, velocities).
        speeds: speeds [m/s] (or ω·length) to hold under ``max_speed`` [m/s].
        max_speed: the bound of an exploding velocity [m/s].
        joint_gap: distance between the two anchors of a joint [m].
        max_gap: the bound of a joint drifting apart [m].

    Returns:
        "non-finite state", "speed over {max_speed} m/s", "joint drifted {gap} m apart" or "".
    """
    if not all(math.isfinite(x) for x in values):
        return "non-finite state"
    fast = max((abs(s) for s in speeds), default=0.0)
    if not fast <= max_speed:
        return f"speed {fast:.3g} m/s over {max_speed:.3g} m/s"
    if not math.isfinite(joint_gap) or joint_gap > max_gap:
        return f"joint drifted {joint_gap:.3g} m apart (limit {max_gap:.3g} m)"
    return ""


class _Tyres:
    """What both tyre tables share: bound checks on construction and surface presets."""

    def __post_init__(self) -> None:
        check_bounds(self)

    def problems(self) -> list[tuple[str, str]]:
        """Cross-field checks (the scenario loader reports them with their lines); none by default."""
        return []

    def check(self) -> None:
        """Raise ValueError naming the first cross-field problem (the bounds hold since construction)."""
        for key, message in self.problems():
            raise ValueError(f"{type(self).__name__}.{key} {message}")

    @classmethod
    def on(cls, surface: str, **overrides: Any) -> Any:
        """These settings with μ of a surface preset (a shipped name or a surface file)."""
        return cls(mu=load_surface(surface).mu, **overrides)  # type: ignore[call-arg]  # the subclasses' field


def check_bounds(spec: Any) -> None:
    """Raise ValueError naming the first field of ``spec`` that is not finite or breaks its range."""
    for f in dataclasses.fields(spec):
        value, meta = getattr(spec, f.name), f.metadata
        unit = f" {meta['unit']}" if meta.get("unit") else ""
        if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
            raise ValueError(f"{type(spec).__name__}.{f.name} must be a finite number, got {value!r}")
        if f.type in ("int", int) and not isinstance(value, int):
            raise ValueError(f"{type(spec).__name__}.{f.name} must be an integer, got {value!r}")
        broken = broken_bound(value, meta)
        if broken is not None:
            word, bound = broken
            raise ValueError(f"{type(spec).__name__}.{f.name} must be {word} {bound:g}{unit}, got {value!r}")


_MU_DOC = ("friction coefficient μ of the tyres on the road (surface presets: dry 0.9, wet 0.5, snow 0.2, "
           "ice 0.1; values ≫ 1 approach the no-slip limit)")


@dataclass(frozen=True)
class RigTyres(_Tyres):
    """The ``[tyre]`` table of a rig file: the caravan rig on the ``tyre`` model (defaults: dry asphalt).

    Dimensions and masses come from the rig itself (a 1500 kg car, a 1200 kg caravan);
    stiffness per axle is for both tyres of the axle; 0 is a tyre without lateral grip.
    """

    mu: float = param(_MU_DOC, "", default=0.9, gt=0, le=1e6)
    front_stiffness: float = param("cornering stiffness C of the car's front axle", "N/rad",
                                   default=90_000.0, ge=0, le=1e10)
    rear_stiffness: float = param("cornering stiffness C of the car's rear axle", "N/rad",
                                  default=120_000.0, ge=0, le=1e10)
    caravan_stiffness: float = param("cornering stiffness C of the caravan's axle", "N/rad",
                                     default=60_000.0, ge=0, le=1e10)
    car_cog: float = param("car: rear axle to its centre of mass, inside (0, wheelbase)", "m",
                           default=1.5, gt=0, le=50)
    car_moment: float = param("car: moment of inertia about its centre of mass", "kg·m²",
                              default=2500.0, ge=1e-3, le=1e7)
    drive_force: float = param("car: drive force limit at the rear (driven) axle", "N",
                               default=6000.0, gt=0, le=1e10)
    substeps: int = param("physics substeps per decision step on the tyre model (0: the rig's own); "
                          "2 keeps Ψ within 0.015° of (A2.5.1) in the no-slip limit", "",
                          default=2, ge=0, le=1000)

    def summary_line(self) -> str:
        """The table in one line (what the rig's ``tyre`` model uses)."""
        return (f"tyre model: μ = {self.mu:g}, cornering stiffness {self.front_stiffness / 1000:g} / "
                f"{self.rear_stiffness / 1000:g} / {self.caravan_stiffness / 1000:g} kN/rad "
                f"(front / rear / caravan), car centre of mass {self.car_cog:g} m ahead of the rear axle, "
                f"{self.car_moment:g} kg·m², drive ≤ {self.drive_force:g} N")


@dataclass(frozen=True)
class RaceTyres(_Tyres):
    """The ``[tyre]`` table of a race experiment: the racing car on the ``tyre`` model.

    A 0.1 kg model car of 5 cm wheelbase (1:40-ish) that suits the thesis's 0.5 m track and
    1 m/s; stiffness per axle is for both tyres of the axle.
    """

    mu: float = param(_MU_DOC, "", default=0.9, gt=0, le=1e6)
    wheelbase: float = param("wheelbase L", "m", default=0.05, ge=1e-3, le=10)
    cog: float = param("rear axle to the centre of mass, inside (0, wheelbase)", "m", default=0.025, gt=0,
                       le=10)
    mass: float = param("mass", "kg", default=0.1, ge=1e-3, le=1e4)
    moment: float = param("moment of inertia about the centre of mass", "kg·m²", default=6.25e-5, ge=1e-9,
                          le=1e5)
    front_stiffness: float = param("front axle cornering stiffness", "N/rad", default=7.5, ge=0, le=1e10)
    rear_stiffness: float = param("rear axle cornering stiffness", "N/rad", default=7.5, ge=0, le=1e10)
    drive_force: float = param("drive force limit at the rear axle", "N", default=1.0, gt=0, le=1e10)
    lock: float = param("steering lock", "°", default=40.0, gt=0, lt=90)
    substeps: int = param("tyre and drive updates per decision step (even, so the heading profile's "
                          "mid-step knot falls on one; they divide the experiment's substeps)", "",
                          default=2, ge=2, le=1000)
    cog_height: float = param("game car: height of the centre of mass (longitudinal load transfer)", "m",
                              default=0.01, ge=0, le=10)
    power: float = param("game car: power limit of the drive (drive force ≤ P/u)", "W", default=2.0, gt=0,
                         le=1e10)
    brake_force: float = param("game car: brake force limit, both axles together", "N", default=1.5, ge=0,
                               le=1e10)
    brake_balance: float = param("game car: the front axle's share of the brake force", "", default=0.6,
                                 ge=0, le=1)
    steer_rate: float = param("game car: steering slew rate", "°/s", default=600.0, gt=0, le=1e6)
    length: float = param("game car: length of its collision box, centred between the axles", "m",
                          default=0.07, gt=0, le=100)
    width: float = param("game car: width of its collision box", "m", default=0.03, gt=0, le=100)
    car_substeps: int = param("game car: force and collision updates per decision step (0: the fewest "
                              "with h ≤ m·V/C, the tyre's time constant)", "", default=0, ge=0, le=1000)

    def problems(self) -> list[tuple[str, str]]:
        """Cog inside the wheelbase; an even substep count."""
        found = []
        if not self.cog < self.wheelbase:
            found.append(("cog", f"must lie inside (0, wheelbase = {self.wheelbase:g} m), got {self.cog!r}"))
        if self.substeps % 2:
            found.append(("substeps", f"must be even, got {self.substeps}"))
        return found

    def summary_line(self) -> str:
        """The table in one line (what the race car's ``tyre`` model uses)."""
        return (f"tyre model: μ = {self.mu:g}, a {self.mass:g} kg car of wheelbase {self.wheelbase:g} m, "
                f"cornering stiffness {self.front_stiffness:g} / {self.rear_stiffness:g} N/rad "
                f"(front / rear), drive ≤ {self.drive_force:g} N, lock ±{self.lock:g}°")


@dataclass(frozen=True)
class SurfaceSpec:
    """A road surface preset (``scenarios/surfaces/``): its friction coefficient μ."""

    kind: Literal["surface"] = param("file kind marker", default="surface")
    name: str = param("surface name", default="surface")
    mu: float = param("friction coefficient μ of a tyre on this surface", "", default=0.9, gt=0, le=1e6)
    about: str = param("one line on where the value comes from", default="")

    def summary(self, refs: Mapping[str, Any] | None = None, experiment: Any = None) -> list[str]:
        """``key = value`` of every field, on one line (``refs`` and ``experiment`` unused)."""
        return [", ".join(f"{f.name} = {getattr(self, f.name)!r}" for f in dataclasses.fields(self))]


def load_surface(name: str | Path) -> SurfaceSpec:
    """A surface by shipped name (``dry``, ``wet``, ``snow``, ``ice``) or file; InputError if neither."""
    from sim.scenario.files import resolve  # the scenario package reads this module's classes

    return load(SurfaceSpec, resolve(name, "surfaces"))


def surfaces() -> dict[str, float]:
    """Shipped surface name → μ, in file order."""
    from sim.scenario.files import shipped

    return {spec.name: spec.mu for spec in (load(SurfaceSpec, p) for p in shipped("surfaces"))}
