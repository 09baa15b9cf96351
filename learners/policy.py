"""Learnt policies (thesis 3.7, end of 5.6) and their versioned JSON document.

- greedy π(s) = argmax_a Q(s, a) (3.7.2);
- the tie-aware stochastic π*(s, a) = 1/n over the n tied maxima (3.7.1);
- the expected action Σ_a π*(s, a)·value(a) (the 5.6 listing's Δα*(s)).

The JSON document holds the aggregation boundaries, the action values, Q, n(s, a) and a free
``meta`` (scenario, seed, scenario hash...). Floats are written with ``repr`` so a load gives
back exactly the saved table; ±inf grid edges are the strings ``"+inf"``/``"-inf"``. A game
loads it with :mod:`learners.policy_runner` (standard library only).

Format versions: 1 (ties go to the lowest index); 2 adds ``"ties"``, the greedy tie rule
(``"lowest-index"`` or ``"smallest-nudge"``), so validation, the Python runner and every language
runner choose the same action on a tied row. A policy whose rule is the lowest index is written
as version 1 (the bytes earlier versions wrote); both versions are read.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any, Literal

import numpy as np

from learners.aggregation import ActionSet, Grid
from learners.atomic import atomic_path
from learners.errors import InputError
from learners.reading import parse_json, read_bytes

FORMAT = "steer-policy"
Ties = Literal["lowest-index", "smallest-nudge"]
TIE_RULES: tuple[Ties, ...] = ("lowest-index", "smallest-nudge")
VERSION = 2  # the newest version written; VERSIONS are read
VERSIONS = (1, 2)


def provenance(scenario: str, seed: int, scenario_text: str | bytes, **extra: Any) -> dict[str, Any]:
    """The ``meta`` a learning run records: scenario name, seed and the SHA-256 of the scenario file."""
    data = scenario_text.encode("utf-8") if isinstance(scenario_text, str) else scenario_text
    return {"scenario": scenario, "seed": int(seed), "scenario_sha256": hashlib.sha256(data).hexdigest(),
            **extra}


class Policy:
    """A learnt table with its aggregation.

    Args:
        grid: the state aggregation.
        actions: action values.
        q: Q(s, a), (S, A).
        counts: n(s, a), (S, A).
        meta: provenance (scenario, seed, scenario hash, selection rule ...); JSON-serialisable.
        ties: the greedy tie rule :meth:`greedy` uses unless told another, stored in the file.
    """

    def __init__(self, grid: Grid, actions: ActionSet, q: np.ndarray, counts: np.ndarray,
                 meta: Mapping[str, Any] | None = None, ties: Ties = "lowest-index") -> None:
        if ties not in TIE_RULES:
            raise InputError(f"policy: ties must be one of {', '.join(TIE_RULES)}, got {ties!r}")
        self.grid, self.actions, self.ties = grid, actions, ties
        self.q = np.array(q, dtype=np.float64)
        self.counts = np.array(counts, dtype=np.int64)
        self.meta = dict(meta or {})
        shape = (grid.n_states, len(actions))
        if self.q.shape != shape or self.counts.shape != shape:
            raise InputError(f"policy: q {self.q.shape} and counts {self.counts.shape} must be {shape}")
        if not np.all(np.isfinite(self.q)):
            raise InputError("policy: q contains NaN or inf")
        if np.any(self.counts < 0):
            raise InputError("policy: counts must be ≥ 0")
        self._rows = self.q.tolist()
        values = self.actions.values
        self._by_magnitude = sorted(range(len(values)), key=lambda a: (abs(values[a]), a))

    def greedy(self, state: int, ties: Ties | None = None) -> int:
        """π(s) (3.7.2): argmax of Q(s, ·); ties to the lowest index, or to the smallest |value| first.

        ``"smallest-nudge"`` is the racing car's rule: a state never learnt (all Q equal) keeps its
        heading (Δα = 0) instead of steering hard; among equal |value| the lowest index wins.
        ``ties=None``: the policy's own rule (:attr:`ties`).
        """
        ties = self.ties if ties is None else ties
        row = self._rows[state]
        best = max(row)
        if ties == "lowest-index":
            return row.index(best)
        return next(a for a in self._by_magnitude if row[a] == best)

    def controller(self, ties: Ties | None = None) -> Callable[[np.ndarray], int]:
        """Observation → greedy action index (:meth:`greedy` of the observation's state)."""
        index, greedy = self.grid.index, self.greedy
        return lambda obs: greedy(index(obs), ties)

    def stochastic(self, state: int) -> np.ndarray:
        """π*(s, ·) (3.7.1): 1/n on each of the n actions tied at the maximum, 0 elsewhere."""
        row = self.q[state]
        tied = row == row.max()
        return tied / np.count_nonzero(tied)

    def expected_action(self, state: int) -> float:
        """Σ_a π*(s, a)·value(a), the deterministic control of the 5.6 listing.

        Summed as the runner does (tied values, then ÷ n), so both give the same float.
        """
        row = self._rows[state]
        best = max(row)
        tied = [float(self.actions.values[i]) for i, q in enumerate(row) if q == best]
        return sum(tied) / len(tied)

    def act(self, values: Any, *, expected: bool = False) -> float:
        """Action value for raw state variables ``values`` (greedy, the policy's tie rule; or expected)."""
        s = self.grid.index(values)
        if s < 0:
            raise ValueError(f"policy.act: state {list(values)} outside the grid")
        return self.expected_action(s) if expected else self.actions.values[self.greedy(s)]

    def with_ties(self, ties: Ties) -> Policy:
        """The same table with another tie rule."""
        return Policy(self.grid, self.actions, self.q, self.counts, self.meta, ties)

    def to_dict(self) -> dict[str, Any]:
        """The versioned JSON document as a dict (version 1 for the lowest-index rule, else 2)."""
        rule = {} if self.ties == "lowest-index" else {"ties": self.ties}
        return {"format": FORMAT, "version": 1 if not rule else VERSION, **rule, "grid": self.grid.to_dict(),
                "actions": self.actions.to_dict(), "q": self.q.tolist(), "counts": self.counts.tolist(),
                "meta": self.meta}

    def dumps(self) -> str:
        """The JSON text (sorted keys, no NaN; byte-stable for the same table)."""
        try:
            return json.dumps(self.to_dict(), sort_keys=True, allow_nan=False, indent=1) + "\n"
        except (TypeError, ValueError) as exc:
            raise InputError(f"policy: cannot write as JSON ({exc})") from None

    def save(self, path: str | os.PathLike) -> Path:
        """Write the JSON document atomically (temp file in the same folder, then rename)."""
        with atomic_path(path) as tmp:
            tmp.write_text(self.dumps(), encoding="utf-8")
        return Path(path)

    @classmethod
    def from_dict(cls, d: Any, where: str = "policy") -> Policy:
        """Rebuild from :meth:`to_dict`; any problem raises a one-line :class:`InputError`."""
        if not isinstance(d, dict):
            raise InputError(f"{where}: not a JSON object")
        if "format" not in d:
            raise InputError(f"{where}: not a {FORMAT} file (no 'format' key; a policy is the "
                             "policy.json a learning run writes)")
        for key in ("format", "version", "grid", "actions", "q", "counts", "meta"):
            if key not in d:
                raise InputError(f"{where}: missing key {key!r}")
        if d["format"] != FORMAT:
            raise InputError(f"{where}: format is {d['format']!r}, expected {FORMAT!r}")
        if d["version"] not in VERSIONS or isinstance(d["version"], bool):
            raise InputError(f"{where}: version {d['version']!r} not supported (this build reads "
                             f"{' and '.join(map(str, VERSIONS))})")
        ties: Ties = "lowest-index"
        if d["version"] == 2:
            rule = d.get("ties")
            if not isinstance(rule, str) or rule not in TIE_RULES:
                raise InputError(f"{where}.ties: expected one of {', '.join(TIE_RULES)} (version 2), "
                                 f"got {rule!r:.60}")
            ties = "smallest-nudge" if rule == "smallest-nudge" else "lowest-index"
        grid = Grid.from_dict(_mapping(d["grid"], f"{where}.grid"), f"{where}.grid")
        actions = ActionSet.from_dict(_mapping(d["actions"], f"{where}.actions"), f"{where}.actions")
        shape = (grid.n_states, len(actions))
        q = _table(d["q"], shape, f"{where}.q", float)
        counts = _table(d["counts"], shape, f"{where}.counts", int)
        if not isinstance(d["meta"], dict):
            raise InputError(f"{where}.meta: must be an object")
        q_array, n_array = np.array(q, dtype=np.float64), np.array(counts, dtype=np.int64)
        return cls(grid, actions, q_array, n_array, d["meta"], ties)

    @classmethod
    def load(cls, path: str | os.PathLike) -> Policy:
        """Read a policy JSON file; a missing, malformed or tampered file raises :class:`InputError`."""
        path = Path(path)
        data = read_bytes(path, "policy")
        if data[:2] == b"\x1f\x8b":
            raise InputError(f"{path}: not a policy JSON file (gzip; a policy is plain JSON text)")
        try:  # strict UTF-8, as every runner reads it (json.loads of bytes would take a BOM and surrogates)
            text = data.decode("utf-8")
        except UnicodeDecodeError:
            raise InputError(f"{path}: not valid policy JSON (not UTF-8 text)") from None
        d = parse_json(text, str(path), what="policy JSON")
        return cls.from_dict(d, str(path))


def _mapping(x: Any, where: str) -> Mapping[str, Any]:
    if not isinstance(x, dict):
        raise InputError(f"{where}: must be an object")
    return x


def _table(rows: Any, shape: tuple[int, int], where: str, kind: type) -> list[list[Any]]:
    """Check a nested list has ``shape`` and holds finite numbers of ``kind``."""
    if not isinstance(rows, list) or len(rows) != shape[0]:
        got = len(rows) if isinstance(rows, list) else type(rows).__name__
        raise InputError(f"{where}: expected {shape[0]} rows of {shape[1]}, got {got} rows")
    for i, row in enumerate(rows):
        if not isinstance(row, list) or len(row) != shape[1]:
            raise InputError(f"{where}[{i}]: expected {shape[1]} values")
        for x in row:
            number = isinstance(x, int) if kind is int else isinstance(x, int | float)
            ok = not isinstance(x, bool) and number
            if not ok or (kind is float and not _finite(x)) or (kind is int and not 0 <= x < 2**63):
                raise InputError(f"{where}[{i}]: bad value {x!r} (expected a finite "
                                 f"{'count in [0, 2⁶³)' if kind is int else 'number'})")
    return rows


def _finite(x: int | float) -> bool:
    """Whether ``x`` is a finite float (an int too large for a float is not: 10**400)."""
    try:
        return math.isfinite(x)
    except OverflowError:
        return False
