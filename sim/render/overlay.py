"""The overlay panel's text: run, episode, step, state variables with units, action, reward, outcome."""

from __future__ import annotations

import math

from sim.render import style
from sim.render.dynamics import AXLES
from sim.snapshot import Scene, Snapshot

# Plain words for the state variables the envs record, shown before the thesis's symbol.
PLAIN = {"d": "distance to left kerb", "v": "speed away from left kerb", "φ": "steering angle",
         "Ψ": "hitch angle"}


def fmt_value(value: float, unit: str) -> str:
    """``+3.0°``, ``0.25 m``, ``−1.20 m/s``: sign, three significant figures, unit."""
    mag = abs(value)
    digits = 0 if mag >= 100 else 1 if mag >= 10 else 2 if mag >= 0.995 else 3
    if unit == "°":
        digits = min(digits, 1)
    text = f"{value:+.{digits}f}".replace("-", "−")
    return f"{text}{unit}" if unit in ("°", "%") else f"{text} {unit}".rstrip()


def overlay_lines(snapshot: Snapshot, *, title: str = "", run_label: str = "",
                  episode: int | None = None, show_cell: bool = False,
                  scene: Scene | None = None) -> list[tuple[str, style.Colour]]:
    """The overlay panel's text: run, episode/step/time, state, action, reward, outcome, cell.

    Each state variable is named in plain words, then by the thesis's symbol; with ``scene`` a
    hitch angle shows its limit. The scene's legend (:func:`scene_legend`) is drawn apart, at the
    bottom (:meth:`sim.render.draw.Renderer.legend`).
    """
    lines: list[tuple[str, style.Colour]] = []
    if title:
        lines.append((title, style.INK))
    if run_label:
        lines.append((run_label, style.MUTED))
    head = [f"episode {episode}"] if episode is not None else []
    head += [f"step {snapshot.step} ({snapshot.time:.1f} s)"]
    lines.append(("   ".join(head), style.INK))
    limit = scene.hitch_limit if scene is not None else 0.0
    for n, v, u in snapshot.state:
        text = f"{PLAIN[n]} {n}" if n in PLAIN else n
        text += f" {fmt_value(v, u)}"
        if n == "Ψ" and limit > 0:
            text += f" (jack-knife beyond ±{math.degrees(limit):g}°)"
        lines.append((text, style.INK))
    reward = "0" if snapshot.reward == 0 else f"{snapshot.reward:+.4g}".replace("-", "−")
    named = snapshot.action[:1].isalpha()  # a named action ("pace 0.8, trim +0°"), else a nudge
    act = (f"action: {snapshot.action}" if named
           else f"action: nudge {(snapshot.action or '—').replace('-', '−')}   reward {reward}")
    lines.append((act, style.INK))
    if snapshot.outcome:
        lines.append((snapshot.outcome, style.OUTCOME.get(snapshot.outcome, style.INK)))
    lines += dynamics_lines(snapshot)
    if show_cell and snapshot.cell:
        lines.append((f"cell {snapshot.cell}", style.MUTED))
    return lines


def scene_legend(scene: Scene) -> list[str]:
    """What the scene's marks mean, in a line or two: start and finish lines, kerbs, grid, hitch limit."""
    kinds = {line.kind for line in scene.lines}
    marks = []
    if "start" in kinds:
        marks.append("green line: start" if scene.kerbs else "green line: where the car started")
    if "finish" in kinds:
        marks.append("chequered line: finish")
    if scene.kerbs:
        marks.append("red-white: kerbs")
    grid = sorted({round(line.a[0], 6) for line in scene.lines
                   if line.kind == "grid" and line.a[0] == line.b[0]})
    if len(grid) > 1:
        marks.append(f"grid: {grid[1] - grid[0]:g} m squares")
    out = ["   ".join(marks)] if marks else []
    if scene.hitch_limit > 0:
        out.append(f"red lines at the hitch: the hitch angle's limit ±{math.degrees(scene.hitch_limit):g}° "
                   "(beyond it: jack-knife)")
    return out


def dynamics_lines(snapshot: Snapshot) -> list[tuple[str, style.Colour]]:
    """``slip angle front +1.2°  rear +0.3°``, the skidding tyres, a legend (none without tyre readings)."""
    e = snapshot.extra
    slips = [f"{a} {fmt_value(math.degrees(e[f'alpha_{a}']), '°')}" for a in AXLES if f"alpha_{a}" in e]
    if not slips:
        return []
    lines: list[tuple[str, style.Colour]] = [("slip angle " + "  ".join(slips), style.INK)]
    skids = [a for a in AXLES if e.get(f"skid_{a}", 0.0) >= 1.0]
    if skids:
        lines.append(("skidding (tyre at μ·N): " + ", ".join(skids), style.OUTCOME["jack-knife"]))
    lines.append(("orange arrow: velocity · dark dots: skid marks", style.MUTED))
    return lines
