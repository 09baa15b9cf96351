"""The park experiment: feasibility, the baseline, a tiny learning run (deterministic) and the command."""

import numpy as np
import page_browser
import pytest
from command_helpers import one_line_error_with, run
from verdict_helpers import _check

from sim.caravan.park import experiment as X
from sim.caravan.park.control import HitchHolder
from sim.caravan.park.env import ParkEnv
from sim.caravan.park.spec import ParkExperimentSpec, load_pitch
from sim.caravan.spec import load_rig

TINY = ParkExperimentSpec(rounds=2, episodes=15)


@pytest.fixture(scope="module")
def setting():
    pitch = load_pitch("scenarios/pitches/dock.toml")
    rig = load_rig("scenarios/rigs/touring_caravan.toml")
    env = ParkEnv(pitch, rig, nudges=TINY.nudges)
    return pitch, rig, env, HitchHolder(rig, TINY.nudges)


def test_park__feasibility_and_the_baseline_from_easy_and_hopeless_starts(setting):
    pitch, rig, env, holder = setting
    assert X.feasible(env, holder, (20.0, 1.0, 0.0, 0.0), TINY.hold)
    # 12.5 m from the target, 6 m off the line, heading away from it: nothing in the family parks it
    assert not X.feasible(env, holder, (16.0, -6.0, 30.0, 0.0), TINY.hold)
    got = X.episode(env, holder, X.pursuit(rig.caravan_length, 4.0, 35.0), (20.0, 1.0, 0.0, 0.0), TINY.hold)
    assert got.parked and abs(got.lateral) < 0.1 and abs(got.heading) < 3


def test_park__desired_heading_and_the_cost_are_worked_answers():
    assert X.desired_heading(4.0, 4.0) == pytest.approx(45.0)
    obs = np.array((0.0, 0.0, 4.0, 50.0, 10.0))  # ε = 50 − 45 = 5°, Ψ = 0
    assert X.heading_error(obs, 4.0) == pytest.approx(5.0)
    assert X.step_cost(obs, 4.0, 0.4) == pytest.approx(0.02 * 0.5)


def test_park__learning_is_deterministic_per_seed(setting):
    pitch, rig, env, holder = setting
    starts = pitch.start.grid()[::9]
    ok = [True] * len(starts)
    a = X.learn(env, holder, TINY, starts, ok, np.random.SeedSequence(5))
    b = X.learn(env, holder, TINY, starts, ok, np.random.SeedSequence(5))
    c = X.learn(env, holder, TINY, starts, ok, np.random.SeedSequence(6))
    assert np.array_equal(a.policy.q, b.policy.q) and a.rounds == b.rounds
    assert not np.array_equal(a.policy.q, c.policy.q)
    assert a.policy.q.shape == (11 * 7, len(TINY.setpoints))


def test_park__command_writes_the_report_files(tmp_path, capsys):
    exp = tmp_path / "tiny.toml"
    exp.write_text('kind = "park-experiment"\nrig = "touring_caravan"\nrounds = 1\nepisodes = 5\n',
                   encoding="utf-8")
    pitch = tmp_path / "small.toml"
    text = open("scenarios/pitches/campsite.toml", encoding="utf-8").read().replace("counts = [2, 3, 3, 3]",
                                                                                   "counts = [1, 2, 1, 1]")
    pitch.write_text(text, encoding="utf-8")
    out = tmp_path / "out"
    argv = ["caravan", "park", str(pitch), "--experiment", str(exp), "--grip", "0.5", "--out", str(out)]
    assert run(argv) == 0
    said = capsys.readouterr().out
    assert "model tyre, μ = 0.5" in said and "geometric baseline" in said and "learnt (seed 2026" in said
    for name in ("PARK.md", "policy.json", "pitch.png", "baseline.png", "validation.mp4", "index.html"):
        assert (out / name).is_file(), name
    assert (out / "PARK.md").read_text(encoding="utf-8").count("\n| ") == 1 + 2  # header + 2 starts
    seen = page_browser.visit(out / "index.html")  # the run's page in headless Chromium
    assert seen.problems == []
    assert {"pitch.png", "baseline.png", "PARK.md", "policy.json"} <= set(seen.dom.links)
    assert [float(f["data-duration"]) > 0 for f in seen.dom.films] == [True]
    verdict = _check(out, said)  # one verdict for console, summary.md and page (issue 27)
    assert verdict.kind == "caravan park" and verdict.done == "parked" and verdict.total == 2


def test_park__setpoints_past_the_jack_knife_are_a_one_line_error(tmp_path, capsys):
    exp = tmp_path / "wide.toml"
    exp.write_text('kind = "park-experiment"\nsetpoints = [-50.0, 0.0, 50.0]\n', encoding="utf-8")
    assert run(["caravan", "park", "dock", "--experiment", str(exp), "--out", str(tmp_path / "o")]) == 2
    one_line_error_with(capsys, "setpoints", "jack-knife limit 45")


def test_park__seeds_as_process_tasks_give_the_same_bytes(tmp_path, capsys):
    exp = tmp_path / "tiny.toml"
    exp.write_text('kind = "park-experiment"\nrounds = 1\nepisodes = 8\n', encoding="utf-8")
    pitch = tmp_path / "small.toml"
    text = open("scenarios/pitches/dock.toml", encoding="utf-8").read()
    pitch.write_text(text.replace("counts = [2, 3, 3, 3]", "counts = [1, 2, 1, 1]"), encoding="utf-8")
    tables = []
    for executor in ("inprocess", "process"):
        out = tmp_path / executor
        assert run(["caravan", "park", str(pitch), "--experiment", str(exp), "--seeds", "2", "--no-films",
                    "--executor", executor, "--out", str(out)]) == 0
        tables.append((out / "policy.json").read_bytes())
    assert tables[0] == tables[1]
    said = capsys.readouterr().out
    assert said.count("learnt (seed 2026") == 2 and said.count("learnt (seed 2027") == 2
