"""The run-time learner on the simulator: an experiment's empty table and env (experiment), the page's playground data."""
