"""Issue 8 acceptance: a track added as a new file only is checked, previewed, learnt and validated."""

import json

from sim.commands.main import main

NEW_TRACK = """\
# A track written by an author: a left kink and a long right-hand sweep.
kind = "track"
name = "authored"
width = 0.6

[start]
heading = 90

[[pieces]]
kind = "straight"
length = 2.0

[[pieces]]
kind = "bend"
radius = 1.2
angle = 45
turn = "left"

[[pieces]]
kind = "bend"
radius = 2.0
angle = 120
turn = "right"

[[pieces]]
kind = "straight"
length = 1.0
"""


def test_new_track__check_preview_learn_validate_with_no_code_change(capsys, tmp_path):
    track = tmp_path / "authored.toml"
    track.write_text(NEW_TRACK)
    assert main(["scenario", "check", str(track)]) == 0
    assert "4 pieces (2 straight, 1 left bend, 1 right bend)" in capsys.readouterr().out
    assert main(["scenario", "preview", str(track), "-o", str(tmp_path / "p.png")]) == 0
    learn_out = tmp_path / "learn"
    assert main(["race", "learn", str(track), "--episodes", "15", "--films", "none",
                 "--out", str(learn_out)]) == 0
    policy = learn_out / "policy.json"
    assert json.loads(policy.read_text())["meta"]["track"] == "authored"
    capsys.readouterr()
    assert main(["race", "validate", str(policy), str(track), "--films", "none",
                 "--out", str(tmp_path / "val")]) == 0
    out = capsys.readouterr().out
    assert " on authored: finished " in out and "/25 (" in out
