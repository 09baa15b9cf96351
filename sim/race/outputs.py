"""Files of ``steer race``: figures, tables, animations and records (thesis Figs 5.5.1–5.7.4).

Every writer takes plain results (snapshots, arrays, policies) and a folder; nothing here runs
the physics.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from learners.aggregation import Grid
from learners.episodes import ValidationRun
from sim.atomic import write_text
from sim.race.experiment import TIES, LearningRun, Validation, thesis_index
from sim.race.feasibility import SEARCH, TESTS
from sim.race.tables import by_v_rows, labels, learnt_cells, p21_markdown, policy_markdown, summary_markdown
from sim.report import run_dt, table_lines
from sim.snapshot import Scene, Snapshot

# Output names, one scheme for both vehicles (the caravan's): fig_<thesis number>_<what>.png,
# table_<thesis number>_<what>.md / .png; a run's other files are named by what they hold.
FIG_5_5_1 = "fig_5_5_1_linear_policy.png"
FIG_5_5_2 = "fig_5_5_2_reference_policy.png"
FIG_5_5_3 = "fig_5_5_3_finish_length.png"
TABLE_5_5_1 = "table_5_5_1_linear_policy.md"
TABLE_5_5_2 = "table_5_5_2_reference_policy.md"
FIG_5_7_1 = "fig_5_7_1_learning_paths.png"
FIG_5_7_2 = "fig_5_7_2_episode_length.png"
TABLE_5_7_1 = "table_5_7_1_p21"  # .md and .png
TABLE_5_7_2 = "table_5_7_2_policy"  # .md and .png
TABLE_5_8_3 = "table_5_8_3_convergence.md"
FIG_5_7_3 = "fig_5_7_3_validation.png"
FIG_5_7_4 = "fig_5_7_4_finish_length.png"
VALIDATION = "validation.md"
FILM_EPISODES = 24  # episodes shown in the learning film (first, last, turning points, evenly spaced)
RULE_NAMES = {"egreedy": "ε-greedy", "ucb": "UCB", "eta-ucb": "η-UCB"}
FALLBACK_GIF: dict[str, Any] = {"size": (480, 360), "max_frames": 240}  # [px]; at 30/s, as the caravan GIFs
VALIDATION_SIZE = (1280, 960)  # [px] the MP4 of the 25 starts side by side: tiles wide enough to see the car


def xy(snaps: Sequence[Snapshot]) -> tuple[list[float], list[float]]:
    """The car's path in a run."""
    return [s.poses[0].x for s in snaps], [s.poses[0].y for s in snaps]


def trajectories(scene: Scene, runs: Sequence[tuple[str, Sequence[Snapshot]]], path: Path,
                 title: str) -> Path:
    """Car paths over the track (Figs 5.5.1, 5.5.2, 5.7.3)."""
    from sim.figures.learning import trajectories_plot

    return trajectories_plot(scene, [(label, *xy(s)) for label, s in runs], path, title=title)


INFEASIBLE_LEGEND = ("start N*: infeasible, no car this fast turns in time from there (turning-radius test, "
                     "5.7.1); at a run's end, green frame: finish, red frame: off track")
SEARCH_LEGEND = ("start N*: infeasible, no sequence of the actions avoids the first kerb on tyre (action "
                 "search); at a run's end, green frame: finish, red frame: off track")


def infeasible_legend(validation: Validation) -> str:
    """The films' legend for the feasibility test this validation used."""
    return SEARCH_LEGEND if validation.test_short == TESTS[SEARCH][1] else INFEASIBLE_LEGEND
D_WORDS = "distance to left kerb d [m]"
V_WORDS = "speed away from left kerb v [m/s]"


def mean_text(validation: Validation, dt: float | None) -> str:
    """``"69.0 steps (6.9 s)"``: the mean finishing length, with seconds at ``dt`` [s] per step."""
    mean = validation.mean_length
    return validation.mean_text + (f" ({mean * dt:.1f} s)" if dt and mean == mean else "")


def start_label(k: int, run: ValidationRun, feasible: bool = True, dt: float | None = None) -> str:
    """``"start 3: finish (56 steps, 5.6 s)"``; ``"start 1*: off track (step 12, 1.2 s)"`` if infeasible.

    ``k``: the start's place (from 0) in the thesis's order of the (D_i, V_j) midpoints; ``dt``
    [s] per step (default: read from the run's snapshots).
    """
    dt = dt or run_dt(run)
    name = f"start {k + 1}{'' if feasible else '*'}"
    seconds = f", {run.length * dt:.1f} s" if dt else ""
    if run.outcome == "finish":
        return f"{name}: finish ({run.length} steps{seconds})"
    return f"{name}: {run.outcome} (step {run.length}{seconds})"


