"""The hand-crafted policies run on the physics (thesis 5.5, Figures 5.5.1–5.5.3)."""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

from learners.aggregation import Grid
from learners.episodes import ValidationRun, validate
from sim.race.env import RaceEnv
from sim.race.experiment import Validation, make_env, run_validation
from sim.race.handcrafted import TablePolicy, linear_policy, race_grid, reference_actions
from sim.race.spec import RaceExperimentSpec
from sim.race.starts import experiment_grid
from sim.track.track import Track

FIG_5_5_1_NUDGES = (6.0, 9.0, 12.0, 15.0, 18.0)  # Δα* [°]
FIG_5_5_1_SPEED = 0.7  # V [m/s] of the 5.5 listing
FIG_5_5_1_CELLS = (9, 6)  # (Nd, Nv) fine aggregation of 5.5
FIG_5_5_1_START_CELL = 2  # D_3 of 9 (d ≈ 0.14 m): 6° turns too late, 9° and 12° pass the first kerb
FIG_5_5_2_CELLS = (0, 1, 2, 3)  # D_1 … D_4 of the coarse aggregation
START_S, START_ANGLE = 0.01, 50.0  # the 5.5 listing: p0 = [Dmid(Di) + 6.0, 0.01], α0 = 50°


@dataclass
class Handcrafted:
    """Results of the three hand-crafted experiments."""

    linear: list[tuple[float, ValidationRun]]  # Fig. 5.5.1: (Δα*, run)
    reference: list[ValidationRun]  # Fig. 5.5.2: four starts
    validation: Validation  # Fig. 5.5.3: every midpoint
    env: RaceEnv
    grid: Grid  # the coarse aggregation of Table 5.5.2


def linear_runs(spec: RaceExperimentSpec, track: Track) -> list[tuple[float, ValidationRun]]:
    """(5.5.1) with Δα* ∈ {6, 9, 12, 15, 18}° on the fine aggregation at V = 0.7 (Fig. 5.5.1)."""
    fine = replace(spec, speed=FIG_5_5_1_SPEED)
    grid = race_grid(track.width, FIG_5_5_1_SPEED, *FIG_5_5_1_CELLS)
    d = grid.axis_midpoints(0)[FIG_5_5_1_START_CELL]
    out = []
    for nudge in FIG_5_5_1_NUDGES:
        policy, values = linear_policy(grid, max_nudge=nudge)
        env = RaceEnv(track, fine.car_settings(), actions=values, max_steps=2 * fine.step_limit(track.length))
        start = {"s": START_S, "d": d, "angle": START_ANGLE}
        out.append((nudge, validate(env, policy, starts=[start], max_steps=env.max_steps)[0]))
    return out


def reference_runs(spec: RaceExperimentSpec, track: Track) -> tuple[list[ValidationRun], Validation, RaceEnv]:
    """Table 5.5.2's policy from four D_i (Fig. 5.5.2) and from every midpoint (Fig. 5.5.3)."""
    grid = experiment_grid(spec, track)
    env = make_env(spec, track, grid)
    policy = TablePolicy(grid, reference_actions(env.actions))
    dm = grid.axis_midpoints(0)
    starts = [{"s": START_S, "d": dm[i], "angle": START_ANGLE} for i in FIG_5_5_2_CELLS]
    four = validate(env, policy, starts=starts, max_steps=env.max_steps)
    return four, run_validation(spec, env, grid, policy), env


def run_handcrafted(spec: RaceExperimentSpec, track: Track) -> Handcrafted:
    """All of 5.5 on ``track``."""
    four, validation, env = reference_runs(spec, track)
    return Handcrafted(linear_runs(spec, track), four, validation, env, experiment_grid(spec, track))


def write_handcrafted(out: Path, result: Handcrafted) -> list[Path]:
    """Figures 5.5.1–5.5.3 and Tables 5.5.1–5.5.2 (Markdown)."""
    from sim.atomic import write_text
    from sim.race.outputs import (
        FIG_5_5_1,
        FIG_5_5_2,
        FIG_5_5_3,
        VALIDATION,
        lengths_heatmap,
        trajectories,
        validation_markdown,
    )

    out.mkdir(parents=True, exist_ok=True)
    scene = result.env.scene()
    fig1 = [(f"Δα* = {n:g}°: {r.outcome} ({r.length} steps)", r.trajectory) for n, r in result.linear]
    fig2 = [(f"d = {r.start['d']:.2f}: {r.outcome} ({r.length} steps)", r.trajectory)
            for r in result.reference]
    grid = result.grid
    return [
        trajectories(scene, fig1, out / FIG_5_5_1,
                     "Fig. 5.5.1 — linear policy (5.5.1), V = 0.7, Δt = 0.1, Nd = 9, Nv = 6"),
        trajectories(scene, fig2, out / FIG_5_5_2,
                     "Fig. 5.5.2 — reference policy (Table 5.5.2), four starts"),
        lengths_heatmap(grid, result.validation.runs, out / FIG_5_5_3,
                        f"Fig. 5.5.3 — reference policy finishing lengths: {result.validation.share}"),
        *(write_text(out / name, text) for name, text in handcrafted_markdown(result).items()),
        write_text(out / VALIDATION, validation_markdown(result.validation)),
    ]


def handcrafted_markdown(result: Handcrafted) -> dict[str, str]:
    """File name → Markdown: Table 5.5.1 with Fig. 5.5.1's runs, and Table 5.5.2."""
    from sim.race.handcrafted import REFERENCE_SIGNS, linear_table
    from sim.race.outputs import TABLE_5_5_1, TABLE_5_5_2
    from sim.report import markdown_grid

    printed = race_grid(3.0, 6.0, 9, 6)  # the table's printed ranges d ∈ [0, 3], v ∈ [−6, 6]
    table = linear_table(printed, max_nudge=9.0)
    d, v = printed.axis_midpoints(0), printed.axis_midpoints(1)
    t1 = markdown_grid("Table 5.5.1 — Δα^π(D_i, V_i) of (5.5.1), Δα* = 9°", [f"{x:.2f}" for x in d],
                       [f"{x:g}" for x in v], [[f"{x:.1f}" for x in row] for row in table], "D \\ V")
    nudge = max(abs(a) for a in result.env.actions)
    cells = [[f"{s * nudge:+.0f}" if s else "0" for s in row] for row in REFERENCE_SIGNS]
    grid = result.grid
    t2 = markdown_grid("Table 5.5.2 — reference policy (thesis prints ±21°; the nudges here are "
                       f"±{nudge:g}°)", [f"{x:.2f}" for x in grid.axis_midpoints(0)],
                       [f"{x:+.1f}" for x in grid.axis_midpoints(1)], cells, "D \\ V")
    runs = "\n".join(f"- Fig. 5.5.1, Δα* = {n:g}°: {r.outcome} after {r.length} steps"
                     for n, r in result.linear)
    return {TABLE_5_5_1: "\n".join([t1, "### Runs", runs]) + "\n", TABLE_5_5_2: t2}
