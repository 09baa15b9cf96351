"""Helpers for the tyre caravan experiments (not a test): kinematic-learnt policies validated on tyre.

Run as a script for the high-grip limit against (A2.5.1) and the issue's two caravan experiments::

    PYTHONPATH=. python tests/sim/caravan/caravan_tyre_harness.py [epochs] [substeps]

1. Policies learnt on ``kinematic`` (the project's own learner, thesis settings, seed 2026),
   validated at 1 m/s on ``physics`` and on ``tyre`` at μ = 0.9: survivors of Table 4.3.3's 36
   starts per epoch (expectation: tyre within 2 starts of physics).
2. The same at 4 m/s (policies learnt on kinematic at 4 m/s), tyre on asphalt (μ = 0.9) and on
   ice (μ = 0.1) (expectation: no more survivors on ice than on asphalt; the film slides).
"""

from __future__ import annotations

import math
import sys
from dataclasses import replace
from pathlib import Path
from typing import Any

from sim.caravan import experiment as X
from sim.caravan.env import CaravanEnv
from sim.caravan.spec import ExperimentSpec, RigSpec, load_experiment, load_rig
from sim.caravan.tyre_physics import TyreCaravanRig
from sim.dynamics.tyre import RigTyres

SEED = 2026
DIVERGED = "physics diverged"


class TyreCaravanEnv(CaravanEnv):
    """CaravanEnv on a TyreCaravanRig, ending an episode "physics diverged" as the lead will wire it."""

    def __init__(self, rig: RigSpec, tyre: RigTyres, **kwargs: Any) -> None:
        super().__init__(rig, **kwargs)
        self.rig = TyreCaravanRig(rig, tyre)

    def step(self, action: int):  # noqa: ANN201 - Gymnasium's tuple
        """CaravanEnv.step, then "physics diverged" if the rig diverged."""
        obs, reward, terminated, truncated, info = super().step(action)
        if self.rig.diverged:
            info["outcome"] = DIVERGED
            return obs, 0.0, True, False, info
        return obs, reward, terminated, truncated, info


def thesis() -> tuple[RigSpec, ExperimentSpec]:
    """The thesis rig and caravan experiment."""
    return (load_rig("scenarios/rigs/thesis_caravan.toml"),
            load_experiment("scenarios/experiments/caravan_thesis.toml"))


def tyre_env(rig: RigSpec, exp: ExperimentSpec, tyre: RigTyres, max_steps: int) -> TyreCaravanEnv:
    """The experiment's env (nudges, aggregation overlay) on the tyre rig."""
    grid = X.grid_of(exp)
    return TyreCaravanEnv(rig, tyre, nudges=exp.actions, max_steps=max_steps,
                          describe=lambda o: grid.describe(grid.index(o)))


def validate_tyre(rig: RigSpec, exp: ExperimentSpec, act: Any, tyre: RigTyres) -> list:
    """Table 4.3.3's protocol on the tyre rig (the same starts and steps as :func:`X.validate`)."""
    from learners.episodes import validate as run_validation

    env = tyre_env(rig, exp, tyre, exp.validate_steps)
    env.record_default = False
    starts = [{"phi": s.phi, "psi": s.psi} for s in X.starts_of(exp)]
    return run_validation(env, act, starts=starts, max_steps=exp.validate_steps, keep=False)


def survivors(runs: list) -> int:
    """Runs that neither jack-knifed nor diverged."""
    return sum(r.outcome not in ("jack-knife", DIVERGED) for r in runs)


def shares(speed: float, models: dict[str, RigTyres | None], epochs: int = 15) -> dict[str, list[int]]:
    """Survivors per epoch of kinematic-learnt policies at ``speed`` [m/s] (reversing), per validation model.

    ``models``: name → RigTyres for the tyre rig, or None for today's ``physics``; the key
    ``"{name} diverged"`` counts the runs that ended "physics diverged".
    """
    rig, exp = thesis()
    rig = replace(rig, speed=-abs(speed))
    learned = X.learn(rig, exp, seed=SEED, model="kinematic", epochs=epochs)
    out: dict[str, list[int]] = {name: [] for name in models}
    for epoch in learned.epochs:
        act = epoch.policy.controller()
        for name, tyre in models.items():
            if tyre is None:
                runs = X.validate(rig, exp, act, model="physics")
            else:
                runs = validate_tyre(rig, exp, act, tyre)
            out[name].append(survivors(runs))
            out.setdefault(f"{name} diverged", []).append(sum(r.outcome == DIVERGED for r in runs))
    return out


def step_times(n: int = 3000, repeats: int = 7, substeps: int | None = None) -> tuple[float, float]:
    """(physics, tyre) caravan env step [µs], random nudges, no snapshots; best of interleaved repeats."""
    import time

    import numpy as np

    rig, exp = thesis()
    tyre = RigTyres() if substeps is None else RigTyres(substeps=substeps)
    envs = [CaravanEnv(rig, nudges=exp.actions), CaravanEnv(rig, nudges=exp.actions)]
    envs[1].rig = TyreCaravanRig(rig, tyre)  # the env as it is, its rig swapped (no divergence check)
    best = [math.inf, math.inf]
    for _ in range(repeats):
        for i, env in enumerate(envs):
            env.record_default = False
            rng = np.random.default_rng(0)
            env.reset()
            start = time.perf_counter()
            for _ in range(n):
                _, _, terminated, truncated, _ = env.step(int(rng.integers(len(exp.actions))))
                if terminated or truncated:
                    env.reset()
            best[i] = min(best[i], (time.perf_counter() - start) / n * 1e6)
    return best[0], best[1]


def high_grip_errors() -> dict[str, list[float]]:
    """Worst |ΔΨ| [°] against (A2.5.1) over 150 reversing steps at φ = −15, −5, 0, 5, 15°, both rigs."""
    sys.path.insert(0, str(Path(__file__).parent))
    from test_tyre_caravan import high_grip, worst_error

    from sim.caravan.physics import CaravanRig

    spec = load_rig("scenarios/rigs/thesis_caravan.toml")
    rigs = {"tyre, high grip": lambda: TyreCaravanRig(spec, high_grip()), "physics": lambda: CaravanRig(spec)}
    return {name: [round(worst_error(make(), spec, p), 4) for p in (-15, -5, 0, 5, 15)]
            for name, make in rigs.items()}


if __name__ == "__main__":
    for name, errors in high_grip_errors().items():
        print(f"{name}: worst |ΔΨ| [°] at φ = −15, −5, 0, 5, 15°: {errors}")
    epochs = int(sys.argv[1]) if len(sys.argv) > 1 else 15
    sub = int(sys.argv[2]) if len(sys.argv) > 2 else RigTyres().substeps
    slow = shares(1.0, {"physics": None, "tyre μ=0.9": RigTyres(substeps=sub)}, epochs)
    for name, row in slow.items():
        print(f"1 m/s, {name}: {row} (mean {sum(row) / len(row):.2f} of 36)")
    diff = [a - b for a, b in zip(slow["tyre μ=0.9"], slow["physics"], strict=True)]
    print("1 m/s, tyre − physics per epoch:", diff)
    fast = shares(4.0, {"physics": None, "tyre μ=0.9": RigTyres(substeps=sub),
                        "tyre μ=0.1": RigTyres(mu=0.1, substeps=sub)}, epochs)
    for name, row in fast.items():
        print(f"4 m/s, {name}: {row} (mean {sum(row) / len(row):.2f} of 36)")
    a, b = step_times(substeps=sub)
    print(f"caravan env step: physics {a:.1f} µs, tyre {b:.1f} µs, ratio {b / a:.2f}")
