"""Bug hunt: caravan, race, render, watch, reproduce, bench on edge input (one line, exit 2, no traceback)."""

import json
from pathlib import Path

import pytest

from sim.commands.main import main
from sim.record import save_record
from sim.render.synthetic import caravan_run, caravan_scene


def _one_line_error(capsys, *words: str) -> str:
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    for word in words:
        assert word in err, err
    return err


@pytest.fixture()
def learning_record(tmp_path: Path) -> Path:
    runs = [(f"episode {e}", caravan_run(6 + 2 * e, gain=0.5 * e)) for e in (0, 1)]
    return save_record(tmp_path / "learn.json", "learning", caravan_scene(), runs,
                       {"lengths": [6, 8], "title": "synthetic"})


@pytest.mark.parametrize("command", ["reproduce", "bench"])
def test_hunt__only_matching_nothing_exits_2_and_keeps_the_report(command, tmp_path, capsys):
    name = "REPRODUCTION.md" if command == "reproduce" else "BENCH.md"
    (tmp_path / name).write_text("an earlier report\n")
    assert main([command, "--quick", "--only", "no-such-thing", "--out", str(tmp_path)]) == 2
    _one_line_error(capsys, "--only", "no-such-thing")
    assert (tmp_path / name).read_text() == "an earlier report\n"


def test_hunt__render_output_under_a_file_exits_2(tmp_path, learning_record, capsys):
    blocker = tmp_path / "a_file"
    blocker.write_text("x")
    assert main(["render", str(learning_record), "--max-frames", "2", "-o", str(blocker / "out.gif")]) == 2
    _one_line_error(capsys, str(blocker))
    folder = tmp_path / "folder.gif"
    folder.mkdir()
    assert main(["render", str(learning_record), "--max-frames", "2", "-o", str(folder)]) == 2
    _one_line_error(capsys, "is a folder")


def _edited(tmp_path: Path, record: Path, name: str, edit) -> Path:  # noqa: ANN001
    doc = json.loads(record.read_text())
    edit(doc)
    path = tmp_path / f"{name}.json"
    path.write_text(json.dumps(doc))  # json.dumps writes NaN/Infinity as Python's json reads them back
    return path


EDITS = {
    "pose-text": lambda d: d["runs"][0]["snapshots"][0]["poses"][0].update(x="a"),
    "pose-nan": lambda d: d["runs"][0]["snapshots"][1]["poses"][0].update(y=float("nan")),
    "steer-inf": lambda d: d["runs"][1]["snapshots"][0].update(steer=float("inf")),
    "bounds-three": lambda d: d["scene"].update(bounds=[0.0, 0.0, 1.0]),
    "bounds-inverted": lambda d: d["scene"].update(bounds=[5.0, 5.0, 0.0, 0.0]),
    "bounds-inf": lambda d: d["scene"].update(bounds=[0.0, 0.0, float("inf"), 1.0]),
    "lengths-text": lambda d: d["meta"].update(lengths="abc"),
    "lengths-mixed": lambda d: d["meta"].update(lengths=[3, "4"]),
}


@pytest.mark.parametrize("name", sorted(EDITS))
@pytest.mark.parametrize("camera", ["fit", "follow"])
def test_hunt__hand_edited_record_exits_2(name, camera, tmp_path, learning_record, capsys):
    path = _edited(tmp_path, learning_record, name, EDITS[name])
    out = tmp_path / "out.gif"
    assert main(["render", str(path), "--camera", camera, "--max-frames", "3", "--size", "64x48",
                 "-o", str(out)]) == 2
    _one_line_error(capsys, str(path), "malformed record")
    assert not out.exists()


SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"


def _copy_with(tmp_path: Path, shipped: str, key: str, value: str) -> Path:
    """A shipped scenario file with one ``key = value`` line replaced."""
    lines = (SCENARIOS / shipped).read_text().splitlines()
    hits = [i for i, line in enumerate(lines) if line.split("=")[0].strip() == key]
    assert hits, key
    lines[hits[0]] = f"{key} = {value}"
    path = tmp_path / f"{key}.toml"
    path.write_text("\n".join(lines) + "\n")
    return path


