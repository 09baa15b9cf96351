"""LEARNING.md's game loop runs as written and prints what the page says it prints."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

from learner_harness import folder, require

from learners.runners import source


def test_learner_guide__game_loop_prints_what_it_says(tmp_path: Path) -> None:
    """The ``learn_loop.js`` block, beside the exported JavaScript learner: its line, and a saved table."""
    require("js")
    text = source("LEARNING.md").read_text(encoding="utf-8")
    code = re.search(r"```js\n(// file: learn_loop\.js\n.*?)```", text, re.DOTALL)
    said = re.search(r"`(300 episodes: \d+ of the last 50 held the track for 100 steps)`", text)
    assert code and said
    work = tmp_path / "js"
    work.mkdir()
    for name in ("learner.js", "policy.json", "package.json"):
        (work / name).write_bytes((folder("js") / name).read_bytes())
    (work / "learn_loop.js").write_text(code.group(1), encoding="utf-8")
    done = subprocess.run(["node", "learn_loop.js"], cwd=work, capture_output=True, text=True, timeout=60,
                          check=False)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == said.group(1)
    assert '"counts"' in (work / "learnt.json").read_text(encoding="utf-8")
