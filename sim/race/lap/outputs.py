"""What a lap run writes: the report (lap time, both limits, the ratio, crashes first), figures, lap.json."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path

import numpy as np

from sim.atomic import write_json
from sim.race.lap.experiment import INFEASIBLE, start_limit
from sim.race.lap.pipeline import TRACE, LapStudy, SeedResult
from sim.race.lap.spec import LapExperimentSpec
from sim.report import Verdict

KMH = 3.6  # km/h per m/s


def speed_text(v: float) -> str:
    """``7.2 m/s (25.9 km/h)``."""
    return f"{v:.3g} m/s ({v * KMH:.3g} km/h)"


def _best(study: LapStudy) -> SeedResult:
    """The first seed (the run's ``--seed``): its laps are what the figures show."""
    return study.seeds[0]


def verdict(study: LapStudy, out: Path) -> Verdict:
    """The run's verdict (:class:`sim.report.Verdict`): the first seed's validation starts that lapped.

    Feasible starts are the denominator (a start faster than its bend's cornering limit is named
    apart: :func:`~sim.race.lap.experiment.split_starts`); the facts are the lap time against both
    QSS limits and the crashes; what next: other seeds, the film.
    """
    first, lim = _best(study), study.limits
    n = len(first.outcomes)
    total = n + len(study.infeasible)
    lapped = sum(o == "finish" for o in first.outcomes)
    lap = first.lap_time
    facts = [("lap time", "—" if math.isnan(lap) else f"{lap:.4g} s ({lap / lim.centre.time:.3f} × the "
                                                      "centre-line limit)"),
             ("limit (QSS)", f"{lim.centre.time:.4g} s on the centre line, {lim.racing.time:.4g} s on the "
                             "racing line"),
             ("crashes in validation", f"{first.crashes} of {n} feasible starts")]
    track = study.track.name
    next_steps = [(f"steer race learn {track} --task lap --seeds 10", "how it varies over seeds"),
                  (f"steer race learn {track} --task lap --films mp4 --out {out.as_posix()}",
                   "the lap beside the limit's ghost")]
    why = INFEASIBLE if study.infeasible else ""
    return Verdict("race learn --task lap", lapped, n, total, "lapped", why, tuple(facts), tuple(next_steps))


def _interface_line(spec: LapExperimentSpec) -> str:
    if spec.interface == "assisted":
        return (
            f"assisted interface: the learner picks a pace ({', '.join(f'{p:g}' for p in spec.paces)} of the "
            f"grip) and a steering trim ({', '.join(f'{t:+g}°' for t in spec.trims)}) per station cell of "
            f"{spec.station_cell:g} W; the aids pursue the racing line v·{spec.pursuit_time:g} s ahead and "
            f"hold the pace's QSS speed inside {spec.grip_margin:g} of the grip left (traction control, ABS)"
        )
    return (
        f"direct interface: the learner picks a steering target ({len(spec.steering)}) and a throttle/brake "
        f"command ({len(spec.longitudinal)}) each Δt"
    )


def report_lines(study: LapStudy) -> list[str]:
    """The report: the lap time against the limits first, then crashes, seeds, speeds, the set-up."""
    lim, first, spec = study.limits, _best(study), study.spec
    centre, racing = lim.centre.time, lim.racing.time
    n = len(first.outcomes)
    lap = first.lap_time
    if math.isnan(lap):
        head = (
            f"lap time: — ({first.crashes} of {n} validation starts crashed; median of the laps made "
            f"{first.median_lap:.4g} s)"
            if not math.isnan(first.median_lap)
            else f"lap time: — (no validation start completed a lap: {first.crashes} of {n} crashed)"
        )
    else:
        run = "flying lap" if study.track.closed else "run from the start line"
        head = (
            f"lap time {lap:.4g} s (the slowest {run} of {n} starts; median {first.median_lap:.4g} s); "
            f"ratio {lap / centre:.3f} × the centre-line limit, {lap / racing:.3f} × the racing line's"
        )
    lines = [
        head,
        f"limit (QSS, μ = {spec.mu:g}): {centre:.4g} s on the centre line, {racing:.4g} s on the "
        f"minimum-curvature racing line (racing / centre {racing / centre:.3f})",
        f"crashes in validation: {first.crashes} of {n} feasible starts "
        f"({', '.join(sorted(set(o for o in first.outcomes if o != 'finish'))) or 'none'})",
    ]
    if study.infeasible:
        lines.append(
            f"infeasible starts: {len(study.infeasible)} of {n + len(study.infeasible)}, "
            + "; ".join(
                f"{start['speed']:g} m/s at s = {start['s']:.4g} m over its cornering limit "
                f"{start_limit(start, lim):.3g} m/s"
                for start in study.infeasible[:3]
            )
            + ("; …" if len(study.infeasible) > 3 else "")
        )
    if len(study.seeds) > 1:
        clean = study.clean
        ratios = [study.ratio(r) for r in clean]
        spread = (
            f"; ratio min {min(ratios):.3f}, median {study.median_ratio:.3f}, max {max(ratios):.3f}"
            if ratios
            else ""
        )
        lines.append(
            f"seeds: {len(clean)} of {len(study.seeds)} with 0 crashes in validation{spread} "
            f"(seeds {study.seeds[0].seed}–{study.seeds[-1].seed})"
        )
    trace = first.trace
    if trace.size:
        v = trace[:, TRACE.index("v")]
        lines.append(
            f"learnt lap: top speed {speed_text(float(v.max()))}, mean "
            f"{speed_text(study.track.length / lap if not math.isnan(lap) else float(v.mean()))}"
        )
    lines += [
        f"limit speeds: centre line {speed_text(float(lim.centre.v.min()))} to "
        f"{speed_text(float(lim.centre.v.max()))}; racing line {speed_text(float(lim.racing.v.min()))} to "
        f"{speed_text(lim.top_speed)}",
        f"track {study.track.name}: {study.track.length:.4g} m, W = {study.track.width:g} m; car "
        f"{study.car.name}: {study.car.mass:g} kg, {study.car.power:g} W, brakes {study.car.brake_force:g} N",
        f"learning: {first.episodes} episodes in {first.rounds} round(s), {first.learning_steps} decisions; "
        f"rule {spec.rule}, γ = {spec.gamma:g}",
        _interface_line(spec),
        f"reward: progress along the centre line per step [m]; −{spec.crash_penalty:g} on a kerb, a stall "
        f"(< {spec.stall_speed:g} m/s after {spec.stall_time:g} s) or diverged physics",
        f"decision step Δt = {spec.dt:g} s ({lim.top_speed * spec.dt:.3g} m at the top limit speed, "
        f"W/{study.track.width / (lim.top_speed * spec.dt):.3g}); preview max({spec.preview_min:g} m, "
        f"v·{spec.preview_time:g} s)",
    ]
    return lines


def write_figures(study: LapStudy, out: Path) -> list[Path]:
    """speed_distance.png, gg.png and line.png of the first seed's fastest lap (or its longest run)."""
    from sim.figures.lap import driven_line, gg_diagram, speed_distance

    trace, lim = _best(study).trace, study.limits
    if not trace.size:
        return []
    wraps = np.flatnonzero(np.diff(trace[:, TRACE.index("s")]) < -study.track.length / 2) + 1
    if len(wraps) >= 2:  # the timed lap: from the first crossing of the line to the second
        trace = trace[wraps[0] : wraps[1]]
    col = {k: trace[:, i] for i, k in enumerate(TRACE)}
    name, mu = study.track.name, study.spec.mu
    paths = [
        speed_distance(
            (col["s"], col["v"]),
            (lim.centre.s, lim.centre.v),
            (lim.line.s, lim.racing.v),
            out / "speed_distance.png",
            title=f"{name}: speed against distance (μ = {mu:g})",
        )
    ]
    ax, ay = lim.centre.accelerations()
    paths.append(
        gg_diagram(
            col["a_x"][1:],
            col["a_y"][1:],
            mu * 9.81,
            out / "gg.png",
            title=f"{name}: g-g diagram of the learnt lap",
            limit=(ax, ay),
        )
    )
    xy = np.stack([col["x"], col["y"]], axis=1)
    paths.append(
        driven_line(
            study.track,
            xy,
            col["v"],
            lim.line.points,
            out / "line.png",
            title=f"{name}: the learnt line by speed, and the racing line",
        )
    )
    return paths


def write_results(study: LapStudy, out: Path) -> Path:
    """lap.json: the limits and every seed's lap times and outcomes (plain numbers; nan as null)."""

    def num(x: float) -> float | None:
        return None if math.isnan(x) else round(float(x), 6)

    doc = {
        "track": study.track.name,
        "car": study.car.name,
        "mu": study.spec.mu,
        "limit_centre_s": num(study.limits.centre.time),
        "limit_racing_s": num(study.limits.racing.time),
        "seeds": [
            {
                "seed": r.seed,
                "lap_time_s": num(r.lap_time),
                "crashes": r.crashes,
                "lap_times_s": [num(t) for t in r.lap_times],
                "outcomes": r.outcomes,
                "episodes": r.episodes,
                "rounds": r.rounds,
            }
            for r in study.seeds
        ],
    }
    return write_json(out / "lap.json", doc)


def ghost_station(
    lim_s: np.ndarray, lim_t: np.ndarray, t: float, length: float, closed: bool = True
) -> float:
    """The station [m] of a ghost driving the limit profile (t [s] from the line, laps repeating).

    An open track: the ghost stops at the end.
    """
    lap = float(lim_t[-1])
    if not closed:
        return float(np.interp(min(t, lap), lim_t, lim_s))
    return float(np.interp(t % lap, lim_t, lim_s)) % length


def _pace_label(study: LapStudy, result: SeedResult) -> Callable[[float, float], str]:
    """(s, v) → the learnt action's label at station s and speed v, else "".

    Only on the assisted interface with a state of station and speed cells (the trace holds both).
    """
    spec = study.spec
    if result.table is None or spec.interface != "assisted" or any(
        (spec.d_cells, spec.heading_cells, spec.demand_cells)
    ):
        return lambda s, v: ""
    from sim.race.lap.experiment import make_grid

    grid, labels, table = make_grid(spec, study.track), spec.labels(), result.table
    return lambda s, v: labels[int(table[grid.index([0.5, 0.0, v, 0.0, s])])]


def write_film(study: LapStudy, out: Path, video: str = "mp4") -> list[Path]:
    """lap.mp4: the learnt car's timed lap beside a ghost driving the centre line's limit, with a lap timer.

    Both start at the line together; the overlay shows the lap timer and both speeds (the title
    both lap times). The boxes are drawn at least 0.8·W long (the model car's 7 cm box is 3 pixels
    on the whole circuit). Nothing is written when the first seed made no lap.
    """
    from sim.race.env import scene
    from sim.race.physics import CarSettings
    from sim.render import animate_validation
    from sim.snapshot import BodyOutline, Pose, Snapshot

    first, lim, track = _best(study), study.limits, study.track
    trace = first.trace
    wraps: np.ndarray = np.flatnonzero(np.diff(trace[:, TRACE.index("s")]) < -track.length / 2) + 1 \
        if trace.size else np.zeros(0, dtype=np.int64)
    if track.closed:
        if video == "none" or len(wraps) < 2:
            return []
        lap = trace[wraps[0] - 1 : wraps[1] + 1]
    else:  # an open track: the whole run, start to end
        if video == "none" or not trace.size or first.crashes == len(first.outcomes):
            return []
        lap = trace
    t0 = float(lap[0, 0])
    base = scene(track, CarSettings(), (study.car.length, study.car.width))
    grow = max(1.0, 0.8 * track.width / study.car.length)  # drawn at least 0.8 W long, to be seen
    car = replace(base.bodies[0], length=study.car.length * grow, width=study.car.width * grow)
    ghost = BodyOutline(name="ghost (limit)", length=car.length, width=car.width)
    drawn = replace(base, bodies=(car, ghost))
    label = _pace_label(study, first)
    snaps = []
    for k, row in enumerate(lap):
        t, x, y, v, s = (float(row[TRACE.index(c)]) for c in ("t", "x", "y", "v", "s"))
        heading = float(np.arctan2(*(lap[min(k + 1, len(lap) - 1), 2:0:-1] - lap[max(k - 1, 0), 2:0:-1])))
        gs = ghost_station(lim.centre.s, lim.centre.t, max(t - t0, 0.0), track.length, track.closed)
        gx, gy = track.position(gs)
        snaps.append(
            Snapshot(
                step=k,
                time=t - t0,
                poses=(Pose(x, y, heading), Pose(gx, gy, track.heading_at(gs))),
                state=(
                    ("lap timer", max(t - t0, 0.0), "s"),
                    ("speed", v * KMH, "km/h"),
                    ("ghost", float(np.interp(gs, lim.centre.s, lim.centre.v)) * KMH, "km/h"),
                ),
                outcome="finish" if k == len(lap) - 1 else "",
                action=label(s, v),
            )
        )
    title = (
        f"{track.name}: learnt lap {first.lap_times[np.nanargmin(first.lap_times)]:.3g} s against the "
        f"limit ghost {lim.centre.time:.3g} s"
    )
    paths = []
    for fmt in video.split("+"):
        path = out / f"lap.{fmt}"
        paths.append(
            animate_validation(
                drawn,
                [("learnt lap beside the limit ghost", snaps)],
                path,
                layout="sequence",
                fps=1.0 / study.spec.dt,
                max_frames=900,
                title=title,
            )
        )
    return paths
