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
from dataclasses import dataclass

from learners.errors import InputError
from sim.commands.common import finite_float, input_file, positive_float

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

    ``--model`` parses to None when absent, so that ``--grip`` can imply ``tyre``: the command
    applies its default after :func:`vehicle_choice`.
    """
    if with_model:
        p.add_argument("--model", choices=MODELS, default=None,
                       help=f"{what}: kinematic (the thesis's equations), physics (rigid bodies without "
                            f"slip) or tyre (tyres of finite grip) (default: {model_default})")
    grip = p.add_mutually_exclusive_group()
    grip.add_argument("--grip", type=positive_float, default=None, metavar="MU",
                      help="tyre friction coefficient μ (implies --model tyre; default: the file's "
                           "[tyre] mu)")
    grip.add_argument("--surface", default=None, metavar="NAME", type=input_file("surfaces"),
                      help="road surface (preset or file) setting μ: dry, wet, snow, ice (implies "
                           "--model tyre)")
    if signed_speed:
        p.add_argument("--speed", type=_nonzero, default=None, metavar="V",
                       help="speed [m/s] at the front wheels; negative reverses (default: the rig file's)")
    else:
        p.add_argument("--speed", type=positive_float, default=None, metavar="V",
                       help="car speed V [m/s] (default: the experiment file's)")


def positive_list(text: str) -> tuple[float, ...]:
    """``--speeds 0.5,1,2``: comma-separated numbers > 0, distinct, in the order given."""
    parts = [p.strip() for p in text.split(",")]
    if not text.strip() or any(not p for p in parts):
        raise argparse.ArgumentTypeError(f"expected comma-separated numbers > 0 (like 0.5,1,2), got {text!r}")
    values = tuple(positive_float(p) for p in parts)
    if len(set(values)) != len(values):
        raise argparse.ArgumentTypeError(f"the values must be distinct, got {text!r}")
    if len(values) > 50:
        raise argparse.ArgumentTypeError(f"at most 50 values, got {len(values)}")
    return values


def _nonzero(text: str) -> float:
    value = finite_float(text)
    if value == 0:
        raise argparse.ArgumentTypeError("must not be 0 (the rig would never move)")
    return value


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

