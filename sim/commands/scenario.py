"""``steer scenario check | preview | reference``: scenario files as checked data (issue 8).

A file's kind (track, rig, experiment) comes from ``--kind``, its top-level ``kind = "..."``
key, or its folder (``tracks/``, ``rigs/``, ``experiments/``); see :mod:`sim.scenario.kinds`.
"""

from __future__ import annotations

import argparse
import contextlib
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any

from learners.errors import InputError
from sim.commands.common import MEDIA, group, say, subcommand, warn, wrote
from sim.registry import Benchmark, BenchRow

if TYPE_CHECKING:
    from sim.scenario.kinds import Checked

TITLES = {"track": 'Tracks (`scenarios/tracks/*.toml`, `kind = "track"`)',
          "rig": 'Rigs (`scenarios/rigs/*.toml`, `kind = "rig"`)',
          "experiment": 'Race experiments (`scenarios/experiments/*.toml`, `kind = "experiment"`)',
          "caravan-experiment": 'Caravan experiments (`scenarios/experiments/*.toml`, '
                                '`kind = "caravan-experiment"`)',
          "surface": 'Road surfaces (`scenarios/surfaces/*.toml`, `kind = "surface"`)',
          "pitch": 'Pitches (`scenarios/pitches/*.toml`, `kind = "pitch"`)',
          "park-experiment": 'Park experiments (`kind = "park-experiment"`, for '
                             '`steer caravan park --experiment`)',
          "car": 'Cars (`scenarios/cars/*.toml`, `kind = "car"`)',
          "lap-experiment": 'Lap experiments (`scenarios/experiments/lap_*.toml`, `kind = "lap-experiment"`)'}

