"""Transfer: learn on one model, validate on the other (rigid-body physics vs the thesis's kinematics).

A designer's question: does a policy learnt on the cheap analytic model hold up on physics,
and the other way round? Every epoch's greedy policy runs Table 4.3.3's protocol on both.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sim import atomic
from sim.caravan import experiment as X
from sim.caravan.pipeline import setup, spread
from sim.caravan.spec import Model
from sim.caravan.tasks import learn_epochs
from sim.report import markdown_grid
from sim.tasks.store import Runner

MODELS: tuple[Model, ...] = ("physics", "kinematic")


def shares(experiment: str, rig_name: str | None, *, seed: int, rule: str | None = None,
           epochs: int | None = None, runner: Runner | None = None) -> dict[tuple[str, str], list[int]]:
    """(learnt on, validated on) → survivors per epoch; the epochs of each model run as tasks."""
    rig, exp = setup(experiment, rig_name)
    out: dict[tuple[str, str], list[int]] = {}
    for learn_on in MODELS:
        _, runs = learn_epochs(rig, exp, seed=seed, model=learn_on, rule=rule or exp.rule,
                               epochs=epochs or exp.epochs, episodes=exp.episodes, models=MODELS,
                               runner=runner)
        for check_on in MODELS:
            out[learn_on, check_on] = [X.survivors(r) for r in runs[check_on]]
    return out


def run(experiment: str, rig_name: str | None, *, seed: int, out_dir: Path, rule: str | None = None,
        epochs: int | None = None, runner: Runner | None = None) -> str:
    """Learn on each model, validate on both, write ``transfer.md``; return its text."""
    rig, exp = setup(experiment, rig_name)
    table = shares(experiment, rig_name, seed=seed, rule=rule, epochs=epochs, runner=runner)
    n = len(X.starts_of(exp))
    cells = [[f"{spread(table[a, b])} of {n}" for b in MODELS] for a in MODELS]
    text = markdown_grid(f"Transfer: validation survivors per epoch ({rule or exp.rule}, seed {seed}, "
                         f"{exp.validate_steps} steps, thesis 29/36)",
                         [f"learnt on {a}" for a in MODELS], [f"validated on {b}" for b in MODELS], cells,
                         "")
    to_phys = np.mean(table["kinematic", "physics"]) - np.mean(table["kinematic", "kinematic"])
    to_kin = np.mean(table["physics", "kinematic"]) - np.mean(table["physics", "physics"])
    text += (f"\nMoving a policy learnt on the kinematic model to physics changes its mean by {to_phys:+.2f} "
             f"starts; moving one learnt on physics to the kinematic model, by {to_kin:+.2f}.\n")
    atomic.write_text(out_dir / "transfer.md", text)
    return text
