"""One run per folder (issue 19, cases 4 and 9): sim.tasks.run_lock, run.json status, --out names."""

import json
import subprocess
import sys

from command_helpers import one_line_error_with, run

from sim.tasks.run_lock import LOCK, one_run

LEARN = ["caravan", "learn", "--epochs", "1", "--episodes", "2", "--no-films"]


def _dead_pid() -> int:
    child = subprocess.Popen([sys.executable, "-c", "pass"])
    child.wait()
    return child.pid


def test_run_lock__a_busy_folder_is_refused(tmp_path, capsys):
    out = tmp_path / "out"
    with one_run(out, "caravan learn"):
        assert run([*LEARN, "--out", str(out)]) == 2
        one_line_error_with(capsys, str(out), "another steer run", "--out")
        assert not (out / "policy.json").exists()
    assert not (out / LOCK).exists()


def test_run_lock__a_stale_lock_is_taken_over_with_a_notice(tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    (out / LOCK).write_text(json.dumps({"pid": _dead_pid(), "command": "caravan learn"}))
    with one_run(out, "caravan learn") as run_id:
        assert run_id
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "stale" in err
    for junk in (b"", b"[1, 2]", b"\xff\x00"):
        (out / LOCK).write_bytes(junk)
        with one_run(out, "caravan learn"):
            pass
    assert not (out / LOCK).exists()


def test_run_lock__run_json_is_running_then_complete_and_only_journaled_temporaries_go(tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    stale = [out / ".summary.ab12cd34.md", out / ".fig_4_3_2.0f9e8d7c.png"]  # named by a killed run
    alike = [out / ".env.template", out / ".secrets.baseline", out / ".notes.abcdefgh.md"]  # a user's
    for path in (*stale, *alike):
        path.write_text("old")
    journal = [json.dumps({"pid": _dead_pid(), "command": "caravan learn"})]
    journal += [json.dumps({"tmp": p.name}) for p in stale]
    (out / LOCK).write_text("\n".join(journal) + "\n")
    assert run([*LEARN, "--out", str(out)]) == 0
    meta = json.loads((out / "run.json").read_text())
    assert meta["status"] == "complete" and len(meta["run"]) >= 16
    assert not any(p.exists() for p in stale) and all(p.read_text() == "old" for p in alike)
    assert not (out / LOCK).exists()


def test_run_lock__run_json_says_running_while_it_runs(tmp_path):
    out = tmp_path / "out"
    with one_run(out, "caravan learn") as run_id:
        from sim.tasks import run_meta

        run_meta.start(out, command="caravan learn", run_id=run_id, started=run_meta.now(),
                       executor={"name": "inprocess"}, settings={})
        meta = json.loads((out / "run.json").read_text())
        assert meta["status"] == "running" and meta["run"] == run_id and meta["finished"] is None


def test_run_lock__empty_and_overlong_out_are_refused(capsys):
    assert run([*LEARN, "--out", ""]) == 2
    one_line_error_with(capsys, "--out")
    assert run([*LEARN, "--out", "x" * 300]) == 2
    one_line_error_with(capsys, "--out", "too long")


def test_one_run__validate_commands_refuse_a_busy_folder_and_leave_no_folder_on_bad_input(tmp_path, capsys):
    from sim.commands.main import main
    from sim.tasks.run_lock import one_run

    busy = tmp_path / "busy"
    with one_run(busy, "another run"):
        for argv in (["race", "handcrafted"], ["race", "validate", str(tmp_path / "none.json")]):
            assert main([*argv, "--out", str(busy)]) == 2
            assert "another steer run" in capsys.readouterr().err  # refused before reading anything
    fresh = tmp_path / "fresh"
    assert main(["race", "validate", str(tmp_path / "none.json"), "--out", str(fresh)]) == 2
    assert not fresh.exists()  # the refused run left nothing behind
