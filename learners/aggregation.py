"""State and action aggregation, thesis section 5.3.

A :class:`Grid` turns continuous state variables into one state index: each variable has explicit
cell boundaries (open ends ±inf allowed), the cells are half-open ``[e_i, e_{i+1})`` and the
per-variable indices are combined in row-major (C) order, like ``np.ravel_multi_index``. (The
thesis's Octave ``sub2ind([Nd, Nv], Di, Vi)`` is column-major; only the numbering differs.)
An :class:`ActionSet` is the list of action values (e.g. steering nudges in degrees).

Lookups are plain Python (``bisect`` on small lists): on a 2-variable grid they cost well under
a microsecond, several times less than going through numpy for one observation.
"""

from __future__ import annotations

import contextlib
import functools
import math
import sys
from bisect import bisect_right
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Literal

from numpy import ndarray

from learners.errors import InputError

Outside = Literal["clip", "report"]
_TIGHT_UNITS = ("°", "%", "")


def _number(x: float) -> str:
    if math.isinf(x):
        return "+∞" if x > 0 else "-∞"
    return f"{x:g}"


def _with_unit(x: float, unit: str) -> str:
    text = _number(x)
    if math.isinf(x) or unit in _TIGHT_UNITS:
        return text + unit if not math.isinf(x) else text
    return f"{text} {unit}"


def _edge_to_json(x: float) -> float | str:
    return ("+inf" if x > 0 else "-inf") if math.isinf(x) else x


def _edge_from_json(x: Any, where: str) -> float:
    if isinstance(x, str) and x in ("+inf", "-inf", "inf"):
        return float(x)
    if isinstance(x, bool) or not isinstance(x, int | float) or not abs(x) <= sys.float_info.max:  # NaN too
        raise InputError(f"{where}: edge must be a finite number or '+inf'/'-inf', got {x!r:.60}")
    return float(x)


@contextlib.contextmanager
def _named_errors(where: str, what: str) -> Iterator[None]:
    """Re-raise an InputError with ``where`` in front, and a KeyError/TypeError as a malformed ``what``."""
    try:
        yield
    except InputError as exc:
        if str(exc).startswith(where):
            raise
        raise InputError(f"{where}: {exc}") from None
    except (KeyError, TypeError, ValueError, OverflowError) as exc:
        raise InputError(f"{where}: malformed {what} ({type(exc).__name__}: {str(exc)[:200]})") from None


@dataclass(frozen=True)
class Axis:
    """One aggregated state variable.

    Attributes:
        name: symbol shown in descriptions, e.g. ``"φ"``.
        unit: display unit, e.g. ``"°"`` or ``"m"``.
        edges: increasing cell boundaries; the first may be -inf and the last +inf.
    """

    name: str
    unit: str
    edges: tuple[float, ...]

    def __post_init__(self) -> None:
        edges = tuple(float(e) for e in self.edges)
        object.__setattr__(self, "edges", edges)
        if len(edges) < 2:
            raise InputError(f"axis {self.name!r}: needs at least 2 edges, got {len(edges)}")
        if any(math.isnan(e) for e in edges):
            raise InputError(f"axis {self.name!r}: edges must not be NaN")
        if any(b <= a for a, b in zip(edges, edges[1:], strict=False)):
            raise InputError(f"axis {self.name!r}: edges must be strictly increasing, got {edges}")
        if any(math.isinf(e) for e in edges[1:-1]) or edges[0] == math.inf or edges[-1] == -math.inf:
            raise InputError(f"axis {self.name!r}: only the first edge may be -inf and the last +inf")

    @property
    def cells(self) -> int:
        """Number of cells, len(edges) − 1."""
        return len(self.edges) - 1

    def midpoints(self) -> list[float]:
        """Cell midpoints; an open end cell uses its finite edge ∓ half the neighbour's width."""
        e, out = self.edges, []
        for i in range(self.cells):
            lo, hi = e[i], e[i + 1]
            if math.isfinite(lo) and math.isfinite(hi):
                out.append(0.5 * (lo + hi))
                continue
            if not math.isfinite(lo) and not math.isfinite(hi):
                out.append(0.0)
                continue
            finite = hi if math.isinf(lo) else lo
            neighbour = i + 1 if math.isinf(lo) else i - 1
            if 0 <= neighbour < self.cells and all(math.isfinite(x) for x in e[neighbour:neighbour + 2]):
                half = 0.5 * (e[neighbour + 1] - e[neighbour])
            else:
                half = 0.0
            # inside the open cell even when half is 0 or below the finite edge's float spacing
            if math.isinf(lo):
                out.append(min(finite - half, math.nextafter(finite, -math.inf)))
            else:
                out.append(max(finite + half, finite))  # [finite, +inf) holds finite itself
        return out

    def describe(self, i: int) -> str:
        """``"φ ∈ [-2°, 0°)"`` for cell ``i`` (open ends shown with ∞ and a round bracket)."""
        lo, hi = self.edges[i], self.edges[i + 1]
        left = "(" if math.isinf(lo) else "["
        return f"{self.name} ∈ {left}{_with_unit(lo, self.unit)}, {_with_unit(hi, self.unit)})"


