"""Report building behind ``steer bandit`` (thesis chapter 2): runs, thesis-beside-ours tables, figures.

The command modules :mod:`sim.commands.bandit` and :mod:`sim.commands.bandit_convergence` parse options
and call these; nothing here reads ``argparse`` namespaces.
"""
