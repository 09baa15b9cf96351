"""The track is built once per load: ``steer scenario check`` and ``steer race learn`` build it once."""

from __future__ import annotations

import pytest

from sim.commands.main import main
from sim.track import spec as spec_module
from sim.track import track as track_module
from sim.track.spec import load_track


@pytest.fixture
def builds(monkeypatch: pytest.MonkeyPatch) -> list[str]:
    """The name of every Track constructed while the test runs."""
    built: list[str] = []
    monkeypatch.setattr(spec_module, "_LOADED", {})  # from cold: no track loaded earlier in this process
    init = track_module.Track.__init__

    def counting(self, pieces, **kwargs) -> None:  # noqa: ANN001
        built.append(kwargs.get("name", "track"))
        init(self, pieces, **kwargs)
    monkeypatch.setattr(track_module.Track, "__init__", counting)
    return built


def test_built_once__spec_checks_and_build_share_the_track(builds):
    spec = load_track("scenarios/tracks/thesis.toml")  # its checks build the track
    assert spec.build() is spec.build()
    assert builds == ["thesis"]


def test_built_once__scenario_check(builds, capsys):
    assert main(["scenario", "check", "thesis"]) == 0
    assert "ok (track)" in capsys.readouterr().out
    assert builds == ["thesis"]


def test_built_once__race_learn(builds, tmp_path, capsys):
    argv = ["race", "learn", "thesis", "--protocol", "thesis", "--episodes", "2", "--video", "none",
            "--seed", "3", "--out", str(tmp_path / "run")]
    assert main(argv) == 0
    assert "validation: finished" in capsys.readouterr().out
    assert builds == ["thesis"]


def test_built_once__race_experiment_check_summarises_the_checked_track(builds, capsys):
    assert main(["scenario", "check", "race_thesis"]) == 0  # its track: checked, summarised, tight pieces
    assert "start feasibility: 21/25" in capsys.readouterr().out
    assert builds == ["thesis"]


def test_built_once__same_file_same_spec(tmp_path):
    """A file loaded twice with the same bytes is the same spec; edited, it is loaded anew."""
    path = tmp_path / "t.toml"
    path.write_bytes(open("scenarios/tracks/thesis.toml", "rb").read())
    first = load_track(path)
    assert load_track(path) is first
    path.write_text(path.read_text().replace('name = "thesis"', 'name = "edited"'))
    assert load_track(path).name == "edited"
