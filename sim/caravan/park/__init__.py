"""Backing the caravan into a pitch (issue 28): ``steer caravan park PITCH``."""