def test_hunt__caravan_one_inner_psi_edge_exits_2(tmp_path, capsys):
    exp = _copy_with(tmp_path, "experiments/caravan_thesis.toml", "psi_edges", "[0.0]")
    assert main(["caravan", "learn", "--experiment", str(exp), "--epochs", "1", "--episodes", "1",
                 "--no-films", "--out", str(tmp_path / "out")]) == 2
    _one_line_error(capsys, "psi_edges")


@pytest.mark.parametrize(("key", "value"), [("speed", "-1e6"), ("dt", "100.0")])
def test_hunt__caravan_rig_moving_far_per_step_exits_2(key, value, tmp_path, capsys):
    rig = _copy_with(tmp_path, "rigs/thesis_caravan.toml", key, value)
    assert main(["caravan", "learn", "--rig", str(rig), "--epochs", "1", "--episodes", "1",
                 "--no-films", "--out", str(tmp_path / "out")]) == 2
    _one_line_error(capsys, str(rig), "speed")


def _caravan_policy(path: Path, **changes) -> Path:  # noqa: ANN003
    """A caravan_thesis-shaped policy (zeros) with grid edges / actions replaced."""
    import numpy as np

    from learners.aggregation import ActionSet, Axis, Grid
    from learners.policy import Policy

    phi = changes.get("phi", (-15.0, -6.0, -2.0, 0.0, 2.0, 6.0, 15.0))
    psi = (-float("inf"), -7.0, -3.0, -1.0, 0.0, 1.0, 3.0, 7.0, float("inf"))
    grid = Grid([Axis("φ", "°", phi), Axis("Ψ", "°", psi)])
    actions = ActionSet("Δφ", "°", changes.get("actions", (-4.0, -1.0, 1.0, 4.0)))
    shape = (grid.n_states, len(actions))
    Policy(grid, actions, np.zeros(shape), np.zeros(shape, dtype=np.int64), {"task": "caravan"}).save(path)
    return path


@pytest.mark.parametrize(("changes", "word"), [
    ({"phi": (-15.0, -10.0, -5.0, 0.0, 5.0, 10.0, 15.0)}, "boundaries"),
    ({"actions": (-8.0, -2.0, 2.0, 8.0)}, "actions"),
])
def test_hunt__caravan_validate_refuses_a_policy_of_another_grid_or_actions(changes, word, tmp_path, capsys):
    policy = _caravan_policy(tmp_path / "policy.json", **changes)
    out = tmp_path / "val"
    assert main(["caravan", "validate", str(policy), "--steps", "2", "--no-films", "--out", str(out)]) == 2
    _one_line_error(capsys, str(policy), word, "--experiment")
    assert not out.exists()
    good = _caravan_policy(tmp_path / "good.json")
    assert main(["caravan", "validate", str(good), "--steps", "2", "--no-films", "--out", str(out)]) == 0


@pytest.mark.parametrize("command", [["race", "handcrafted", "thesis"],
                                     ["race", "learn", "thesis", "--episodes", "1", "--video", "none"]])
def test_hunt__race_car_wider_than_the_track_exits_2(command, tmp_path, capsys):
    exp = _copy_with(tmp_path, "experiments/race_thesis.toml", "car_radius", "0.3")
    assert main([*command, "--experiment", str(exp), "--out", str(tmp_path / "out")]) == 2
    _one_line_error(capsys, "car_radius", "does not fit")
    assert not (tmp_path / "out").exists()


