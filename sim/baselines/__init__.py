"""``steer baselines``: Stable-Baselines3's DQN and PPO beside tabular SARSA(0) on the same Gymnasium env.

:mod:`~sim.baselines.problems` (the env and its validation starts), :mod:`~sim.baselines.training`
(one learner, one seed, one budget), :mod:`~sim.baselines.hyperparams` (cited settings) and
:mod:`~sim.baselines.report` (``baselines.md`` and the figure); the lap task's counterparts
:mod:`~sim.baselines.lap` (env, learning starts, flying-lap validation, the lap-time ratio),
:mod:`~sim.baselines.lap_training` and :mod:`~sim.baselines.lap_report`. torch and stable-baselines3 are
imported only when a deep learner runs (the ``[baselines]`` extra).
"""
