"""What ``steer caravan park PITCH`` does, step by step: load, feasibility, baseline, learn, write.

1. The pitch, the park experiment (defaults, or ``--experiment FILE``) and its rig, with
   ``--model`` and ``--grip`` applied.
2. Feasibility of every start of the pitch's grid (:func:`~sim.caravan.park.experiment.feasible`).
3. The geometric baseline (pure pursuit, ℓ = the experiment's look-ahead, |Ψ*| ≤ 35°) from
   every start.
4. For each root seed: validation-aware rounds of the outer table (seed → ``SeedSequence``),
   the kept table validated from every start.
5. ``PARK.md`` (headline and per-start table), ``policy.json`` (the first seed's kept table),
   ``pitch.png`` (every learnt run's axle path and end), ``baseline.png``.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from learners.errors import InputError
from learners.policy import Policy
from sim import atomic
from sim.caravan.park import experiment as X
from sim.caravan.park import outputs
from sim.caravan.park.control import HitchHolder
from sim.caravan.park.env import OUTCOMES, ParkEnv
from sim.caravan.park.spec import ParkExperimentSpec, PitchSpec, load_park, load_pitch
from sim.caravan.spec import Model, RigSpec, load_rig
from sim.registry import BenchRow
from sim.report import Verdict
from sim.scenario.files import resolve
from sim.tasks.store import Runner

BASELINE_PSI_MAX = 35.0  # [°] the baseline's largest |Ψ*|


def setup(pitch: str, experiment: str | None = None, *, model: Model | None = None,
          mu: float | None = None) -> tuple[PitchSpec, RigSpec, ParkExperimentSpec]:
    """Load the pitch, the experiment (defaults if None) and its rig; ``model``, ``mu`` override theirs."""
    pitch_spec = load_pitch(resolve(pitch, "pitches"))
    if experiment is None:
        spec, beside = ParkExperimentSpec(), None
    else:
        path = resolve(experiment, "experiments")
        spec, beside = load_park(path), path.parent
    rig = load_rig(resolve(spec.rig, "rigs", beside=beside))
    if model is not None:
        spec = replace(spec, model=model)
    if mu is not None:
        if spec.model != "tyre":
            raise InputError(f"--grip: only the tyre model has a grip, not model {spec.model}")
        rig = replace(rig, tyre=replace(rig.tyre, mu=mu))
    if max(abs(p) for p in spec.setpoints) >= rig.jackknife:
        raise InputError(f"setpoints: |Ψ*| up to {max(abs(p) for p in spec.setpoints):g}° reaches the rig's "
                         f"jack-knife limit {rig.jackknife:g}°")
    return pitch_spec, rig, spec


@dataclass
class ParkResult:
    """Everything a park run measured."""

    starts: list[tuple[float, float, float, float]]
    ok: list[bool]
    baseline: list[X.Run]
    learnt: list[X.Learnt]
    seconds: list[float]  # learning time of each seed [s]
    lines: list[str] = field(default_factory=list)


_SeedArg = tuple[PitchSpec, RigSpec, ParkExperimentSpec, list, list, int]


def seed_task(arg: _SeedArg, _seed: Any) -> dict[str, np.ndarray]:
    """Task: one root seed's rounds (:func:`~sim.caravan.park.experiment.learn`), as arrays.

    ``q``, ``n`` of the kept table; ``rounds`` (parked, median error) per round; ``kept``,
    ``episodes``, ``seconds``; per start the kept table's ``outcome`` (index in
    :data:`~sim.caravan.park.env.OUTCOMES`), ``steps`` and ``ends`` (lateral, heading, Ψ).
    The seed is the task's root seed (``np.random.SeedSequence(root)``), so a task gives the
    same arrays in process, in a process pool or on Ray.
    """
    pitch, rig, spec, starts, ok, root = arg
    env = ParkEnv(pitch, rig, model=spec.model, nudges=spec.nudges)
    holder = HitchHolder(rig, spec.nudges)
    began = time.perf_counter()
    got = X.learn(env, holder, spec, [tuple(s) for s in starts], ok, np.random.SeedSequence(root))
    seconds = time.perf_counter() - began
    return {"q": got.policy.q, "n": got.policy.counts, "rounds": np.array(got.rounds, dtype=np.float64),
            "kept": np.array([got.kept, got.episodes], dtype=np.int64), "seconds": np.array([seconds]),
            "outcome": np.array([OUTCOMES.index(r.outcome) for r in got.runs], dtype=np.int64),
            "steps": np.array([r.steps for r in got.runs], dtype=np.int64),
            "ends": np.array([(r.lateral, r.heading, r.psi) for r in got.runs], dtype=np.float64)}


def unpack(spec: ParkExperimentSpec, starts: list, result: dict[str, np.ndarray]) -> tuple[X.Learnt, float]:
    """The :class:`~sim.caravan.park.experiment.Learnt`, learning time [s] of :func:`seed_task`'s arrays."""
    policy = Policy(X.grid_of(spec), X.actions_of(spec), result["q"], result["n"])
    runs = [X.Run(tuple(s), OUTCOMES[int(o)], int(k), float(e[0]), float(e[1]), float(e[2]))
            for s, o, k, e in zip(starts, result["outcome"], result["steps"], result["ends"], strict=True)]
    rounds = [(int(a), float(b)) for a, b in result["rounds"]]
    kept, episodes = (int(v) for v in result["kept"])
    return X.Learnt(policy, runs, kept, rounds, episodes), float(result["seconds"][0])


