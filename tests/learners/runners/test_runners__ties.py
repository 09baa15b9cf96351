"""The tie rule stored in the policy file (version 2): validation's greedy choice is the runners'.

The language runners are checked against the Python runner on the tied tables of both rules by
test_runners__golden.py (policies "ties" and "ties-nudge"); here the Python runner is checked
against :meth:`learners.policy.Policy.greedy`, what validation steers with.
"""

import json
import math

import pytest

from learners.policy import Policy
from learners.policy_runner import PolicyRunner


def _middles(policy: Policy) -> list[list[float]]:
    """One raw state inside each cell of the grid, in state order."""
    per_axis = []
    for axis in policy.grid.axes:
        e = axis.edges
        per_axis.append([(lo + hi) / 2 if math.isfinite(lo + hi) else hi - 1.0 if math.isinf(lo) else lo + 1.0
                         for lo, hi in zip(e, e[1:], strict=False)])
    states = [[]]
    for values in per_axis:
        states = [s + [v] for s in states for v in values]
    return states


@pytest.mark.parametrize("rule", ["lowest-index", "smallest-nudge"])
def test_runners__runner_ties_as_validation_does(rule, policies, tmp_path):
    path = Policy.load(policies["ties"]).with_ties(rule).save(tmp_path / "p.json")
    policy = Policy.load(path)
    assert policy.ties == rule
    runner = PolicyRunner(path)
    states = _middles(policy)
    assert len(states) == policy.grid.n_states
    tied_rows = 0
    for s, x in enumerate(states):
        assert policy.grid.index(x) == s == runner.state(x)
        assert runner.decide(x) == policy.actions.values[policy.greedy(s)], (s, policy.q[s])
        tied_rows += int((policy.q[s] == policy.q[s].max()).sum() > 1)
    assert tied_rows >= 10


def test_runners__tie_rule_in_the_file_and_old_files_still_read(policies, tmp_path):
    lowest = Policy.load(policies["ties"])
    doc = json.loads(policies["ties"].read_text())
    assert doc["version"] == 1 and "ties" not in doc  # the lowest-index rule keeps version 1's bytes
    nudge = json.loads(lowest.with_ties("smallest-nudge").dumps())
    assert nudge["version"] == 2 and nudge["ties"] == "smallest-nudge"
    # a row where the lowest index and the smallest nudge differ: Q ties at -20 and 0
    s = next(s for s in range(lowest.grid.n_states)
             if lowest.greedy(s, "lowest-index") != lowest.greedy(s, "smallest-nudge"))
    assert lowest.greedy(s) == lowest.greedy(s, "lowest-index")
    assert Policy.from_dict(nudge).greedy(s) == lowest.greedy(s, "smallest-nudge")


def test_runners__race_learning_writes_its_tie_rule(tmp_path):
    from sim.commands.main import main
    from sim.race.experiment import TIES

    out = tmp_path / "race"
    args = ["race", "learn", "--episodes", "1", "--films", "none", "--seed", "3", "--out", str(out)]
    assert main(args) == 0
    policy = Policy.load(out / "policy.json")
    assert policy.ties == TIES == "smallest-nudge"
    assert PolicyRunner(out / "policy.json").ties == TIES
