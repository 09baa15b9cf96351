"""Thesis 4.3 reproduced (Tables 4.3.1–4.3.3, Figures 4.3.2–4.3.4), benchmarks and the demo step."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from sim.caravan import experiment as X
from sim.caravan import pipeline, tables
from sim.caravan.baseline import lqr_policy
from sim.registry import BenchRow, RunContext
from sim.report import ComparisonTable

EXPERIMENT, DEMO_EXPERIMENT = "caravan_thesis", "caravan_demo"


def _learned(ctx: RunContext, rule: str,
             exploring: bool = False) -> tuple[X.LearningRun, dict[str, list[int]]]:
    import dataclasses

    rig, exp = pipeline.setup(EXPERIMENT)
    exp = dataclasses.replace(exp, exploring_starts=exploring)
    learned = X.learn(rig, exp, seed=ctx.seed, rule=rule, epochs=5 if ctx.quick else None)
    return learned, {"physics": X.epoch_survivors(learned)}


def run(ctx: RunContext) -> list[ComparisonTable]:
    """Learn with ε-greedy and UCB on physics; compare with the thesis's tables and figures."""
    out_dir = Path(ctx.out) / "caravan"
    rig, exp = pipeline.setup(EXPERIMENT)
    outcome = pipeline.learn(rig, exp, seed=ctx.seed, out_dir=out_dir, epochs=5 if ctx.quick else None,
                             films=())
    pipeline.finish(outcome, out_dir, f"caravan reproduction (seed {ctx.seed})")
    eg, eg_shares, best = outcome.learned, outcome.shares["physics"], outcome.chosen
    assert eg is not None and best is not None
    ucb, ucb_shares = _learned(ctx, "ucb")
    explored = _learned(ctx, "egreedy", exploring=True)[1]["physics"]
    random = X.random_lengths(rig, exp, seed=ctx.seed)
    return [table_4_3_1(best), table_4_3_2(best),
            table_4_3_3(rig, exp, eg_shares, ucb_shares["physics"], explored, outcome),
            figure_4_3_2(eg, ucb, random), figure_4_3_3(eg), figure_4_3_4(rig, exp, best)]


def table_4_3_1(epoch: X.Epoch) -> ComparisonTable:
    """Visit counts: where the visits concentrate (a single stochastic run: shapes, not numbers).

    Ours is compared Ψ-mirrored: the thesis's Ψ has the opposite sign (see Table 4.3.2's note).
    """
    ours, thesis = epoch.table()[:, ::-1].astype(float), tables.THESIS_VISITS.astype(float)
    t = ComparisonTable("Table 4.3.1: visits to states (ε-greedy, physics; ours Ψ-mirrored)", digits=3,
                        notes=[f"Our table is `table_4_3_1_visits.md` (epoch {epoch.index}), in our Ψ sign; "
                               "here its columns are mirrored to the thesis's sign. Thesis rows 3 and 4 are "
                               "near copies; both tables are one stochastic run each."])
    named = (("the thesis's most visited cell (3, 4)", (2, 3)), ("the thesis's rare cell (1, 2)", (0, 1)))
    for name, cell in named:
        t.add(f"share of visits, {name}", "", thesis[cell] / thesis.sum(), ours[cell] / ours.sum())
    t.add("most visited cell (φ row, Ψ column)", "", "(3, 4)",
          str(tuple(int(v) + 1 for v in np.unravel_index(np.argmax(ours), ours.shape))),
          verdict=bool(np.argmax(ours) in (np.ravel_multi_index((2, 3), ours.shape),
                                            np.ravel_multi_index((3, 3), ours.shape))),
          note="rows 3 and 4 both hold φ ≈ 0")
    central = ours[2:4, 3:5].sum() / ours.sum()
    t.add("share in the 4 central cells |φ| < 2°, |Ψ| < 1°", "", thesis[2:4, 3:5].sum() / thesis.sum(),
          central, tolerance=0.25)
    extreme = ours[:, [0, 7]].sum() / ours.sum()
    t.add("share in the jack-knife columns |Ψ| > 7°", "", thesis[:, [0, 7]].sum() / thesis.sum(), extreme,
          tolerance=0.02)
    return t


