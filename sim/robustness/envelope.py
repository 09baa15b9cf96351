"""A policy's robustness envelope: every start validated at each (speed, grip) cell on the ``tyre`` model.

A designer's question after learning: will the policy hold where the vehicle is faster or the
road wetter? Each cell of the grid speeds × grips is one executor task (in-process, processes
or Ray: the same bytes, resumable) that validates the policy from every start at that setting;
the result is the count of starts kept per cell, out of the starts feasible there (those some
steering could save at that speed and grip: the race's turning-radius test, the caravan's
strongest correcting steering): feasible starts are the denominator, so a cell at 100 % is a
policy that saves everything that can be saved. ``envelope.md`` lists "x of F feasible" (rows
speed, columns grip) and each failing cell's worst start; ``envelope.png`` draws x/F as a heatmap
with the cells holding infeasible starts hatched, the 80 % boundary and the thesis's setting
marked; ``cells/<speed>_<grip>.mp4`` films the boundary cells and the thesis cell.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from sim import atomic
from sim.report import Verdict, markdown_grid, wilson, write_summary
from sim.tasks.store import Runner

BOUNDARY = 0.8  # the share of starts a cell must keep to count as inside the envelope


@dataclass(frozen=True)
class Envelope:
    """Kept starts per (speed, grip) cell, of the feasible ones there, and each cell's worst start."""

    speeds: tuple[float, ...]  # [m/s] rows
    grips: tuple[float, ...]  # μ [-] columns
    total: int  # starts per cell
    kept: np.ndarray  # [speed, grip] starts kept
    worst: dict[tuple[int, int], str]  # failing cell → "s 7 (…): off track at step 12"
    what: str  # what a kept start did: "finished" / "kept from jack-knifing"
    home: tuple[float, float]  # (speed, grip) of the thesis's setting
    feasible: np.ndarray | None = None  # [speed, grip] starts some steering could save (None: all)
    why_infeasible: str = ""  # why a start is infeasible, in words
    copies: int = 1  # validations per start (> 1: jittered copies; each cell's share gets its interval)

    @property
    def feasible_counts(self) -> np.ndarray:
        """[speed, grip] the denominator of each cell: its feasible starts."""
        return np.full(self.kept.shape, self.total) if self.feasible is None else self.feasible

    def inside(self) -> np.ndarray:
        """[speed, grip] bool: the cell keeps at least 80 % of its feasible starts (and has some)."""
        feasible = self.feasible_counts
        return (feasible > 0) & (self.kept >= BOUNDARY * feasible)

    def cell_text(self, i: int, j: int) -> str:
        """``21 of 23 feasible`` (and ``; 2 infeasible`` where some start cannot be saved)."""
        feasible = int(self.feasible_counts[i, j])
        infeasible = self.total - feasible
        text = f"{self.kept[i, j]} of {feasible} feasible" + (f"; {infeasible} infeasible" * bool(infeasible))
        if self.copies > 1:
            lo, hi = wilson(int(self.kept[i, j]), feasible)
            text += f" (95 % {100 * lo:.0f}–{100 * hi:.0f} %)"
        return text

    def cell_name(self, i: int, j: int) -> str:
        """``1.25_0.5``: the file stem of cell (i, j)'s film."""
        return f"{self.speeds[i]:g}_{self.grips[j]:g}"

    def boundary(self) -> list[tuple[int, int]]:
        """Cells on the envelope's edge (a neighbour on the other side of 80 %), and the home cell."""
        inside = self.inside()
        out = []
        rows, cols = inside.shape
        for i in range(rows):
            for j in range(cols):
                near = [inside[a, b] for a, b in ((i - 1, j), (i + 1, j), (i, j - 1), (i, j + 1))
                        if 0 <= a < rows and 0 <= b < cols]
                if any(n != inside[i, j] for n in near):
                    out.append((i, j))
        home = self.home_cell()
        if home is not None and home not in out:
            out.append(home)
        return out

    def home_cell(self) -> tuple[int, int] | None:
        """(i, j) of the thesis's setting, if the grid holds it."""
        speed, grip = self.home
        if speed in self.speeds and grip in self.grips:
            return self.speeds.index(speed), self.grips.index(grip)
        return None


def measure(runner: Runner, task: Callable[[Any, Any], dict[str, Any]],
            make_arg: Callable[[float, float], Any], speeds: Sequence[float],
            grips: Sequence[float]) -> list[dict[str, Any]]:
    """One task per cell, row-major (speed, grip); each returns ``kept`` and ``worst`` (text as bytes)."""
    args = [make_arg(v, mu) for v in speeds for mu in grips]
    return runner.map(task, args, key="robustness-cells", desc="envelope cells (speed × grip)")


def assemble(parts: Sequence[dict[str, Any]], speeds: Sequence[float], grips: Sequence[float], total: int,
             what: str, home: tuple[float, float], why_infeasible: str = "", copies: int = 1) -> Envelope:
    """The envelope from the cell tasks' results (``feasible``: the cell's feasible starts, else all)."""
    shape = (len(speeds), len(grips))
    kept = np.array([int(p["kept"]) for p in parts], dtype=np.int64).reshape(shape)
    feasible = np.array([int(p.get("feasible", total)) for p in parts], dtype=np.int64).reshape(shape)
    worst = {}
    for k, p in enumerate(parts):
        text = bytes(np.asarray(p["worst"], dtype=np.uint8)).decode()
        if text and kept.flat[k] < BOUNDARY * feasible.flat[k]:
            worst[divmod(k, len(grips))] = text
    return Envelope(tuple(speeds), tuple(grips), total, kept, worst, what, home, feasible, why_infeasible,
                    copies)


