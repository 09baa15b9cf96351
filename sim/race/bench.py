"""``steer bench`` rows of the race: env steps per second against the raw pymunk step.

The tyre model's game car (:mod:`sim.race.game_physics`, 8 force updates per step) must stay
within 2× the physics model's step: ``steer bench`` (its row "race env step (tyre model, game car)";
each model's row measures it and the physics env alternately, best of 3; measured 0.55–0.57 at
load 1–3 on the shared 2-core machine: ``steer bench --quick --only race``).
The ``gym.make`` envs, snapshots off by default, must run at least 1.5× the steps/s of ``record=True``
(the old default), measured alternately in one process from the learning start (rows "… gym.make
default"; measured 1.3–1.7× on the shared 2-core machine at load 5–6, about 1.5× typical, so the row
misses its target on some runs: ``steer bench --quick --only race``).
"""

from __future__ import annotations

import math
import time
from dataclasses import replace
from typing import Any, Literal

from sim.race.spec import RaceModel
from sim.registry import BenchRow


def env_rate(env, policy, steps: int) -> float:  # noqa: ANN001
    """Decision steps per second of ``env`` driven by ``policy`` (episodes restarted as needed).

    Seeded, so two envs that draw their starts meet the same sequence of episodes.
    """
    obs, _ = env.reset(seed=0)
    start = time.perf_counter()
    for _ in range(steps):
        obs, _, terminated, truncated, _ = env.step(policy(obs))
        if terminated or truncated:
            obs, _ = env.reset()
    return steps / (time.perf_counter() - start)


def _raw_rate(world, steps: int) -> float:  # noqa: ANN001
    """Decision steps per second of bare ``space.step`` × substeps on the same space (no query, no env)."""
    space, h, n = world.space, world.car.dt / world.car.substeps, world.car.substeps
    world.reset(world.track.position(0.1), math.pi / 2)
    world.body.velocity = (0.0, 0.0)
    start = time.perf_counter()
    for _ in range(steps):
        for _ in range(n):
            space.step(h)
    return steps / (time.perf_counter() - start)


def bench_rows(quick: bool) -> list[BenchRow]:
    """Race env steps/s (reference policy on the thesis track) vs raw space.step steps/s."""
    from sim.race.experiment import make_env, setup
    from sim.race.handcrafted import TablePolicy, reference_actions
    from sim.race.starts import experiment_grid

    spec, track = setup("race_thesis")
    grid = experiment_grid(spec, track)
    env = make_env(spec, track, grid)
    policy = TablePolicy(grid, reference_actions(env.actions))
    steps = 2000 if quick else 20000
    rate = env_rate(env, policy, steps)
    raw_rate = _raw_rate(env.world, steps)
    rows = [
        BenchRow(f"race env step ({spec.substeps} substeps, d/v query, snapshot)", rate, "steps/s",
                 f"raw space.step × {spec.substeps}", raw_rate, "ratio ≥ 0.2 (Python around the step "
                 "costs at most 5× the physics)", rate / raw_rate >= 0.2),
        BenchRow("race env step time", 1e6 / rate, "µs/step", "", math.nan,
                 "learn defaults < 20 s (about 10 000 steps)", 1e6 / rate * 10000 * 1e-6 < 5.0),
    ]
    others: tuple[tuple[str, RaceModel, float | None, Literal["game", "thesis"]], ...] = (
        ("tyre model, game car", "tyre", 0.5, "game"), ("tyre model, thesis nudges", "tyre", None, "thesis"),
        ("kinematic model", "kinematic", None, "game"))
    for name, model, target, interface in others:
        chosen = replace(spec, model=model, car_actions=replace(spec.car_actions, interface=interface))
        other = make_env(chosen, track, grid)
        base, other_rate = paired_rates(env, other, policy, steps)  # alternately: the load hits both
        rows.append(BenchRow(f"race env step ({name})", other_rate, "steps/s", "physics env step",
                             base,
                             f"ratio ≥ {target} (a {model} step at most {1 / target:g}× a physics step)"
                             if target else "", None if target is None else other_rate / base >= target))
    rows.extend(gym_rows(steps))
    if not quick:
        seconds = _learn_seconds()
        rows.append(BenchRow("steer race learn thesis (defaults: 200 episodes, figures, films)", seconds, "s",
                             target="< 20 s", ok=seconds < 20.0))
    return rows


def paired_rates(first, second, policy, steps: int, repeats: int = 3) -> tuple[float, float]:  # noqa: ANN001
    """Best-of-``repeats`` steps/s of two envs, measured alternately (a shared machine's load hits both)."""
    a, b = 0.0, 0.0
    for _ in range(repeats):
        a = max(a, env_rate(first, policy, steps))
        b = max(b, env_rate(second, policy, steps))
    return a, b


def gym_rows(steps: int) -> list[BenchRow]:
    """``gym.make`` envs with their default (snapshots off) against ``record=True`` (the old default).

    Same process, same policy (Table 5.5.2 on the race, always nudge 1 on the caravan), the same
    learning start.
    """
    import gymnasium as gym

    import sim.gym  # noqa: F401 - registers the envs
    from sim.race.handcrafted import TablePolicy, reference_actions

    rows = []
    for env_id in ("steer/Race-v0", "steer/RaceTyre-v0", "steer/Caravan-v0"):
        # the learning start: long episodes, the step's cost (as the rows above), not the reset's
        fast, slow = gym.make(env_id, starts="learning"), gym.make(env_id, starts="learning", record=True)
        base: Any = fast.unwrapped
        policy = (TablePolicy(base.grid, reference_actions(base.actions)) if hasattr(base, "track")
                  else (lambda obs: 1))
        rate, old = paired_rates(fast, slow, policy, steps)
        rows.append(BenchRow(f"{env_id} step, gym.make default (no snapshots)", rate, "steps/s",
                             "record=True (snapshots in info, the old default)", old,
                             "ratio ≥ 1.5", rate / old >= 1.5))
    return rows


def _learn_seconds() -> float:
    """Wall time of ``steer race learn thesis``'s work with its defaults (learn, validate, figures, MP4)."""
    import tempfile
    from pathlib import Path

    from sim.race.experiment import setup
    from sim.race.pipeline import learn_and_validate
    from sim.tasks.store import Runner

    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        spec, track = setup("race_thesis")
        learn_and_validate(spec, track, 2026, Runner(progress=False), Path(tmp), video="mp4")
        return time.perf_counter() - start
