"""rule_for: an experiment's ε and η reach the selection rule they belong to."""

import pytest

from learners.errors import InputError
from learners.selection import UCB, EpsilonGreedy, EtaUCB, Greedy, rule_for


def test_tabular__rule_for_passes_epsilon_to_egreedy():
    rule = rule_for("egreedy", epsilon=0.35, eta=7)
    assert type(rule) is EpsilonGreedy
    assert rule.epsilon == 0.35


def test_tabular__rule_for_passes_eta_to_eta_ucb():
    rule = rule_for("eta-ucb", epsilon=0.35, eta=7)
    assert type(rule) is EtaUCB
    assert rule.eta == 7


def test_tabular__rule_for_other_rules_keep_defaults():
    ucb = rule_for("ucb", epsilon=0.35, eta=7)
    assert type(ucb) is UCB
    assert (ucb.c, ucb.clock) == (2.0, "global")
    assert type(rule_for("greedy", epsilon=0.35, eta=7)) is Greedy


@pytest.mark.parametrize(("name", "epsilon", "eta"), [("softmax", 0.2, 4), ("egreedy", 1.5, 4),
                                                       ("eta-ucb", 0.2, 0)])
def test_tabular__rule_for_bad_input_raises(name, epsilon, eta):
    with pytest.raises(InputError):
        rule_for(name, epsilon=epsilon, eta=eta)
