"""The overlay panel's text: run, episode, step, state variables with units, action, reward, outcome."""

from __future__ import annotations

import math

from sim.render import style
from sim.render.dynamics import AXLES
from sim.snapshot import Snapshot


def fmt_value(value: float, unit: str) -> str:
    """``+3.0°``, ``0.25 m``, ``−1.20 m/s``: sign, three significant figures, unit."""
    mag = abs(value)
    digits = 0 if mag >= 100 else 1 if mag >= 10 else 2 if mag >= 0.995 else 3
    if unit == "°":
        digits = min(digits, 1)
    text = f"{value:+.{digits}f}".replace("-", "−")
    return f"{text}{unit}" if unit in ("°", "%") else f"{text} {unit}".rstrip()


def overlay_lines(snapshot: Snapshot, *, title: str = "", run_label: str = "",
                  episode: int | None = None, show_cell: bool = False) -> list[tuple[str, style.Colour]]:
    """The overlay panel's text: run, episode/step/time, state, action, reward, outcome, cell."""
    lines: list[tuple[str, style.Colour]] = []
    if title:
        lines.append((title, style.INK))
    if run_label:
        lines.append((run_label, style.MUTED))
    head = [f"episode {episode}"] if episode is not None else []
    head += [f"step {snapshot.step}", f"t {snapshot.time:.1f} s"]
    lines.append(("   ".join(head), style.INK))
    state = [f"{n} {fmt_value(v, u)}" for n, v, u in snapshot.state]
    for i in range(0, len(state), 2):
        lines.append(("   ".join(state[i:i + 2]), style.INK))
    reward = "0" if snapshot.reward == 0 else f"{snapshot.reward:+.4g}".replace("-", "−")
    act = f"action {(snapshot.action or '—').replace('-', '−')}   reward {reward}"
    lines.append((act, style.INK))
    if snapshot.outcome:
        lines.append((snapshot.outcome, style.OUTCOME.get(snapshot.outcome, style.INK)))
    lines += dynamics_lines(snapshot)
    if show_cell and snapshot.cell:
        lines.append((f"cell {snapshot.cell}", style.MUTED))
    return lines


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
