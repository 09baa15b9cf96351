import pytest

from learners.errors import InputError
from sim.scenario.files import resolve, shipped_dir


def test_resolve__missing_name_lists_choices():
    with pytest.raises(InputError, match="no such file"):
        resolve("surely-not-a-track", "tracks")


def test_resolve__path_passes_through(tmp_path):
    f = tmp_path / "t.toml"
    f.write_text("kind = 'track'\n")
    assert resolve(f, "tracks") == f


def test_shipped_dir__exists():
    assert shipped_dir("tracks").is_dir()
