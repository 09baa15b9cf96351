"""The words a run page uses, in plain language first and the thesis's terms second."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Entry:
    """One glossary word: ``key`` its anchor, ``plain`` for a game designer, ``thesis`` the source."""

    key: str
    term: str
    plain: str
    thesis: str


ENTRIES: tuple[Entry, ...] = (
    Entry("p21", "P21",
          "How sure the learner is that, in one situation (state), the action it now rates best really "
          "is the best: 0.5 means a coin toss between the top two actions, 1.0 means certain. It grows "
          "as the learner tries both top actions more often and their scores separate.",
          "P21 = P[Q(2) ≤ Q(1)] = Φ(ΔQ / √(σ₁² + σ₂²)), the probability that the action of largest "
          "sample mean beats the runner-up, from their sample means and the variances of those means "
          "(2.10.2; with counts, 2.20.1). Learning counts a state as converged when P21 > 0.95."),
    Entry("p21-bar", "P̄21",
          "One number for the whole table: the chance that the next action the learnt policy takes is "
          "the right one, averaging P21 over the states weighted by how often the car is in each. "
          "Close to 1 means learning could stop.",
          "P̄21 = Σ_s d(s)·P21(s), d the stationary distribution of states estimated from visit counts "
          "(5.8.3; Table 5.8.3; d from 3.2.1)."),
    Entry("pmsmmpm", "PMSMMPM",
          "The exact version of P21 when there are more than two actions: the probability that the "
          "action that looks best is truly the best. P21 is its quick two-action approximation.",
          "Probability that the action of Maximum Sample Mean is the action of Maximum Population Mean "
          "(2.9.5), an integral over order statistics; used as a stopping rule in 2.14."),
    Entry("sarsa", "SARSA(0)",
          "The learning rule: after each step the score of the action just taken is nudged toward the "
          "reward received plus the score of the next action chosen. Scores of actions that lead to a "
          "crash fall; the policy is then to take the best-scored action in each situation.",
          "TD SARSA(0): Q(s, a) ← (1 − α)·Q(s, a) + α·[r + γ·Q(s′, a′)] (4.1.1), with α = 1/n(s, a) "
          "and γ = 0.9 (4.1–4.2, 5.6)."),
    Entry("egreedy", "ε-greedy",
          "How the learner explores: most of the time it takes the action it rates best; with a small "
          "probability ε (0.2 here) it tries a random one instead, so it keeps finding out about the "
          "others.",
          "ε-greedy action selection (2.1; constant-α ε-greedy 2.7, Table 2.7.1); ε = 0.2 in 4.3 and "
          "5.6."),
    Entry("ucb", "UCB",
          "Another way to explore: each action's score gets a bonus that is large while the action has "
          "been tried only a few times, so rarely tried actions are tried until the learner is sure "
          "about them. No random choices.",
          "Upper Confidence Bound: a = argmax_a [Q(a) + U(a)], U(a) = √(log t / (2·k(t, a))) "
          "(2.6.3–2.6.5)."),
    Entry("eta-ucb", "η-UCB",
          "UCB that, a fraction η of the time, instead picks whichever of the two best actions would "
          "most raise P21: it spends its tries where they settle the question of which action is best.",
          "η-UCB (2.20): the P21 selection rule (2.20.3–2.20.4) a fraction η of the plays, UCB "
          "otherwise."),
    Entry("lqr", "LQR",
          "A textbook controller used as a yardstick, not learnt: it steers the caravan back to straight "
          "with a fixed formula worked out from the equations of motion. If the learnt policy does "
          "nearly as well as this, it has learnt something useful.",
          "Linear-quadratic regulator on the caravan model linearised about straight reversing "
          "(Appendix 2, A2.5.1), its steering rounded to the nearest allowed nudge: Steer's classic "
          "controller for the thesis's objective 2.2, shown beside Table 4.3.3."),
)
