"""`steer scenario check|preview|reference`: names, folders and output files on edge input."""

import pytest
from command_helpers import one_line_error, run


@pytest.mark.parametrize("command", [["scenario", "preview", "thesis"], ["scenario", "reference"]])
@pytest.mark.parametrize("where", ["folder", "under_a_file"])
def test_hunt__scenario_output_not_writable(command, where, capsys, tmp_path):
    """-o naming a folder, or a path under a plain file: one-line error, exit 2, nothing written."""
    (tmp_path / "file").write_text("keep")
    (tmp_path / "out.png").mkdir()
    target = tmp_path / "out.png" if where == "folder" else tmp_path / "file" / "out.png"
    assert run([*command, "-o", str(target)]) == 2
    assert "--output" in one_line_error(capsys)
    assert (tmp_path / "file").read_text() == "keep"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file", "out.png"]
    assert not any((tmp_path / "out.png").iterdir())


def test_hunt__preview_caravan_experiment_draws_its_rig(capsys, tmp_path):
    """A race experiment previews its track; a caravan experiment said 'no preview' instead of its rig."""
    out = tmp_path / "exp.png"
    assert run(["scenario", "preview", "caravan_thesis", "-o", str(out)]) == 0
    assert run(["scenario", "preview", "thesis_caravan", "-o", str(tmp_path / "rig.png")]) == 0
    assert out.read_bytes() == (tmp_path / "rig.png").read_bytes()


@pytest.mark.parametrize("command", [["scenario", "check"], ["scenario", "preview"]])
def test_hunt__scenario_empty_name(command, capsys, tmp_path, monkeypatch):
    """'' became Path('.') : check walked the whole current folder instead of saying the name is empty."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "x.toml").write_text('kind = "track"\n')
    assert run([*command, ""]) == 2
    assert "empty name" in one_line_error(capsys)


def test_hunt__scenario_check_folder_skips_subfolder_named_toml(capsys, tmp_path):
    """A subfolder called old.toml made 'check FOLDER' fail with 'cannot read: Is a directory'."""
    import shutil

    from sim.scenario.files import shipped_dir

    shutil.copy(shipped_dir("tracks") / "thesis.toml", tmp_path / "thesis.toml")
    (tmp_path / "old.toml").mkdir()
    assert run(["scenario", "check", str(tmp_path)]) == 0
    assert "ok (track)" in capsys.readouterr().out


def test_hunt__reference_check_on_binary_file(capsys, tmp_path):
    """--check against a non-UTF-8 file raised UnicodeDecodeError; it is simply out of date."""
    target = tmp_path / "README.md"
    target.write_bytes(b"\xff\xfe binary")
    assert run(["scenario", "reference", "--check", "-o", str(target)]) == 2
    assert "out of date" in one_line_error(capsys)
    assert target.read_bytes() == b"\xff\xfe binary"