def run(pitch: PitchSpec, rig: RigSpec, spec: ParkExperimentSpec, seeds: list[int],
        runner: Runner | None = None) -> ParkResult:
    """Feasibility, the baseline, each root seed's learnt table (executor tasks), from the pitch's starts.

    The first seed's kept table runs again with its paths recorded (figures, film, contacts).
    """
    env = ParkEnv(pitch, rig, model=spec.model, nudges=spec.nudges)
    holder = HitchHolder(rig, spec.nudges)
    starts = pitch.start.grid()
    ok = [X.feasible(env, holder, s, spec.hold) for s in starts]
    chooser = X.pursuit(rig.caravan_length, spec.lookahead, BASELINE_PSI_MAX)
    baseline = [X.episode(env, holder, chooser, s, spec.hold, record=True) for s in starts]
    args = [(pitch, rig, spec, [list(s) for s in starts], ok, seed) for seed in seeds]
    if runner is None:
        results = [seed_task(a, None) for a in args]
    else:
        results = runner.map(seed_task, args, seeds=list(seeds), key="park-seeds", desc="seeds")
    learnt, seconds = [], []
    for seed, result in zip(seeds, results, strict=True):
        got, took = unpack(spec, starts, result)
        got.policy.meta.update({"pitch": pitch.name, "seed": seed, "model": spec.model, "rig": rig.name,
                                "lookahead": spec.lookahead, "hold": spec.hold})
        learnt.append(got)
        seconds.append(took)
    first = learnt[0]
    first.runs = [X.episode(env, holder, X.table_chooser(first.policy, spec.lookahead), s, spec.hold,
                            record=True) for s in starts]
    return ParkResult(starts, ok, baseline, learnt, seconds)


def report(pitch: PitchSpec, rig: RigSpec, spec: ParkExperimentSpec, result: ParkResult,
           seeds: list[int]) -> list[str]:
    """The headline lines: feasibility, each seed's learnt table, the baseline beside it."""
    grip = f", μ = {rig.tyre.mu:g}" if spec.model == "tyre" else ""
    lines = [f'pitch "{pitch.name}", rig {rig.name}, model {spec.model}{grip}, {len(result.starts)} starts',
             outputs.infeasible_line(result.starts, result.ok)]
    for seed, got, secs in zip(seeds, result.learnt, result.seconds, strict=True):
        lines.append(outputs.headline(f"learnt (seed {seed}, round {got.kept + 1} of {len(got.rounds)} kept, "
                                      f"{got.episodes} episodes, {secs:.1f} s)", got.runs, result.ok))
    lines.append(outputs.headline(f"geometric baseline (pure pursuit, ℓ = {spec.lookahead:g} m, |Ψ*| ≤ "
                                  f"{BASELINE_PSI_MAX:g}°)", result.baseline, result.ok))
    return lines


FILM_RUNS = 12  # starts in the validation film, evenly spread over the grid


