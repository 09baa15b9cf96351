"""Appendix 0: each selection rule over the thesis's parameter values at T = 1000."""

from __future__ import annotations

from pathlib import Path

from learners.bandits.catalog import RULES, appendix0
from learners.errors import InputError
from sim.bandit_reports.compare import (
    MEASURE_NOTE,
    PURSUIT_NOTE,
    RC_MISS,
    RC_NOTE,
    SINGLE_RUN_NOTE,
    UCB_NOTE,
    Settings,
    params_text,
    run_many,
    stderr_text,
)
from sim.report import ComparisonTable
from sim.tasks.store import Runner


def _sweep_rows(s: Settings, rules: list[str], tau_rc: float | None, table: ComparisonTable,
                curves: dict[str, list[tuple[float, float, float]]], runner: Runner | None = None) -> None:
    """Run Appendix 0's cells for ``rules`` into ``table`` (``tau_rc``: RC's softmax temperature)."""
    points = [p for p in appendix0() if p.rule in rules and (tau_rc is None or p.rule == "rc")]
    runnable = [p for p in points if not (p.rule == "softmax" and p.params["tau"] <= 0)]
    tasks = [(p.rule, p.params if tau_rc is None else {**p.params, "tau": tau_rc}) for p in runnable]
    results = dict(zip(map(id, runnable), run_many(tasks, s, "bandit sweep", runner), strict=True))
    greedy = next((results[id(p)].final_percent() for p in runnable
                   if p.rule == "egreedy" and p.params["epsilon"] == 0), None)
    for p in points:
        thesis = p.thesis if s.plays == 1000 and s.arms == 10 else None
        if id(p) not in results:  # τ = 0
            limit = "" if greedy is None else f", ours {greedy:.1f} % (the ε = 0 row)"
            table.add(RULES[p.rule].title, "τ=0", thesis, "not run", s.tolerance,
                      note=f"τ = 0 is outside (2.3.3), which needs τ > 0; its limit τ → 0⁺ is greedy{limit}")
            continue
        result = results[id(p)]
        ours = result.final_percent()
        miss = tau_rc is None and p.rule == "rc" and thesis is not None and abs(ours - thesis) > s.tolerance
        parts = (stderr_text(result), "thesis best (*)" if p.best else "",
                 RC_MISS if miss else "")
        table.add(RULES[p.rule].title, params_text(result), thesis, ours, s.tolerance,
                  note="; ".join(x for x in parts if x))
        key, value = next(iter(p.params.items()))
        if p.rule != "rc" or p.params["beta"] == 0.01:
            label = RULES[p.rule].title + ("" if tau_rc is None else f" τ={tau_rc:g}")
            symbol = {"epsilon": "ε", "tau": "τ", "beta": "β", "alpha": "α", "c": "c"}[key]
            curves.setdefault(f"{label}|{symbol}", []).append((value, ours, p.thesis))


def sweep(s: Settings, out: Path, rules: list[str],
          runner: Runner | None = None) -> tuple[list[ComparisonTable], list[Path]]:
    """Appendix 0 for ``rules``: the table, RC read with τ = 0.1, and the parameter-study plot."""
    swept = list(dict.fromkeys(p.rule for p in appendix0()))
    for name in rules:
        if name not in swept:
            raise InputError(f"--rules: Appendix 0 sweeps no parameter of {name!r} (choose from "
                             f"{', '.join(swept)})")
    size = f"X = {s.epochs}, T = {s.plays}"
    main = ComparisonTable(f"Appendix 0: % optimal action over each rule's parameters ({size})", digits=1,
                           unit="%", columns=("rule", "parameters"))
    curves: dict[str, list[tuple[float, float, float]]] = {}
    _sweep_rows(s, rules, None, main, curves, runner)
    tables = [main]
    if "rc" in rules:
        alt = ComparisonTable(f"Appendix 0, reinforcement comparison read as π = e^(p/τ), τ = 0.1 ({size})",
                              digits=1, unit="%", columns=("rule", "parameters"))
        _sweep_rows(s, ["rc"], 0.1, alt, curves, runner)
        alt.notes = ["Evidence for the RC note: the same rule with the temperature of (2.3.3) set to the "
                     "softmax rule's best τ = 0.1."]
        tables.append(alt)
    main.notes = [MEASURE_NOTE.format(window=min(s.window, s.plays)).split("; non-greedy")[0] + ".", "",
                  f"{size}, A = {s.arms}, seed {s.seed}.",
                  "", SINGLE_RUN_NOTE, "", UCB_NOTE, "", PURSUIT_NOTE, "", RC_NOTE]
    from sim.figures.bandit import parameter_study

    series: list[tuple[str, str, list[float], list[float], list[float]]] = []
    for key, points in curves.items():
        label, symbol = key.split("|")
        values, ours, thesis = (list(column) for column in zip(*points, strict=True))
        series.append((label, symbol, values, ours, thesis))
    files = [common_write(tables, out / "table.md"),
             parameter_study(series, out / "parameter-study.png",
                             title=f"Appendix 0: parameter study, % optimal at T = {s.plays} "
                                   "(after S&B Fig. 2.6)")]
    return tables, files


def common_write(tables: list[ComparisonTable], path: Path) -> Path:
    """Write several tables into one Markdown file atomically."""
    from sim.atomic import write_text

    return write_text(path, "\n".join(t.markdown() for t in tables))

