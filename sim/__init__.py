"""Steer's physics, tracks, envs, rendering and the ``steer`` command."""
