"""A run removes only what runs made (issue 24, items 2 and 5): sim.tasks.run_files, sim.tasks.run_lock.

User dotfiles that look like temporaries, a ``.git/``, an ``--out`` that is a symbolic link:
every user file survives a run, a crash (SIGKILL in the middle of an atomic write, and of a
command) and a ``--resume``. A rerun of the same kind removes that kind's previous outputs.
"""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from command_helpers import TINY_CARAVAN, run

from sim import atomic
from sim.tasks import run_files
from sim.tasks.run_lock import LOCK, one_run

ROOT = Path(__file__).resolve().parents[3]
LEARN = ["caravan", "learn", "--epochs", "1", "--episodes", "2", "--no-films"]
USER = {".env.template": "A=1", ".secrets.baseline": "{}", ".config.defaults": "x",
        "sub/.config.defaults": "y",
        ".notes.abcdefgh.md": "mine", "sub/.summary.k2j3h4g5.md": "mine too", ".git/HEAD": "ref: main",
        ".git/.COMMIT_EDITMSG.ab_cd12x.swp": "wip", ".git/objects/.pack.abcdefgh.idx": "p",
        ".cache.0123abcd.json": "named as steer names its temporaries", "notes.md": "my notes"}
# every dotfile matches the old pattern ^\..+\.[a-z0-9_]{8}(\.[^.]+)*$; ".cache.0123abcd.json" the new
# form of a temporary too (only a name a run's journal recorded is ever removed)


def _user_folder(folder: Path) -> None:
    for name, text in USER.items():
        (folder / name).parent.mkdir(parents=True, exist_ok=True)
        (folder / name).write_text(text)


def _survived(folder: Path) -> None:
    assert {n: (folder / n).read_text() for n in USER if (folder / n).is_file()} == USER


def test_run_files__every_user_file_survives_runs_through_a_folder_and_a_symlink(tmp_path, capsys):
    real = tmp_path / "real"
    real.mkdir()
    _user_folder(real)
    link = tmp_path / "link"
    link.symlink_to(real)
    for out in (link, link, real):
        capsys.readouterr()
        assert run([*LEARN, "--out", str(out)]) == 0
        _survived(real)
        assert json.loads((real / "run.json").read_text())["status"] == "complete"
        assert 'href="policy.json"' in (real / "index.html").read_text()  # the run's files, via a link too
    (real / "left.md").write_text("x")
    with one_run(link, "caravan learn"):
        atomic.write_text(link / "left.md", "y")  # recorded by this run, removed by no run through the link
    with one_run(link, "caravan learn"):
        atomic.write_text(link / "other.md", "z")
    assert (real / "left.md").read_text() == "y"
    err = capsys.readouterr().err
    assert err.count("\n") == 2 and err.count("a symbolic link, so nothing") == 2  # one line per run
    assert not (real / LOCK).exists()
    assert "notes.md" not in (real / "index.html").read_text()  # the page shows only the run's files


