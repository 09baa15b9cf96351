"""Learning and validation records: a scene, runs of snapshots and metadata, as versioned JSON.

A record is what ``steer render`` re-renders, so the look can change without relearning.
``.json.gz`` is written compressed (deterministically: no timestamp in the gzip header).
"""

from __future__ import annotations

import gzip
import json
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from learners.errors import InputError
from learners.reading import check_depth, gunzip, parse_json, read_bytes
from sim.atomic import write_bytes
from sim.snapshot import Scene, Snapshot, scene_from_dict, scene_to_dict

FORMAT = "steer-record"
VERSION = 1
KINDS = ("learning", "validation")


@dataclass(frozen=True)
class Record:
    """A loaded record.

    Attributes:
        kind: ``"learning"`` (runs are episodes) or ``"validation"`` (runs are start states).
        scene: what does not move.
        runs: (label, snapshots) per episode or start, e.g. ``("episode 12", [...])``,
            ``("start 3: finish", [...])``.
        meta: free JSON metadata (e.g. ``lengths`` of every episode, rule, seed).
    """

    kind: str
    scene: Scene
    runs: list[tuple[str, list[Snapshot]]]
    meta: dict[str, Any] = field(default_factory=dict)

    def episodes(self) -> list[tuple[int, list[Snapshot]]]:
        """Runs as (episode number, snapshots).

        The number is the label's first integer ("episode 12: 45 steps" → 12), else the index.
        """
        out = []
        for i, (label, snaps) in enumerate(self.runs):
            numbers = re.findall(r"\d+", label)
            out.append((int(numbers[0]) if numbers else i, snaps))
        return out


def save_record(path: str | Path, kind: str, scene: Scene, runs: Sequence[tuple[str, Sequence[Snapshot]]],
                meta: dict[str, Any] | None = None) -> Path:
    """Write a record atomically (``.json`` or ``.json.gz``); return its path."""
    if kind not in KINDS:
        raise ValueError(f"kind must be one of {KINDS}, got {kind!r}")
    document = {"format": FORMAT, "version": VERSION, "kind": kind, "scene": scene_to_dict(scene),
                "runs": [{"label": str(label), "snapshots": [s.to_dict() for s in snaps]}
                         for label, snaps in runs],
                "meta": dict(meta or {})}
    text = json.dumps(document, sort_keys=True, separators=(",", ":"), allow_nan=False,
                      ensure_ascii=False).encode("utf-8")
    target = Path(path)
    if target.suffix == ".gz":
        text = gzip.compress(text, compresslevel=6, mtime=0)
    return write_bytes(target, text)


def _read(target: Path) -> Any:
    """Parse the file's JSON (gunzipping if needed, within the record cap); InputError, one line."""
    data = read_bytes(target, "record")
    if not data.strip():
        raise InputError(f"{target}: empty file (a truncated record, or not a steer record)")
    if data[:2] == b"\x1f\x8b":
        data = gunzip(data, "record", str(target))
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        raise InputError(f"{target}: not a steer record (not UTF-8 JSON text)") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as error:
        if text.lstrip()[:1] in ("{", "[") and error.pos >= len(text.rstrip()) - 1:
            raise InputError(f"{target}: truncated record (JSON ends early at byte {error.pos})") from None
        raise InputError(f"{target}: not a steer record (not JSON: {error.msg} at line "
                         f"{error.lineno})") from None
    except (RecursionError, ValueError, OverflowError):
        return parse_json(text, str(target), what="steer record JSON")  # one line saying why


MAX_EXTENT = 1e6  # [m] largest side of a record's bounds (and distance of anything from them)


def scene_problem(scene: Scene, runs: Sequence[tuple[str, Sequence[Snapshot]]]) -> str | None:
    """What makes a scene undrawable (a film's scale comes from the bounds), or None.

    The bounds must enclose an area of sides up to MAX_EXTENT; bodies may not be larger than
    the bounds, nor poses and kerbs farther from them than their size (a renderer would draw
    a 1e308 m disc, or divide by a zero-width view).
    """
    xmin, ymin, xmax, ymax = scene.bounds
    side = max(xmax - xmin, ymax - ymin)
    if not (xmax > xmin and ymax > ymin):
        return f"bounds {list(scene.bounds)} enclose no area"
    if side > MAX_EXTENT or max(abs(v) for v in scene.bounds) > MAX_EXTENT:
        return f"bounds {list(scene.bounds)} are over {MAX_EXTENT:g} m"
    for body in scene.bodies:
        sizes = (body.length, body.width, body.radius, body.wheel_length, body.wheel_width)
        if any(not 0 <= v <= side for v in sizes):
            return f"body {body.name!r} has a size outside [0, {side:g} m] (the bounds' largest side)"
    lo_x, hi_x, lo_y, hi_y = xmin - side, xmax + side, ymin - side, ymax + side
    points = [p for kerb in scene.kerbs for p in kerb]
    points += [(pose.x, pose.y) for _, snaps in runs for snap in snaps for pose in snap.poses]
    for x, y in points:
        if not (lo_x <= x <= hi_x and lo_y <= y <= hi_y):
            return f"point ({x:g}, {y:g}) is far outside the bounds {list(scene.bounds)}"
    return None


def load_record(path: str | Path) -> Record:
    """Read a record written by :func:`save_record`.

    Raises:
        InputError: one line naming the file, if it is missing, truncated, of another version,
            not a steer record, or malformed.
    """
    target = Path(path)
    doc = _read(target)
    check_depth(doc, str(target))
    if not isinstance(doc, dict) or doc.get("format") != FORMAT:
        raise InputError(f"{target}: not a steer record (no \"format\": \"{FORMAT}\")")
    if doc.get("version") != VERSION:
        raise InputError(f"{target}: record version {doc.get('version')!r}; this steer reads version "
                         f"{VERSION}")
    if doc.get("kind") not in KINDS:
        raise InputError(f"{target}: record kind {doc.get('kind')!r} is not one of {', '.join(KINDS)}")
    try:
        scene = scene_from_dict(doc["scene"])
        runs = [(str(r["label"]), [Snapshot.from_dict(s) for s in r["snapshots"]]) for r in doc["runs"]]
        meta = dict(doc.get("meta") or {})
    except (KeyError, TypeError, ValueError, AttributeError, OverflowError) as error:
        raise InputError(f"{target}: malformed record ({type(error).__name__}: {str(error)[:200]})") from None
    if not runs:
        raise InputError(f"{target}: record has no runs to show")
    lengths = meta.get("lengths")
    if lengths is not None and not (isinstance(lengths, list) and all(
            isinstance(n, int) and not isinstance(n, bool) and n >= 0 for n in lengths)):
        raise InputError(f"{target}: malformed record (meta.lengths must be a list of episode lengths, "
                         f"whole numbers ≥ 0)")
    problem = scene_problem(scene, runs)
    if problem:
        raise InputError(f"{target}: malformed record ({problem})")
    for label, snaps in runs:
        if not snaps or any(len(s.poses) != len(scene.bodies) for s in snaps):
            raise InputError(f"{target}: malformed record (run {label!r} is empty or its poses do not "
                             f"match the scene's {len(scene.bodies)} bodies)")
    return Record(doc["kind"], scene, runs, meta)