def test_hunt__watch_on_an_unreachable_display_exits_2(monkeypatch, tmp_path, learning_record, capsys):
    import sim.render._pygame as loader
    from learners.errors import InputError
    from sim.render.live import LiveLearning

    monkeypatch.setenv("DISPLAY", ":hunt-no-such-display")
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.delenv("SDL_VIDEODRIVER", raising=False)
    monkeypatch.setattr(loader, "_SET_DUMMY", False)
    assert main(["watch", str(learning_record), "--max-frames", "2", "--size", "64x48"]) == 2
    _one_line_error(capsys, "cannot open a window", ":hunt-no-such-display")
    with pytest.raises(InputError, match="cannot open a window"):
        LiveLearning(caravan_scene(), episodes=2, max_steps=5)


@pytest.mark.parametrize("cap", [1, 3, 7, 40])
@pytest.mark.parametrize("layout", ["grid", "sequence"])
def test_hunt__render_max_frames_is_a_cap(cap, layout, tmp_path, learning_record, capsys):
    from sim.render.synthetic import track_run, track_scene

    val = save_record(tmp_path / "val.json", "validation", track_scene(),
                      [(f"start {i}: finish", track_run(12, d0=0.1 * i + 0.05)) for i in range(1, 5)], {})
    for record in (learning_record, val):
        capsys.readouterr()
        assert main(["render", str(record), "--max-frames", str(cap), "--size", "64x48", "--layout", layout,
                     "-o", str(tmp_path / "out.gif")]) == 0
        frames = int(capsys.readouterr().out.splitlines()[-1].split()[0])
        assert 1 <= frames <= cap


def test_hunt__frame_plan_fits_the_cap_when_it_allows_two_frames_per_run():
    from sim.render.films import frame_plan, picks

    for counts in ([150] * 12, [3, 200, 41, 7], [11, 21], [1, 1, 1]):
        for cap in range(2 * len(counts), 700, 37):
            stride, hold = frame_plan(counts, 30, cap)
            assert sum(len(picks(c, stride)) + hold for c in counts) <= cap, (counts, cap)


@pytest.mark.parametrize("size", ["32x32", "33x33", "4096x32", "32x40"])
def test_hunt__render_smallest_sizes_render_or_exit_2(size, tmp_path, learning_record, capsys):
    from sim.render.synthetic import track_run, track_scene

    val = save_record(tmp_path / "val.json", "validation", track_scene(),
                      [(f"start {i}: finish", track_run(4, d0=0.018 * i + 0.01)) for i in range(1, 26)], {})
    for record, layout in ((learning_record, "grid"), (val, "sequence")):
        assert main(["render", str(record), "--size", size, "--layout", layout, "--max-frames", "2",
                     "-o", str(tmp_path / "out.gif")]) == 0
    grid = ["render", str(val), "--size", "32x32", "--max-frames", "2", "-o", str(tmp_path / "g.gif")]
    assert main(grid) == 2
    _one_line_error(capsys, "too small", "sequence layout")


