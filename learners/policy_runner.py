"""Dependency-free policy runner: what a game embeds (standard library only; copy this file alone).

    runner = PolicyRunner("policy.json")         # a file written by learners.policy.Policy.save
    nudge = runner.decide([d, v])                 # raw state variables → action value

Values outside the grid go to its end cells. ``expected=True`` returns Σ π*(s, a)·value(a)
(thesis 3.7.1 and the end of 5.6) instead of the greedy value (3.7.2; ties by the file's rule:
version 1 the lowest index, version 2 its ``"ties"``, ``"lowest-index"`` or ``"smallest-nudge"``,
the smallest |value| and then the lowest index).

A file that breaks the malformed-policy contract (``learners/runners/GUIDE.md``, "What every
runner refuses") raises :class:`ValueError` with the contract's one-line message, the same text
the C, C#, GDScript and JavaScript runners give; nothing else is raised for any file content.
"""

import json
from bisect import bisect_right
from json.decoder import scanstring  # type: ignore[attr-defined]  # (C or pure Python; public since 2.6)

DEPTH = 64  # deepest nesting of JSON arrays and objects accepted
_INF = {"-inf": -float("inf"), "+inf": float("inf"), "inf": float("inf")}
TIES = ("lowest-index", "smallest-nudge")


def _int(text):
    """A JSON integer as the nearest double (a huge one becomes ±inf, refused where it is read)."""
    x = float(text)
    return 0.0 if x == 0 else x  # JSON -0 is the integer 0: +0.0


def _first_too_deep(text):
    """Where the first bracket nested deeper than DEPTH opens (strings skipped), or None.

    Exact while the text is valid JSON up to there; past a bad string it stops (the parse stops
    there too, before any later bracket).
    """
    if text.count("[") + text.count("{") <= DEPTH:
        return None
    depth, at = 0, {c: text.find(c) for c in '"[]{}'}
    while True:
        i = min((p for p in at.values() if p >= 0), default=-1)
        if i < 0:
            return None
        c = text[i]
        if c == '"':
            try:
                i = scanstring(text, i + 1)[1] - 1
            except ValueError:
                return None
        elif c in "[{":
            depth += 1
            if depth > DEPTH:
                return i
        else:
            depth -= 1
        for k, p in at.items():
            if 0 <= p <= i:
                at[k] = text.find(k, i + 1)


def _parse(text, where):
    """The JSON document; the first problem from the left is the one reported (syntax or depth)."""
    constants = []  # NaN, Infinity, -Infinity: Python's json reads them, JSON has none
    decoder = json.JSONDecoder(parse_constant=constants.append, parse_int=_int)
    deep = _first_too_deep(text)
    try:
        doc = decoder.decode(text if deep is None else text[:deep])
    except json.JSONDecodeError as error:
        if deep is None or error.pos < deep or constants:
            raise ValueError(f"{where}: not valid JSON") from None
        raise ValueError(f"{where}: nested more than {DEPTH} levels deep") from None
    except RecursionError:  # not reached: the depth is checked first
        raise ValueError(f"{where}: nested more than {DEPTH} levels deep") from None
    if constants:
        raise ValueError(f"{where}: not valid JSON")
    return doc


def _number(x, where):
    if type(x) is not float:  # (every JSON number is read as a float; true/false and text are not)
        raise ValueError(f"{where}: not a number")
    if x - x != 0.0:  # ±inf (NaN cannot come from JSON)
        raise ValueError(f"{where}: out of range")
    return x


def _edge(x, where):
    if type(x) is str and x in _INF:
        return _INF[x]
    if type(x) is not float:
        raise ValueError(f'{where}: not a number, "-inf" or "+inf"')
    return _number(x, where)


def _member(obj, key, kind, where):
    if key not in obj:
        raise ValueError(f"{where}: missing")
    value = obj[key]
    if not isinstance(value, kind):
        raise ValueError(f"{where}: not {'an object' if kind is dict else 'a list'}")
    return value


