"""Transfer: learn on each model, validate on each (the thesis's kinematics, rigid bodies, tyres).

A designer's question: does a policy learnt on the cheap analytic model hold up on physics,
and on tyres that slide? Every epoch's greedy policy runs Table 4.3.3's protocol on all three
models; the matrix's rows are the model learnt on, its columns the model validated on.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sim import atomic
from sim.caravan import experiment as X
from sim.caravan.pipeline import setup, spread
from sim.caravan.spec import ExperimentSpec, Model, RigSpec
from sim.caravan.tasks import learn_epochs
from sim.report import markdown_grid, transfer_moves
from sim.tasks.store import Runner

MODELS: tuple[Model, ...] = ("kinematic", "physics", "tyre")


def shares(rig: RigSpec, exp: ExperimentSpec, *, seed: int, rule: str | None = None,
           epochs: int | None = None, runner: Runner | None = None) -> dict[tuple[str, str], list[int]]:
    """(learnt on, validated on) → survivors per epoch; the epochs of each model run as tasks."""
    out: dict[tuple[str, str], list[int]] = {}
    for learn_on in MODELS:
        _, runs = learn_epochs(rig, exp, seed=seed, model=learn_on, rule=rule or exp.rule,
                               epochs=epochs or exp.epochs, episodes=exp.episodes, models=MODELS,
                               runner=runner)
        for check_on in MODELS:
            out[learn_on, check_on] = [X.survivors(r) for r in runs[check_on]]
    return out


def run(experiment: str, rig_name: str | None, *, seed: int, out_dir: Path, rule: str | None = None,
        epochs: int | None = None, runner: Runner | None = None, mu: float | None = None,
        speed: float | None = None) -> str:
    """Learn on each model, validate on each, write ``transfer.md``; return its text.

    ``mu`` sets the tyre model's grip and ``speed`` [m/s] the rig's speed (for all three models).
    """
    rig, exp = setup(experiment, rig_name, mu=mu, speed=speed)
    table = shares(rig, exp, seed=seed, rule=rule, epochs=epochs, runner=runner)
    n = len(X.starts_of(exp))
    cells = [[f"{spread(table[a, b])} of {n}" for b in MODELS] for a in MODELS]
    text = markdown_grid(f"Transfer: validation survivors per epoch ({rule or exp.rule}, seed {seed}, "
                         f"{exp.validate_steps} steps; speed {rig.speed:g} m/s, tyre μ = {rig.tyre.mu:g}; "
                         f"thesis 29/36 learnt on physics)",
                         [f"learnt on {a}" for a in MODELS], [f"validated on {b}" for b in MODELS], cells,
                         "")
    text += "\n" + transfer_moves(MODELS, {k: float(np.mean(v)) for k, v in table.items()}, "starts")
    atomic.write_text(out_dir / "transfer.md", text)
    return text