def film(out: Path, pitch: PitchSpec, rig: RigSpec, result: ParkResult,
         formats: tuple[str, ...]) -> list[Path]:
    """The learnt table's validation film: up to :data:`FILM_RUNS` starts of the grid side by side."""
    from sim.render import animate_validation

    if not formats:
        return []
    runs = result.learnt[0].runs
    n = min(FILM_RUNS, len(runs))
    pick = sorted({round(i * (len(runs) - 1) / max(n - 1, 1)) for i in range(n)})
    clips = [(f"start {i + 1}: {runs[i].outcome}", outputs.snapshots(runs[i], rig.dt)) for i in pick]
    scene = outputs.scene_of(pitch, rig)
    return [animate_validation(scene, clips, out / f"validation.{fmt}", size=(960, 720), max_frames=240,
                               title=f'"{pitch.name}": the learnt table, {len(clips)} of {len(runs)} starts',
                               legend="boxes: the car and caravan footprints; kerbs: the obstacles")
            for fmt in formats]


def verdict(pitch: PitchSpec, spec: ParkExperimentSpec, result: ParkResult, seeds: list[int],
            out: Path) -> Verdict:
    """The run's verdict (:class:`sim.report.Verdict`): the first seed's table, feasible starts parked.

    The facts beside it: every seed's share, the baseline's from the same starts, crashes and the
    median errors; what next: the envelope over grip and speed, tyres, the export.
    """
    parked, feasible, crashed = outputs.share(result.learnt[0].runs, result.ok)
    pos, head = outputs.errors(result.learnt[0].runs, result.ok)
    base, _, base_crashed = outputs.share(result.baseline, result.ok)
    facts = [("crashes (learnt table)", f"{crashed}"),
             ("median final error", f"{pos:.3f} m, {head:.2f}°"),
             ("geometric baseline (pure pursuit), same starts", f"{base} of {feasible} parked, "
                                                                f"{base_crashed} crashes")]
    if len(seeds) > 1:
        shares = [outputs.share(got.runs, result.ok)[0] for got in result.learnt]
        facts.append((f"feasible starts parked, seeds {seeds[0]}–{seeds[-1]}", ", ".join(map(str, shares))))
    folder = out.as_posix()
    next_steps = [(f"steer caravan robustness {folder}/policy.json --task park --pitch {pitch.name}",
                   "its envelope over grip and speed"),
                  (f"steer caravan park {pitch.name} --grip 0.5", "on tyres at μ = 0.5"),
                  (f"steer policy export {folder}/policy.json --lang js -o {folder}/export",
                   "the hitch-angle table, for a game")]
    if spec.model != "tyre":
        next_steps.insert(1, (f"steer caravan park {pitch.name} --model tyre", "on tyres"))
    return Verdict("caravan park", parked, feasible, len(result.starts), "parked",
                   "no pure-pursuit setting of the bounded search parks it", tuple(facts), tuple(next_steps))


def write(out: Path, pitch: PitchSpec, rig: RigSpec, result: ParkResult, lines: list[str],
          films: tuple[str, ...] = ()) -> list[Path]:
    """PARK.md, policy.json, pitch.png, baseline.png and the films in ``out``."""
    from sim.figures.pitch import pitch_figure

    out.mkdir(parents=True, exist_ok=True)
    first = result.learnt[0]
    paths = [atomic.write_text(out / "PARK.md", outputs.markdown(f"steer caravan park {pitch.name}", lines,
                                                                result.starts, result.ok, first.runs,
                                                                result.baseline)),
             first.policy.save(out / "policy.json"),
             pitch_figure(pitch, out / "pitch.png", runs=first.runs, length=rig.caravan_length,
                          title=f'"{pitch.name}": the learnt table from every start (axle paths)'),
             pitch_figure(pitch, out / "baseline.png", runs=result.baseline, length=rig.caravan_length,
                          title=f'"{pitch.name}": the geometric baseline from every start (axle paths)')]
    return paths + film(out, pitch, rig, result, films)


def bench(quick: bool) -> list[BenchRow]:
    """``steer bench``: learning the default pitch (dock, physics, seed 2026), feasibility, baseline."""
    pitch, rig, spec = setup("dock")
    if quick:
        spec = replace(spec, rounds=2)
    began = time.perf_counter()
    result = run(pitch, rig, spec, [2026])
    took = time.perf_counter() - began
    parked, feasible, _ = outputs.share(result.learnt[0].runs, result.ok)
    note = ", 2 rounds" if quick else ""
    name = f"caravan park dock (physics, seed 2026{note}): {parked}/{feasible} feasible parked"
    return [BenchRow(name, took, "s", "", float("nan"), "< 60 s", took < 60)]
