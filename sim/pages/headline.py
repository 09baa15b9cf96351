"""The headline figures of a run, read from what it wrote (its report lines and ``policy.json``).

For a run folder without ``verdict.json`` (a bandit run, one written before verdicts): a run
with one shows its verdict's own facts. Nothing is computed here: each figure is a phrase the run
itself printed, found by its wording
(``validation of the policy on physics: 29/36 (81 %)``, ``finished 21/25 (84 %)``, ``P̄21 0.912``,
``9035 learning steps``), or a value the run recorded. Wall-clock times stay out (they are in
``run.json``): the same seed gives the same page.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from learners import reading
from learners.errors import InputError

_SHARE = r"(\d+/\d+ \(\d+ %\))"
_STARTS = (re.compile(r"validation of the policy on (\w+): " + _SHARE),
           re.compile(r"(?:validation|on [\w-]+)[^:]*: finished " + _SHARE),
           re.compile(r"finished " + _SHARE))
_P21_BAR = re.compile(r"P̄21(?: =|:)? ?([01](?:\.\d+)?)")
_STEPS = re.compile(r"(\d+) episodes\b.*?(\d+) learning steps")


def starts_finished(lines: Iterable[str]) -> str | None:
    """``29/36 (81 %) on physics`` from the first validation line, or None."""
    for line in lines:
        for pattern in _STARTS:
            m = pattern.search(line)
            if m:
                return f"{m.group(2)} on {m.group(1)}" if m.lastindex == 2 else m.group(1)
    return None


def p21_bar(lines: Iterable[str]) -> str | None:
    """The first P̄21 (5.8.3) a line prints, or None."""
    for line in lines:
        m = _P21_BAR.search(line)
        if m:
            return m.group(1)
    return None


def learning(lines: Iterable[str], meta: Mapping[str, Any]) -> str | None:
    """``20 episodes, 512 steps (51.2 s of driving at Δt 0.1 s)`` from the report's own line, or None.

    Pages of runs with a ``verdict.json`` show its learning fact instead (:class:`sim.report.Verdict`).
    """
    dt = meta.get("dt")
    for line in lines:
        m = _STEPS.search(line)
        if m:
            episodes, steps = int(m.group(1)), int(m.group(2))
            seconds = f" ({steps * float(dt):.1f} s of driving at Δt {float(dt):g} s)" if dt else ""
            return f"{episodes} episodes, {steps} steps{seconds}"
    return None  # not the policy's meta "episodes": a validation-aware run's is one round's, not the run's


def read_json(path: Path) -> dict[str, Any]:
    """A JSON object file, or {} if absent or not an object (a page shows what it can)."""
    try:
        data = reading.read_json(path, "policy")  # regular files only, size-capped
    except (InputError, OSError):
        return {}
    return data if isinstance(data, dict) else {}


def figures(lines: list[str], policy_meta: Mapping[str, Any]) -> dict[str, str]:
    """Label → value of every headline figure found (labels in plain words, thesis names after)."""
    found = {"starts finished (validation)": starts_finished(lines),
             "confidence in the learnt actions, P̄21 (5.8.3)": p21_bar(lines),
             "learning time": learning(lines, policy_meta)}
    return {k: v for k, v in found.items() if v}