def table_4_3_2(epoch: X.Epoch) -> ComparisonTable:
    """The deterministic policy: antidiagonal symmetry and agreement with the thesis's table."""
    ours = tables.policy_grid(epoch.policy)
    same, mirrored = tables.agreement(ours)
    broken, pairs, _ = X.symmetry(epoch.policy)
    t = ComparisonTable("Table 4.3.2: deterministic policy (ε-greedy, physics)",
                        digits=0, notes=[
                            "Our table is `table_4_3_2_policy.md`. The thesis's text says a negative φ "
                            "increases Ψ; in (A2.5.1) with q < 0 (reversing) a positive φ does, so its "
                            "Ψ sign is the mirror of ours: the mirrored agreement is the meaningful one. "
                            "Cells rarely visited keep arbitrary actions in both."])
    t.add("antidiagonal pairs breaking π(i,j) = −π(5−i,7−j)", f"of {pairs}", tables.thesis_symmetry_breaks(),
          broken, verdict=None)
    t.add("cells equal to the thesis's, as printed", "of 48", None, same)
    t.add("cells equal to the thesis's, Ψ mirrored", "of 48", None, mirrored)
    return t


def table_4_3_3(rig, exp, eg: list[int], ucb: list[int], explored: list[int],
                outcome: pipeline.CommandReport) -> ComparisonTable:
    """Validation share over the epochs' policies, the LQR baseline beside it."""
    base = pipeline.check(rig, exp, lqr_policy(rig, exp.actions)[0], "physics")
    keys = ("jack-knifes under", "fails", "no steering can save")
    why = [f"- {line.strip()}" for line in outcome.lines if any(k in line for k in keys)]
    t = ComparisonTable("Table 4.3.3: starts reaching 100 steps without jack-knife, physics", unit="of 36",
                        notes=["Per-start rows: `caravan/table_4_3_3_validation.md`.", "", *why])
    t.add("ε-greedy, mean over epochs", f"{len(eg)} epochs, range {min(eg)}–{max(eg)}", tables.THESIS_SHARE,
          float(np.mean(eg)), verdict=bool(np.mean(eg) >= tables.THESIS_SHARE), note="target: mean ≥ 29")
    t.add("UCB, mean over epochs", f"{len(ucb)} epochs, range {min(ucb)}–{max(ucb)}", None,
          float(np.mean(ucb)))
    t.add("ε-greedy with exploring starts, mean over epochs",
          f"every other episode from a Table 4.3.3 start; range {min(explored)}–{max(explored)}", None,
          float(np.mean(explored)), note="the thesis's suggested improvement")
    t.add("LQR baseline (linearised A2.5.1)", "nearest nudge", None, base.ok,
          note="control theory, no learning")
    return t


def _first_reach(lengths: np.ndarray, level: float) -> int:
    mean = lengths.mean(axis=0)
    hit = np.nonzero(mean >= level)[0]
    return int(hit[0]) + 1 if hit.size else -1


def figure_4_3_2(eg: X.LearningRun, ucb: X.LearningRun, random: np.ndarray) -> ComparisonTable:
    """Episode length against episode: random start, learning by ~episode 40, plateau at 150."""
    lengths = eg.lengths()
    last = [e.last_mean for e in eg.epochs]
    t = ComparisonTable("Figure 4.3.2: mean episode length against episode (physics)", digits=1,
                        notes=["Figure: `caravan/fig_4_3_2_episode_length.png` (ε-greedy)."])
    t.add("random steering: mean length", f"{random.size} episodes", 25.0, float(random.mean()),
          verdict=bool(15 <= random.mean() <= 40), note="acceptance 15–40")
    t.add("episode where the mean over epochs first reaches 140", "ε-greedy", 40.0,
          float(_first_reach(lengths, 140.0)), tolerance=25.0, note="thesis: 'by episode 40'")
    t.add(f"mean length of the last {X.LAST} episodes", f"ε-greedy, range {min(last):.0f}–{max(last):.0f}",
          150.0, float(np.mean(last)), verdict=bool(np.mean(last) >= 140), note="target ≥ 140")
    t.add(f"mean length of the last {X.LAST} episodes", "UCB", None,
          float(np.mean([e.last_mean for e in ucb.epochs])), note="UCB keeps exploring")
    return t