def validation_runs(validation: Validation) -> list[tuple[str, list[Snapshot]]]:
    """(label, snapshots) per start (:func:`start_label`)."""
    return [(start_label(state, run, feas.feasible), list(run.trajectory))
            for state, (run, feas) in enumerate(zip(validation.runs, validation.feasible, strict=True))]


def lengths_heatmap(grid: Grid, runs: Sequence[ValidationRun], path: Path, title: str) -> Path:
    """Finishing trajectory length from every state midpoint, rows V descending (Fig. 5.5.3, 5.7.4).

    A start that does not finish shows "—".
    """
    from sim.figures.learning import grid_heatmap

    # validation starts are in the thesis order (d fastest); the grid is row-major (d, v)
    lengths = np.full(grid.n_states, np.nan)
    for state in range(grid.n_states):
        run = runs[thesis_index(grid, state) - 1]
        if run.outcome == "finish":
            lengths[state] = run.length
    table = by_v_rows(grid, lengths, descending=True)
    return grid_heatmap(table, path, row_labels=labels(grid.axis_midpoints(1))[::-1],
                        col_labels=labels(grid.axis_midpoints(0)), title=title, fmt="{:.0f}",
                        vmin=None, vmax=None, xlabel=f"start: {D_WORDS}", ylabel=f"start: {V_WORDS}",
                        legend="steps to the finish line (— : did not finish)")


def write_learning(out: Path, learnt: LearningRun, validation: Validation, *,
                   video: str = "mp4") -> list[Path]:
    """Everything ``steer race learn`` writes (Figs 5.7.1–5.7.4, Tables 5.7.1, 5.7.2, 5.8.3).

    ``video``: ``mp4``, ``gif``, ``mp4+gif`` (the demo's: both films in both, as the caravan's) or ``none``.
    """
    from sim.figures.learning import grid_heatmap, learning_curve, policy_table
    from sim.record import save_record
    from sim.render import animate_learning, animate_validation, overlay_still, sample_episodes

    out.mkdir(parents=True, exist_ok=True)
    rule = RULE_NAMES[learnt.spec.rule]
    scene, grid, record = learnt.env.scene(), learnt.grid, learnt.record
    episodes = sorted(record.trajectories.items())
    written = [learnt.policy.with_ties(TIES).save(out / "policy.json")]  # runners tie as validation did
    written.append(overlay_still(scene, episodes, out / FIG_5_7_1,
                                 title=f"Fig. 5.7.1 — {record.episodes} {rule} learning trajectories"))
    written.append(learning_curve(record.lengths, out / FIG_5_7_2,
                                  title=f"Fig. 5.7.2 — trajectory length per episode ({rule})"))
    d_labels, v_labels = labels(grid.axis_midpoints(0)), labels(grid.axis_midpoints(1))
    written.append(grid_heatmap(by_v_rows(grid, learnt.p21, descending=True), out / f"{TABLE_5_7_1}.png",
                                row_labels=v_labels[::-1], col_labels=d_labels, fmt="{:.3f}",
                                title=f"Table 5.7.1 — how sure of its best action, P21 per state ({rule})",
                                xlabel=D_WORDS, ylabel=V_WORDS,
                                legend="P21: 0.5 a coin toss, 1 certain (see the glossary)"))
    cells, _ = learnt_cells(learnt.policy)
    written.append(policy_table(cells[::-1], out / f"{TABLE_5_7_2}.png", row_labels=v_labels[::-1],
                                col_labels=d_labels,
                                title=f"Table 5.7.2 — learnt policy ({rule}; R: not Table 5.5.2)",
                                xlabel=D_WORDS, ylabel=V_WORDS,
                                legend="each cell: the expected heading nudge [°] the policy takes there; "
                                       "R: differs from the reference policy of Table 5.5.2"))
    runs = validation_runs(validation)
    written.append(trajectories(scene, runs, out / FIG_5_7_3,
                                f"Fig. 5.7.3 — validation of the {rule} policy: {validation.share}"))
    written.append(lengths_heatmap(grid, validation.runs, out / FIG_5_7_4,
                                   f"Fig. 5.7.4 — finishing length per start ({rule})"))
    written += [write_text(out / name, text) for name, text in learning_markdown(learnt, validation).items()]
    # the film and its record hold the episodes worth watching; the still above holds them all
    watched = [(ep, record.trajectories[ep]) for ep in sample_episodes(list(record.lengths), k=FILM_EPISODES)
               if ep in record.trajectories]
    meta = {"rule": learnt.spec.rule, "track": learnt.track.name, "share": validation.share,
            "lengths": [int(x) for x in record.lengths]}
    # labels carry the 0-based episode index, as meta["lengths"] and the caravan's records do
    written.append(save_record(out / "learning.record.json.gz", "learning", scene,
                               [(f"episode {ep}", snaps) for ep, snaps in watched], meta))
    written.append(save_record(out / "validation.record.json.gz", "validation", scene, runs,
                               {**meta, "legend": infeasible_legend(validation)}))
    formats = () if video == "none" else tuple(video.split("+"))
    for fmt in formats:  # a GIF beside an MP4 is its small fallback, as the caravan's (FALLBACK_GIF)
        look: dict[str, Any] = FALLBACK_GIF if fmt == "gif" and len(formats) > 1 else {}
        written.append(animate_learning(scene, watched, out / f"learning.{fmt}", lengths=record.lengths,
                                        title=f"{rule} learning (cf. Fig. 5.7.1)", **look))
        sized = {"size": (640, 480) if look else VALIDATION_SIZE}  # 25 side-by-side views, legible
        written.append(animate_validation(scene, runs, out / f"validation.{fmt}",
                                          title=film_title(validation),
                                          legend=infeasible_legend(validation),
                                          **{**look, **sized}))
    return written


