"""The words a run page or film uses, in plain language first and the thesis's terms second.

Pages link a word to its entry with the ``term(key, text)`` macro (``templates/terms.html.j2``);
a test fails on a key without an entry here.
"""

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
    Entry("start", "start",
          "One place the vehicle is put before it drives on its own: the racing car at a distance from the "
          "kerb and heading, the caravan at a steering angle and hitch angle. Validation drives the policy "
          "from every start, one after another (25 for the race, 36 for the caravan).",
          "The midpoints (D_i, V_j) of the race's 5 × 5 cells (5.7, Figs 5.7.3–5.7.4); the 36 start states "
          "of Table 4.3.3 for the caravan."),
    Entry("feasible", "feasible start (infeasible start)",
          "A start some steering could still save. From an infeasible one, even full lock the right way "
          "hits the kerb (race) or the caravan jack-knifes (caravan), so it says nothing about the learner: "
          "pages count successes out of the feasible starts only, and name the infeasible ones apart.",
          "Race: the turning-radius test (5.7.1–5.7.2): the full-lock circle from the start must clear the "
          "kerb it heads for. Caravan: the strongest correcting nudge every step must turn Ψ back before "
          "the jack-knife limit."),
    Entry("episode", "episode",
          "One attempt while learning: from a start until the car leaves the track or finishes, or the "
          "caravan jack-knifes or reaches the step limit.",
          "An episode of TD SARSA(0) (4.1; the listing of 5.6); the caravan's have at most 150 steps (4.3)."),
    Entry("step", "step",
          "One decision: the learner picks a nudge, the physics runs for one decision time (0.1 s), and "
          "the learner sees where the vehicle is now.",
          "One transition (s, a, r, s′) at Δt = 0.1 s, several physics substeps each."),
    Entry("epoch", "epoch",
          "One independent learning run from scratch with its own random seed. The caravan learns 15 and "
          "keeps the one whose policy validates best.",
          "The thesis's 15 runs of 100 episodes each (4.3, Tables 4.3.1–4.3.3)."),
    Entry("round", "round",
          "A block of learning episodes (50 for the race, 25 for the caravan) after which the current "
          "policy is tested from every start; learning stops once every feasible start succeeds, and the "
          "best round's policy is kept.",
          "Steer's validation-aware protocol (not in the thesis, which learns a fixed number of episodes; "
          "--protocol thesis does that)."),
    Entry("state", "state (cell)",
          "The situation as the learner sees it: the measured values cut into a few ranges, so that all "
          "situations in one cell of the grid share one action. A coarse grid learns fast but blurs "
          "situations that need different steering.",
          "The aggregated state: the race's (d, v) in 5 × 5 cells (5.2–5.3), the caravan's (φ, Ψ) in 6 × 8 "
          "(4.3); the probability that a step leaves the cell unchanged is (5.4.7)."),
    Entry("policy", "policy",
          "The learnt table: for every state, the nudge the learner rates best. It is what a game ships: a "
          "small JSON file, or the exported runner.",
          "The greedy policy π(s) = argmax_a Q(s, a) (3.7.2)."),
    Entry("nudge", "nudge (action)",
          "What the learner can do each step: turn the steering by a fixed small angle, left or right "
          "(the race's ±20° to the heading, the caravan's −4°, −1°, +1°, +4° to the steering angle).",
          "The action set: Δα ∈ {−20°, 0°, +20°} (5.2), Δφ ∈ {−4°, −1°, 1°, 4°} (4.3)."),
    Entry("jackknife", "jack-knife",
          "When reversing, the caravan folds against the car: the hitch angle grows past a limit and no "
          "steering can bring it back. It ends a caravan episode as a failure.",
          "|Ψ| beyond the rig's jack-knife limit (4.3, reward −1; App. 2)."),
    Entry("hitch", "hitch angle Ψ",
          "The angle between the car and the caravan at the tow ball: 0 when they are in line.",
          "Ψ, the caravan's state variable beside the steering angle φ (4.3, A2.5.1)."),
    Entry("steering", "steering angle φ",
          "How far the car's front wheels are turned, up to the steering lock.",
          "φ (4.3, A2.5.1); clamped to the lock (the thesis reports 19° with a 15° lock)."),
    Entry("kerb", "kerb",
          "The edge of the race track. Touching it ends the episode: the car is off track.",
          "The track's boundaries (5.1); reward −1 off track."),
    Entry("d", "d",
          "How far the racing car is from the left kerb [m].",
          "d, the distance to the left kerb (5.2)."),
    Entry("v", "v",
          "How fast the racing car moves away from the left kerb [m/s]; negative when it heads for it.",
          "v = V·sin(heading relative to the track) (5.2)."),
    Entry("grip", "grip μ",
          "How much sideways force the tyres can give before they slide, as a share of the weight: about "
          "0.9 on dry asphalt, 0.5 wet, 0.2 snow, 0.1 ice. Only the tyre model has it.",
          "The friction coefficient μ capping each axle's lateral force at μ·N (Steer's tyre model; not in "
          "the thesis)."),
    Entry("tyre", "tyre model (physics, kinematic)",
          "Three ways to move the vehicle. kinematic: the thesis's equations. physics: rigid bodies that "
          "never slide (the thesis's system, reproduced). tyre: bodies with mass and tyres of finite grip "
          "that slide, skid and spin, as in a game engine.",
          "--model kinematic|physics|tyre; tyre: lateral force C·α up to μ·N per axle (slip angle α)."),
    Entry("envelope", "envelope (setting)",
          "Where a policy still works: every start validated at each combination (setting) of speed and "
          "grip. A setting holds when 80 % of its feasible starts succeed; the line between holding and "
          "failing settings is the envelope's boundary.",
          "Steer's robustness grid (steer race|caravan robustness); not in the thesis."),
    Entry("validation", "validation",
          "Driving the learnt policy from every start without exploring, to see what it really does.",
          "The validation from every start (5.7, Table 4.3.3)."),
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
