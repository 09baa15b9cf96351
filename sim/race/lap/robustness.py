"""``steer race robustness --task lap [TRACK]``: one learnt lap policy driven at each tyre grip μ.

A designer's question after a lap run: does the car that laps at μ = 0.9 still lap in the wet,
and how far off the limit is it there? The policy is learnt once, at the experiment's μ, from
one seed (:func:`sim.race.lap.experiment.learn`); its greedy table is then validated from the
experiment's grid of starts in every grip cell. A cell at μ is the experiment with ``mu = μ``:
the tyres' friction, the QSS limits (centre line and racing line, :func:`limits` at μ) and the
env's collision substeps (from μ's top limit speed) are μ's; the table and its cells are the
learnt ones. Learning and each cell are executor tasks (in process, processes or Ray) that
return plain arrays, so the bytes are the same however they run.

The aids of the assisted interface read the cell's μ (a game's AI knows the surface it drives
on); the learnt pace per station is held. Per cell: starts lapped of the grid's feasible starts
at μ (:func:`~sim.race.lap.experiment.split_starts`), crashes by reason, the median flying lap [s] and
its ratio to μ's centre-line limit T_c(μ) and racing-line limit T_r(μ), the slowest lap. A cell
is *clean* when every start laps; it is *within* the ratio when it is clean and its slowest
lap ≤ 1.20 · T_c(μ) (the issue's acceptance for one seed, per cell).
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from sim import atomic
from sim.race.lap.car import CarSpec
from sim.race.lap.env import FINISH
from sim.race.lap.experiment import (
    learn,
    limits,
    make_env,
    make_grid,
    split_starts,
    validate,
    validation_starts,
)
from sim.race.lap.pipeline import OUTCOMES
from sim.race.lap.spec import LapExperimentSpec
from sim.report import Verdict, table_lines
from sim.tasks.store import Runner
from sim.track.track import Track

GRIPS = (0.5, 0.7, 0.9, 1.1)  # μ [-]: wet, damp, dry asphalt, sticky
RATIO = 1.20  # a clean cell is within when its slowest lap ≤ RATIO × its centre-line limit
NAMES = (*OUTCOMES, "other")  # outcome codes of the task arrays

LearnArg = tuple[LapExperimentSpec, Track, CarSpec]
CellArg = tuple[LapExperimentSpec, Track, CarSpec, np.ndarray, float]


def learn_task(arg: LearnArg, seed: Any) -> dict[str, np.ndarray]:
    """Task: learn at the experiment's μ from ``seed``; the greedy table, episodes and rounds."""
    spec, track, car = arg
    lim = limits(car, track, spec.mu)
    learnt = learn(spec, track, make_env(spec, track, car, lim), seed, lim=lim)
    return {"table": np.asarray(learnt.table, dtype=np.int64), "episodes": np.array(learnt.episodes),
            "rounds": np.array(learnt.rounds)}


def cell_task(arg: CellArg, _seed: Any) -> dict[str, np.ndarray]:
    """Task: the greedy ``table`` from every start at grip μ; lap times, outcome codes, both limits [s]."""
    spec, track, car, table, mu = arg
    at = replace(spec, mu=mu)
    lim = limits(car, track, mu)
    env = make_env(at, track, car, lim)
    feasible = split_starts(validation_starts(at, track), lim)[0]
    runs = validate(env, make_grid(at, track), table, feasible)
    return {
        "lap_times": np.array([r.lap_time for r in runs], dtype=float),
        "outcomes": np.array([OUTCOMES.index(r.outcome) if r.outcome in OUTCOMES else len(OUTCOMES)
                              for r in runs], dtype=np.int64),
        "limits": np.array([lim.centre.time, lim.racing.time], dtype=float),
    }


