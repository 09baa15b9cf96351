"""Pictures, films and records of caravan runs (Figures 4.3.2–4.3.4, animations, sim.record files).

Only plumbing: the numbers come from :mod:`sim.caravan.experiment`; matplotlib lives in
:mod:`sim.figures`, pygame in :mod:`sim.render` (both imported lazily here).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from learners.episodes import ValidationRun
from sim.caravan.experiment import FAILURES, Epoch, LearningRun, Start
from sim.snapshot import Scene, Snapshot

FILM_SIZE = {"mp4": (640, 480), "gif": (480, 360)}  # [px]
GRID_SIZE = (720, 540)  # [px] the 36 validation runs side by side, either format: legible tiles
FILM_FRAMES = {"mp4": 600, "gif": 240}  # at most, at 30 frames/s


def learning_figures(learned: LearningRun, epoch: Epoch, out: Path) -> list[Path]:
    """Figure 4.3.2 (episode length), 4.3.3 (% Q still zero), P21 per state, Table 4.3.2 as PNG."""
    from sim.figures.learning import grid_heatmap, learning_curve, policy_table, share_curve

    model, rule = learned.model, learned.rule
    n = len(learned.epochs)
    paths = [
        learning_curve(learned.lengths(), out / "fig_4_3_2_episode_length.png",
                       title=f"Figure 4.3.2: mean episode length over {n} epochs ({rule}, {model})"),
        share_curve(learned.q_zero(), out / "fig_4_3_3_q_zero.png", percent=False,
                    title=f"Figure 4.3.3: % of Q values still zero ({rule}, {model})",
                    ylabel="Q values still zero [%]"),
    ]
    from sim.caravan.tables import grid_labels, policy_grid, top_down

    grid = epoch.policy.grid
    rows = [f"{v:g}" for v in grid.axis_midpoints(0)][::-1]  # the largest φ on top, as every table
    _, cols = grid_labels(epoch.policy)
    paths.append(grid_heatmap(top_down(epoch.p21.reshape(grid.shape)), out / "p21_per_state.png",
                              row_labels=rows, col_labels=cols,
                              title=f"How sure of its best action, P21 per state, epoch {epoch.index}",
                              xlabel="hitch angle Ψ [°]", ylabel="steering angle φ, cell midpoint [°]",
                              legend="P21: 0.5 a coin toss, 1 certain (see the glossary)"))
    labels = [[f"{v:+g}" for v in row] for row in top_down(policy_grid(epoch.policy))]
    paths.append(policy_table(labels, out / "table_4_3_2_policy.png", row_labels=rows, col_labels=cols,
                              title=f"Table 4.3.2: learnt steering nudge Δφ [°], epoch {epoch.index}",
                              xlabel="hitch angle Ψ [°]", ylabel="steering angle φ, cell midpoint [°]",
                              legend="each cell: the nudge to the steering the policy takes there [°]; "
                                     "blue: towards −, red: towards +"))
    return paths


def learning_films(scene: Scene, epoch: Epoch, out: Path, formats: Sequence[str] = ("mp4", "gif"),
                   title: str = "") -> list[Path]:
    """Films of the recorded episodes of ``epoch`` (drawn over one another) and their record."""
    from sim.record import save_record
    from sim.render import animate_learning

    episodes = sorted(epoch.record.trajectories.items())
    lengths = epoch.record.lengths.tolist()
    paths = []
    for fmt in formats:
        paths.append(animate_learning(scene, episodes, out / f"learning.{fmt}", lengths=lengths, title=title,
                                      size=FILM_SIZE[fmt], max_frames=FILM_FRAMES[fmt]))
    runs = [(f"episode {ep}", snaps) for ep, snaps in episodes]
    paths.append(save_record(out / "learning.record.json.gz", "learning", scene, runs,
                             {"task": "caravan", "epoch": epoch.index, "lengths": lengths}))
    return paths


def run_label(k: int, start: Start, run: ValidationRun, dt: float | None = None) -> str:
    """``"start 29 (φ 4°, Ψ 2°): 100 steps (10.0 s)"`` or ``": jack-knife (step 18, 1.8 s, Ψ +7.2°)"``.

    ``k``: the start's place in :func:`sim.caravan.experiment.starts_of` (from 0); ``dt`` [s] per
    step (default: read from the run's snapshots).
    """
    from sim.caravan.tables import start_name
    from sim.report import run_dt

    head = f"{start_name(k)} (φ {start.phi:g}°, Ψ {start.psi:g}°)".replace("-", "−")
    dt = dt or run_dt(run)
    seconds = f"{run.length * dt:.1f} s" if dt else ""
    if run.outcome in FAILURES:
        psi = f"Ψ {run.final_obs[1]:+.1f}°".replace("-", "−")
        return f"{head}: {run.outcome} ({', '.join(t for t in (f'step {run.length}', seconds, psi) if t)})"
    return f"{head}: {run.length} steps" + (f" ({seconds})" if seconds else "")


def validation_media(scene: Scene, starts: Sequence[Start], runs: Sequence[ValidationRun], out: Path,
                     *, layout: str = "grid", formats: Sequence[str] = ("mp4", "gif"),
                     title: str = "") -> list[Path]:
    """Film of every validation run (grid of small views or one after another) and its record."""
    from sim.record import save_record
    from sim.render import animate_validation

    labelled: list[tuple[str, list[Snapshot]]] = [(run_label(k, s, r), r.trajectory)
                                                  for k, (s, r) in enumerate(zip(starts, runs, strict=True))]
    size = {fmt: GRID_SIZE if layout == "grid" else FILM_SIZE[fmt] for fmt in formats}
    paths = [animate_validation(scene, labelled, out / f"validation.{fmt}", layout=layout, title=title,
                                size=size[fmt], max_frames=FILM_FRAMES[fmt], legend=VALIDATION_LEGEND)
             for fmt in formats]
    paths.append(save_record(out / "validation.record.json.gz", "validation", scene, labelled,
                             {"task": "caravan", "legend": VALIDATION_LEGEND}))
    return paths


VALIDATION_LEGEND = ("each view: one start (steering angle φ, hitch angle Ψ); at its end, grey frame: no "
                     "jack-knife in the validation steps, red frame: jack-knife")


def phase_figure(start: Start, run: ValidationRun, out: Path, extra: Sequence[tuple[str, ValidationRun]] = (),
                 number: int = 0) -> Path:
    """Figure 4.3.4: successive (φ, Ψ) of a validation run (and optional others, e.g. the LQR).

    ``number``: the start's number (:func:`sim.caravan.tables.start_name`; 0: named by s0 alone).
    """
    from sim.figures.learning import phase_plot

    def series(label: str, r: ValidationRun) -> tuple[str, list[float], list[float]]:
        pts = np.array([[dict((n, v) for n, v, _ in s.state)[k] for k in ("φ", "Ψ")] for s in r.trajectory])
        return label, pts[:, 0].tolist(), pts[:, 1].tolist()

    items = [series(f"policy from ({start.phi:g}°, {start.psi:g}°)", run)]
    items += [series(label, r) for label, r in extra]
    which = f"start {number} (thesis s0 = {start.thesis})" if number else f"s0 = {start.thesis}"
    return phase_plot(items, out / "fig_4_3_4_phase.png", xlabel="steering angle φ [°]",
                      ylabel="hitch angle Ψ [°]", title=f"Figure 4.3.4: successive (φ, Ψ) from {which}")