class Grid:
    """A product of axes: raw state variables → one state index (row-major).

    Args:
        axes: the aggregated variables, in observation order.
        outside: ``"clip"`` sends values beyond the edges to the end cells; ``"report"`` makes
            :meth:`index` return -1 for them.
    """

    def __init__(self, axes: Sequence[Axis], outside: Outside = "clip") -> None:
        if not axes:
            raise InputError("grid: needs at least one axis")
        if outside not in ("clip", "report"):
            raise InputError(f"grid: outside must be 'clip' or 'report', got {outside!r}")
        self.axes: tuple[Axis, ...] = tuple(axes)
        self.outside: Outside = outside
        self.shape: tuple[int, ...] = tuple(a.cells for a in self.axes)
        self.n_states: int = math.prod(self.shape)
        strides, acc = [], 1
        for n in reversed(self.shape):
            strides.append(acc)
            acc *= n
        self._strides = tuple(reversed(strides))
        self._plan = tuple((list(a.edges), a.cells, s) for a, s in zip(self.axes, self._strides, strict=True))
        if len(self.axes) == 2:
            self.index = self._fast_index2()  # type: ignore[method-assign, assignment]

    def _fast_index2(self) -> Callable[[Sequence[float]], int]:
        """A closure doing :meth:`index` for two variables (the caravan's and the race's case)."""
        (e0, c0, _), (e1, c1, _) = self._plan
        general = functools.partial(Grid.index, self)

        offset = c1 + 1

        def index2(values: Sequence[float]) -> int:
            kind = type(values)
            if kind is ndarray:
                values = values.tolist()  # type: ignore[attr-defined]
            elif kind is not list:
                values = list(values)
            i = bisect_right(e0, values[0])
            j = bisect_right(e1, values[1])
            if 0 < i <= c0 and 0 < j <= c1:
                return i * c1 + j - offset
            return general(values)

        index2.__doc__ = Grid.index.__doc__
        return index2

    def index(self, values: Sequence[float] | ndarray) -> int:
        """The state index of the raw state variables ``values`` (a sequence or 1-D array)."""
        if type(values) is not list:
            values = values.tolist() if isinstance(values, ndarray) else list(values)
        clip = self.outside == "clip"
        s = 0
        for v, (edges, cells, stride) in zip(values, self._plan, strict=True):
            i = bisect_right(edges, v) - 1
            if i < 0 or i >= cells or v != v:
                if v != v:
                    if clip:
                        raise ValueError(f"grid.index: NaN state variable in {values}")
                    return -1
                if i >= cells and v == edges[-1] == math.inf:
                    i = cells - 1
                elif clip:
                    i = 0 if i < 0 else cells - 1
                else:
                    return -1
            s += i * stride
        return s

    def cell(self, index: int) -> tuple[int, ...]:
        """Per-axis cell indices of state ``index``."""
        if not 0 <= index < self.n_states:
            raise IndexError(f"state index {index} outside 0..{self.n_states - 1}")
        return tuple((index // st) % n for st, n in zip(self._strides, self.shape, strict=True))

    def midpoint(self, index: int) -> tuple[float, ...]:
        """Midpoint of state ``index`` in every variable."""
        return tuple(a.midpoints()[i] for a, i in zip(self.axes, self.cell(index), strict=True))

    def axis_midpoints(self, axis_i: int) -> list[float]:
        """Cell midpoints of axis ``axis_i`` (open ends: finite edge ∓ half the neighbour width)."""
        return self.axes[axis_i].midpoints()

    def describe(self, index: int) -> str:
        """State ``index`` in words: ``"φ ∈ [-2°, 0°), Ψ ∈ [1°, 3°)"``."""
        return ", ".join(a.describe(i) for a, i in zip(self.axes, self.cell(index), strict=True))

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (±inf edges as the strings ``"+inf"``/``"-inf"``)."""
        return {
            "axes": [{"name": a.name, "unit": a.unit, "edges": [_edge_to_json(e) for e in a.edges]}
                     for a in self.axes],
            "outside": self.outside,
        }

    @classmethod
    def from_dict(cls, d: Mapping[str, Any], where: str = "grid") -> Grid:
        """Inverse of :meth:`to_dict`; bad content raises :class:`InputError` naming ``where``."""
        with _named_errors(where, "grid"):
            axes = [Axis(str(a["name"]), str(a["unit"]),
                         tuple(_edge_from_json(e, f"{where}.axes[{k}].edges") for e in a["edges"]))
                    for k, a in enumerate(d["axes"])]
            return cls(axes, d.get("outside", "clip"))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Grid) and self.axes == other.axes and self.outside == other.outside

    def __hash__(self) -> int:
        return hash((self.axes, self.outside))

    def __repr__(self) -> str:
        return f"Grid(shape={self.shape}, outside={self.outside!r})"


@dataclass(frozen=True)
class ActionSet:
    """The aggregated action values, e.g. steering nudges [-4, -1, 1, 4]° (thesis 4.3).

    Attributes:
        name: symbol, e.g. ``"Δφ"``.
        unit: display unit.
        values: action value per action index.
    """

    name: str
    unit: str
    values: tuple[float, ...]

    def __post_init__(self) -> None:
        values = tuple(float(v) for v in self.values)
        object.__setattr__(self, "values", values)
        if not values:
            raise InputError(f"action set {self.name!r}: needs at least one value")
        if not all(math.isfinite(v) for v in values):
            raise InputError(f"action set {self.name!r}: values must be finite, got {values}")

    def __len__(self) -> int:
        return len(self.values)

    def label(self, i: int) -> str:
        """Signed value with unit, e.g. ``"+4°"``."""
        v = self.values[i]
        text = f"{v:+g}"
        return text + self.unit if self.unit in _TIGHT_UNITS else f"{text} {self.unit}"

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {"name": self.name, "unit": self.unit, "values": list(self.values)}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any], where: str = "actions") -> ActionSet:
        """Inverse of :meth:`to_dict`; bad content raises :class:`InputError`."""
        with _named_errors(where, "action set"):
            values = d["values"]
            if any(isinstance(v, bool) or not isinstance(v, int | float) for v in values):
                raise InputError(f"{where}.values: must be numbers, got {values!r}")
            return cls(str(d["name"]), str(d["unit"]), tuple(values))
