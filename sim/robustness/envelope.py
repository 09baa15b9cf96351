"""A policy's robustness envelope: every start validated at each (speed, grip) cell on the ``tyre`` model.

A designer's question after learning: will the policy hold where the vehicle is faster or the
road wetter? Each cell of the grid speeds × grips is one executor task (in-process, processes
or Ray: the same bytes, resumable) that validates the policy from every start at that setting;
the result is the count of starts kept per cell. ``envelope.md`` lists the counts (rows speed,
columns grip) and each failing cell's worst start; ``envelope.png`` draws them as a heatmap with
the 80 % boundary and the thesis's setting marked; ``cells/<speed>_<grip>.mp4`` films the
boundary cells and the thesis cell.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from sim import atomic
from sim.report import markdown_grid
from sim.tasks.store import Runner

BOUNDARY = 0.8  # the share of starts a cell must keep to count as inside the envelope


@dataclass(frozen=True)
class Envelope:
    """Counts of kept starts per (speed, grip) cell, and each cell's worst start."""

    speeds: tuple[float, ...]  # [m/s] rows
    grips: tuple[float, ...]  # μ [-] columns
    total: int  # starts per cell
    kept: np.ndarray  # [speed, grip] starts kept
    worst: dict[tuple[int, int], str]  # failing cell → "s 7 (…): off track at step 12"
    what: str  # what a kept start did: "finished" / "kept from jack-knifing"
    home: tuple[float, float]  # (speed, grip) of the thesis's setting

    def cell_name(self, i: int, j: int) -> str:
        """``1.25_0.5``: the file stem of cell (i, j)'s film."""
        return f"{self.speeds[i]:g}_{self.grips[j]:g}"

    def boundary(self) -> list[tuple[int, int]]:
        """Cells on the envelope's edge (a neighbour on the other side of 80 %), and the home cell."""
        inside = self.kept >= BOUNDARY * self.total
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
             what: str, home: tuple[float, float]) -> Envelope:
    """The envelope from the cell tasks' results."""
    kept = np.array([int(p["kept"]) for p in parts], dtype=np.int64).reshape(len(speeds), len(grips))
    worst = {}
    for k, p in enumerate(parts):
        text = bytes(np.asarray(p["worst"], dtype=np.uint8)).decode()
        if text and kept.flat[k] < BOUNDARY * total:
            worst[divmod(k, len(grips))] = text
    return Envelope(tuple(speeds), tuple(grips), total, kept, worst, what, home)


def text_bytes(text: str) -> np.ndarray:
    """A string as a uint8 array (task results are arrays)."""
    return np.frombuffer(text.encode(), dtype=np.uint8).copy()


def markdown(env: Envelope, title: str, note: str = "") -> str:
    """``envelope.md``: the counts, the 80 % boundary, the thesis's cell, each failing cell's worst start."""
    home = env.home_cell()
    down = list(reversed(range(len(env.speeds))))  # the last speed on top, as the heatmap (origin lower)
    cells = [[f"{'**' if (i, j) == home else ''}{env.kept[i, j]}/{env.total}{'**' if (i, j) == home else ''}"
              for j in range(len(env.grips))] for i in down]
    text = markdown_grid(title, [f"{env.speeds[i]:g} m/s" for i in down], [f"μ = {g:g}" for g in env.grips],
                         cells, "speed \\ grip")
    inside = int(np.sum(env.kept >= BOUNDARY * env.total))
    text += (f"\nEach cell: starts {env.what} of {env.total}, validated on the `tyre` model at that speed "
             f"and grip. **Bold**: the thesis's setting ({env.home[0]:g} m/s, μ = {env.home[1]:g}). "
             f"{inside} of {env.kept.size} cells keep at least {BOUNDARY:.0%} of the starts.\n")
    if note:
        text += f"\n{note}\n"
    if env.worst:
        text += "\nWorst start of each cell under 80 %:\n\n"
        for (i, j), line in sorted(env.worst.items()):
            text += f"- {env.speeds[i]:g} m/s, μ = {env.grips[j]:g}: {line}\n"
    return text


def write(env: Envelope, out_dir: Path, title: str, note: str = "") -> list[Path]:
    """``envelope.md`` and ``envelope.png`` in ``out_dir``."""
    from sim.figures.envelope import envelope_heatmap

    out_dir.mkdir(parents=True, exist_ok=True)
    md = atomic.write_text(out_dir / "envelope.md", markdown(env, title, note))
    png = envelope_heatmap(env.kept, env.total, env.speeds, env.grips, out_dir / "envelope.png", title=title,
                           what=env.what, home=env.home, boundary=BOUNDARY)
    return [md, png]

