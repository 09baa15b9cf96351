"""``--model``, ``--grip``, ``--surface``, ``--speed``: the vehicle options of the caravan and race commands.

- ``--model kinematic|physics|tyre`` picks the backend (the thesis's kinematics, rigid bodies
  without slip, or rigid bodies on tyres of finite grip).
- ``--grip MU`` sets the tyres' friction coefficient μ; ``--surface NAME|FILE`` sets it from a
  surface preset (``scenarios/surfaces/``: dry 0.9, wet 0.5, snow 0.2, ice 0.1). Either one
  implies ``--model tyre`` when ``--model`` is not given, and is refused with another model.
- ``--speed V`` [m/s] replaces the file's speed: signed for the caravan (negative reverses,
  as in the rig file), > 0 for the racing car.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from dataclasses import dataclass

from learners.errors import InputError
from sim.commands.common import input_file, number_in, number_list, spec_number

MODELS = ("kinematic", "physics", "tyre")


@dataclass(frozen=True)
class VehicleChoice:
    """What the options asked for; None: the scenario file's value."""

    model: str | None = None
    mu: float | None = None  # [-]
    speed: float | None = None  # [m/s]


def add_vehicle_options(p: argparse.ArgumentParser, *, model_default: str, signed_speed: bool,
                        what: str = "backend", with_model: bool = True) -> None:
    """Add the options to ``p`` (``--model`` only ``with_model``); ``model_default`` is for the help text.

    ``signed_speed``: the caravan's options (a signed ``--speed``, the rig's bounds), else the
    racing car's. ``--model`` parses to None when absent, so that ``--grip`` can imply ``tyre``:
    the command applies its default after :func:`vehicle_choice`. The numbers take the bounds
    of the file keys they replace (:func:`grip`, :func:`speed`).
    """
    vehicle = "caravan" if signed_speed else "race"
    if with_model:
        p.add_argument("--model", choices=MODELS, default=None,
                       help=f"{what}: kinematic (the thesis's equations), physics (rigid bodies without "
                            f"slip) or tyre (tyres of finite grip) (default: {model_default})")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--grip", type=grip(vehicle), default=None, metavar="MU",
                   help="tyre friction coefficient μ (implies --model tyre; default: the file's [tyre] mu)")
    g.add_argument("--surface", default=None, metavar="NAME", type=input_file("surfaces"),
                   help="road surface (preset or file) setting μ: dry, wet, snow, ice (implies --model tyre)")
    if signed_speed:
        p.add_argument("--speed", type=speed(vehicle), default=None, metavar="V",
                       help="speed [m/s] at the front wheels; negative reverses (default: the rig file's)")
    else:
        p.add_argument("--speed", type=speed(vehicle), default=None, metavar="V",
                       help="car speed V [m/s] (default: the experiment file's)")


def grip(vehicle: str) -> Callable[[str], float]:
    """``--grip``'s type: the bounds of the ``[tyre] mu`` key of the vehicle's file."""
    from sim.dynamics.tyre import RaceTyres, RigTyres

    return spec_number(RigTyres if vehicle == "caravan" else RaceTyres, "mu")


def speed(vehicle: str, magnitude: bool = False) -> Callable[[str], float]:
    """``--speed``'s type: the bounds of the file's ``speed`` key (the rig's: signed, |q| ≥ MIN_SPEED).

    ``magnitude``: the caravan's |q| (``--speeds``), the direction kept from the rig.
    """
    if vehicle == "race":
        from sim.race.spec import RaceExperimentSpec

        return spec_number(RaceExperimentSpec, "speed")
    from sim.caravan.spec import MIN_SPEED, RigSpec

    signed = spec_number(RigSpec, "speed")
    top = signed.bounds["le"]  # type: ignore[attr-defined]
    if magnitude:
        return number_in(ge=MIN_SPEED, le=top)

    def parse(text: str) -> float:
        value = signed(text)
        if value == 0:
            raise argparse.ArgumentTypeError("must not be 0 (the rig would never move)")
        if abs(value) < MIN_SPEED:
            raise argparse.ArgumentTypeError(f"|speed| must be ≥ {MIN_SPEED:g} m/s (the rig file's bound), "
                                             f"got {text}")
        return value
    parse.__name__ = signed.__name__
    parse.bounds = signed.bounds  # type: ignore[attr-defined]
    return parse


def speed_list(vehicle: str) -> Callable[[str], tuple[float, ...]]:
    """``--speeds 0.5,1,2``: the race car's speeds, the caravan's |q| (its direction kept), each bounded."""
    return number_list(speed(vehicle, magnitude=True))


def grip_list(vehicle: str) -> Callable[[str], tuple[float, ...]]:
    """``--grips 0.1,0.5,0.9``: tyre grips μ, each with ``--grip``'s bounds."""
    return number_list(grip(vehicle))


def vehicle_choice(args: argparse.Namespace) -> VehicleChoice:
    """The options as a :class:`VehicleChoice` (InputError for a grip with a model that has no tyres)."""
    mu = args.grip
    if args.surface is not None:
        from sim.dynamics.tyre import load_surface

        try:
            mu = load_surface(args.surface).mu
        except InputError as error:
            raise InputError(f"--surface: {error}") from None
    model = getattr(args, "model", None)
    if mu is not None and hasattr(args, "model"):
        if model not in (None, "tyre"):
            flag = "--grip" if args.grip is not None else "--surface"
            raise InputError(f"{flag} sets the tyres' grip: it needs --model tyre, not --model {model}")
        model = "tyre"
    return VehicleChoice(model=model, mu=mu, speed=args.speed)