@dataclass(frozen=True)
class Cell:
    """One grip cell's validation: each start's flying lap [s] (nan: none) and outcome, μ's limits [s]."""

    mu: float
    lap_times: np.ndarray
    outcomes: tuple[str, ...]
    centre: float  # T_c(μ): the QSS limit on the centre line [s]
    racing: float  # T_r(μ): on the minimum-curvature racing line [s]

    @property
    def starts(self) -> int:
        """Validation starts of the grid."""
        return len(self.outcomes)

    @property
    def laps(self) -> int:
        """Starts that drove their flying lap to the line."""
        return sum(o == FINISH for o in self.outcomes)

    @property
    def crashes(self) -> Counter[str]:
        """Starts that did not lap, by reason (off track, stalled, ...)."""
        return Counter(o for o in self.outcomes if o != FINISH)

    @property
    def clean(self) -> bool:
        """Every start lapped."""
        return self.laps == self.starts

    @property
    def median(self) -> float:
        """The median flying lap of the starts that lapped [s] (nan if none)."""
        done = self.lap_times[~np.isnan(self.lap_times)]
        return float(np.median(done)) if done.size else math.nan

    @property
    def slowest(self) -> float:
        """The slowest flying lap of the starts that lapped [s] (nan if none)."""
        done = self.lap_times[~np.isnan(self.lap_times)]
        return float(np.max(done)) if done.size else math.nan

    @property
    def within(self) -> bool:
        """Clean, and the slowest lap ≤ RATIO × the centre-line limit."""
        return self.clean and self.slowest <= RATIO * self.centre


def from_arrays(mu: float, arrays: dict[str, np.ndarray]) -> Cell:
    """A cell task's arrays as a :class:`Cell`."""
    centre, racing = (float(x) for x in arrays["limits"])
    return Cell(mu, np.asarray(arrays["lap_times"], dtype=float),
                tuple(NAMES[int(c)] for c in arrays["outcomes"]), centre, racing)


@dataclass(frozen=True)
class LapEnvelope:
    """The learnt policy (seed, episodes, rounds at the experiment's μ) and its grip cells."""

    spec: LapExperimentSpec
    track: Track
    car: CarSpec
    seed: int
    episodes: int
    rounds: int
    cells: tuple[Cell, ...]

    @property
    def clean(self) -> int:
        """Cells where every start lapped."""
        return sum(c.clean for c in self.cells)

    @property
    def within(self) -> int:
        """Clean cells whose slowest lap is within RATIO × the centre-line limit."""
        return sum(c.within for c in self.cells)


def run(spec: LapExperimentSpec, track: Track, car: CarSpec, seed: int, grips: Sequence[float],
        runner: Runner) -> LapEnvelope:
    """Learn once (one task, ``seed``), then one task per grip cell, in the order of ``grips``."""
    learnt = runner.map(learn_task, [(spec, track, car)], seeds=[seed], key="lap-learn",
                        desc="lap learning")[0]
    table = np.asarray(learnt["table"], dtype=np.int64)
    args = [(spec, track, car, table, float(mu)) for mu in grips]
    parts = runner.map(cell_task, args, seeds=[None] * len(args), key="lap-grip-cells", desc="grip cells")
    return LapEnvelope(spec, track, car, seed, int(learnt["episodes"]), int(learnt["rounds"]),
                       tuple(from_arrays(float(mu), p) for mu, p in zip(grips, parts, strict=True)))


COLUMNS = ("μ", "laps", "crashes", "median lap [s]", "median / centre-line limit",
           "median / racing-line limit", "slowest lap [s]", "centre-line limit [s]", "racing-line limit [s]")


def _time(t: float) -> str:
    return "—" if math.isnan(t) else f"{t:.4g}"


def _ratio(t: float, limit: float) -> str:
    return "—" if math.isnan(t) else f"{t / limit:.3f}"


def crash_text(cell: Cell) -> str:
    """``3 (2 off track, 1 stalled)`` or ``0``."""
    crashes = cell.crashes
    total = sum(crashes.values())
    return f"{total} ({', '.join(f'{n} {why}' for why, n in sorted(crashes.items()))})" if total else "0"


def table_rows(envelope: LapEnvelope) -> list[list[str]]:
    """One row per grip cell (columns :data:`COLUMNS`); the learnt μ is marked ``(learnt)``."""
    rows = []
    for c in envelope.cells:
        mu = f"{c.mu:g}" + (" (learnt)" if c.mu == envelope.spec.mu else "")
        rows.append([mu, f"{c.laps} of {c.starts}", crash_text(c), _time(c.median),
                     _ratio(c.median, c.centre), _ratio(c.median, c.racing), _time(c.slowest),
                     f"{c.centre:.4g}", f"{c.racing:.4g}"])
    return rows


