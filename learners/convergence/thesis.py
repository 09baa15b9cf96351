"""The thesis's printed numbers for chapter 2's convergence experiments (reference data only).

Settings are read from the text: Tables 2.15.1 and 2.16.1 say Q*(1)=1, Q*(2)=3.5, Q*(3)=2, but
their RR = 5 row is the same run (12-Jun-2017.17.50) as Table 2.17.1's row with Q* = (4, 3.5, 2),
so Q*(1) = 4 is used (with Q*(1) = 1 the "best" action would be the second). Tables 2.17.x use
RR = 5 and X = 500 (the shared rows are the RR = 5, X = 500 runs). V are reward variances.
"""

from __future__ import annotations

from dataclasses import dataclass

#: Table 2.11.1: Q*(3) (None = absent) → PMSMMPM printed (integrated over [-8, 8]).
TABLE_2_11_1: tuple[tuple[float | None, float], ...] = (
    (3.0, 0.63367), (2.0, 0.72872), (1.0, 0.75560), (-5.0, 0.76022), (None, 0.76025))
#: Table 2.11.1's Q*(1), Q*(2) and the common standard deviation of the sample means.
TABLE_2_11_1_TOP = (4.0, 3.0)
TABLE_2_11_1_SD = 1.0


@dataclass(frozen=True)
class StopRow:
    """One row of Tables 2.15.1–2.17.3: the setting and the printed statistics."""

    label: str
    means: tuple[float, ...]
    variances: tuple[float, ...]
    rr: int
    epochs: int
    optx: float
    optT: float
    mean_tx: float
    sdm_tx: float
    k_star: float
    median_tx: float
    sd_median_tx: float


_Q = (4.0, 3.5, 2.0)
_V = (1.0, 1.0, 1.0)
STOP_TABLES: dict[str, tuple[StopRow, ...]] = {
    "2.15.1": tuple(StopRow(f"X={x}", _Q, _V, 5, x, *vals) for x, vals in (
        (100, (98, 98, 58.8, 6.4, 38, 32, 5.00)), (200, (97, 97, 50.7, 3.4, 38, 26, 1.77)),
        (300, (95, 97, 52.9, 3.0, 38, 28, 4.33)), (400, (97, 97, 57.9, 2.7, 38, 34, 2.86)),
        (500, (97, 97, 59.1, 2.4, 38, 36, 3.73)))),
    "2.16.1": tuple(StopRow(f"RR={rr}", _Q, _V, rr, 500, *vals) for rr, vals in (
        (2, (88, 88, 47.0, 2.5, 38, 20, 1.40)), (3, (93, 94, 50.2, 2.4, 38, 27, 5.59)),
        (4, (97, 97, 60.3, 2.6, 38, 39, 2.80)), (5, (97, 97, 58.1, 2.2, 38, 38, 3.73)))),
    "2.17.1": tuple(StopRow(f"ΔQ={4 - q2:g}", (4.0, q2, 2.0), _V, 5, 500, *vals) for q2, vals in (
        (3.0, (99, 99, 28.6, 1.3, 26, 15, 0.04)), (3.5, (97, 97, 58.1, 2.2, 38, 38, 3.73)),
        (3.75, (90, 89, 97.6, 3.4, 44, 76, 11.18)))),
    "2.17.2": tuple(StopRow(f"V(1)={v:g}", (4.0, 3.0, 2.0), (v, 1.0, 1.0), 5, 500, *vals) for v, vals in (
        (1.0, (99, 99, 28.6, 1.3, 26, 15, 0.04)), (0.75, (99, 99, 27.6, 1.2, 23, 16, 0.36)),
        (0.5, (99, 99, 26.9, 1.2, 19, 15, 0.04)))),
    "2.17.3": tuple(StopRow(f"V(2)={v:g}", (4.0, 3.0, 2.0), (1.0, v, 1.0), 5, 500, *vals) for v, vals in (
        (1.0, (99, 99, 28.6, 1.3, 26, 15, 0.04)), (0.75, (99, 99, 21.9, 0.7, 23, 15, 0.04)),
        (0.5, (99, 99, 19.6, 0.4, 19, 15, 0.04)))),
}

@dataclass(frozen=True)
class TracePoint:
    """Where one printed path crossed 1 − δ."""

    t_x: int
    pmsmmpm: float
    rr: int = 0


@dataclass(frozen=True)
class Histogram:
    """Figure 2.15.1's readings."""

    rr: int
    at_first: int
    beyond_200: int


@dataclass(frozen=True)
class Optimum:
    """A figure's optimum point (k1*, k2*) and its setting (two actions)."""

    means: tuple[float, float]
    variances: tuple[float, float]
    k1: int
    k2: int

    @property
    def delta_q(self) -> float:
        """ΔQ = Q*(1) − Q*(2)."""
        return self.means[0] - self.means[1]


#: Figure 2.14.1: PMSMMPM 0.988 at t = 26 with RR = 6; Figure 2.14.2: 0.9524 at t = 142.
FIG_2_14_1 = TracePoint(t_x=26, pmsmmpm=0.988, rr=6)
FIG_2_14_2 = TracePoint(t_x=142, pmsmmpm=0.9524)
#: Figure 2.15.1: RR = 3, X = 500, 115 epochs stop at t = 9 = RR·A, "over 20" beyond t = 200.
FIG_2_15_1 = Histogram(rr=3, at_first=115, beyond_200=20)
#: Figure 2.19.1: V = (1, 4), optimum (k1*, k2*) = (8, 16) (ΔQ = 1 fits, δ = 0.05).
FIG_2_19_1 = Optimum(means=(1.0, 0.0), variances=(1.0, 4.0), k1=8, k2=16)
#: Figures 2.20.1/2.20.2: optimum (60, 60) → ΔQ ≈ 0.3 with V = (1, 1).
FIG_2_20 = Optimum(means=(1.0, 0.7), variances=(1.0, 1.0), k1=60, k2=60)
#: (k1, k2) where P21 reached 0.95 on the thesis's one path, by rule variances and rule.
FIG_2_20_PATHS: dict[str, dict[str, tuple[int, int]]] = {
    "population": {"ucb": (183, 33), "eta4": (107, 40)},
    "sample": {"ucb": (183, 36), "eta4": (106, 42)},
}
