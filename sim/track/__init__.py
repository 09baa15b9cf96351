"""Race tracks: piece geometry, tracks, track scenario specs and the pymunk world (thesis 5.1–5.2)."""
