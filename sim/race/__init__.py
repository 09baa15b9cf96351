"""The kerb-avoiding racing car (thesis chapter 5): env, hand-crafted policies, feasibility, experiments."""
