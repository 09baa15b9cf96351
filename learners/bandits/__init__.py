"""The n-armed bandit workbench (thesis chapter 2): problem, selection rules, lockstep runner."""

from learners.bandits.comparison import ReinforcementComparison
from learners.bandits.egreedy import ConstantAlpha, EpsilonGreedy, Greedy
from learners.bandits.pursuit import Pursuit
from learners.bandits.roundrobin import RoundRobin
from learners.bandits.rule import Rule
from learners.bandits.runner import BanditResult, random_floor, run
from learners.bandits.softmax import Softmax
from learners.bandits.testbed import Testbed
from learners.bandits.ucb import UCB

__all__ = ["BanditResult", "ConstantAlpha", "EpsilonGreedy", "Greedy", "Pursuit",
           "ReinforcementComparison", "RoundRobin", "Rule", "Softmax", "Testbed", "UCB",
           "random_floor", "run"]