class PolicyRunner:
    """Raw state variables → action value, from a steer-policy JSON file (version 1 or 2)."""

    def __init__(self, path, expected=False):
        """Load ``path``; a file that breaks the contract raises ValueError (a game catches just that)."""
        try:
            with open(path, "rb") as f:
                data = f.read()
        except (OSError, ValueError, TypeError):
            raise ValueError(f"{path}: cannot read the policy file") from None
        try:
            text = data.decode("utf-8")
        except UnicodeDecodeError:
            raise ValueError(f"{path}: not valid JSON") from None
        self._build(_parse(text, path), expected, path)

    def _build(self, doc, expected, path):
        version = doc.get("version") if isinstance(doc, dict) else None
        if not isinstance(doc, dict) or doc.get("format") != "steer-policy" or type(version) is not float \
                or version not in (1.0, 2.0):
            raise ValueError(f"{path}: not a version-1 or version-2 steer-policy file")
        self.ties = "lowest-index"
        if version == 2.0:
            if "ties" not in doc:
                raise ValueError(f"{path}: ties: missing")
            if doc["ties"] not in TIES or type(doc["ties"]) is not str:
                raise ValueError(f'{path}: ties: not "lowest-index" or "smallest-nudge"')
            self.ties = doc["ties"]
        grid = _member(doc, "grid", dict, f"{path}: grid")
        axes = _member(grid, "axes", list, f"{path}: grid.axes")
        if not axes:
            raise ValueError(f"{path}: grid.axes: empty")
        self.edges = []
        for k, axis in enumerate(axes):
            where = f"{path}: grid.axes[{k}]"
            if not isinstance(axis, dict):
                raise ValueError(f"{where}: not an object")
            edges = _member(axis, "edges", list, f"{where}.edges")
            if len(edges) < 2:
                raise ValueError(f"{where}.edges: fewer than 2 edges")
            row = []
            for i, e in enumerate(edges):
                row.append(_edge(e, f"{where}.edges[{i}]"))
                if i and not row[i] > row[i - 1]:
                    raise ValueError(f"{where}.edges[{i}]: not above the edge before it")
            self.edges.append(row)
        actions = _member(doc, "actions", dict, f"{path}: actions")
        jvalues = _member(actions, "values", list, f"{path}: actions.values")
        if not jvalues:
            raise ValueError(f"{path}: actions.values: empty")
        values = [_number(v, f"{path}: actions.values[{a}]") for a, v in enumerate(jvalues)]
        q = _member(doc, "q", list, f"{path}: q")
        self.cells = [len(e) - 1 for e in self.edges]
        states = 1
        for c in self.cells:  # the product, checked against the rows before it can grow past them
            if states > len(q) // c:
                states = -1
                break
            states *= c
        if states != len(q):
            raise ValueError(f"{path}: q: {len(q)} rows, not one per state of the grid")
        self.strides = [1] * len(self.cells)
        for k in range(len(self.cells) - 2, -1, -1):
            self.strides[k] = self.strides[k + 1] * self.cells[k + 1]
        nudge = self.ties == "smallest-nudge"
        self.table = [self._choose(row, values, expected, nudge, f"{path}: q[{r}]")
                      for r, row in enumerate(q)]
        self._plan = list(zip(self.edges, self.cells, self.strides, strict=True))
        if len(self.cells) == 2:
            self.decide = self._decide2

    @staticmethod
    def _choose(row, values, expected, nudge, where):
        """The greedy or expected action value of one row of Q.

        Greedy ties go to the lowest index, or (``nudge``) to the smallest |value|, then the lowest index.
        """
        if not isinstance(row, list):
            raise ValueError(f"{where}: not a list")
        if len(row) != len(values):
            raise ValueError(f"{where}: {len(row)} values, not one per action")
        qs = [_number(x, f"{where}[{a}]") for a, x in enumerate(row)]
        best = max(qs)
        tied = [i for i, x in enumerate(qs) if x == best]
        if not expected:
            return values[min(tied, key=lambda i: abs(values[i])) if nudge else tied[0]]
        total = 0.0
        for i in tied:  # summed in index order (not sum(): Python >= 3.12 compensates)
            total += values[i]
        return total / len(tied)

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
