"""The robustness envelope of a learnt policy: validation over a grid of settings (issue 15)."""
