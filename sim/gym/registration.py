"""Registers Steer's env ids with Gymnasium (idempotent): the thesis tasks on each model and the game car.

Gymnasium 1.x loads no plugin entry points (0.26–0.29's ``load_plugin_envs`` is gone): the envs
register when :mod:`sim.gym` is imported, or, with no import in the user's code, through
Gymnasium's ``"module:env_id"`` form: ``gym.make("sim.gym:steer/Race-v0")`` imports it first.

Every id has ``max_episode_steps`` (a ``TimeLimit``; the env's own step limit, the experiment's
``max_steps`` else 2·length/(V·Δt), truncates too, whichever comes first) and ``reward_threshold``:
the mean return over the validation grid's starts when every feasible start finishes (+1) and
every other one crashes (−1) on the race, 0 (no jack-knife) on the caravan, whose 36 starts are
none of them hopeless, +1 (parked) on the pitch (no feasibility test there: an upper bound), and
the circuit's centre-line length L [m] on the lap (the return of any finished lap: the progress
of a lap, at the centre-line QSS limit or slower; see :mod:`sim.gym.lap`).
``tests/sim/gym/test_gym__variants.py`` recomputes the race's and the caravan's from the feasibility
tests.

A task another module provides registers through :func:`register_variant` (its module calls it
at import, or adds a :class:`Variant` to :data:`OPTIONAL`, registered when its entry point's
module imports).
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym


@dataclass(frozen=True)
class Variant:
    """One registered id: its factory, fixed keyword arguments, step limit and solved return."""

    entry_point: str  # "module:function"
    kwargs: dict[str, Any] = field(default_factory=dict)
    max_episode_steps: int = 0
    reward_threshold: float = 0.0
    summary: str = ""  # the README's one line: spaces and rewards


_RACE, _CARAVAN = "sim.gym.factories:make_race", "sim.gym.factories:make_caravan"
_RACE_TEXT = "Box(2) (d [m], v [m/s]); Discrete(3) nudges; −1 kerb or diverged, +1 finish"
_CARAVAN_TEXT = "Box(2) (φ, Ψ [°]); Discrete(4) nudges; −1 jack-knife or diverged"

VARIANTS: dict[str, Variant] = {
    "steer/Race-v0": Variant(_RACE, {}, 132, 0.68,
                             f"thesis race, physics model (21/25 feasible); {_RACE_TEXT}"),
    "steer/RaceKinematic-v0": Variant(_RACE, {"model": "kinematic"}, 132, 0.68,
                                      f"thesis race, kinematic model (21/25 feasible); {_RACE_TEXT}"),
    "steer/RaceTyre-v0": Variant(_RACE, {"model": "tyre"}, 132, 0.84,
                                 "thesis race, tyre model's game car, the nudges' steady steering held at V "
                                 f"(23/25 feasible, μ = 0.9); {_RACE_TEXT}"),
    "steer/RaceTyreNudges-v0": Variant(_RACE, {"model": "tyre", "car_actions": {"interface": "thesis"}}, 132,
                                       0.68, "thesis race, tyre model following the thesis's heading nudges "
                                       f"(21/25 feasible); {_RACE_TEXT}"),
    "steer/GameCarKerb-v0": Variant(_RACE, {"model": "tyre", "continuous": True, "observation": "lookahead"},
                                    132, 0.84, "kerb task of the game car: Box(13) state and curvature ahead "
                                    "in [−1, 1]; Box(2) (steering target, longitudinal command) in [−1, 1]; "
                                    "−1 kerb or diverged, +1 finish"),
    "steer/Caravan-v0": Variant(_CARAVAN, {}, 150, 0.0, f"thesis caravan, physics model; {_CARAVAN_TEXT}"),
    "steer/CaravanKinematic-v0": Variant(_CARAVAN, {"model": "kinematic"}, 150, 0.0,
                                         f"thesis caravan, kinematic model; {_CARAVAN_TEXT}"),
    "steer/CaravanTyre-v0": Variant(_CARAVAN, {"model": "tyre"}, 150, 0.0,
                                    f"thesis caravan, tyre model; {_CARAVAN_TEXT}"),
    "steer/CaravanPitch-v0": Variant("sim.gym.pitch:make_pitch", {}, 600, 1.0,
                                     "back the touring caravan onto the dock pitch (issue 28): Box(5) φ, "
                                     "Ψ [°], lateral [m], heading error [°], along [m]; Discrete(7) nudges; "
                                     "+1 parked, −1 crash, jack-knife, missed or diverged"),
    "steer/RaceLap-v0": Variant("sim.gym.lap:make_lap", {}, 1259, 36.03269944819749,
                                "the game car round `circuit` against the clock (issue 26's lap_circuit): "
                                "Box(5) d/W, ψ [°], v [m/s], preview demand, station s [m]; Discrete(5) "
                                "paces (assisted: the aids steer the racing line and hold the pace's "
                                "speed); Δs [m] per step, −20 kerb, stall or diverged"),
}

# Tasks of other modules, registered when their entry point's module imports.
OPTIONAL: dict[str, Variant] = {}

ENV_IDS: dict[str, str] = {env_id: v.entry_point for env_id, v in VARIANTS.items()}


def register_variant(env_id: str, variant: Variant) -> None:
    """Register ``env_id`` (once) and list it in :data:`VARIANTS` and :data:`ENV_IDS`."""
    VARIANTS.setdefault(env_id, variant)
    ENV_IDS.setdefault(env_id, variant.entry_point)
    if env_id not in gym.registry:
        gym.register(id=env_id, entry_point=variant.entry_point, kwargs=dict(variant.kwargs),
                     max_episode_steps=variant.max_episode_steps or None,
                     reward_threshold=variant.reward_threshold)


def register_envs() -> None:
    """Register every Steer env id not yet in Gymnasium's registry (optional ones whose module imports)."""
    for env_id, variant in list(VARIANTS.items()):
        register_variant(env_id, variant)
    for env_id, variant in OPTIONAL.items():
        try:
            importlib.import_module(variant.entry_point.split(":")[0])
        except ImportError:
            continue
        register_variant(env_id, variant)