def figure_4_3_3(eg: X.LearningRun) -> ComparisonTable:
    """% of Q still zero: a steady decline that does not reach 0."""
    zero = eg.q_zero().mean(axis=0)
    grid = eg.epochs[0].policy.grid
    ends = [s for s in range(grid.n_states) if grid.cell(s)[1] in (0, grid.shape[1] - 1)]
    inner = np.mean([np.mean(np.delete(e.policy.q, ends, axis=0) == 0) for e in eg.epochs]) * 100
    t = ComparisonTable("Figure 4.3.3: % of Q values still zero (ε-greedy, physics)", unit="%", digits=1,
                        notes=["Figure: `caravan/fig_4_3_3_q_zero.png`. The thesis shows the curve only. "
                               f"The {len(ends)} cells beyond the jack-knife limit "
                               f"({100 * len(ends) / grid.n_states:.0f} % of Q) are never a decision state, "
                               "so their Q stays 0 by construction."])
    t.add("after episode 1", "mean over epochs", None, float(zero[0]))
    t.add("after the last episode", "mean over epochs", "> 0 (some Q stay zero)", float(zero[-1]),
          verdict=bool(0 < zero[-1] < zero[0]))
    t.add("after the last episode, cells inside the limit only", "mean over epochs", None, float(inner))
    return t


def figure_4_3_4(rig, exp, epoch: X.Epoch) -> ComparisonTable:
    """Successive (φ, Ψ) from the start nearest the learning start."""
    checked = pipeline.check(rig, exp, epoch.policy.controller(), "physics", keep=True)
    k = pipeline._phase_start(checked.starts, exp, None)
    traj = checked.runs[k].trajectory
    phi = [dict((n, v) for n, v, _ in s.state)["φ"] for s in traj]
    psi = [dict((n, v) for n, v, _ in s.state)["Ψ"] for s in traj]
    t = ComparisonTable(f"Figure 4.3.4: successive (φ, Ψ) from s0 = {checked.starts[k].thesis}", unit="°",
                        digits=1, notes=["Figure: `caravan/fig_4_3_4_phase.png`. The thesis's φ reached 19° "
                                         "past its 15° lock; ours is clamped to the lock."])
    t.add("Ψ min", "one run", -1.8, min(psi), note="a range, not a target")
    t.add("Ψ max", "one run", 5.5, max(psi), note="ours settles near Ψ = 0 instead of swinging")
    inside = max(map(abs, psi)) < rig.jackknife
    t.add("|Ψ| < limit at every step", "", "yes", "yes" if inside else "no", verdict=inside)
    t.add("φ max", "one run", 19.0, max(phi), verdict=max(phi) <= rig.lock, note="ours never past the lock")
    t.add("steps without jack-knife", "", 100, checked.runs[k].length, tolerance=0)
    return t


def appendix_2(ctx: RunContext) -> list[ComparisonTable]:
    """The rigid bodies and the move-then-turn model against the ODE (A2.5.1) and its closed form."""
    import math

    from sim.angles import wrap
    from sim.caravan.kinematic import KinematicRig, exact_psi, integrate_psi
    from sim.caravan.physics import CaravanRig

    rig, _ = pipeline.setup(EXPERIMENT)
    t = ComparisonTable("Appendix 2: Ψ of the models against (A2.5.1), 150 reversing steps at constant φ",
                        unit="°", digits=4, notes=[
                            "Worst |Ψ − Ψ_ODE| over the run, from Ψ = 2°; (A2.5.1) by RK4 at 1 ms. The "
                            "move-then-turn row stops when |Ψ_ODE| reaches 15°. The closed form (A2.7.1) "
                            "uses C = −(q/L)·sin φ (the thesis prints −q·sin φ)."])
    for phi_deg in (-15, -5, 0, 5, 15):
        phi, psi0 = math.radians(phi_deg), math.radians(2.0)
        worst = {"physics": 0.0, "kinematic": 0.0, "closed form": 0.0}
        models: dict[str, CaravanRig | KinematicRig] = {"physics": CaravanRig(rig),
                                                        "kinematic": KinematicRig(rig)}
        for m in models.values():
            m.reset(phi, psi0)
        ref, inside = psi0, True
        for k in range(1, 151):
            ref = integrate_psi(rig, ref, phi, rig.dt)
            inside = inside and abs(math.degrees(ref)) < 15
            for name, m in models.items():
                m.step(phi)
                if name == "physics" or inside:
                    worst[name] = max(worst[name], abs(math.degrees(wrap(m.psi - ref))))
            if inside:
                exact = exact_psi(rig, psi0, phi, k * rig.dt)
                worst["closed form"] = max(worst["closed form"], abs(math.degrees(wrap(exact - ref))))
        t.add("rigid bodies (pymunk)", f"φ = {phi_deg}°, {rig.substeps} substeps", 0.0, worst["physics"],
              tolerance=0.5)
        t.add("move-then-turn (4.3.1–4.3.4)", f"φ = {phi_deg}°, |Ψ| < 15°", 0.0, worst["kinematic"],
              tolerance=0.5)
        t.add("closed form (A2.7.1)", f"φ = {phi_deg}°, |Ψ| < 15°", 0.0, worst["closed form"], tolerance=1e-6)
    return [t]


