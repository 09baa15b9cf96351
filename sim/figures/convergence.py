"""Figures of thesis chapter 2's convergence statistics (2.11, 2.14, 2.15, 2.19, 2.20, App. 1)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
from scipy.special import ndtr
from scipy.stats import norm

from sim.figures import new_figure, save


def components(means: Sequence[float], sds: Sequence[float], path: Path) -> Path:
    """Figures 2.11.1–2.11.2: the cdfs, their product, the top pdf and the integrand of (2.9.5)."""
    order = np.argsort(-np.asarray(means), kind="stable")
    m, s = np.asarray(means)[order], np.asarray(sds)[order]
    z = np.linspace(m.min() - 4 * s.max(), m.max() + 4 * s.max(), 600)
    cdfs = [ndtr((z - m[a]) / s[a]) for a in range(1, len(m))]
    product = np.prod(cdfs, axis=0)
    pdf = norm.pdf(z, m[0], s[0])
    fig, (left, right) = new_figure(ncols=2, figsize=(11, 4.2))
    for a, cdf in enumerate(cdfs, start=2):
        curve = f" (curve {4 - a})" if a <= 3 else ""
        left.plot(z, cdf, label=f"F(z | Q*S({a}) = {m[a - 1]:g}){curve}")
    left.plot(z, product, "k", lw=2, label="∏ F (curve 3)")
    left.set(title="Figure 2.11.1: cdf components", xlabel="z", ylabel="probability")
    right.plot(z, pdf, label=f"f(z | Q*S(1) = {m[0]:g}) (curve 4)")
    right.plot(z, pdf * product, "k", lw=2, label="f·∏F (curve 5), area = PMSMMPM")
    right.fill_between(z, pdf * product, alpha=0.2, color="k")
    right.set(title="Figure 2.11.2: density of PMSMMPM", xlabel="z", ylabel="density")
    left.legend(loc="upper left")
    right.legend(loc="upper left")
    return save(fig, path)


def trace(pm: np.ndarray, path: Path, *, t_x: int, delta: float, dq_star: np.ndarray | None = None,
          title: str) -> Path:
    """Figure 2.14.1 (PMSMMPM against plays) or 2.14.2 (with ΔQ*_t of eq. 2.14.1)."""
    t = np.arange(1, len(pm) + 1)
    fig, ax = new_figure()
    ax.plot(t, pm, label="PMSMMPM (2.9.5)")
    if dq_star is not None:
        ax.plot(t, dq_star, lw=0.8, label="ΔQ*_t (2.14.1)")
        ax.set_ylim(0, 1.5)
    ax.axhline(1 - delta, color="grey", ls="--", lw=0.8, label=f"1 − δ = {1 - delta:g}")
    if t_x:
        ax.axvline(t_x, color="k", ls=":", lw=0.8, label=f"t_x = {t_x}")
    ax.set(title=title, xlabel="play t", ylabel="probability / |ΔQ|")
    ax.legend()
    return save(fig, path)


def tx_histogram(t_x: np.ndarray, path: Path, *, title: str, upper: int = 200) -> Path:
    """Figure 2.15.1: frequency of plays to convergence t_x (values past ``upper`` counted)."""
    fig, ax = new_figure()
    shown = t_x[(t_x > 0) & (t_x <= upper)]
    ax.hist(shown, bins=np.arange(0.5, upper + 1.5, 1.0))
    beyond = int(np.sum((t_x > upper) | (t_x == 0)))
    ax.set(title=f"{title}\n{beyond} epochs beyond t = {upper}", xlabel="t_x [plays]",
           ylabel="epochs")
    return save(fig, path)


def p21_contour(delta_q: float, v1: float, v2: float, path: Path, *, optimum: tuple[float, float],
                paths: Sequence[tuple[str, np.ndarray, np.ndarray]] = (), k_max: int | None = None,
                title: str) -> Path:
    """Figures 2.19.1 / 2.20.x: contours of P21 (2.18.3) over (k1, k2), k* and k paths."""
    top = k_max or int(max([3 * max(optimum)] + [int(p[1].max()) + 10 for p in paths]
                           + [int(p[2].max()) + 10 for p in paths]))
    k1, k2 = np.meshgrid(np.linspace(1, top, 300), np.linspace(1, top, 300))
    p = ndtr(delta_q / np.sqrt(v1 / k1 + v2 / k2))
    fig, ax = new_figure(figsize=(6.5, 5.5))
    cs = ax.contour(k1, k2, p, levels=[0.6, 0.7, 0.8, 0.9, 0.95, 0.99], cmap="viridis")
    ax.clabel(cs, fmt="%.2f", fontsize=8)
    for label, xs, ys in paths:
        ax.step(xs, ys, where="post", lw=1.2, label=label)
    ax.plot(*optimum, "ko", label=f"(k1*, k2*) = ({optimum[0]:.1f}, {optimum[1]:.1f})")
    ax.plot([0, sum(optimum)], [sum(optimum), 0], "k--", lw=0.6, label=f"k1 + k2 = k* = {sum(optimum):.1f}")
    ax.set(xlim=(0, top), ylim=(0, top), title=title, xlabel="k1 = k(t, a*(1)) [plays]",
           ylabel="k2 = k(t, a*(2)) [plays]")
    ax.legend(loc="upper right")
    return save(fig, path)


def plays_summary(labels: Sequence[str], plays: Sequence[np.ndarray], path: Path, *, optimum: float,
                  title: str, delta: float = 0.05) -> Path:
    """Box plot of plays to reach P21 ≥ 1 − δ over epochs (epochs that reached it), means and k*."""
    fig, ax = new_figure()
    data = [p[p > 0] for p in plays]
    ax.boxplot(data, whis=(2.5, 97.5), showfliers=False)
    ax.set_xticks(range(1, len(labels) + 1), labels)
    ax.plot(range(1, len(data) + 1), [d.mean() if d.size else np.nan for d in data], "rD", label="mean")
    ax.axhline(optimum, color="grey", ls="--", lw=0.8, label=f"k* = {optimum:.1f} (2.19.8)")
    ax.set(title=title, ylabel=f"plays to P21 ≥ {1 - delta:g} (box: quartiles, whiskers: 2.5–97.5 %)",
           yscale="log")
    ax.legend()
    return save(fig, path)


def sharma_curve(bound: np.ndarray, path: Path, *, title: str) -> Path:
    """Appendix 1: the averaged Sharma lower bound (2.13.2) against sample size n."""
    fig, ax = new_figure()
    n = np.arange(1, len(bound) + 1)
    ax.plot(n, bound, "o-", ms=3)
    ax.axvline(5, color="grey", ls="--", lw=0.8, label="n = 5")
    ax.set(title=title, xlabel="n [samples]", ylabel="mean lower bound on σ²")
    ax.legend()
    return save(fig, path)
