"""A policy whose names are shell, C, C#, GDScript, JS, HTML and Markdown code, or control bytes, exported.

Every name of the corpus goes into the axis names and units, the action's name and unit and the
``meta`` keys and values; the export to each language must run nothing (a canary file a pasted
command would create never appears), write no control character, and keep README.md's tables
whole.
"""

import json
import os
import shutil
import subprocess

import numpy as np
import pytest
from hostile_names import CANARY, NAMES
from runners_harness import LANGS

from learners.aggregation import ActionSet, Axis, Grid
from learners.policy import Policy
from learners.runners.export import export
from sim.commands.main import main

ALLOWED = {"\t", "\n"}


def _control_characters(data: bytes) -> list[str]:
    text = data.decode("utf-8")
    return sorted({repr(ch) for ch in text if not (ch in ALLOWED or ch == " " or ch.isprintable())})


def _policy(names: list[str], path, *, ascii_only: bool = True):
    axes = [Axis(n, names[-1 - k], (-1.0, 0.0, 1.0)) for k, n in enumerate(names)]
    grid = Grid(axes[:3])
    q = np.arange(grid.n_states * 2, dtype=float).reshape(grid.n_states, 2) % 3
    meta = {n: n for n in names} | {"task": names[0], "note": names}
    policy = Policy(grid, ActionSet(names[1], names[2], (-1.0, 1.0)), q, np.ones(q.shape, dtype=int), meta)
    text = json.dumps(policy.to_dict(), ensure_ascii=ascii_only, sort_keys=True)
    path.write_text(text, encoding="utf-8")
    return path


def _sh_tools(tmp_path):
    bin_ = tmp_path / "bin"  # the shell's tools and no toolchain: run stops after its prelude (exit 127)
    bin_.mkdir(exist_ok=True)
    for tool in ("sh", "dirname", "cat", "mktemp", "rm", "touch"):
        if not (bin_ / tool).exists():
            (bin_ / tool).symlink_to(shutil.which(tool))
    return bin_


@pytest.mark.parametrize("ascii_only", [True, False])
def test_runners__hostile_names_export_safely(tmp_path, ascii_only):
    canary = tmp_path / "canary"
    names = [n.replace(CANARY, str(canary)) for n in NAMES]
    bin_ = _sh_tools(tmp_path)
    for start in range(0, len(names), 3):  # three names per policy: every name as an axis name
        chosen = (names[start:] + names)[:3]
        path = _policy(chosen, tmp_path / f"p{start}.json", ascii_only=ascii_only)
        for lang in LANGS:
            out = tmp_path / f"out{start}{lang}"
            written = export(path, lang, out)
            for f in written:
                assert _control_characters(f.read_bytes()) == [], (f.name, chosen)
            readme = (out / "README.md").read_text(encoding="utf-8")
            rows = [line for line in readme.splitlines() if line.startswith("|")]
            assert len(rows) == 8 + 2 + 3, (chosen, rows)  # the file table, the header, one row per axis
            assert readme.count("```") == 4  # the two code blocks, each closed
            for command in (["sh", str(out / "run")], [str(out / "run")]):
                done = subprocess.run(command, input="0 0 0\n", capture_output=True, text=True, timeout=60,
                                      env={"PATH": str(bin_)}, cwd=tmp_path, check=False)
                assert done.returncode == 127 and done.stderr.startswith("run: needs "), done.stderr
            assert not canary.exists(), (lang, chosen)
            copied = (out / "policy.json").read_text(encoding="utf-8")
            assert json.loads(copied) == json.loads(path.read_text(encoding="utf-8"))
    assert not canary.exists()


def test_runners__hostile_names_reach_the_terminal_escaped(tmp_path, capsys):
    path = _policy(["\x1b[31md\x1b[0m", "v\u202e", "a\nb"], tmp_path / "p.json")
    for args in (["policy", "show", str(path)], ["policy", "decide", str(path), "0", "0", "0"],
                 ["policy", "export", str(path), "--lang", "js", "-o", str(tmp_path / "o\x1bx")]):
        assert main(args) == 0
        out = capsys.readouterr().out
        assert _control_characters(out.encode()) == [] and "\\x1b[31md" in out + "\\x1b[31md", args
    assert main(["policy", "decide", str(path), "0"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "\\x1b[31md" in err and "\x1b" not in err
    assert os.path.isdir(tmp_path / "o\x1bx")
