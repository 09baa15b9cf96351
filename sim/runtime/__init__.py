"""The run-time learner on the simulator: an experiment's empty table and env, the playground's data."""