INTRO = """\
# Scenario files

Tracks, rigs, experiments and road surfaces are TOML files in this folder; adding a track is adding
a file.
This page is generated from the spec classes by `steer scenario reference` (a test fails if it
is out of date), so every key, unit, default and range below is what the loader enforces.

- **Kind.** Each file says what it is with a top-level `kind`: `"track"`, `"rig"`,
  `"experiment"` (a race experiment: a track and a learner) or `"caravan-experiment"` (a rig
  and a learner). Where the spec gives `kind` a default, a file under `tracks/` or `rigs/` may
  leave it out; `steer scenario check --kind track FILE` forces a kind.
- **Models.** Rigs and race experiments run on three models: `kinematic` (the thesis's
  equations, no physics engine), `physics` (pymunk rigid bodies without slip: the thesis's car)
  and `tyre` (pymunk bodies with mass, inertia, a drive force and tyres of finite grip, set by
  the `[tyre]` table). A surface file sets the tyres' μ: `--surface ice` or `--surface FILE`.
- **References.** An experiment names its track or rig by path (relative to the experiment
  file) or by shipped stem; `steer scenario check` checks the named file too.
- **Strict.** An unknown key is an error (with the nearest spelling suggested), never ignored.
  Numbers must be finite (no `nan`, `inf`); integers are accepted where a number is expected.
- **Check.** `steer scenario check FILE...` loads and validates files and prints a summary, or
  every problem, one per line as `FILE:LINE: key: what is wrong`, and exits with status 2.
  Misspelt keys and geometry problems are reported together. `--experiment FILE` checks a
  track for that experiment's car: every piece tighter than its turning radius (5.7.1) is a
  problem when even the widest line through it is too tight, else a warning (a race experiment
  file is always checked for its own car).
- **Preview.** `steer scenario preview FILE -o preview.png` draws a track (kerbs, start and
  finish, piece numbers, start heading) or a rig at rest with its dimensions. A track that
  fails its checks is drawn too, each problem marked on its piece and listed below (status 2).
- **Names.** A command taking a scenario accepts a path or the stem of a shipped file
  (`thesis` means `tracks/thesis.toml` for `steer race learn`).
{limits}

Units: lengths in metres, angles in degrees, times in seconds, masses in kilograms, forces in
newtons, cornering stiffness in newtons per radian of slip angle.
"""


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``steer scenario check``, ``preview`` and ``reference``."""
    scen = group(sub, "scenario", "check, preview and document scenario files (tracks, rigs, experiments)")
    p = subcommand(scen, "check", "load and validate scenario files; print a summary or every problem",
                   run_check, description="Load and validate scenario files. On success print a one-screen "
                   "summary of each; otherwise print every problem as FILE:LINE: key: what is wrong "
                   "and exit with status 2.")
    p.add_argument("files", nargs="+", metavar="FILE",
                   help="TOML file, folder of them, or the stem of a shipped scenario")
    _kind_option(p)
    p.add_argument("--experiment", default=None, metavar="FILE",
                   help="race experiment (file or shipped name) whose car the tracks are checked for: "
                        "start feasibility and every piece tighter than its turning radius (5.7.1); "
                        "an experiment file is always checked with its own car")
    p = subcommand(scen, "preview", "draw a track or rig as a PNG", run_preview)
    p.add_argument("file", metavar="FILE", help="TOML file, or the stem of a shipped scenario")
    p.add_argument("-o", "--output", "--out", type=Path, default=None,
                   help="PNG to write (default: media/scenario/<file stem>.png)")
    _kind_option(p)
    p = subcommand(scen, "reference", "regenerate scenarios/README.md from the spec classes", run_reference)
    p.add_argument("-o", "--output", "--out", type=Path, default=None,
                   help="file to write (default: the shipped scenarios/README.md)")
    p.add_argument("--check", action="store_true",
                   help="write nothing; exit 2 if the file differs from the generated page")


def _kind_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--kind", choices=tuple(TITLES), default=None,
                   help="scenario kind, when neither the file's kind key nor its folder tells it")


def locate(name: str) -> Path:
    """A path as given, else the one shipped scenario with that stem (tracks, rigs, experiments)."""
    from sim.scenario.files import KINDS, shipped_dir

    if not name.strip():
        raise InputError("FILE: empty name (give a TOML file, a folder or a shipped stem)")
    path = Path(name)
    if path.exists() or path.suffix:
        return path
    matches = [shipped_dir(k) / f"{name}.toml" for k in KINDS if (shipped_dir(k) / f"{name}.toml").is_file()]
    if len(matches) > 1:
        listed = ", ".join(str(m) for m in matches)
        raise InputError(f"{name}: ambiguous shipped name ({listed}); give a path")
    return matches[0] if matches else path


def start_feasibility(checked: Checked, car: Any) -> list[str]:
    """The race's start feasibility (:func:`sim.race.starts.feasibility_lines`) as summary lines.

    For a track, with ``car`` (``--experiment``'s, else the thesis's); for a race experiment, on
    its own track with its own car; nothing for other kinds. The command composes it: the track
    format and the race spec stay free of the race's analysis.
    """
    from sim.race.starts import feasibility_lines

    if checked.kind == "track":
        return feasibility_lines(checked.spec.build(), car)
    if checked.kind == "experiment" and "track" in checked.references:
        return feasibility_lines(checked.references["track"].build(), checked.spec)
    return []


def run_check(args: argparse.Namespace) -> int:
    """Check every file; print summaries to stdout and problems to stderr."""
    from sim.scenario.kinds import check_file, referenced_files, spec_kinds
    from sim.scenario.summary import summary

    kinds = spec_kinds()
    failed = 0
    car = race_experiment(args.experiment) if getattr(args, "experiment", None) else None
    paths = [p for name in args.files for p in expand(locate(name))]
    for path in paths:
        checked = check_file(path, kinds, args.kind)
        lines: list[str] = []
        notes: list = []
        if not checked.problems:
            try:
                lines = summary(checked.spec, checked.references, experiment=car)
                lines += start_feasibility(checked, car)
                errors, notes = car_problems(checked, dict(referenced_files(checked)), car)
                checked.problems = errors
            except Exception as error:  # noqa: BLE001 - a summary bug must not print a traceback
                from sim.scenario.schema import Problem

                checked.problems = [Problem(str(checked.path), 0, "",
                                            f"cannot summarise: {type(error).__name__}: {error}")]
        if checked.problems:
            failed += 1
            for problem in [*checked.problems, *notes]:
                warn(str(problem))
            continue
        say(f"{checked.path}: ok ({checked.kind})" + (f", {len(notes)} warning{'s' * (len(notes) != 1)}"
                                                       if notes else ""))
        for note in notes:
            warn(f"warning: {note}")
        for line in lines:
            say(f"  {line}")
    if len(paths) > 1:
        say(f"{len(paths) - failed} of {len(paths)} files ok")
    return 2 if failed else 0


def race_experiment(name: str):  # noqa: ANN201 - a RaceExperimentSpec
    """``--experiment``: a checked race experiment file (InputError listing its problems, or another kind)."""
    checked = load_checked(name)
    if not hasattr(checked.spec, "car_settings") or not hasattr(checked.spec, "track"):
        raise InputError(f"--experiment: {checked.path} is a {checked.kind} file, not a race experiment "
                         '(kind = "experiment")')
    return checked.spec


def car_problems(checked, refs: dict, car) -> tuple[list, list]:  # noqa: ANN001
    """Pieces tighter than the car can turn (5.7.1): (errors, warnings) of a track or race experiment.

    A track is checked for ``car`` (``--experiment``) when given; a race experiment for its own car,
    on the track it names. Other kinds (and a track without ``--experiment``) have none.
    """
    from sim.scenario.summary import tight_problems

    if checked.kind == "track" and car is not None:
        return tight_problems(checked.path, checked.spec, car)
    if hasattr(checked.spec, "car_settings") and "track" in refs:  # the track checked with the experiment
        return tight_problems(refs["track"], checked.references["track"], checked.spec)
    return [], []


def expand(path: Path) -> list[Path]:
    """A folder stands for every TOML file under it (sorted); a file for itself."""
    if path.is_dir():
        found = sorted(p for p in path.rglob("*.toml") if p.is_file())  # not a folder named x.toml
        if not found:
            raise InputError(f"{path}: no .toml files in this folder")
        return found
    return [path]


def load_checked(name: str, kind: str | None = None):  # noqa: ANN201 - (Checked, kinds)
    """Check one file and raise the problems as one InputError; return the Checked result."""
    from sim.scenario.kinds import check_file, spec_kinds
    from sim.scenario.schema import ScenarioError

    checked = check_file(locate(name), spec_kinds(), kind)
    if checked.problems:
        raise ScenarioError(checked.problems)
    return checked


def run_preview(args: argparse.Namespace) -> int:
    """Draw the file's track or rig (an experiment: the track or rig it names).

    A track whose geometry is wrong (closure, crossing, a bend under W/2, typos) is drawn anyway,
    with each problem marked on the piece it names and listed under the picture; the problems
    are printed as ``scenario check`` prints them and the status is 2.
    """
    from sim.scenario.kinds import referenced_files
    from sim.scenario.schema import ScenarioError

    try:
        checked = load_checked(args.file, args.kind)
    except ScenarioError as error:
        return preview_invalid(args, error)
    if checked.kind not in ("track", "rig", "pitch"):  # an experiment: the track or rig it names
        refs = referenced_files(checked)
        if not refs:
            raise InputError(f"{checked.path}: names no track or rig to preview")
        checked = load_checked(str(refs[0][1]))
    out = output_file(args.output or MEDIA / "scenario" / f"{Path(args.file).stem}.png")
    if out.suffix.lower() != ".png":
        raise InputError(f"--output: must end in .png, got {out}")
    from sim.figures.preview import rig_preview, track_preview

    if checked.kind not in ("track", "rig", "pitch"):
        raise InputError(f"{checked.path}: no preview for kind {checked.kind}")
    with writing(out):
        if checked.kind == "pitch":
            from sim.figures.pitch import pitch_figure

            path = pitch_figure(checked.spec, out)
        elif checked.kind == "track":
            path = track_preview(checked.spec.build(), out)
        else:
            path = rig_preview(checked.spec, out)
    wrote([path])
    return 0


def preview_invalid(args: argparse.Namespace, error: Exception) -> int:
    """Draw a track file that fails its checks, problems marked; re-raise when it cannot be built."""
    from sim.figures.preview import track_preview
    from sim.scenario.kinds import check_file, spec_kinds
    from sim.scenario.schema import ScenarioError, from_mapping, read_toml

    path = locate(args.file)
    checked = check_file(path, spec_kinds(), args.kind)
    if checked.kind != "track":
        raise error
    text, data = read_toml(path)
    try:
        spec = from_mapping(spec_kinds()["track"], data, source=str(path), text=text, base=path.parent,
                            cross_check=False, strict=False)
        track = spec.build()
    except (ScenarioError, ValueError, ArithmeticError):  # a field itself is wrong: nothing to draw
        raise error from None
    out = output_file(args.output or MEDIA / "scenario" / f"{Path(args.file).stem}.png")
    if out.suffix.lower() != ".png":
        raise InputError(f"--output: must end in .png, got {out}")
    problems = list(checked.problems)
    with writing(out):
        drawn = track_preview(track, out, problems=[(p.key, p.message) for p in problems])
    for problem in problems:
        warn(str(problem))
    wrote([drawn])
    say(f"{path}: {len(problems)} problem{'s' * (len(problems) != 1)}, marked in the picture")
    return 2


def output_file(path: Path) -> Path:
    """``--output`` must name a file: an existing folder there is a one-line error."""
    if path.is_dir():
        raise InputError(f"--output: {path} is a folder; give a file name")
    return path


@contextlib.contextmanager
def writing(path: Path) -> Iterator[None]:
    """Turn an OS error while writing ``path`` (a parent that is a file, no permission) into one line."""
    try:
        yield
    except OSError as error:
        raise InputError(f"--output: cannot write {path} ({error.strerror or error})") from None


def reference_page() -> str:
    """The whole ``scenarios/README.md``: the introduction and one reference per kind."""
    from sim.scenario.kinds import spec_kinds
    from sim.scenario.reference import markdown as reference_markdown

    kinds = spec_kinds()
    order = [k for k in TITLES if k in kinds] + sorted(k for k in kinds if k not in TITLES)
    parts = [INTRO.replace("{limits}", limits_text())] + [reference_markdown(kinds[k], TITLES.get(k, k))
                                                           for k in order]
    return "\n".join(parts)


def limits_text() -> str:
    """The limits every scenario file meets besides each key's range (a bullet of the introduction)."""
    from learners.reading import LIMITS, size_text
    from sim.scenario.schema import MAX_TEXT
    from sim.track.spec import LENGTH_PER_WIDTH, MAX_KERB_SEGMENTS, MAX_PIECES

    return (f"- **Limits.** A scenario file is a regular file of at most {size_text(LIMITS['scenario'])}; "
            f"a string is at most\n  {MAX_TEXT} characters. A track has at most {MAX_PIECES} pieces, a "
            f"centre line of at most\n  {LENGTH_PER_WIDTH} × W and at most {MAX_KERB_SEGMENTS:_} kerb "
            "chords over its bends. These and the\n  ranges below keep every file that checks ok "
            "quick to load, learn on and draw.")


