"""``steer race robustness --task lap``: the lap policy across grip (issue 26 item 7), on tiny budgets."""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from sim.race.lap.experiment import (
    limits,
    make_env,
    make_grid,
    setup,
    split_starts,
    validate,
    validation_starts,
)
from sim.race.lap.robustness import (
    COLUMNS,
    RATIO,
    Cell,
    LapEnvelope,
    cell_task,
    from_arrays,
    learn_task,
    markdown,
    run,
    table_rows,
    verdict,
)
from sim.tasks.executors import Processes
from sim.tasks.store import Runner


@pytest.fixture(scope="module")
def tiny():  # noqa: ANN201 - (spec, track, car, table)
    """The circuit experiment learnt for one round of 20 episodes, validated from 3 starts (speeds)."""
    spec, track, car = setup("lap_circuit", episodes=20, greedy_episodes=3, rounds=1)
    spec = replace(spec, validate_offsets=(0.0,), validate_headings=(0.0,))
    return spec, track, car, learn_task((spec, track, car), 7)["table"]


def test_lap_robustness__a_cell_is_its_validation(tiny) -> None:  # noqa: ANN001
    """A cell's outcomes and lap times are validate()'s at that μ; its limits are limits() at μ."""
    spec, track, car, table = tiny
    for mu in (0.5, 1.1):
        at = replace(spec, mu=mu)
        lim = limits(car, track, mu)
        starts = split_starts(validation_starts(at, track), lim)[0]
        runs = validate(make_env(at, track, car, lim), make_grid(at, track), table, starts)
        cell = from_arrays(mu, cell_task((spec, track, car, table, mu), None))
        assert cell.outcomes == tuple(r.outcome for r in runs)
        assert np.array_equal(cell.lap_times, [r.lap_time for r in runs], equal_nan=True)
        assert (cell.centre, cell.racing) == (lim.centre.time, lim.racing.time)
        assert cell.racing < cell.centre  # the racing line's limit is the faster (issue 26 acceptance)
    slick, wet = limits(car, track, 1.1), limits(car, track, 0.5)
    assert slick.centre.time < wet.centre.time  # more grip, a faster limit


def test_lap_robustness__table_columns_from_the_laps() -> None:
    """Median, ratios, slowest and crashes by reason of known laps; clean and within as defined."""
    nan = math.nan
    mixed = Cell(0.5, np.array([10.0, 12.0, nan, 11.0, nan]),
                 ("finish", "finish", "off track", "finish", "stalled"), 10.0, 9.0)
    clean = Cell(0.9, np.array([8.0, 8.5, 8.2]), ("finish",) * 3, 7.5, 7.0)
    slow = Cell(1.1, np.array([9.5, 9.0]), ("finish",) * 2, 7.0, 6.5)
    spec, track, car = setup("lap_circuit")
    envelope = LapEnvelope(spec, track, car, 7, 20, 1, (mixed, clean, slow))
    rows = table_rows(envelope)
    assert len(rows) == 3 and all(len(r) == len(COLUMNS) for r in rows)
    assert rows[0] == ["0.5", "3 of 5", "2 (1 off track, 1 stalled)", "11", "1.100", "1.222", "12", "10", "9"]
    assert rows[1][:2] == ["0.9 (learnt)", "3 of 3"] and rows[1][2] == "0" and rows[1][3] == "8.2"
    assert (mixed.clean, clean.clean, slow.clean) == (False, True, True)
    assert 8.5 <= RATIO * 7.5 and 9.5 > RATIO * 7.0  # clean is within 1.2×, slow is not
    assert (mixed.within, clean.within, slow.within) == (False, True, False)
    found = verdict(envelope)
    assert (found.finished, found.feasible, found.total) == (2, 3, 3)
    assert found.headline().startswith("2 of 3 grip cells lapped clean")
    assert found.headline().endswith(f"≤ {RATIO:.2f} × the centre-line limit in 1 of 3")
    text = markdown(envelope, found).splitlines()
    assert text[2] == f"**{found.headline()}**"  # the verdict first
    assert sum(line.startswith("| 0.") or line.startswith("| 1.") for line in text) == 3


def test_lap_robustness__cells_are_the_same_on_worker_processes(tiny) -> None:  # noqa: ANN001
    """Learning and the grip cells give the same bytes in process and on a worker process."""
    spec, track, car, _ = tiny
    here = run(spec, track, car, 7, (0.5, 0.9), Runner(progress=False))
    there = run(spec, track, car, 7, (0.5, 0.9), Runner(Processes(1), progress=False))
    assert (here.episodes, here.rounds) == (there.episodes, there.rounds)
    for a, b in zip(here.cells, there.cells, strict=True):
        assert a.lap_times.tobytes() == b.lap_times.tobytes() and a.outcomes == b.outcomes
        assert (a.mu, a.centre, a.racing) == (b.mu, b.centre, b.racing)


def test_lap_robustness__command_writes_its_files(tmp_path, capsys) -> None:  # noqa: ANN001
    """The command leads with its verdict (console, summary, page) and writes the envelope's files."""
    from verdict_helpers import _check

    from sim.commands.main import main

    out = tmp_path / "env"
    assert main(["race", "robustness", "--task", "lap", "circuit", "--episodes", "20", "--grips", "0.5,0.9",
                 "--out", str(out)]) == 0
    stdout = capsys.readouterr().out
    found = _check(out, stdout)
    assert found.kind == "race robustness --task lap" and found.total == 2 and found.unit == "grip cell"
    for name in ("envelope.md", "envelope.png", "verdict.json", "summary.md", "run.json", "index.html"):
        assert (out / name).stat().st_size > 0, name
    md = (out / "envelope.md").read_text(encoding="utf-8")
    assert "| 0.5 | " in md and "| 0.9 (learnt) | " in md and "| 0.5 | " in stdout
    files = json.loads((out / "run.json").read_text(encoding="utf-8"))["settings"]["files"]
    names = {Path(f).name for f in files}  # the resume identity hashes the files the lap run read
    assert {"lap_circuit.toml", "circuit.toml", "model_car.toml"} <= names and "race_thesis.toml" not in names


@pytest.mark.parametrize(("argv", "words"), [
    (["--task", "lap", "--grips", "0.5,11"], "--grips: must be a number in (0, 10], got 11"),
    (["--task", "lap", "--grips", "0.5,nan"], "--grips: must be a number"),
    (["--task", "lap", "--grips", "0,0.9"], "--grips: must be a number"),
    (["--task", "lap", "--speeds", "1"], "--speeds: only with --task race"),
    (["--task", "lap", "a.json", "circuit"], "--task lap learns its own policy"),
    ([], "POLICY is required"),
    (["p.json", "--car", "hatchback"], "--car: only with --task lap"),
])
def test_lap_robustness__bad_options_are_one_line(argv, words, tmp_path, capsys) -> None:  # noqa: ANN001
    """A bad grip, an option of the other task, a missing or extra positional: one line, exit 2."""
    from command_helpers import run as steer

    assert steer(["race", "robustness", *argv, "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and words in err and "Traceback" not in err, err
    assert not (tmp_path / "o").exists()
