"""Same seed, same bytes across refactors: small seeded runs of every command group keep their digests.

Regenerate only for a change meant to alter output (name it in the commit):
    python tests/golden_outputs.py --update
"""

import json

from golden_outputs import CASES, GOLDEN, differences, run_cases


def test_golden__every_command_group_is_covered():
    groups = {argv[0] for _, argv in CASES}
    assert groups >= {"bandit", "tabular", "scenario", "caravan", "race", "policy", "render", "reproduce"}


def test_golden__outputs_keep_their_digests(tmp_path):
    want = json.loads(GOLDEN.read_text(encoding="utf-8"))
    got = run_cases(tmp_path)
    assert all(entry["status"] == "0" for entry in got.values()), {k: v["status"] for k, v in got.items()}
    assert differences(want, got) == []