def bench(quick: bool) -> list[BenchRow]:
    """Decision steps per second: physics env, bare rig, raw ``space.step``; the kinematic env."""
    from sim.caravan.env import CaravanEnv

    rig, exp = pipeline.setup(EXPERIMENT)
    n = 3000 if quick else 30000
    env = CaravanEnv(rig, nudges=exp.actions)
    kin = CaravanEnv(rig, model="kinematic", nudges=exp.actions)
    tyre = CaravanEnv(rig, model="tyre", nudges=exp.actions)
    space = env.rig.space  # type: ignore[union-attr]
    raw = _rate(lambda: [space.step(rig.substep_dt) for _ in range(rig.substeps)], n)
    rows = [BenchRow("caravan rig.step (physics, cffi loop)", _rate(lambda: env.rig.step(0.05), n), "steps/s",
                     f"raw space.step × {rig.substeps}", raw, "ratio ≥ 0.25", None),
            BenchRow("caravan env.step (physics, no snapshot)", _env_rate(env, n, False), "steps/s",
                     f"raw space.step × {rig.substeps}", raw, "ratio ≥ 0.15", None),
            BenchRow("caravan env.step (physics, snapshot)", _env_rate(env, n, True), "steps/s",
                     f"raw space.step × {rig.substeps}", raw, "", None),
            BenchRow("caravan env.step (kinematic, no snapshot)", _env_rate(kin, n, False), "steps/s",
                     f"raw space.step × {rig.substeps}", raw, "", None)]
    physics_rate = rows[1].value
    rows.append(BenchRow("caravan env.step (tyre, no snapshot)", _env_rate(tyre, n, False), "steps/s",
                         "physics env.step, no snapshot", physics_rate,
                         "ratio ≥ 0.5 (a tyre step at most 2× a physics step)", None))
    rows = [BenchRow(r.name, r.value, r.unit, r.baseline, r.baseline_value, r.target,
                     None if not r.target else r.ratio >= float(r.target.split("≥")[1].split()[0]))
            for r in rows]
    epochs = 2 if quick else exp.epochs
    start = time.perf_counter()
    X.learn(rig, exp, seed=2026, epochs=epochs)
    took = (time.perf_counter() - start) * exp.epochs / epochs
    scaled = ", scaled from 2 epochs" if quick else ""
    rows.append(BenchRow(f"caravan learn defaults (15 × 100 × ≤150, physics{scaled})", took, "s",
                         "thesis (Octave, i5)", 480.0, "< 60 s", took < 60))
    start = time.perf_counter()
    X.learn(rig, exp, seed=2026, epochs=epochs, model="tyre")
    took = (time.perf_counter() - start) * exp.epochs / epochs
    rows.append(BenchRow(f"caravan learn defaults on tyre (15 × 100 × ≤150{scaled})", took, "s",
                         "thesis (Octave, i5)", 480.0, "< 30 s", took < 30))
    return rows


def _rate(fn, n: int) -> float:
    fn()
    start = time.perf_counter()
    for _ in range(n):
        fn()
    return n / (time.perf_counter() - start)


def _env_rate(env, n: int, record: bool) -> float:
    env.reset(options={"start": (0.0, 0.0), "record": record})
    actions = [1, 2] * (n // 2 + 1)
    start = time.perf_counter()
    for k in range(n):
        if any(env.step(actions[k])[2:4]):
            env.reset(options={"start": (0.0, 0.0), "record": record})
    return n / (time.perf_counter() - start)


def demo(ctx: RunContext) -> list[Path]:
    """A short learn + validate on physics (``caravan_demo.toml``) with films and figures."""
    rig, exp = pipeline.setup(DEMO_EXPERIMENT)
    out_dir = Path(ctx.out) / "caravan-demo"
    outcome = pipeline.learn(rig, exp, seed=ctx.seed, out_dir=out_dir, validation_films=("mp4", "gif"))
    pipeline.finish(outcome, out_dir, f"caravan demo (seed {ctx.seed})")
    return outcome.paths
