"""GUIDE.md's snippets run as written: the state formulas match the envs, the game loops agree."""

import math
import os
import re
import subprocess
from pathlib import Path

import pytest
from runners_harness import DATA, LANGS, TIMEOUT, require

from learners.policy_runner import PolicyRunner
from learners.runners import source
from learners.runners.export import export

SNIPPET = re.compile(r"```\w+\n(?:#|//) file: (\S+)\n(.*?)```", re.S)
GAME_LOOP = {"c": "game_loop.c", "cs": "game_loop.cs", "gd": "car.gd", "js": "game_loop.js"}


def _snippets() -> dict[str, str]:
    return {name: body for name, body in SNIPPET.findall(source("GUIDE.md").read_text(encoding="utf-8"))}


def _module(name: str) -> dict:
    space: dict = {}
    exec(compile(_snippets()[name], name, "exec"), space)  # noqa: S102 - the guide's own code
    return space


def test_runners__guide_has_a_game_loop_per_language_and_its_figures():
    snippets = _snippets()
    assert set(GAME_LOOP.values()) | {"race_state.py", "caravan_loop.py"} <= set(snippets)
    text = source("GUIDE.md").read_text(encoding="utf-8")
    for figure in re.findall(r"\]\((\S+\.svg)\)", text):
        assert source(figure).read_text(encoding="utf-8").startswith("<svg")


def test_runners__guide_race_state_is_the_envs_d_and_v():
    from sim.race.env import RaceEnv
    from sim.track.spec import load_track

    race_state = _module("race_state.py")["race_state"]
    env = RaceEnv(load_track("scenarios/tracks/thesis.toml").build())
    kerb = env.track.kerb("left")
    checked = 0
    for s, d, angle in [(0.1, 0.25, 50.0), (1.0, 0.1, 120.0), (3.0, 0.45, 70.0), (5.3, 0.2, 90.0),
                        (5.8, 0.3, 40.0), (6.2, 0.4, 100.0)]:
        obs, info = env.reset(options={"start": {"s": s, "d": d, "angle": angle}})
        for _ in range(3):
            x, y, heading = info["pose"]
            want_d, want_v = obs
            got_d, got_v = race_state(x, y, math.degrees(heading), env.car.speed, kerb)
            bend = info["s"] > 5.0  # the kerb of the bend is chords: the env's normal is the arc's radius
            assert got_d == pytest.approx(want_d, abs=1e-9)
            assert got_v == pytest.approx(want_v, abs=0.05 if bend else 1e-9)
            checked += 1
            obs, _, terminated, _, info = env.step(1)
            if terminated:
                break
    assert checked >= 12


def test_runners__guide_caravan_loop_is_the_kinematic_env():
    from sim.caravan.env import CaravanEnv
    from sim.caravan.spec import load_rig
    from sim.scenario.files import resolve

    path = DATA / "caravan_policy.json"
    trace = _module("caravan_loop.py")["reverse"](path, steps=150)
    runner = PolicyRunner(path)
    rig = load_rig(resolve("thesis_caravan", "rigs"))
    env = CaravanEnv(rig, model="kinematic", nudges=(-4.0, -1.0, 1.0, 4.0))
    obs, _ = env.reset(options={"start": (3.0, 2.0)})
    for k in range(150):
        assert trace[k][0] == obs[0] and trace[k][1] == pytest.approx(obs[1], abs=1e-9), k
        action = (-4.0, -1.0, 1.0, 4.0).index(runner.decide(list(obs)))
        obs, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            break
    assert k > 20


def _python_game_loop(path: Path) -> str:
    runner = PolicyRunner(path)
    v, dt, width, rad = 1.0, 0.1, 0.5, math.pi / 180.0
    x, heading, step = 0.25, 50.0, 0
    while step < 100:
        nudge = runner.decide([x, v * math.cos(heading * rad)])
        x += v * dt * math.cos(heading * rad)
        heading += nudge
        if not 0.0 <= x <= width:
            break
        step += 1
    return f"{step} steps on track, heading {heading:.1f} degrees, d {x:.4f} m"


def _build_and_run(lang: str, folder: Path) -> str:
    commands = {
        "c": [["cc", "-O2", "-std=c99", "-o", "game_loop", "game_loop.c", "policy_runner.c", "-lm"],
              ["./game_loop"]],
        "cs": [["mcs", "-nologo", "-r:System.Numerics.dll", "-out:game_loop.exe", "game_loop.cs",
                "policy_runner.cs"], ["mono", "game_loop.exe"]],
        "js": [["node", "game_loop.js"]],
        "gd": [["godot3-server", "--no-window", "--fixed-fps", "60", "-s", "main.gd"]],
    }[lang]
    if lang == "gd":  # a scene of one node: the car, with the exported folder at res://steer/
        folder = folder.parent
        (folder / "main.gd").write_text('extends SceneTree\n\n\nfunc _init():\n\tget_root().call_deferred('
                                        '"add_child", load("res://car.gd").new())\n')
    out = ""
    for command in commands:
        env = {**os.environ, "LANG": "en", "HOME": str(folder)}  # Godot: no locale warning, logs in tmp
        done = subprocess.run(command, cwd=folder, env=env, capture_output=True, text=True, timeout=TIMEOUT,
                              check=False)
        assert done.returncode == 0, (command, done.stdout[-1000:], done.stderr[-1000:])
        out = done.stdout
    return out.strip().splitlines()[-1]


@pytest.mark.parametrize("lang", LANGS)
def test_runners__guide_game_loop_runs_and_agrees(lang, tmp_path):
    require(lang)
    path = DATA / "race_policy.json"
    folder = tmp_path / "steer"
    export(path, lang, folder)
    name = GAME_LOOP[lang]
    (folder.parent if lang == "gd" else folder).joinpath(name).write_text(_snippets()[name], encoding="utf-8")
    want = _python_game_loop(path)
    assert want in source("GUIDE.md").read_text(encoding="utf-8")
    assert _build_and_run(lang, folder) == want
