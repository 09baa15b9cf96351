"""The playground's JavaScript kinematic models against the Python ones: 1000-step trajectories within 1e-9.

Episodes one after another from the experiment's learning start and its validation starts, the
nudges from a seeded draw; every step's observation, reward, done and pose are compared.
"""

from __future__ import annotations

import json
import shutil
import subprocess
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from sim.runtime.experiment import experiment
from sim.runtime.playground import caravan_model, race_model

MODELS = Path(__file__).resolve().parents[3] / "sim" / "pages" / "playground" / "models.js"
STEPS = 1000

DRIVER = """
import { RaceModel, CaravanModel } from %s;
import { readFileSync } from "node:fs";
const job = JSON.parse(readFileSync(0, "utf8"));
const model = job.task === "race" ? new RaceModel(job.model) : new CaravanModel(job.model);
const out = [];
let k = 0, start = 0;
const pose = () => (job.task === "race" ? model.pose() : model.poses().flat());
out.push({ obs: model.reset(job.starts[0]), pose: pose() });
while (out.length <= job.actions.length) {
  const r = model.step(job.actions[k++]);
  out.push({ obs: r.obs, reward: r.reward, done: r.done, pose: pose() });
  if (r.done) {
    start = (start + 1) %% job.starts.length;
    out.push({ obs: model.reset(job.starts[start]), pose: pose() });
  }
}
process.stdout.write(JSON.stringify(out.slice(0, job.actions.length + 1)));
"""


def _python(task: str, name: str, starts: list[dict], actions: list[int]) -> list[dict]:
    exp = experiment(name)
    env: Any
    if task == "race":
        from sim.race.experiment import make_env

        env = make_env(replace(exp.spec, model="kinematic"), exp.track_or_rig)
    else:
        from sim.caravan.experiment import make_env as caravan_env

        env = caravan_env(exp.track_or_rig, exp.spec, "kinematic")

    def pose() -> list[float]:
        if task == "race":
            return [*env.world.position, env.world.heading]
        return [c for p in env.rig.poses() for c in (p.x, p.y, p.angle)]
    out: list[dict] = []
    k, start = 0, 0
    obs, _ = env.reset(options={"start": starts[0], "record": False})
    out.append({"obs": obs.tolist(), "pose": pose()})
    while len(out) <= len(actions):
        obs, r, term, trunc, _ = env.step(actions[k])
        k += 1
        done = 1 if term else 2 if trunc else 0
        out.append({"obs": obs.tolist(), "reward": r, "done": done, "pose": pose()})
        if done:
            start = (start + 1) % len(starts)
            obs, _ = env.reset(options={"start": starts[start], "record": False})
            out.append({"obs": obs.tolist(), "pose": pose()})
    return out[:len(actions) + 1]


@pytest.mark.parametrize(("task", "name"), [("race", "race_thesis"), ("caravan", "caravan_thesis")])
def test_playground_models__agree_with_python(task: str, name: str) -> None:
    """Observations and poses agree to 1e-9, rewards and episode ends exactly, over 1000 steps."""
    assert shutil.which("node"), "node not found: apt-get install nodejs"
    exp = experiment(name)
    if task == "race":
        from sim.race.starts import validation_starts

        model = race_model(exp)
        spec = exp.spec
        starts = [{"s": spec.start_s, "d": spec.start_d, "angle": spec.start_angle},
                  *validation_starts(exp.policy.grid, spec.validate_s)]
    else:
        from sim.caravan.experiment import starts_of

        model = caravan_model(exp)
        starts = [{"phi": exp.spec.start_phi, "psi": exp.spec.start_psi},
                  *({"phi": s.phi, "psi": s.psi} for s in starts_of(exp.spec))]
    # mostly the straight-ahead nudges, so episodes run long and go round the bend
    actions = np.random.default_rng(11).choice(len(exp.spec.actions), STEPS,
                                               p=None if task == "caravan" else [0.15, 0.7, 0.15]).tolist()
    job = {"task": task, "model": model, "starts": starts, "actions": actions}
    script = DRIVER % json.dumps(MODELS.as_uri())
    done = subprocess.run(["node", "--input-type=module", "-e", script], input=json.dumps(job),
                          capture_output=True, text=True, timeout=60, check=False)
    assert done.returncode == 0, done.stderr
    js, py = json.loads(done.stdout), _python(task, name, starts, actions)
    assert len(js) == len(py) == STEPS + 1
    assert [r.get("done") for r in js] == [r.get("done") for r in py]
    assert [r.get("reward") for r in js] == [r.get("reward") for r in py]
    worst = max(max(abs(a - b) for a, b in zip(j["obs"] + j["pose"], p["obs"] + p["pose"], strict=True))
                for j, p in zip(js, py, strict=True))
    assert worst <= 1e-9, worst
    ends = sum(1 for r in py if r.get("done"))
    assert ends >= 5  # many episodes: resets, bends and kerbs (or jack-knifes) all exercised