def test_hunt__race_learn_one_episode_prints_no_nan_or_none(tmp_path, capsys):
    out = tmp_path / "learn"
    assert main(["race", "learn", "thesis", "--episodes", "1", "--video", "none", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "no start finished" in text and "no length plateau yet" in text
    for words in (text, (out / "tables.md").read_text()):
        assert "nan" not in words and "None" not in words
    assert main(["race", "validate", str(out / "policy.json"), "thesis", "--video", "none",
                 "--out", str(tmp_path / "val")]) == 0
    assert "nan" not in capsys.readouterr().out + (tmp_path / "val" / "validation.md").read_text()


def _race_policy(path: Path, width: float, speed: float) -> Path:
    import numpy as np

    from learners.policy import Policy
    from sim.race.experiment import action_set
    from sim.race.handcrafted import race_grid

    class Spec:
        actions = (-20.0, 0.0, 20.0)
    grid = race_grid(width, speed, 5, 5)
    shape = (grid.n_states, 3)
    counts = np.zeros(shape, dtype=np.int64)
    Policy(grid, action_set(Spec), np.zeros(shape), counts, {"task": "race"}).save(path)
    return path


@pytest.mark.parametrize(("width", "speed", "word"), [(0.5, 2.0, "speed V"), (1.0, 1.0, "track width W")])
def test_hunt__race_validate_refuses_cells_of_another_width_or_speed(width, speed, word, tmp_path, capsys):
    policy = _race_policy(tmp_path / "policy.json", width, speed)
    out = tmp_path / "val"
    assert main(["race", "validate", str(policy), "thesis", "--video", "none", "--out", str(out)]) == 2
    _one_line_error(capsys, str(policy), word, "--experiment")
    assert not out.exists()
    good = _race_policy(tmp_path / "good.json", 0.5, 1.0)
    assert main(["race", "validate", str(good), "s_bend", "--video", "none", "--out", str(out)]) == 0


def test_hunt__caravan_validate_phase_psi_alone_moves_the_phase_start(tmp_path):
    policy = _caravan_policy(tmp_path / "policy.json")
    figures = []
    for extra in ([], ["--phase-psi", "-5"], ["--phase-phi", "3", "--phase-psi", "-5"]):
        out = tmp_path / f"val{len(figures)}"
        assert main(["caravan", "validate", str(policy), "--steps", "3", "--no-films", "--out", str(out),
                     *extra]) == 0
        figures.append((out / "fig_4_3_4_phase.png").read_bytes())
    assert figures[1] != figures[0] and figures[1] == figures[2]


@pytest.mark.parametrize("phi", ["1e300", "-1e308"])
def test_hunt__caravan_validate_huge_phase_phi_picks_the_nearest_start(phi, tmp_path, capsys):
    policy = _caravan_policy(tmp_path / "policy.json")
    out = tmp_path / "val"
    assert main(["caravan", "validate", str(policy), "--steps", "2", "--no-films", "--out", str(out),
                 f"--phase-phi={phi}"]) == 0
    assert (out / "fig_4_3_4_phase.png").stat().st_size > 0


def test_hunt__race_commands_use_the_experiment_track_when_none_is_given(tmp_path, capsys):
    exp = _copy_with(tmp_path, "experiments/race_thesis.toml", "track", '"s_bend"')
    assert main(["race", "handcrafted", "--experiment", str(exp), "--out", str(tmp_path / "hand")]) == 0
    assert "Table 5.5.2) on s_bend" in capsys.readouterr().out
    assert main(["race", "learn", "--experiment", str(exp), "--episodes", "1", "--video", "none",
                 "--out", str(tmp_path / "learn")]) == 0
    assert "egreedy on s_bend" in capsys.readouterr().out
    assert main(["race", "validate", str(tmp_path / "learn" / "policy.json"), "--experiment", str(exp),
                 "--video", "none", "--out", str(tmp_path / "val")]) == 0
    assert "on s_bend: finished" in capsys.readouterr().out


def test_hunt__race_handcrafted_help_is_a_whole_sentence(capsys):
    with pytest.raises(SystemExit):
        main(["race", "handcrafted", "--help"])
    assert "Table 5.5.2's reference policy" in " ".join(capsys.readouterr().out.split())


def test_hunt__caravan_transfer_help_says_what_no_rule_or_epochs_means(capsys):
    with pytest.raises(SystemExit):
        main(["caravan", "transfer", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "action selection rule (default: the experiment's, egreedy)" in text
    assert "epochs per model (default: the experiment's, 15)" in text


def test_hunt__experiment_finds_its_rig_and_track_beside_it(tmp_path, capsys):
    (tmp_path / "my_rig.toml").write_text((SCENARIOS / "rigs/thesis_caravan.toml").read_text())
    (tmp_path / "my_track.toml").write_text((SCENARIOS / "tracks/s_bend.toml").read_text())
    caravan = _copy_with(tmp_path, "experiments/caravan_thesis.toml", "rig", '"my_rig.toml"')
    race = _copy_with(tmp_path, "experiments/race_thesis.toml", "track", '"my_track.toml"')
    assert main(["scenario", "check", str(caravan), str(race)]) == 0  # the checker finds them beside
    assert main(["caravan", "learn", "--experiment", str(caravan), "--epochs", "1", "--episodes", "1",
                 "--no-films", "--out", str(tmp_path / "c")]) == 0
    assert main(["race", "handcrafted", "--experiment", str(race), "--out", str(tmp_path / "r")]) == 0
    assert "Table 5.5.2) on s_bend" in capsys.readouterr().out


def test_hunt__caravan_validate_names_a_race_policy(tmp_path, capsys):
    policy = _race_policy(tmp_path / "race_policy.json", 0.5, 1.0)
    assert main(["caravan", "validate", str(policy), "--no-films", "--out", str(tmp_path / "v")]) == 2
    _one_line_error(capsys, "not a caravan policy", "d, v")


def test_hunt__render_learning_record_numbering_an_episode_1e9_without_lengths(tmp_path, capsys):
    runs = [("episode 0", caravan_run(4)), ("episode 1000000000", caravan_run(5, gain=1.0))]
    record = save_record(tmp_path / "far.json", "learning", caravan_scene(), runs, {})
    assert main(["render", str(record), "--size", "64x48", "-o", str(tmp_path / "far.gif")]) == 0
    assert capsys.readouterr().out.splitlines()[-1].split()[0] != "0"


@pytest.mark.parametrize(("key", "value", "word"), [("start_psi", "7.0", "jack-knife"),
                                                    ("start_phi", "30.0", "steering lock"),
                                                    ("psi_edges", "[-10.0, 0.0, 10.0]", "jack-knife"),
                                                    ("phi_edges", "[-30.0, 0.0, 30.0]", "steering lock")])
def test_hunt__caravan_experiment_beyond_the_rig_exits_2(key, value, word, tmp_path, capsys):
    exp = _copy_with(tmp_path, "experiments/caravan_thesis.toml", key, value)
    out = tmp_path / "out"
    assert main(["caravan", "learn", "--experiment", str(exp), "--epochs", "1", "--episodes", "1",
                 "--no-films", "--out", str(out)]) == 2
    _one_line_error(capsys, str(exp), key, word)
    assert not out.exists()


def test_hunt__watch_streams_frames_and_r_replays(monkeypatch):
    import numpy as np

    import sim.render._pygame as loader
    from sim.render.live import play

    monkeypatch.setenv("DISPLAY", ":fake")
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    monkeypatch.setattr(loader, "_SET_DUMMY", False)
    pg = loader.load(headless=False)
    calls = []

    def film():
        calls.append(1)
        for k in range(4):
            if k >= 1:  # drawn while the window shows: not all rendered before it opens
                assert pg.display.get_surface() is not None
            if len(calls) == 1 and k == 2:
                pg.event.post(pg.event.Event(pg.KEYDOWN, key=pg.K_r))
            yield np.full((24, 32, 3), 40 * k, dtype=np.uint8)
    assert play(film, fps=1000, title="test", hold=False) == 3 + 4
    assert len(calls) == 2


@pytest.mark.parametrize("fps", ["1e9", "1000", "0.001", "nan", "inf"])
def test_hunt__render_fps_out_of_range_exits_2(fps, tmp_path, learning_record, capsys):
    with pytest.raises(SystemExit) as stop:
        main(["render", str(learning_record), "--fps", fps, "-o", str(tmp_path / "x.mp4")])
    assert stop.value.code == 2
    _one_line_error(capsys, "--fps", "0.1…120")
    assert main(["render", str(learning_record), "--fps", "120", "--max-frames", "2", "--size", "64x48",
                 "-o", str(tmp_path / "ok.mp4")]) == 0


def test_hunt__bench_out_a_file_exits_2_before_measuring(tmp_path, capsys):
    blocker = tmp_path / "BENCH.md"
    blocker.write_text("x")
    assert main(["bench", "--quick", "--only", "render", "--out", str(blocker)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""  # no "… render" line: nothing was measured
    assert captured.err.count("\n") == 1 and "is a file, not a folder" in captured.err