def run_reference(args: argparse.Namespace) -> int:
    """Write (or, with --check, compare) the reference page."""
    from sim.atomic import write_text
    from sim.scenario.files import shipped_dir

    target = output_file(args.output or shipped_dir() / "README.md")
    page = reference_page()
    if args.check:
        current = target.read_bytes().decode("utf-8", errors="replace") if target.is_file() else ""
        if current != page:
            warn(f"{target}: out of date; run steer scenario reference")
            return 2
        say(f"{target}: up to date")
        return 0
    with writing(target):
        write_text(target, page)
    wrote([target])
    return 0


def _bench_big_track(quick: bool) -> list[BenchRow]:
    """Load and check a 200-piece track (acceptance: under 200 ms), against parsing its TOML alone."""
    import tempfile
    import time
    import tomllib

    from sim.scenario.kinds import check_file, spec_kinds
    from sim.track.generated import zigzag_track

    kinds = spec_kinds()
    text = zigzag_track(200)
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "big.toml"
        path.write_text(text, encoding="utf-8")
        best, parse = float("inf"), float("inf")
        for _ in range(2 if quick else 5):
            t0 = time.perf_counter()
            checked = check_file(path, kinds)
            t1 = time.perf_counter()
            tomllib.loads(text)
            best, parse = min(best, t1 - t0), min(parse, time.perf_counter() - t1)
    if checked.problems:
        raise InputError(f"benchmark track has problems: {checked.problems[0]}")
    ms = best * 1e3
    return [BenchRow("scenario check, 200-piece track (178 m, W = 0.5 m)", ms, "ms",
                     "tomllib.loads of the file", parse * 1e3, "< 200 ms", ms < 200)]


