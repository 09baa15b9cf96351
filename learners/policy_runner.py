"""Dependency-free policy runner: what a game embeds (standard library only; copy this file alone).

    runner = PolicyRunner("policy.json")         # a file written by learners.policy.Policy.save
    nudge = runner.decide([d, v])                 # raw state variables → action value

Values outside the grid go to its end cells. ``expected=True`` returns Σ π*(s, a)·value(a)
(thesis 3.7.1 and the end of 5.6) instead of the greedy value (3.7.2, lowest index on ties).
"""

import json
from bisect import bisect_right


def _reject(name):
    raise ValueError(f"{name} is not allowed in a policy file")


class PolicyRunner:
    """Raw state variables → action value, from a steer-policy JSON file (version 1)."""

    def __init__(self, path, expected=False):
        """Load ``path``; any malformed content raises ValueError (a game catches just that)."""
        with open(path, encoding="utf-8") as f:
            doc = json.load(f, parse_constant=_reject)
        if not isinstance(doc, dict) or doc.get("format") != "steer-policy" or doc.get("version") != 1:
            raise ValueError(f"{path}: not a version-1 steer-policy file")
        try:
            self._build(doc, expected, path)
        except (KeyError, TypeError, IndexError, AttributeError) as exc:
            raise ValueError(f"{path}: malformed steer-policy file ({type(exc).__name__}: {exc})") from None

    def _build(self, doc, expected, path):
        self.edges = [[float(e) for e in axis["edges"]] for axis in doc["grid"]["axes"]]
        self.cells = [len(e) - 1 for e in self.edges]
        self.strides = [1] * len(self.cells)
        for k in range(len(self.cells) - 2, -1, -1):
            self.strides[k] = self.strides[k + 1] * self.cells[k + 1]
        values = [float(v) for v in doc["actions"]["values"]]
        self.table = []
        for row in doc["q"]:
            if not values or len(row) != len(values):
                raise ValueError(f"{path}: table shape does not match the grid and actions")
            best = max(row)
            tied = [i for i, q in enumerate(row) if q == best]
            self.table.append(sum(values[i] for i in tied) / len(tied) if expected else values[tied[0]])
        if not self.cells or len(self.table) != self.strides[0] * self.cells[0]:
            raise ValueError(f"{path}: table shape does not match the grid and actions")
        self._plan = list(zip(self.edges, self.cells, self.strides, strict=True))
        if len(self.cells) == 2:
            self.decide = self._decide2

    def _decide2(self, variables):
        """:meth:`decide` unrolled for two state variables (the caravan's and the race's grids)."""
        (e0, c0, s0), (e1, c1, _) = self._plan
        i, j = bisect_right(e0, variables[0]) - 1, bisect_right(e1, variables[1]) - 1
        i = 0 if i < 0 else c0 - 1 if i >= c0 else i
        return self.table[i * s0 + (0 if j < 0 else c1 - 1 if j >= c1 else j)]

    def state(self, variables):
        """The state index of the raw state variables (clipped to the grid's end cells)."""
        s = 0
        for v, (edges, cells, stride) in zip(variables, self._plan, strict=True):
            i = bisect_right(edges, v) - 1
            s += stride * (0 if i < 0 else cells - 1 if i >= cells else i)
        return s

    def decide(self, variables):
        """The action value for the raw state variables."""
        return self.table[self.state(variables)]