def text_bytes(text: str) -> np.ndarray:
    """A string as a uint8 array (task results are arrays)."""
    return np.frombuffer(text.encode(), dtype=np.uint8).copy()


def markdown(env: Envelope, title: str, note: str = "") -> str:
    """``envelope.md``: the counts, the 80 % boundary, the thesis's cell, each failing cell's worst start."""
    home = env.home_cell()
    down = list(reversed(range(len(env.speeds))))  # the last speed on top, as the heatmap (origin lower)
    cells = [[f"**{env.cell_text(i, j)}**" if (i, j) == home else env.cell_text(i, j)
              for j in range(len(env.grips))] for i in down]
    text = markdown_grid(title, [f"{env.speeds[i]:g} m/s" for i in down], [f"μ = {g:g}" for g in env.grips],
                         cells, "speed \\ grip")
    inside = int(np.sum(env.inside()))
    text += (f"\nEach cell: starts {env.what} of the starts feasible at that speed and grip (those some "
             f"steering could save), validated on the `tyre` model; {env.total} starts in all. **Bold**: the "
             f"thesis's setting ({env.home[0]:g} m/s, μ = {env.home[1]:g}). {inside} of {env.kept.size} "
             f"cells keep at least {BOUNDARY * 100:g} % of their feasible starts.\n")
    short = int(np.sum(env.feasible_counts < env.total))
    if short:
        why = f": {env.why_infeasible}" if env.why_infeasible else ""
        text += (f"\n{short} of {env.kept.size} cells have infeasible starts (drawn hatched){why}; they do "
                 "not count against the policy.\n")
    if note:
        text += f"\n{note}\n"
    if env.worst:
        text += "\nWorst start of each cell under 80 % of its feasible starts:\n\n"
        for (i, j), line in sorted(env.worst.items()):
            text += f"- {env.speeds[i]:g} m/s, μ = {env.grips[j]:g}: {line}\n"
    return text


def write(env: Envelope, out_dir: Path, title: str, note: str = "") -> list[Path]:
    """``envelope.md`` and ``envelope.png`` in ``out_dir``."""
    from sim.figures.envelope import envelope_heatmap

    out_dir.mkdir(parents=True, exist_ok=True)
    md = atomic.write_text(out_dir / "envelope.md", markdown(env, title, note))
    png = envelope_heatmap(env.kept, env.total, env.speeds, env.grips, out_dir / "envelope.png", title=title,
                           what=env.what, home=env.home, boundary=BOUNDARY, feasible=env.feasible_counts)
    return [md, png]



def verdict(env: Envelope, kind: str, next_steps: Sequence[tuple[str, str]]) -> Verdict:
    """The envelope's verdict: settings (cells) that keep 80 % of their feasible starts, of those with any."""
    feasible = env.feasible_counts
    home = env.home_cell()
    facts = [("settings", f"{len(env.speeds)} speeds × {len(env.grips)} grips on the tyre model, {env.total} "
                          "starts each")]
    if home is not None:
        facts.append(("at the thesis's setting", f"{env.cell_text(*home)} {env.what} ({env.home[0]:g} m/s, "
                                                   f"μ = {env.home[1]:g})"))
    return Verdict(kind, int(np.sum(env.inside())), int(np.sum(feasible > 0)), env.kept.size, "held",
                   "no start can be saved there", tuple(facts), tuple(next_steps), unit="setting",
                   rule=f"a setting holds when {BOUNDARY * 100:g} % of its feasible starts are {env.what}")


def write_verdict(env: Envelope, out_dir: Path, kind: str, title: str,
                  next_steps: Sequence[tuple[str, str]]) -> tuple[Verdict, list[Path]]:
    """``verdict.json`` and ``summary.md`` (the headline and each cell's count) of an envelope."""
    v = verdict(env, kind, next_steps)
    paths = [v.write(out_dir)]
    lines = [v.headline(), *(f"{label}: {value}" for label, value in v.facts)]
    paths.append(write_summary(out_dir, title, lines))
    return v, paths


def failing_grip(env: Envelope) -> float | None:
    """The highest grip μ at which a setting fails, at the thesis's speed if one fails there (else None)."""
    failing = np.argwhere(~env.inside())
    home = env.home_cell()
    at_home = [j for i, j in failing if home is not None and i == home[0]]
    columns = at_home or [j for _, j in failing]
    return env.grips[max(columns)] if columns else None


def next_steps(env: Envelope, *, learn: str, tail: str, validate: str, policy: str,
               out: str) -> list[tuple[str, str]]:
    """What a robustness page suggests next: learn on tyres (at the grip it fails at), watch it, export.

    ``learn``: the learn command up to its options (``steer race learn thesis``), ``tail`` the
    options it must keep (`` --experiment FILE``); ``validate``: the validate command with the
    policy and its options; ``policy`` and ``out`` as posix paths.
    """
    grip = failing_grip(env)
    steps = [(f"{learn} --model tyre{tail}", "learn on tyres: a policy that knows the slide")]
    if grip is not None:
        steps += [(f"{learn} --model tyre --grip {grip:g}{tail}",
                   f"learn at μ = {grip:g}, where this policy fails"),
                  (f"{validate} --grip {grip:g}", "watch it fail there")]
    steps.append((f"steer policy export {policy} --lang js -o {out}/export", "a folder a game drops in"))
    return steps