def table(envelope: LapEnvelope) -> str:
    """The cells as a Markdown table (:data:`COLUMNS`)."""
    return "\n".join(table_lines(list(COLUMNS), table_rows(envelope))) + "\n"


def verdict(envelope: LapEnvelope, next_steps: Sequence[tuple[str, str]] = ()) -> Verdict:
    """Grip cells that lapped clean, of all; the headline adds how many were within RATIO × the limit."""
    n, spec = len(envelope.cells), envelope.spec
    facts = (
        ("policy", f"learnt at μ = {spec.mu:g} on {envelope.track.name} with {envelope.car.name} (seed "
                   f"{envelope.seed}, {envelope.episodes} episodes in {envelope.rounds} round(s)), the same "
                   "greedy table in every cell"),
        ("grips", ", ".join(f"{c.mu:g}" for c in envelope.cells)
                  + f"; {max((c.starts for c in envelope.cells), default=0)} validation starts each"),
        (f"within {RATIO:.2f} × the limit", f"{envelope.within} of {n} cells (clean, slowest lap ≤ "
                                             f"{RATIO:.2f} × that μ's centre-line limit)"),
    )
    return Verdict("race robustness --task lap", envelope.clean, n, n, "lapped clean", "", facts,
                   tuple(next_steps), unit="grip cell",
                   rule=f"clean: every start laps; slowest lap ≤ {RATIO:.2f} × the centre-line limit in "
                        f"{envelope.within} of {n}")


def markdown(envelope: LapEnvelope, found: Verdict) -> str:
    """``envelope.md``: the verdict first, then the table and how to read it."""
    spec = envelope.spec
    return (f"# Grip envelope of the lap policy on {envelope.track.name}\n\n**{found.headline()}**\n\n"
            + table(envelope)
            + f"\nThe policy is learnt once at μ = {spec.mu:g} (seed {envelope.seed}) and validated at each "
              "μ from the experiment's grid of starts (a flying lap from the line). Each cell's limits are "
              "the quasi-steady-state lap times at that μ on the centre line and on the racing line. A "
              f"cell is clean when every start laps; within when also its slowest lap ≤ {RATIO:.2f} × "
              "its centre-line limit.\n")


def report_lines(envelope: LapEnvelope, found: Verdict) -> list[str]:
    """The headline, the verdict's facts, then one line per cell (for the console's and summary's list)."""
    lines = [found.headline(), *(f"{label}: {value}" for label, value in found.facts)]
    for c in envelope.cells:
        laps = (f"median lap {c.median:.4g} s ({_ratio(c.median, c.centre)} × the centre-line limit "
                f"{c.centre:.4g} s, {_ratio(c.median, c.racing)} × the racing line's {c.racing:.4g} s); "
                f"slowest {c.slowest:.4g} s" if c.laps else
                f"no lap (limits {c.centre:.4g} s on the centre line, {c.racing:.4g} s on the racing line)")
        lines.append(f"μ = {c.mu:g}: {c.laps} of {c.starts} lapped, crashes {crash_text(c)}; {laps}")
    return lines


def write(envelope: LapEnvelope, found: Verdict, out: Path) -> list[Path]:
    """``verdict.json``, ``envelope.md`` and ``envelope.png`` (ratio and crashes against μ) in ``out``."""
    from sim.figures.lap_envelope import lap_envelope

    out.mkdir(parents=True, exist_ok=True)
    cells = envelope.cells
    reasons = sorted({why for c in cells for why in c.crashes})
    png = lap_envelope([c.mu for c in cells], [c.median / c.centre for c in cells],
                       [c.median / c.racing for c in cells],
                       {why: [c.crashes[why] for c in cells] for why in reasons},
                       max((c.starts for c in cells), default=0), out / "envelope.png",
                       title=f"Lap policy on {envelope.track.name} across grip ({envelope.car.name})",
                       learnt=envelope.spec.mu, ratio=RATIO)
    return [found.write(out), atomic.write_text(out / "envelope.md", markdown(envelope, found)), png]
