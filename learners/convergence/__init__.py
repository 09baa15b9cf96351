"""Convergence statistics of the thesis (2.8–2.20, Appendix 1).

- :mod:`.stats`: running count, mean and well-conditioned sum of squares (2.12.3).
- :mod:`.p21`: P21 in closed form (2.10.2), vectorised.
- :mod:`.pmsmmpm`: PMSMMPM (2.9.5) by quadrature over the whole line (Table 2.11.1).
- :mod:`.sharma`: Sharma's variance bounds (2.13.2) and the five-sample safeguard.
- :mod:`.engine`: many bandit epochs in lockstep (round robin, UCB, η-UCB).
- :mod:`.stopping`: the PMSMMPM stopping rule (2.14–2.17).
- :mod:`.sampling`: optimal sample sizes k1*, k2*, k* (2.19.6–2.19.8).
- :mod:`.eta_ucb`: the gradient rule of η-UCB (2.20.3/2.20.4), ``gradient_choice``.
- :mod:`.kpath`: k paths and plays-to-P21 statistics of UCB and η-UCB (2.20).
- :mod:`.thesis`: the thesis's printed numbers for these experiments.
"""
