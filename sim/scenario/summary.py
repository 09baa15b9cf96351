"""One-screen summaries of checked scenario files (``steer scenario check``)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from sim.scenario.schema import fields_of


def summary(kind: str, spec: Any, refs: Mapping[str, Path] | None = None, *,
            experiment: Any = None) -> list[str]:
    """Indented summary lines of a valid spec of ``kind``.

    ``refs``: key → file of the scenarios the spec names (``sim.scenario.kinds.referenced_files``),
    so a track named relative to its experiment file is found. ``experiment``: the race
    experiment whose car a track's start feasibility is tested for (default: the thesis's car).
    """
    if kind == "track" and hasattr(spec, "build"):
        return track_summary(spec, experiment)
    if kind == "rig":
        return rig_summary(spec)
    if hasattr(spec, "track") and hasattr(spec, "car_settings"):
        return race_experiment_summary(spec, (refs or {}).get("track"))
    if "experiment" in kind:
        return experiment_summary(spec)
    return generic_summary(spec)


def track_summary(spec: Any, experiment: Any = None) -> list[str]:
    """Pieces, length, min radius, closure and start feasibility (for ``experiment``'s car) of a track."""
    track = spec.build()
    bends = [p for p in spec.pieces if getattr(p, "kind", "") == "bend"]
    free = [p for p in track.pieces if hasattr(p, "min_radius")]  # centre lines through points
    left = sum(1 for p in bends if p.turn == "left")
    radii = [(p.radius, f"{p.radius:g} m") for p in bends]
    radii += [(r, f"{r:.3g} m") for r in (p.min_radius()[0] for p in free)]
    radius = min(radii)[1] if radii else "none (no bends)"
    right = len(bends) - left
    straight = len(spec.pieces) - len(bends) - len(free)
    lines = [
        f'track "{spec.name}": {len(spec.pieces)} pieces ({straight} straight, '
        f"{left} left bend{'s' * (left != 1)}, {right} right bend{'s' * (right != 1)}"
        + (f", {len(free)} centre line{'s' * (len(free) != 1)} through points)" if free else ")"),
        f"length {track.length:.4g} m, width W = {spec.width:g} m, min radius {radius}",
    ]
    if spec.closed:
        gap, turn = track.closure_gap()
        lines.append(f"closed: the end meets the start (gap {gap:.2g} m, {math.degrees(turn):.2g}°)")
    else:
        end = track.end
        lines.append(f"open: start ({spec.start.x:g}, {spec.start.y:g}) heading {spec.start.heading:g}°, "
                     f"finish ({end.x:.4g}, {end.y:.4g}) heading {math.degrees(end.heading):.4g}°")
    return lines + feasibility_lines(track, experiment)


def feasibility_lines(track: Any, experiment: Any = None) -> list[str]:
    """Start feasibility by the turning-radius test (5.7.1–5.7.2) at the validation starts.

    Uses the race code's own grid, starts and test; without an experiment, the thesis's car
    (the race experiment spec's defaults: V = 1 m/s, Δt = 0.1 s, nudges ±20°, 5 × 5 starts).
    """
    try:
        from sim.race.feasibility import turning_radius
        from sim.race.spec import RaceExperimentSpec
        from sim.race.starts import experiment_grid, start_feasibility, validation_starts
    except ImportError as error:
        return [f"start feasibility: not checked ({error})"]
    spec = experiment or RaceExperimentSpec(kind="experiment", track=track.name)
    grid = experiment_grid(spec, track)
    lock = spec.max_nudge
    tests = start_feasibility(spec, validation_starts(grid, spec.validate_s), track.width, spec.actions)
    bad = [i + 1 for i, t in enumerate(tests) if not t.feasible]
    first = (f"start feasibility: {len(tests) - len(bad)}/{len(tests)} of the {grid.shape[0]} × "
             f"{grid.shape[1]} validation starts")
    first += f" (infeasible s = {', '.join(map(str, bad))})" if bad else ""
    car = "" if experiment else "thesis car, "
    return [first, f"  by the turning-radius test ({car}V = {spec.speed:g} m/s, Δt = {spec.dt:g} s, "
                   f"Δα = {lock:g}°: R = {turning_radius(spec.dt, spec.speed, lock):.3g} m)"]


def race_experiment_summary(spec: Any, track_file: Path | None = None) -> list[str]:
    """Track, car, grid, learner and start feasibility of a race experiment.

    The track is ``track_file``, else the shipped track the experiment names.
    """
    from sim.scenario.files import resolve
    from sim.scenario.schema import load
    from sim.track.spec import TrackSpec

    track = load(TrackSpec, track_file or resolve(spec.track, "tracks")).build()
    episodes = spec.episodes if spec.episodes is not None else "200 (ε-greedy) / 300 (UCB)"
    return [
        f'race experiment "{spec.name}" on track "{track.name}" '
        f"({track.length:.4g} m, W = {track.width:g} m)",
        f"car V = {spec.speed:g} m/s, Δt = {spec.dt:g} s in {spec.substeps} substeps, radius "
        f"{spec.car_radius:g} m; grid {spec.nd} × {spec.nv} (d × v), nudges "
        f"{', '.join(f'{a:+g}°' for a in spec.actions)}",
        f"rule {spec.rule} (first action: {spec.first_action}), γ = {spec.gamma:g}, episodes {episodes}",
        f"model {spec.model}; {tyre_text(spec.tyre, race=True)}",
        *feasibility_lines(track, spec),
    ]


def tyre_text(t: Any, race: bool) -> str:
    """The ``[tyre]`` table in one line (what the ``tyre`` model uses)."""
    if race:
        return (f"tyre model: μ = {t.mu:g}, a {t.mass:g} kg car of wheelbase {t.wheelbase:g} m, cornering "
                f"stiffness {t.front_stiffness:g} / {t.rear_stiffness:g} N/rad (front / rear), drive ≤ "
                f"{t.drive_force:g} N, lock ±{t.lock:g}°")
    return (f"tyre model: μ = {t.mu:g}, cornering stiffness {t.front_stiffness / 1000:g} / "
            f"{t.rear_stiffness / 1000:g} / {t.caravan_stiffness / 1000:g} kN/rad (front / rear / caravan), "
            f"car centre of mass {t.car_cog:g} m ahead of the rear axle, {t.car_moment:g} kg·m², drive ≤ "
            f"{t.drive_force:g} N")


def rig_summary(spec: Any) -> list[str]:
    """Dimensions, masses, speed, steering and stepping of a caravan rig."""
    turning = spec.wheelbase / math.tan(math.radians(spec.lock))
    return [
        f'rig "{spec.name}": car wheelbase {spec.wheelbase:g} m, hitch offset {spec.hitch_offset:g} m, '
        f"caravan tow ball to axle {spec.caravan_length:g} m",
        f"car {spec.car_length:g} × {spec.car_width:g} m, {spec.car_mass:g} kg; caravan "
        f"{spec.caravan_body_length:g} × {spec.caravan_width:g} m, {spec.caravan_mass:g} kg",
        f"speed {spec.speed:g} m/s ({'reversing' if spec.speed < 0 else 'forwards'}), lock ±{spec.lock:g}° "
        f"(car turning radius {turning:.3g} m), jack-knife at |Ψ| > {spec.jackknife:g}°",
        f"decision step {spec.dt:g} s in {spec.substeps} physics substeps of {spec.dt / spec.substeps:.3g} s",
        tyre_text(spec.tyre, race=False),
    ]


def experiment_summary(spec: Any) -> list[str]:
    """What an experiment learns on, with which grid, actions and budget."""
    lines = [f'experiment "{getattr(spec, "name", "")}"']
    for key in ("rig", "track", "model", "rule"):
        if hasattr(spec, key):
            lines[-1] += f", {key} {getattr(spec, key)}"
    if hasattr(spec, "phi_edges") and hasattr(spec, "psi_edges"):
        rows, cols = len(spec.phi_edges) - 1, len(spec.psi_edges) + 1
        lines.append(f"grid {rows} × {cols} = {rows * cols} states (φ × Ψ), "
                     f"actions {', '.join(f'{a:+g}°' for a in spec.actions)}")
    budget = [f"{getattr(spec, k)} {k.replace('_', ' ')}" for k in ("epochs", "episodes", "max_steps")
              if hasattr(spec, k)]
    if budget:
        lines.append("budget: " + " × ".join(budget))
    return lines


def generic_summary(spec: Any) -> list[str]:
    """``key = value`` for every scalar field (kinds without a dedicated summary)."""
    parts = [f"{f.name} = {getattr(spec, f.name)!r}" for f, _ in fields_of(type(spec))
             if isinstance(getattr(spec, f.name), int | float | str | bool)]
    return [", ".join(parts)]


def tight_problems(track_path: Path, track_spec: Any, experiment: Any) -> tuple[list[Any], list[Any]]:
    """Pieces of a track tighter than an experiment's car can turn (5.7.1), as problems of the track file.

    Returns (errors, warnings): an error where even the widest line through the piece is tighter
    than the car's turning radius (no policy gets round), a warning where only a line using the
    track's width does. Each names the piece's line in the track file and what would pass.
    """
    from sim.race.feasibility import tight_pieces
    from sim.scenario.lines import key_lines, line_of
    from sim.scenario.schema import Problem

    try:
        text = track_path.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError):
        text = ""
    lines = key_lines(text) if text else {}
    found = tight_pieces(track_spec.build(), speed=experiment.speed, dt=experiment.dt,
                         turn_deg=experiment.max_nudge, car_radius=experiment.car_radius)
    errors: list[Problem] = []
    warnings: list[Problem] = []
    for tight in found:
        problem = Problem(str(track_path), line_of(lines, tight.key, 1), tight.key, tight.message)
        (errors if tight.impossible else warnings).append(problem)
    return errors, warnings
