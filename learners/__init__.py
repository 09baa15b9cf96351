"""Tabular learners: bandits, convergence statistics, SARSA(0), aggregation, policies.

No physics here: this package never imports ``sim``, pymunk, pygame or imageio.
"""