def film_title(validation: Validation) -> str:
    """``validation: 21 of 21 feasible finished (25 starts)``: a validation film's title."""
    return (f"validation: {validation.feasible_finished} of {validation.n_feasible} feasible finished "
            f"({len(validation.runs)} starts)")


def learning_markdown(learnt: LearningRun, validation: Validation) -> dict[str, str]:
    """File name → Markdown: Tables 5.7.1, 5.7.2 and 5.8.3 and the validation of one run."""
    rule = RULE_NAMES[learnt.spec.rule]
    policy_text, _ = policy_markdown(learnt.policy, f"Table 5.7.2 — output policy ({rule})")
    summary = summary_markdown([(learnt.spec.rule, learnt.summary, learnt.record.episodes)],
                               "Table 5.8.3 — aggregate convergence")
    on = f"{rule} on {learnt.track.name}"
    p21 = (p21_markdown(learnt.grid, learnt.p21, f"Table 5.7.1 — P21 per state ({on})")
           + f"\nP21 > 0.95 in {learnt.summary.converged}/{learnt.grid.n_states} states.\n")
    return {f"{TABLE_5_7_1}.md": p21, f"{TABLE_5_7_2}.md": policy_text, TABLE_5_8_3: summary,
            VALIDATION: validation_markdown(validation, learnt.spec.dt)}


def validation_markdown(validation: Validation, dt: float | None = None) -> str:
    """One line per start, the share finishing and a key to the columns; ``dt`` [s] per step."""
    dt = dt or next((d for d in map(run_dt, validation.runs) if d), None)
    lines = ["### Validation from every (D_i, V_j) midpoint", "",
             f"finished {validation.share}, mean finishing length {mean_text(validation, dt)}; "
             f"infeasible by the {validation.test}: start {validation.infeasible or 'none'}; "
             f"did not finish: start {validation.failed or 'none'}", ""]
    rows = [[f"{i + 1}", f"{run.start['d']:.2f}", f"{run.start['v']:+.1f}", run.outcome, f"{run.length}",
             f"{run.length * dt:.1f}" if dt else "—", "yes" if feas.feasible else "no"]
            for i, (run, feas) in enumerate(zip(validation.runs, validation.feasible, strict=True))]
    head = ["start", "start d [m]", "start v [m/s]", "outcome", "steps", "time [s]", "feasible"]
    key = ("Columns — start: the start's number (as in the films and the page), in the thesis's order; "
           "start d, v: the cell midpoint it starts from (d the distance to the left kerb, v the speed away "
           "from it); "
           "outcome: finish, off track (hit a kerb) or truncated (out of steps); steps: decision steps "
           f"driven{f' (Δt = {dt:g} s each)' if dt else ''}; time: those steps in seconds; feasible: whether "
           + ("the turning-radius test (5.7.1) says a car this fast can avoid the kerb from there."
              if validation.test_short != TESTS[SEARCH][1] else
              "some sequence of the actions avoids the first kerb on tyre (the tyre model's action search)."))
    return "\n".join([*lines, *table_lines(head, rows), "", key]) + "\n"