def _bench_shipped_tracks(quick: bool) -> list[BenchRow]:
    """Learn (ε-greedy, race_thesis settings) and validate on shipped tracks: a new track is data only."""
    from sim.race.experiment import TIES, learn, run_validation
    from sim.race.spec import RaceExperimentSpec
    from sim.scenario.files import resolve
    from sim.scenario.schema import load
    from sim.track.spec import TrackSpec

    spec = load(RaceExperimentSpec, resolve("race_thesis", "experiments"))
    rows = []
    for name in ("hairpin", "circuit") if quick else ("hairpin", "circuit", "oval", "s_bend", "chicane"):
        track = load(TrackSpec, resolve(name, "tracks")).build()
        learnt = learn(spec, track, 2026)
        act = learnt.policy.controller(TIES)
        val = run_validation(spec, learnt.env, learnt.grid, act, keep=False)
        n = len(val.runs)
        rows.append(BenchRow(f"learn + validate on {name}: starts finished (seed 2026, {spec.episode_count} "
                             f"episodes; infeasible {len(val.infeasible)})", float(val.finished), f"of {n}",
                             "feasible starts", float(n - len(val.infeasible)), "≥ 80 % of starts",
                             val.finished >= 0.8 * n))
    return rows


BENCHMARKS = [Benchmark("scenario check 200 pieces", _bench_big_track),
              Benchmark("scenario tracks learnt and validated", _bench_shipped_tracks)]