def test_run_files__a_write_killed_midway_leaves_a_temporary_the_next_run_removes_by_name(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    _user_folder(out)
    script = ("import os, signal, sys; from pathlib import Path; from sim import atomic; "
              "from sim.tasks.run_lock import one_run\n"
              "with one_run(sys.argv[1], 'caravan learn'):\n"
              "    with atomic.atomic_path(Path(sys.argv[1]) / 'sub' / 'table.md') as tmp:\n"
              "        tmp.write_text('half'); os.kill(os.getpid(), signal.SIGKILL)\n")
    child = subprocess.run([sys.executable, "-c", script, str(out)], cwd=ROOT, capture_output=True,
                           env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert child.returncode == -signal.SIGKILL, child.stderr
    left = [p for p in (out / "sub").iterdir() if p.name.startswith(".table.")]
    assert len(left) == 1 and (out / LOCK).exists()
    with one_run(out, "caravan validate"):
        pass
    assert not left[0].exists()
    _survived(out)


def test_run_files__a_command_killed_then_resumed_keeps_every_user_file(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    _user_folder(out)
    tiny = tmp_path / "tiny.toml"
    tiny.write_text(TINY_CARAVAN)
    argv = ["caravan", "learn", "--experiment", str(tiny), "--epochs", "12", "--no-films", "--out", str(out)]
    child = subprocess.Popen([sys.executable, "-m", "sim.commands.main", *argv], cwd=ROOT,
                             env={**os.environ, "PYTHONPATH": str(ROOT)}, stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and not list(out.glob(".tasks/*/*.npz")):
        time.sleep(0.02)
    child.send_signal(signal.SIGKILL)
    child.wait(timeout=10)
    assert list(out.glob(".tasks/*/*.npz")), "the run was killed before it kept a task"
    assert json.loads((out / "run.json").read_text())["status"] == "running"  # killed: nothing could say more
    _survived(out)
    assert run([*argv, "--resume"]) == 0
    _survived(out)
    assert json.loads((out / "run.json").read_text())["status"] == "complete"
    assert not (out / LOCK).exists() and not (out / ".tasks").exists()


def test_run_files__a_rerun_removes_its_kinds_previous_outputs_only(tmp_path, capsys):
    out = tmp_path / "out"
    with one_run(out, "race learn"):
        for name in ("learning.mp4", "validation.mp4", "summary.md", "cells/1_0.5.mp4"):
            atomic.write_text(out / name, "old " + name)
    with one_run(out, "race robustness"):
        atomic.write_text(out / "envelope.md", "envelope")
    (out / "mine.mp4").write_text("a user's film")
    (out / "summary.md").write_text("edited by hand")  # no longer as the run left it: kept
    with one_run(out, "race learn"):
        assert (out / "learning.mp4").exists()  # nothing is removed before the run's first write
        atomic.write_text(out / "policy.json", "{}")
        assert run_files.outputs(out) == ["envelope.md", "policy.json"]  # this run's, and other kinds'
    assert not (out / "learning.mp4").exists() and not (out / "validation.mp4").exists()
    assert not (out / "cells" / "1_0.5.mp4").exists()
    assert (out / "envelope.md").read_text() == "envelope" and (out / "mine.mp4").exists()
    assert (out / "summary.md").read_text() == "edited by hand"
    manifest = json.loads((out / run_files.MANIFEST).read_text())
    assert set(manifest["runs"]["race learn"]) == {"policy.json"}
    assert set(manifest["runs"]["race robustness"]) == {"envelope.md"}


def test_run_files__a_rerun_refused_on_bad_input_removes_nothing(tmp_path, capsys):
    out = tmp_path / "out"
    assert run([*LEARN, "--out", str(out)]) == 0
    before = sorted(p.name for p in out.iterdir())
    assert run([*LEARN, "--out", str(out), "--rig", str(tmp_path / "missing.toml")]) == 2
    assert sorted(p.name for p in out.iterdir()) == before


def test_run_files__a_hostile_manifest_cannot_reach_outside_or_into_dotfolders(tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    _user_folder(out)
    outside = tmp_path / "outside.txt"
    outside.write_text("keep")
    (out / "via").symlink_to(tmp_path)
    names = {"../outside.txt": outside, str(outside): outside, "via/outside.txt": outside,
             ".git/HEAD": out / ".git/HEAD", "sub/.config.defaults": out / "sub/.config.defaults"}
    runs = {"caravan learn": {n: [os.stat(p).st_size, os.stat(p).st_mtime_ns] for n, p in names.items()}}
    (out / run_files.MANIFEST).write_text(json.dumps({"runs": runs, "temporaries": list(names)}))
    assert run([*LEARN, "--out", str(out)]) == 0  # even with the right sizes and times
    assert outside.read_text() == "keep"
    _survived(out)


def test_run_files__a_no_films_rerun_shows_and_keeps_no_old_film(tmp_path, capsys):
    tiny = tmp_path / "tiny.toml"
    tiny.write_text(TINY_CARAVAN)
    out = tmp_path / "out"
    learn = ["caravan", "learn", "--experiment", str(tiny), "--epochs", "1", "--episodes", "2",
             "--out", str(out)]
    assert run([*learn, "--films", "mp4"]) == 0
    assert (out / "learning.mp4").is_file() and "learning.mp4" in (out / "index.html").read_text()
    (out / "my.mp4").write_bytes(b"a user's film")
    assert run([*learn, "--no-films"]) == 0
    html = (out / "index.html").read_text()
    assert not (out / "learning.mp4").exists() and not (out / "validation.mp4").exists()
    assert ".mp4" not in html and (out / "my.mp4").read_bytes() == b"a user's film"


def test_run_files__an_unwritable_manifest_leaves_the_journal_to_the_next_run(tmp_path, monkeypatch, capsys):
    out = tmp_path / "out"
    real_write = run_files.Manifest.write

    def full(self, folder):  # noqa: ANN001, ANN202
        raise OSError(28, "No space left on device", str(folder / run_files.MANIFEST))

    monkeypatch.setattr(run_files.Manifest, "write", full)
    with one_run(out, "race learn"):
        atomic.write_text(out / "learning.mp4", "film")
    assert (out / LOCK).exists() and not (out / run_files.MANIFEST).exists()
    monkeypatch.setattr(run_files.Manifest, "write", real_write)
    with one_run(out, "race learn"):
        assert (out / "learning.mp4").exists()
        atomic.write_text(out / "policy.json", "{}")
        assert not (out / "learning.mp4").exists()  # the journal said the earlier run wrote it
    assert "stale lock" in capsys.readouterr().err and not (out / LOCK).exists()
