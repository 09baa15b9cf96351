"""``--watch`` on ``steer caravan learn`` and ``steer race learn``: every episode shown live, same bytes.

The window opens on SDL's dummy display (as the live-window tests of test_render__record.py do).
"""

import pytest
from executors_helpers import outputs, run

COMMANDS = {
    "caravan": ["caravan", "learn", "--epochs", "2", "--episodes", "4", "--no-films"],
    "race": ["race", "learn", "thesis", "--episodes", "6", "--films", "gif"],
}
FAST = ["--watch-fps", "100000"]  # the window does not hold learning back in a test


@pytest.fixture()
def fake_display(monkeypatch):
    import sim.render._pygame as loader

    monkeypatch.setenv("DISPLAY", ":fake")
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    monkeypatch.setattr(loader, "_SET_DUMMY", False)


@pytest.fixture()
def shown(monkeypatch):
    """(episode, snapshots) of every episode the live window played, in order."""
    from sim.render.live import LiveLearning

    played, real = [], LiveLearning.episode

    def spy(self, ep, snapshots, length=None):
        played.append((ep, list(snapshots)))
        return real(self, ep, snapshots, length)
    monkeypatch.setattr(LiveLearning, "episode", spy)
    return played


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_render__watch_shows_every_episode_and_changes_no_output(name, tmp_path, fake_display, shown):
    plain, watched = tmp_path / "plain", tmp_path / "watched"
    assert run([*COMMANDS[name], "--out", str(plain)]) == 0
    assert shown == []
    assert run([*COMMANDS[name], "--out", str(watched), "--watch", *FAST]) == 0
    a, b = outputs(plain), outputs(watched)
    assert a and a.keys() == b.keys()
    assert [k for k in a if a[k] != b[k]] == []
    if name == "race":
        assert any(k.endswith(".gif") for k in a)  # a film rendered after the window: unchanged too
    per_epoch = 4 if name == "caravan" else 6
    epochs = 2 if name == "caravan" else 1
    assert [ep for ep, _ in shown] == list(range(per_epoch)) * epochs
    for _, snaps in shown:  # the reset and every step, in order
        assert len(snaps) >= 2 and [s.step for s in snaps] == list(range(len(snaps)))


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_render__watch_without_display_exits_2_before_learning(name, tmp_path, monkeypatch, capsys):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    out = tmp_path / "out"
    assert run([*COMMANDS[name], "--out", str(out), "--watch"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "no display" in err and "--watch" in err
    assert not out.exists()


@pytest.mark.parametrize("name", sorted(COMMANDS))
@pytest.mark.parametrize("executor", ["process", "ray"])
def test_render__watch_needs_the_inprocess_executor(name, executor, tmp_path, fake_display, capsys):
    out = tmp_path / "out"
    assert run([*COMMANDS[name], "--out", str(out), "--watch", "--executor", executor]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "--watch" in err and "inprocess" in err
    assert not out.exists()
