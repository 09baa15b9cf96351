"""The exported learner takes a policy's names as data (issue 24 item 1, as the policy export does).

Every hostile name of the corpus goes into a learner policy's axis names, units and meta; the
export to each language must run nothing (the canary a pasted command would create never appears,
the ``run`` prelude included) and write no control character into any file.
"""

import subprocess

from hostile_names import CANARY, NAMES
from runners_harness import LANGS
from test_runners__export_hostile import _control_characters, _policy, _sh_tools

from learners.live import LearnerSettings, empty_policy
from learners.policy import Policy
from learners.runners.learner_export import export


def test_learner_export__hostile_names_run_nothing(tmp_path):
    canary = tmp_path / "canary"
    names = [n.replace(CANARY, str(canary)) for n in NAMES]
    bin_ = _sh_tools(tmp_path)
    for start in range(0, len(names), 3):
        chosen = (names[start:] + names)[:3]
        policy = empty_policy(Policy.load(_policy(chosen, tmp_path / f"p{start}.json")), LearnerSettings())
        for lang in LANGS:
            out = tmp_path / f"out{start}-{lang}"
            export(policy, lang, out)
            for f in out.rglob("*"):
                if f.is_file():
                    assert _control_characters(f.read_bytes()) == [], (f.name, chosen)
            done = subprocess.run(["sh", str(out / "run")], input=b"0 0 0 0 0\n", capture_output=True,
                                  env={"PATH": str(bin_), "CC": "no-such-cc"}, timeout=20, check=False,
                                  cwd=tmp_path)
            assert done.returncode in (2, 127), (lang, done.stderr[-300:])
            assert not canary.exists(), (lang, chosen)
